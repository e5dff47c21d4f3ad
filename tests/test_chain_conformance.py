"""The lake frame (water -> fog -> FXAA) on all seven backends: each pass and the final image
against the NumPy reference's chain; and the harness's wiring (a pass reads the previous output)."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from watergraph.conformance.chain import conform_frame
from watergraph.harness.chain import render_frame
from watergraph.harness.fixtures import scene_inputs
from watergraph.harness.render import BACKENDS, render

from .conftest import IN_CI, ROOT

sys.path.insert(0, str(ROOT / "examples"))
import lake_frame

SIZE = (64, 48)


def test_each_pass_reads_the_previous_pass_output():
    images = render_frame(lake_frame.lake_frame, "numpy", size=SIZE)
    assert len(images) == 3
    fog_alone = render(lake_frame.lake_fog, "numpy", size=SIZE, inputs=lambda program, size, convention: {
        **scene_inputs(program, size, convention), "frame_color": images[0]})
    assert np.array_equal(fog_alone, images[1])
    assert not np.array_equal(images[1], images[0])  # the fog did something


@pytest.fixture(scope="module")
def lake_results() -> dict:
    results, _ = conform_frame(lake_frame.lake_frame, list(BACKENDS), SIZE)
    return {r.backend: r for r in results}


@pytest.mark.browser  # its lake_results fixture renders on every backend
@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
def test_the_lake_frame_agrees_pass_by_pass(lake_results, backend):
    result = lake_results[backend]
    if result.status == "unavailable":
        if IN_CI:
            pytest.fail(f"{backend} is required under CI=true: {result.note}")
        pytest.skip(f"{backend} unavailable (outside CI): {result.note}")
    assert result.status == "pass", (result.note, result.final_problems, [(p.name, p.problems) for p in
                                                                          result.passes])
    assert [p.name for p in result.passes] == ["lake_water", "lake_fog", "lake_fxaa"]
