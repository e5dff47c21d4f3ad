"""examples/harbour.py: the full-screen ``harbour`` on every backend at its tolerance (what
``watergraph conformance examples/harbour.py --graph harbour`` checks), and its material on every target.

The conformance scene holds a hull volume (fixtures.HULL_VOLUME) floating in the water, so the mask
takes part: where its front face is nearer than the water, the reference shows the scene, not water
(counted below against the same graph given no hull).
"""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest

import watergraph as wg
from watergraph.conformance.metrics import compare, failures, tolerance_for
from watergraph.emit import compile_to_files
from watergraph.harness.fixtures import scene_inputs
from watergraph.harness.render import BACKENDS, render

from .conftest import ROOT, need

sys.path.insert(0, str(ROOT / "examples"))
import harbour

SIZE = (128, 96)
_reference: dict[str, np.ndarray] = {}


def reference() -> np.ndarray:
    if "gl" not in _reference:
        _reference["gl"] = render(harbour.harbour, "numpy", size=SIZE)
    return _reference["gl"]


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
def test_harbour_agrees_on_every_backend(backend):
    image = need(lambda: render(harbour.harbour, backend, size=SIZE), backend)
    assert failures(compare(reference(), image), tolerance_for(harbour.harbour.tolerance)) == []


@pytest.mark.gpu
@pytest.mark.browser
def test_the_harbour_material_agrees_on_every_backend_on_its_clipmap():
    """harbour_water through conformance as ``watergraph conformance examples/harbour.py`` runs it: on
    the clipmap of CONFORMANCE_MESH, seen by the mesh camera, compared on the pixels its reference
    raster marks reliable, at the default tolerance."""
    from watergraph.conformance.run import conform_graph, conformance_meshes

    meshes = conformance_meshes([harbour.harbour_water], harbour.CONFORMANCE_MESH)
    result, images = conform_graph(harbour.harbour_water, list(BACKENDS), SIZE, None, mesh=meshes["harbour_water"])
    assert (images["numpy"][..., 3] > 0.5).mean() > 0.5  # the sea covers most of the view: not vacuous
    for backend in result.backends:
        if backend.status == "unavailable":
            need(lambda b=backend: (_ for _ in ()).throw(wg.errors.BackendUnavailable(b.note)), backend.backend)
        assert backend.status == "pass", (backend.backend, backend.problems, backend.note)


def test_the_conformance_scene_masks_water_inside_the_hull():
    def without_hull(program, size, convention):
        inputs = scene_inputs(program, size, convention)
        inputs["hull_depth"] = np.ones_like(inputs["hull_depth"])
        return inputs

    masked = reference()
    unmasked = render(harbour.harbour, "numpy", inputs=without_hull, size=SIZE)
    changed = np.abs(masked - unmasked).max(axis=2) > 2 / 255
    scene = render(harbour.harbour, "numpy", inputs=lambda p, s, c: {**scene_inputs(p, s, c),
                                                                    "view_normal": np.zeros((s[1], s[0], 3))},
                   size=SIZE)  # no water anywhere: the scene itself
    assert changed.sum() > 200  # the hull covers a real patch of water
    assert np.abs(masked[changed] - scene[changed]).max() <= 1e-6  # and there the scene shows, unchanged


def test_the_material_compiles_to_every_target(tmp_path):
    written = [os.path.basename(p) for p in compile_to_files(harbour.harbour_water, "all", str(tmp_path))]
    for suffix in (".vert", ".frag", ".es.vert", ".es.frag", ".wgsl", ".tsl.js"):
        assert f"harbour_water{suffix}" in written
    program = wg.compile_graph(harbour.harbour_water)
    assert {t.name for t in program.textures} >= {"hull_depth", "reflection", "scene_color", "scene_depth"}


@pytest.mark.parametrize("graph", [harbour.harbour, harbour.harbour_water], ids=lambda g: g.name)
def test_no_subexpression_is_printed_twice(graph):
    from watergraph.backends.registry import TARGETS, emit_all

    from .duplication import duplicated, function_bodies, ir_copies

    program = wg.compile_graph(graph)
    for target, source in emit_all(program, sorted(TARGETS)).items():
        emitter = TARGETS[target].emitter(program)
        allowed = {emitter.expr(e) for group in ir_copies(program) for e in group}
        assert function_bodies(source), target
        assert duplicated(source, 8, allowed) == [], target
