"""The wake's slopes (nodes/wake.py) are the gradient of its own height, checked in float64 NumPy.

Why the plane wave's slope is not the surface's. One ring's height is h = W cos(phi) with the
amplitude W = A alive fade band(x) hull(cos_theta(x)) and the phase phi = k(x) r - omega(x) tau,
r = |x - P|, n = (x - P) / r, k = g / c^2, omega = g / c, c = U cos_theta + 1e-3 (above the clamp
0.35 U). Its exact gradient is

    grad h = cos(phi) grad W - W sin(phi) grad phi,
    grad W = W (-2 off / w) m + A alive fade band hull'(cos_theta) grad cos_theta,
    grad cos_theta = (heading - cos_theta n) / r,
    grad phi = k n + r grad k - tau grad omega = k n + k (tau - 2 r / c) U grad cos_theta,

with off = (|x - C| - R) / w the distance off the ring in band widths and m the unit vector from
the ring's centre C. The plane wave's (WKB) slope keeps only -W sin(phi) k n. That is the leading
term only when the other three are smaller by a large factor: the band's term is 2 off / (k w)
of it and the hull's hull' / (k r hull) of it, so WKB needs k w >> 1 and k r >> 1. Here
k w = g w / c^2 is 0.29 for the fastest (cos_theta = 1) waves of a 5.25 m/s boat with w = 0.8 m
(wavelength 17.6 m against a 0.8 m band) and 2.3 at the clamp: the neglected terms are as large
as the kept one, everywhere, so the hand-written slopes were a wrong normal, not an approximation
that holds in the node's own range. (The phase's direction term vanishes on the ring's centre line,
where r = c tau / 2: that is the stationary phase that puts the energy on the ring; across the band
it does not.) The height itself is continuous in x (step() acts on time only, mod() wraps a phase
that cos and sin forget, the max() clamp and the smoothstep are continuous), except at each
sample's origin P, where the phase -omega(theta) tau depends on the direction alone: there the
gradient grows as 1 / r, which the exact slope shows and the central differences below see too
(their step-halving error estimate widens the tolerance there).

The reference is a float64 NumPy transcription of the height, differentiated by central
differences, not anything watergraph computes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import watergraph as wg
from watergraph.nodes.wake import GRAVITY, MIN_PHASE_SPEED, PATH_SAMPLES, kelvin_wake, wake_normal

RESOLUTION = 96
HALF = 12.0  # the window is |x|, |z| < 12 m
NOW = 1.25
ARC = np.array([(6.0 * math.cos(0.35 * k), -4.0 + 6.0 * math.sin(0.35 * k), NOW - 0.4 * k, 1.0 if k < 14 else 0.0)
                for k in range(PATH_SAMPLES)])  # a turning boat at 5.25 m/s, two slots unused
STRAIGHT = np.array([(-5.0 * 0.5 * k, 0.0, NOW - 0.5 * k, 1.0) for k in range(PATH_SAMPLES)])


def _smoothstep(edge0: float, edge1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def wake_height(x: np.ndarray, z: np.ndarray, time: float, path: np.ndarray, amplitude: float = 0.06,
                ring_width: float = 0.8, lifetime: float = 8.0) -> np.ndarray:
    """The wake's height (m) in float64, from the model in nodes/wake.py's docstring."""
    height = np.zeros_like(x)
    last = len(path) - 1
    for i, sample in enumerate(path):
        older, newer = path[min(i + 1, last)], path[max(i - 1, 0)]
        since = time - sample[2]
        alive = float(since >= 0.0) * sample[3]
        age = max(since, 0.0)
        velocity = (newer[:2] - older[:2]) / max(newer[2] - older[2], 1e-3)
        speed = math.hypot(*velocity)
        heading = velocity / max(speed, 1e-4)
        radius = 0.25 * speed * age
        centre = sample[:2] + heading * radius
        off_ring = (np.hypot(x - centre[0], z - centre[1]) - radius) / ring_width
        fade = math.exp(-age / lifetime) * math.sqrt(ring_width / (ring_width + radius))
        distance = np.hypot(x - sample[0], z - sample[1])
        cos_theta = ((x - sample[0]) * heading[0] + (z - sample[1]) * heading[1]) / np.maximum(distance, 1e-4)
        phase_speed = np.maximum(speed * cos_theta, speed * MIN_PHASE_SPEED) + 1e-3
        phase = GRAVITY / phase_speed**2 * distance - GRAVITY / phase_speed * age
        wave = amplitude * alive * fade * np.exp(-off_ring**2) * _smoothstep(0.25, 0.5, cos_theta)
        height += wave * np.cos(phase)
    return height


def _differences(x: np.ndarray, z: np.ndarray, path: np.ndarray, step: float) -> np.ndarray:
    def d(dx: float, dz: float) -> np.ndarray:
        return (wake_height(x + dx, z + dz, NOW, path) - wake_height(x - dx, z - dz, NOW, path)) / (2.0 * step)

    return np.stack([d(step, 0.0), d(0.0, step)], axis=-1)


@wg.graph
def wake_window() -> wg.Value:
    """The wake's vec4(height, dh/dx, dh/dz, foam) over the window."""
    uv = wg.screen_uv()
    xz = wg.vec2(-HALF + 2.0 * HALF * uv.x, -HALF + 2.0 * HALF * uv.y)
    return kelvin_wake(xz, wg.time(), wg.uniform("boat_path", wg.array(wg.vec4, PATH_SAMPLES), 0.0))


