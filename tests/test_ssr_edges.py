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

from .ssr_edge_scenes import NEAR_EXIT, SCENES, near_edges, projection, render, tally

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


def test_a_thin_target_near_the_screen_exit_is_hit():
    """NEAR_EXIT at 128 x 128: the reflected segments run 40 m, mostly off screen, so the stride comes from
    the part that stays on it. Each target pixel's segment is computed here in float64 (reflect, project,
    the slab rule): only about a third lies on screen, so 64 taps along all of it would be 4.3 to 4.6
    pixels apart, against 1.5 to 1.6 along the clipped part; the plank's image is 6 pixels high, and
    the ray crosses the plank inside it, leaving a window of a few pixels between the crossing and the
    image's top edge where a tap must land. With the clip every ray the truth sees hit the plank is a hit
    (measured 156 of 156); without it, 0 of 156."""
    size = 128
    inputs, truth = render(NEAR_EXIT, size)
    on_plank = truth["water"] & np.all(truth["visible"], axis=0) & (truth["label"] == 1)
    start = inputs["view_position"].astype(np.float64)[on_plank]
    normal = np.array(NEAR_EXIT.water_normal) / np.linalg.norm(NEAR_EXIT.water_normal)
    view = start / np.linalg.norm(start, axis=-1, keepdims=True)
    ray = view - 2.0 * (view @ normal)[:, None] * normal

    def pixel(point: np.ndarray) -> np.ndarray:
        clip = np.c_[point, np.ones(len(point))] @ projection().T
        return (clip[:, :2] / clip[:, 3:] * 0.5 + 0.5) * size

    begin, delta = pixel(start), pixel(start + 40.0 * ray) - pixel(start)
    room = np.where(delta >= 0, size - begin, begin)
    on_screen = np.minimum((room / np.abs(delta)).min(axis=1), 1.0)
    assert on_plank.sum() > 100 and on_screen.max() < 0.4  # the segments run far off the top of the screen

    out = wg.evaluate(wg.compile_graph(ssr_graph()), inputs, (size, size))
    target, frame = tally(truth, out, on_plank), tally(truth, out, truth["water"])
    print(f"plank: {target}; whole frame: {frame}")
    assert target.hits >= 0.95 * on_plank.sum(), str(target)
    assert frame.false_hits == 0, str(frame)
