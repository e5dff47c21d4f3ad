"""examples/boat.py: the boat's waterline, sampled by the emitted js module, lies on the rendered water.

The rendered surface is the boat_water material's own vertex stage on a fine mesh around the boat
(320 x 320 quads over 13 m: the linear interpolation between displaced vertices departs from the
waves by at most curvature * h^2 / 8 = 0.25 /m * (0.04 m)^2 / 8 = 5e-5 m), drawn from straight above
with its world height as colour, read back in float32 and interpolated bilinearly at each hull
point (the same curvature bound per pixel). The js heights come from gerstner_height, whose
undisplaced-point solve is bounded by nodes.waves.rest_point_error_bound. Tolerance: 1e-3 m.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.js import write_js_module
from watergraph.harness.mesh import plane_mesh, render_material_moderngl, surface_height_material, top_down_inputs
from watergraph.nodes.buoyancy import HULL_POINTS, hull_water_plane

from .conftest import ROOT, need
from .test_js_target import call_in_node

sys.path.insert(0, str(ROOT / "examples"))
import boat

CENTER = (1234.5, -987.25)  # far from the origin, late in the hour: the large phases
YAW = 0.6
TIME = 3599.0
HALF = 5.0
PIXELS = 256


def bilinear(image: np.ndarray, x: float, z: float) -> float:
    """The image value at world (x, z), from the pixel centres of :func:`top_down_inputs`'s camera."""
    column = (x - (CENTER[0] - HALF)) / (2 * HALF) * PIXELS - 0.5
    row = (z - (CENTER[1] - HALF)) / (2 * HALF) * PIXELS - 0.5
    c0, r0 = int(np.floor(column)), int(np.floor(row))
    fc, fr = column - c0, row - r0
    patch = image[r0:r0 + 2, c0:c0 + 2, 0].astype(np.float64)
    return float((patch[0, 0] * (1 - fc) + patch[0, 1] * fc) * (1 - fr) + (patch[1, 0] * (1 - fc) + patch[1, 1]
                                                                         * fc) * fr)


@pytest.fixture(scope="module")
def js_module(tmp_path_factory) -> Path:
    return Path(write_js_module(boat.CPU_FUNCTIONS, str(tmp_path_factory.mktemp("boat") / "boat.js"))[0])


def test_the_sampled_waterline_lies_on_the_rendered_surface(js_module, gl_context):
    program = wg.compile_graph(surface_height_material(boat.boat_water))
    mesh = plane_mesh(320, HALF + 1.5, center=CENTER)  # larger than the view: the waves move its edges inward
    inputs = top_down_inputs(CENTER, HALF, "gl", TIME)
    image = need(lambda: render_material_moderngl(program, inputs, (PIXELS, PIXELS), mesh), "moderngl")
    assert (image[..., 3] == 1.0).all()  # the water covers the whole view
    calls = [("hull_point_world", [list(CENTER), YAW, list(point)]) for point in HULL_POINTS]
    world_points = call_in_node(js_module, calls)
    heights = call_in_node(js_module, [("gerstner_height", [w, TIME, 1.0]) for w in world_points])
    rendered = [bilinear(image, x, z) for x, z in world_points]
    print(f"waterline vs rendered surface: max {np.abs(np.array(heights) - np.array(rendered)).max():.2e} m")
    assert np.abs(np.array(heights) - np.array(rendered)).max() < 1e-3
    assert np.ptp(heights) > 0.05  # the hull spans real waves, not a flat patch


def test_the_boat_pose_is_the_same_in_node_and_in_sample(js_module):
    js = np.array(call_in_node(js_module, [("hull_water_plane", [list(CENTER), YAW, TIME, 1.0])])[0])
    sampled = wg.sample(hull_water_plane, center_xz=np.array(CENTER, np.float32), yaw=YAW, time=TIME,
                        amplitude_scale=1.0)
    assert np.abs(js - sampled).max() < 1e-4
