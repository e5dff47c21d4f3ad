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
from watergraph.nodes import buoyancy
from watergraph.nodes.buoyancy import HULL_POINTS, hull_water_plane
from watergraph.nodes.waves import gerstner_height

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


def least_squares_pose(center: tuple[float, float], yaw: float, heights: np.ndarray) -> np.ndarray:
    """(heave, pitch, roll) of the float64 least-squares plane h = heave + x tan(pitch) + z tan(roll)
    through ``heights`` at the body-space HULL_POINTS (numpy.linalg.lstsq, not the node's weights)."""
    design = np.array([[1.0, x, z] for x, z in HULL_POINTS])
    (heave, slope_x, slope_z), *_ = np.linalg.lstsq(design, heights, rcond=None)
    return np.array([heave, np.arctan(slope_x), np.arctan(slope_z)])


def hull_world_points(center: tuple[float, float], yaw: float) -> np.ndarray:
    """World (x, z) of each hull point, in float64: x along (cos yaw, sin yaw), z along (-sin yaw, cos yaw)."""
    forward, starboard = np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)])
    return np.array([np.array(center) + forward * x + starboard * z for x, z in HULL_POINTS])


@pytest.mark.parametrize("center, yaw, time", [(CENTER, YAW, TIME), ((3.0, -2.0), -2.3, 17.25)])
def test_the_pose_is_the_least_squares_plane_of_the_hull_heights(js_module, center, yaw, time):
    """hull_water_plane, through wg.sample and the emitted js, against a float64 lstsq fit of the
    Gerstner heights sampled at the hull points (world points placed here, in float64).

    Tolerance 1e-4 (m, rad): the node places its points in float32, rounded by up to 6.1e-5 m at 1234 m,
    where the surface's slope (at most sum k A = 0.30) moves a height by up to 1.8e-5 m; the fit's
    weights (at most 0.27 /m in magnitude, 8 points) carry that to under 4e-5. Measured: 1.2e-6 (sample)
    and 4.2e-6 (js). Fitting the first point only moves the pose by 0.48 and 0.15 m here."""
    world = hull_world_points(center, yaw)
    heights = wg.sample(gerstner_height, world_xz=world.astype(np.float32), time=time,
                        amplitude_scale=1.0).astype(np.float64)
    assert np.ptp(heights) > 0.02  # the hull spans real waves
    expected = least_squares_pose(center, yaw, heights)
    sampled = wg.sample(hull_water_plane, center_xz=np.array(center, np.float32), yaw=yaw, time=time,
                        amplitude_scale=1.0)
    js = np.array(call_in_node(js_module, [("hull_water_plane", [list(center), yaw, time, 1.0])])[0])
    off = np.abs(sampled - expected).max(), np.abs(js - expected).max()
    print(f"pose {expected}: wg.sample off by {off[0]:.1e}, js by {off[1]:.1e}")
    assert np.abs(sampled - expected).max() < 1e-4
    assert np.abs(js - expected).max() < 1e-4


WAVE_AMPLITUDE, WAVE_LENGTH, WAVE_ANGLE = 0.5, 200.0, 0.4  # m, m, rad: a long swell, crests 200 m apart


@wg.function
def planar_wave_height(world_xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.float:
    """One straight-crested wave A sin(k d.x - omega t), at rest phase 0 at the origin at t = 0."""
    k = 2.0 * np.pi / WAVE_LENGTH
    direction = wg.vec2(float(np.cos(WAVE_ANGLE)), float(np.sin(WAVE_ANGLE)))
    return amplitude_scale * WAVE_AMPLITUDE * wg.sin(k * wg.dot(direction, world_xz) - np.sqrt(9.81 * k) * time)


@pytest.mark.parametrize("yaw", [0.0, 0.9, -2.2])
def test_one_planar_wave_gives_its_closed_form_pitch_and_roll(monkeypatch, yaw):
    """hull_water_plane's own body, traced afresh over one planar wave (instead of the Gerstner sea): at a
    node of the wave (h = 0 at the hull's centre) the surface is h = A sin(k d.r), r the offset from the
    centre, whose tangent plane gives heave 0, tan(pitch) = A k d.forward, tan(roll) = A k d.starboard.

    Tolerance: the plane through A sin(k d.r) departs from its tangent by at most A (k R)^3 / 6 at the
    hull points (no quadratic term at a node), R = 2.2 m the farthest point; the least-squares fit carries
    that through each row of its weights (sum of magnitudes, computed here), plus 1e-6 for float32."""
    monkeypatch.setattr(buoyancy, "gerstner_height", planar_wave_height)
    plane = wg.function(hull_water_plane.fn)  # a fresh trace that calls the wave above
    k = 2.0 * np.pi / WAVE_LENGTH
    direction = np.array([np.cos(WAVE_ANGLE), np.sin(WAVE_ANGLE)])
    forward, starboard = np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)])
    found = wg.sample(plane, center_xz=np.zeros(2, np.float32), yaw=yaw, time=0.0, amplitude_scale=1.0)
    expected = np.array([0.0, np.arctan(WAVE_AMPLITUDE * k * direction @ forward),
                         np.arctan(WAVE_AMPLITUDE * k * direction @ starboard)])
    radius = max(np.hypot(x, z) for x, z in HULL_POINTS)
    weights = np.linalg.pinv(np.array([[1.0, x, z] for x, z in HULL_POINTS]))
    bound = np.abs(weights).sum(axis=1) * WAVE_AMPLITUDE * (k * radius) ** 3 / 6.0 + 1e-6
    assert abs(expected[1]) + abs(expected[2]) > 0.01  # the wave tilts the hull both ways
    assert np.all(np.abs(found - expected) <= bound), (found, expected, bound)
