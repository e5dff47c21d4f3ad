"""Closed-form checks of the post-process nodes (fog, FXAA), by the NumPy reference evaluator.

Fog: the optical depth of exponential height fog along a straight segment, integrated here in
float64 (by the closed form and, independently, by a 4000-step midpoint rule). FXAA: fixed points
(flat and sub-threshold images are returned unchanged) and, on aliased straight edges, the error
against the exact pixel coverage (computed by 32 x 32 supersampling of the half-plane).
"""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg
from watergraph.harness.fixtures import Camera, window_depth
from watergraph.nodes.antialias import fxaa
from watergraph.nodes.fog import depth_fog

FOG = {"fog_density": 0.08, "fog_height_falloff": 0.3, "fog_base_height": 0.5, "fog_color": (0.9, 0.8, 0.7)}


def numeric_optical_depth(eye: np.ndarray, point: np.ndarray, density: float, falloff: float, base: float) -> float:
    steps = 4000
    s = (np.arange(steps) + 0.5) / steps
    heights = eye[1] + (point[1] - eye[1]) * s
    return float(np.sum(density * np.exp(-falloff * (heights - base))) * np.linalg.norm(point - eye) / steps)


@pytest.fixture(scope="module")
def fog_frame():
    width, height = 24, 16
    camera = Camera(position=(0.0, 3.0, 6.0), target=(0.0, 0.0, -4.0))
    projection = camera.projection(width / height, "gl")
    rng = np.random.default_rng(3)
    view_depth = rng.uniform(1.0, 60.0, (height, width))
    view_depth[:4, :] = np.inf  # the top rows are sky
    colour = rng.uniform(0.0, 1.0, (height, width, 4)).astype(np.float32)
    inputs = {
        "frame_color": colour, "scene_depth": window_depth(view_depth, projection, "gl"),
        "projection": projection, "inverse_projection": np.linalg.inv(projection), "view": camera.view_matrix(),
        "inverse_view": np.linalg.inv(camera.view_matrix()), "camera_position": np.array(camera.position), **FOG,
    }
    out = wg.evaluate(wg.graph(depth_fog), inputs, (width, height))
    return camera, projection, view_depth, colour, out


def test_fog_matches_the_integrated_optical_depth(fog_frame):
    camera, projection, view_depth, colour, out = fog_frame
    height, width = view_depth.shape
    eye = np.array(camera.position)
    to_world = np.linalg.inv(camera.view_matrix())
    checked = 0
    for row in range(4, height, 3):
        for col in range(0, width, 5):
            u, v = (col + 0.5) / width, 1 - (row + 0.5) / height
            z = view_depth[row, col]
            view_point = np.array([(2 * u - 1) * z / projection[0, 0], (2 * v - 1) * z / projection[1, 1], -z])
            point = (to_world @ np.append(view_point, 1.0))[:3]
            tau = numeric_optical_depth(eye, point, FOG["fog_density"], FOG["fog_height_falloff"],
                                        FOG["fog_base_height"])
            keep = np.exp(-tau)
            expected = np.array(FOG["fog_color"]) * (1 - keep) + colour[row, col, :3] * keep
            # float32 depth-buffer unprojection of depths up to 60 m: 1e-4 relative on the distance
            assert np.allclose(out[row, col, :3], expected, atol=2e-4), (row, col)
            checked += 1
    assert checked > 10
    assert np.array_equal(out[..., 3], colour[..., 3])  # alpha passes through


def test_the_sky_is_not_fogged(fog_frame):
    *_, colour, out = fog_frame
    assert np.array_equal(out[:4], colour[:4])


def test_no_height_falloff_is_plain_distance_fog():
    """falloff 0: 1 - exp(-density d) of fog colour, on a level view straight ahead."""
    projection = Camera().projection(1.0, "gl")
    distances = np.array([[2.0, 10.0, 40.0, 80.0]])
    inputs = {"frame_color": np.zeros((1, 4, 4), np.float32), "scene_depth": window_depth(distances, projection, "gl"),
              "projection": projection, "inverse_projection": np.linalg.inv(projection), **FOG,
              "fog_height_falloff": 0.0, "fog_color": (1.0, 1.0, 1.0)}
    out = wg.evaluate(wg.graph(depth_fog), inputs, (4, 1))
    centres = (np.arange(4) + 0.5) / 4 * 2 - 1  # pixel centres are off axis: the distance is the ray length
    length = distances[0] * np.sqrt(1 + (centres / projection[0, 0]) ** 2)
    assert np.allclose(out[0, :, 0], 1 - np.exp(-FOG["fog_density"] * length), atol=2e-5)


def image(values: np.ndarray) -> np.ndarray:
    """A grey (H, W) array, top row first, as an RGBA frame."""
    rgb = np.repeat(values[:, :, None], 3, axis=2)
    return np.concatenate([rgb, np.ones((*values.shape, 1))], axis=2).astype(np.float32)


def test_fxaa_keeps_flat_and_low_contrast_images():
    flat = image(np.full((8, 8), 0.4))
    assert np.array_equal(wg.evaluate(wg.graph(fxaa), {"frame_color": flat}, (8, 8)), flat)
    # a step of 0.04 is below the 0.05 minimum threshold: kept
    step = image(np.where(np.arange(8)[None, :] < 4, 0.30, 0.34) * np.ones((8, 1)))
    assert np.array_equal(wg.evaluate(wg.graph(fxaa), {"frame_color": step}, (8, 8)), step)


@pytest.mark.parametrize("slope", [0.25, 1.0, 4.0])
def test_fxaa_brings_an_aliased_edge_closer_to_its_coverage(slope):
    size, offset, n = 48, 17.3, 32
    centres = np.arange(size) + 0.5
    x, y = np.meshgrid(centres, centres)  # y up: row 0 here is the bottom row
    aliased = (y < offset + slope * x).astype(float)
    sub = (np.arange(n) + 0.5) / n - 0.5
    coverage = np.mean([(y + b < offset + slope * (x + a)) for a in sub for b in sub], axis=0)
    out = wg.evaluate(wg.graph(fxaa), {"frame_color": image(aliased[::-1])}, (size, size))[::-1, :, 0]
    band = (coverage > 0) & (coverage < 1)
    before, after = np.abs(aliased - coverage)[band].mean(), np.abs(out - coverage)[band].mean()
    assert after < 0.8 * before, (before, after)
    assert np.all(out >= 0) and np.all(out <= 1)
