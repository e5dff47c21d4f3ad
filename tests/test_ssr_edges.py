"""SSR near silhouettes, judged by float64 ray casting on the analytic scenes of ``ssr_edge_scenes``.

Bounds (stated per scene, 256 x 256, NumPy reference): no false hit near an edge, and at most 2 in
the whole frame (a ray running along a silhouette within a hundredth of a pixel); misses of a visible
point at most 1.5% of the water pixels whose ray rises (the rays that pass within one stride of an
edge: the march cannot tell them from a crossing, and reports a miss rather than a hit on the edge).
"""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg
from watergraph.nodes.ssr import screen_reflection

from .ssr_edge_scenes import SCENES, near_edges, render, tally

SIZE = 256


def ssr_graph() -> wg.Graph:
    def body() -> wg.Value:
        return screen_reflection(wg.view_position(), wg.normalize(wg.view_normal()), wg.vec3(0.0, 1.0, 0.0), 40.0,
                                 1.0, 1.5, 0.02)

    return wg.trace_graph(body)


@pytest.fixture(scope="module")
def program() -> wg.Program:
    return wg.compile_graph(ssr_graph())


@pytest.mark.parametrize("name", sorted(SCENES))
def test_no_false_hits_near_silhouettes_and_few_misses(program, name):
    inputs, truth = render(SCENES[name], SIZE)
    out = wg.evaluate(program, inputs, (SIZE, SIZE))
    water = truth["water"]
    edges = near_edges(truth)
    everywhere, near = tally(truth, out, water), tally(truth, out, edges)
    assert edges.sum() > 500, "the scene has silhouettes in the reflection"
    assert near.false_hits == 0, str(near)
    assert everywhere.false_hits <= 2, str(everywhere)
    assert everywhere.misses <= 0.015 * water.sum(), str(everywhere)
    assert everywhere.hits >= 0.9 * np.sum(np.all(truth["visible"], axis=0) & water), str(everywhere)


def test_the_truth_sees_both_directions_of_silhouette():
    """The board hides part of the back wall (the truth has unseen points); the low wall hides none."""
    _, board = render(SCENES["board"], 64)
    _, low_wall = render(SCENES["low_wall"], 64)
    assert np.sum(board["water"] & ~np.all(board["visible"], axis=0)) > 0
    assert np.sum(low_wall["water"] & ~np.any(low_wall["visible"], axis=0)) == 0
