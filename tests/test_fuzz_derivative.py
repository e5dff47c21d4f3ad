"""The derivative tier of the fuzzer in CI: random differentiable graphs (tests/fuzzing/generator.py
without the ops that have no derivative) must differentiate exactly and render alike.

Fixed seeds, a few seconds: :data:`EXACT_SEEDS` graphs against float64 central differences, the
first :data:`RENDERED_SEEDS` of them also rendered on moderngl and wgpu. ``bench/fuzz_derivative.py``
runs any number, the browsers too. The tolerance and the conditioning rule are argued in
``tests/fuzzing/derivatives.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

from .fuzzing.derivatives import MIN_COMPARED, compare_with_differences, generate_case
from .fuzzing.generator import RandomChooser
from .fuzzing.oracles import CPU_BACKENDS, check

EXACT_SEEDS = 40
RENDERED_SEEDS = 4


@pytest.fixture(scope="module")
def cpu_backends(gl_context, wgpu_device):
    return CPU_BACKENDS


def test_random_graphs_differentiate_as_their_float64_central_differences():
    compared, moving = 0, 0
    for seed in range(EXACT_SEEDS):
        case = generate_case(RandomChooser(seed))
        result = compare_with_differences(case)
        failing = np.argwhere(result.failing)
        assert len(failing) == 0, (
            f"seed {seed}: {len(failing)} values off, first at pixel/channel {failing[0].tolist()}: derived "
            f"{result.derived[tuple(failing[0])]!r}, central differences {result.differences[tuple(failing[0])]!r} "
            f"+- {result.tolerance[tuple(failing[0])]!r}\n{case.derived.text}")
        if result.fraction >= MIN_COMPARED:
            compared += 1
            moving += bool(np.abs(np.where(result.compared, result.derived, 0.0)).max() > 1e-6)
    # the sample means something: most graphs are well-conditioned and half depend on p at all
    assert compared >= 0.8 * EXACT_SEEDS and moving >= 0.4 * EXACT_SEEDS, (compared, moving)


@pytest.mark.parametrize("seed", range(RENDERED_SEEDS))
def test_random_derived_graphs_render_as_in_numpy(seed, cpu_backends):
    verdict = check(generate_case(RandomChooser(seed)).derived, cpu_backends, validate=False, metamorphic=False)
    assert verdict.failures == [], "\n".join(f"{f.stage}: {f.message[:600]}" for f in verdict.failures)
