"""The fringe test (see ``fringe_scene``): MSAA resolved before the fog leaves a dark fringe along
silhouettes; single-sampled geometry, fog, then the FXAA graph leaves none -- on every backend."""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg
from watergraph.harness.chain import render_frame
from watergraph.harness.fixtures import Camera
from watergraph.harness.render import BACKENDS
from watergraph.nodes.antialias import fxaa
from watergraph.nodes.fog import depth_fog

from .conftest import need
from .fringe_scene import (
    CARD_DEPTH,
    CARD_GREY,
    DENSITY,
    FOG_GREY,
    HILL_DEPTH,
    HILL_GREY,
    fringe_count,
    on_card,
    predicted_msaa_fringe,
    scene,
    silhouette,
)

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


def coverage_weighted(size: tuple[int, int], samples: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """Each pixel's card coverage (a samples x samples grid of its area) and the coverage-weighted
    fogged grey ``c fog(card) + (1 - c) fog(hill)``, the fog's closed form along each pixel's own ray
    (distance fog: keep exp(-density * depth * |ray|), ray = ((2u - 1) / P00, (2v - 1) / P11, -1))."""
    width, height = size
    cols, rows = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    y_up = height - rows
    offsets = (np.arange(samples) + 0.5) / samples - 0.5
    coverage = np.mean([on_card(cols + dx, y_up + dy, width, height) for dx in offsets for dy in offsets], axis=0)
    projection = Camera(position=(0.0, 0.0, 0.0), target=(0.0, 0.0, -1.0)).projection(width / height, "gl")
    ray = np.sqrt(((2 * cols / width - 1) / projection[0, 0]) ** 2 + ((2 * y_up / height - 1) / projection[1, 1]) ** 2
                  + 1.0)

    def fogged(grey: float, depth: float) -> np.ndarray:
        keep = np.exp(-DENSITY * depth * ray)
        return grey * keep + FOG_GREY * (1 - keep)

    return coverage, coverage * fogged(CARD_GREY, CARD_DEPTH) + (1 - coverage) * fogged(HILL_GREY, HILL_DEPTH)


@pytest.mark.parametrize("backend", BACKENDS)
def test_fxaa_blends_the_medium_contrast_edge_towards_its_coverage(backend):
    """FXAA after the fog really anti-aliases the card's edge (fogged 0.29 against 0.76), not just adds no fringe.

    * Off the silhouette every pixel keeps the fog's value (within the 1/255 of the RGBA8 frame between passes).
    * It changes more than half of the silhouette's pixels (measured: 190 of 304 on every backend). Each
      one with a neighbour of the other side must leave FXAA's early exit: a corner's 2x2 mean differs from
      the centre's luma by at least (0.76 - 0.29) / 4 = 0.12, above max(0.05, 0.125 * 0.76) = 0.095.
    * On the partly covered pixels its result lies nearer the coverage-weighted grey (16 x 16 samples a
      pixel, computed above) than the single-sampled fog's does: the mean distance falls by more than a
      quarter (measured 0.088 -> 0.051, a ratio of 0.58, on every backend). A no-op FXAA keeps the ratio at 1."""
    passes = need(lambda: render_frame(FOG_THEN_FXAA, backend,
                                       lambda program, size, convention: scene(size, False, convention)[0], SIZE),
                  backend)
    fogged, anti_aliased = passes[1][..., 0].astype(np.float64), passes[2][..., 0].astype(np.float64)
    edge, _ = silhouette(SIZE)
    changed = np.abs(anti_aliased - fogged) > 1.0 / 255.0
    coverage, weighted = coverage_weighted(SIZE)
    partial = (coverage > 0) & (coverage < 1)
    before, after = (np.abs(image - weighted)[partial].mean() for image in (fogged, anti_aliased))
    print(f"{backend}: {int(changed[edge].sum())} of {int(edge.sum())} silhouette pixels changed; "
          f"distance to the coverage-weighted grey {before:.3f} -> {after:.3f} over {int(partial.sum())} pixels")
    assert partial.sum() > 100 and edge.sum() > 250
    assert not changed[~edge].any()
    assert changed[edge].mean() > 0.5
    assert after < 0.75 * before