@wg.graph
def wake_normal_window() -> wg.Value:
    """The wake's unit normal over the window."""
    uv = wg.screen_uv()
    xz = wg.vec2(-HALF + 2.0 * HALF * uv.x, -HALF + 2.0 * HALF * uv.y)
    wake = kelvin_wake(xz, wg.time(), wg.uniform("boat_path", wg.array(wg.vec4, PATH_SAMPLES), 0.0))
    return wg.vec4(wake_normal(wake), 0.0)


def _grid() -> tuple[np.ndarray, np.ndarray]:
    """The pixel centres' world x, z in the float32 the graph computes them in, row 0 at uv.y = 0."""
    u = ((np.arange(RESOLUTION, dtype=np.float32) + np.float32(0.5)) / np.float32(RESOLUTION))
    axis = (np.float32(-HALF) + np.float32(2.0 * HALF) * u).astype(np.float64)
    return np.meshgrid(axis, axis)


def _render(graph: wg.Graph, path: np.ndarray) -> np.ndarray:
    return wg.evaluate(graph, {"boat_path": path.astype(np.float32), "time": NOW}, (RESOLUTION, RESOLUTION))[::-1]


def _slope_tolerance(path: np.ndarray, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The float64 gradient and the tolerance on each component.

    Central differences err by h^2 f''' / 6; halving h cuts that by 4, so |D(h) - D(2h)| is three
    times D(h)'s error: the tolerance allows that (times 2) per point, which is large only near the
    samples' origins where the height's gradient goes as 1 / r. The rest is float32 evaluation: the
    phase reaches k r ~ 60 rad, whose float32 rounding (4e-6 rad) times the largest W k (0.7) and
    the slopes' own rounding give 1e-5 of the largest slope plus 3e-6.
    """
    fine, coarse = _differences(x, z, path, 1e-4), _differences(x, z, path, 2e-4)
    truncation = np.abs(fine - coarse) / 3.0
    return fine, 2.0 * truncation + 1e-5 * np.abs(fine).max() + 3e-6


@pytest.mark.parametrize("path", [ARC, STRAIGHT], ids=["turning", "straight"])
def test_height_matches_the_float64_transcription(path):
    """The transcription differentiated below is the node's height (so the slopes test means something)."""
    x, z = _grid()
    image = _render(wake_window, path)
    expected = wake_height(x, z, NOW, path)
    assert np.abs(expected).max() > 0.03  # the window shows the wake, not calm water
    # float32: the phase's rounding (4e-6 rad at 60 rad) times the amplitude (<= 0.12 summed)
    np.testing.assert_allclose(image[..., 0], expected, atol=2e-6)


@pytest.mark.parametrize("path", [ARC, STRAIGHT], ids=["turning", "straight"])
def test_slopes_are_the_gradient_of_the_height(path):
    x, z = _grid()
    image = _render(wake_window, path)
    gradient, tolerance = _slope_tolerance(path, x, z)
    gap = np.abs(image[..., 1:3] - gradient)
    worst = np.unravel_index(np.argmax(gap - tolerance), gap.shape)
    assert (gap <= tolerance).all(), (worst, gap[worst], tolerance[worst], gradient[worst])


def test_wake_normal_is_the_height_fields_normal():
    x, z = _grid()
    gradient, tolerance = _slope_tolerance(ARC, x, z)
    expected = np.stack([-gradient[..., 0], np.ones_like(x), -gradient[..., 1]], axis=-1)
    expected /= np.linalg.norm(expected, axis=-1, keepdims=True)
    normal = _render(wake_normal_window, ARC)[..., :3]
    # a unit normal moves by at most the slope vector's change (|d n / d slope| <= 1), plus float32 rounding
    allowed = math.sqrt(2.0) * tolerance.max(axis=-1) + 1e-6
    assert (np.abs(normal - expected).max(axis=-1) <= allowed).all()
