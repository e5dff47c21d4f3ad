"""The fringe test (see ``fringe_scene``): MSAA resolved before the fog leaves a dark fringe along
silhouettes; single-sampled geometry, fog, then the FXAA graph leaves none -- on every backend."""

from __future__ import annotations

import pytest

import watergraph as wg
from watergraph.harness.chain import render_frame
from watergraph.harness.render import BACKENDS
from watergraph.nodes.antialias import fxaa
from watergraph.nodes.fog import depth_fog

from .conftest import need
from .fringe_scene import fringe_count, predicted_msaa_fringe, scene, silhouette

SIZE = (64, 48)


@wg.graph
def resolved_scene() -> wg.Value:
    """The application's (resolved) scene colour, as the frame's first pass."""
    return wg.texture("scene_color", "color", doc="the scene, resolved").sample(wg.screen_uv())


FOG = wg.graph(depth_fog, name="fog")
FXAA = wg.graph(fxaa, name="fxaa")
MSAA_THEN_FOG = wg.frame("msaa_then_fog", resolved_scene, FOG)
FOG_THEN_FXAA = wg.frame("fog_then_fxaa", resolved_scene, FOG, FXAA)


def counts(backend: str) -> tuple[int, int]:
    def inputs(multisampled: bool):
        return lambda program, size, convention: scene(size, multisampled, convention)[0]

    msaa = render_frame(MSAA_THEN_FOG, backend, inputs(True), SIZE)[-1]
    fxaa_after = render_frame(FOG_THEN_FXAA, backend, inputs(False), SIZE)[-1]
    return fringe_count(msaa, SIZE), fringe_count(fxaa_after, SIZE)


def test_the_scene_has_a_long_silhouette_and_a_predicted_fringe():
    edge, coverage = silhouette(SIZE)
    assert edge.sum() > 100 and ((coverage > 0) & (coverage < 1)).sum() > 60
    assert predicted_msaa_fringe(SIZE) > 40


@pytest.mark.parametrize("backend", BACKENDS)
def test_msaa_before_fog_fringes_and_fxaa_after_fog_does_not(backend):
    with_msaa, with_fxaa = need(lambda: counts(backend), backend)
    assert with_msaa == predicted_msaa_fringe(SIZE), with_msaa
    assert with_fxaa == 0
