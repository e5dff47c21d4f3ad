"""The Kelvin wake node (nodes/wake.py): half-angle, fading with age, a turning path, all 7 backends."""

from __future__ import annotations

import math

import numpy as np
import pytest

import watergraph as wg
from watergraph.conformance.metrics import compare, failures, tolerance_for
from watergraph.harness.render import BACKENDS, render
from watergraph.nodes.wake import KELVIN_HALF_ANGLE, PATH_SAMPLES, boat_path, kelvin_envelope, kelvin_wake, wake_normal

from .conftest import need

SPEED, STEP, NOW = 5.0, 0.5, 10.0  # a boat at 5 m/s, one path sample every 0.5 s
X0, X1, Z0, Z1 = -30.0, 2.0, -14.0, 14.0  # the grid's world window (m); the boat is at the origin
GRID = (321, 281)  # 0.1 m cells


def _window_xz() -> wg.Value:
    uv = wg.screen_uv()
    return wg.vec2(X0 + (X1 - X0) * uv.x, Z0 + (Z1 - Z0) * uv.y)


@wg.graph
def wake_envelope_grid() -> wg.Value:
    """The wake's envelope (r) and its height, slopes and foam (g, b, a) over the window."""
    xz = _window_xz()
    path = boat_path()
    wake = kelvin_wake(xz, wg.time(), path)
    return wg.vec4(kelvin_envelope(xz, wg.time(), path), wake.x, wake.w, wake.y)


def _straight_path(strengths: np.ndarray | None = None) -> np.ndarray:
    ages = np.arange(PATH_SAMPLES) * STEP
    strength = np.ones(PATH_SAMPLES) if strengths is None else strengths
    return np.stack([-SPEED * ages, np.zeros(PATH_SAMPLES), NOW - ages, strength], axis=1)


def _grid_axes() -> tuple[np.ndarray, np.ndarray]:
    xs = X0 + (X1 - X0) * (np.arange(GRID[0]) + 0.5) / GRID[0]
    zs = Z0 + (Z1 - Z0) * (np.arange(GRID[1]) + 0.5) / GRID[1]
    return xs, zs


def _evaluate(path: np.ndarray, time: float = NOW) -> np.ndarray:
    image = wg.evaluate(wake_envelope_grid, {"boat_path": path, "time": time}, GRID)
    return image[::-1]  # row 0 at z = Z0


def test_straight_run_makes_the_kelvin_half_angle():
    image = _evaluate(_straight_path())
    xs, zs = _grid_axes()
    envelope = image[..., 0]
    behind = (-xs >= 6.0) & (-xs <= 22.0)  # from well clear of the bow to where the 16 samples' V still reaches
    cusp = []
    for j in np.flatnonzero(behind):
        for side in (1, -1):
            column = np.where(side * zs > 0.3, envelope[:, j], -1.0)
            cusp.append((-xs[j], abs(zs[np.argmax(column)])))
    distance, offset = np.array(cusp).T
    slope = np.polyfit(distance, offset, 1)[0]
    measured = math.degrees(math.atan(slope))
    # Tolerance from the sampling: the cusp row is found to +-dz/2 in each column, which bounds the
    # fitted slope's error by dz / (fit length); between the samples' tangent points the discrete
    # rings lie inside the envelope by a chord sag whose mean is U dt^2 / (12 tau), tau = x / (0.667 U)
    # the age at distance x, so its change over the fit range tilts the line by at most that much more.
    dz = (Z1 - Z0) / GRID[1]
    span = distance.max() - distance.min()
    sag = [SPEED * STEP**2 / (12.0 * (x / (0.667 * SPEED))) for x in (distance.min(), distance.max())]
    slope_error = dz / span + (sag[0] - sag[1]) / span
    tolerance = math.degrees(slope_error / (1.0 + slope**2))
    assert abs(KELVIN_HALF_ANGLE - math.degrees(math.asin(1.0 / 3.0))) < 1e-12
    assert tolerance < 0.6
    assert abs(measured - KELVIN_HALF_ANGLE) <= tolerance, (measured, tolerance)
    # and nothing outside the V: three ring widths (0.8 m) beyond the cusp line, a Gaussian band is
    # down to exp(-9); the envelope there is below 1 % of its peak
    alpha = math.radians(KELVIN_HALF_ANGLE)
    beyond = np.abs(zs)[:, None] * math.cos(alpha) - (-xs[None, :]) * math.sin(alpha)
    outside = (beyond > 3.0 * 0.8) & behind[None, :]
    assert envelope[outside].max() < 0.01 * envelope.max()


@pytest.mark.parametrize("age", [0.5, 2.0, 5.0, 9.0])
def test_a_ring_fades_with_age_as_the_closed_form_says(age):
    # One live sample (its neighbours, strength 0, only give it its velocity), read on its own ring.
    k = 4
    strengths = np.zeros(PATH_SAMPLES)
    strengths[k] = 1.0
    path = _straight_path(strengths)
    emitted = path[k, 2]
    radius = SPEED * age / 4.0
    centre = path[k, :2] + np.array([radius, 0.0])

    @wg.graph
    def on_the_ring() -> wg.Value:
        point = wg.uniform("point", wg.vec2, 0.0)
        return wg.vec4(kelvin_envelope(point, wg.time(), boat_path()), 0.0, 0.0, 1.0)

    points = [centre + radius * np.array([np.cos(a), np.sin(a)]) for a in (0.3, 1.2, 2.0)]
    expected = math.exp(-age / 8.0) * math.sqrt(0.8 / (0.8 + radius))  # lifetime 8 s, ring width 0.8 m
    for point in points:
        value = wg.evaluate(on_the_ring, {"boat_path": path, "time": emitted + age, "point": point}, (1, 1))[0, 0, 0]
        assert abs(value - expected) < 1e-5 * max(1.0, expected) + 2e-6  # float32 exp/sqrt on values near 1


def test_the_foam_trail_fades_behind_the_boat():
    image = _evaluate(_straight_path())
    xs, zs = _grid_axes()
    foam = image[..., 2]
    near = (-xs > 4) & (-xs < 8)
    far = (-xs > 16) & (-xs < 20)
    on_track = np.argmin(np.abs(zs))
    assert foam[on_track, near].mean() > 1.5 * foam[on_track, far].mean() > 0.0  # exp(-tau / 5 s)
    assert foam[np.abs(zs) > 8.0].max() == 0.0  # the trail stays within its widened half-width


def test_the_wake_follows_a_turning_path():
    # A quarter circle of radius 12 m at 5 m/s, the boat now at (0, 12) heading -x; older samples
    # lie on the arc towards (12, 0). A straight run would have left them along +x from (0, 12).
    radius = 12.0
    ages = np.arange(PATH_SAMPLES) * STEP
    angles = math.pi / 2 - SPEED * ages / radius  # angle of each sample on the circle about the origin
    path = np.stack([radius * np.cos(angles), radius * np.sin(angles),
                     NOW - ages, np.ones(PATH_SAMPLES)], axis=1)

    @wg.graph
    def at_points() -> wg.Value:
        point = wg.uniform("point", wg.vec2, 0.0)
        wake = kelvin_wake(point, wg.time(), boat_path())
        return wg.vec4(wake.w, kelvin_envelope(point, wg.time(), boat_path()), 0.0, 1.0)

    def at(point: np.ndarray) -> np.ndarray:
        return wg.evaluate(at_points, {"boat_path": path, "time": NOW, "point": point}, (1, 1))[0, 0]

    for k in (3, 6, 9):  # foam on the curved path itself, none where a straight run would have gone
        on_path = at(path[k, :2])
        straight = at(path[0, :2] + np.array([SPEED * ages[k], 0.0]))
        assert on_path[0] > 0.2 and straight[0] == 0.0, (k, on_path, straight)
    # the waves too: each sample's ring lies along the heading the boat had there (the central
    # difference of its neighbours, computed here in float64), not along the current heading
    for k in (4, 8, 12):
        velocity = (path[k - 1, :2] - path[k + 1, :2]) / (path[k - 1, 2] - path[k + 1, 2])
        speed = np.linalg.norm(velocity)
        heading = velocity / speed
        ring = speed * ages[k] / 4.0
        on_ring = path[k, :2] + ring * heading + ring * np.array([-heading[1], heading[0]])
        own = math.exp(-ages[k] / 8.0) * math.sqrt(0.8 / (0.8 + ring))  # its own ring's closed-form value
        assert at(on_ring)[1] >= own - 1e-5, k


def test_the_normal_of_still_water_is_up():
    @wg.graph
    def normal_of_no_wake() -> wg.Value:
        return wg.vec4(wake_normal(kelvin_wake(_window_xz(), wg.time(), boat_path())), 1.0)

    image = wg.evaluate(normal_of_no_wake, {}, (8, 8))
    assert np.array_equal(image[..., :3], np.broadcast_to(np.float32([0.0, 1.0, 0.0]), (8, 8, 3)))


ARC = [(6.0 * math.cos(0.35 * k), -4.0 + 6.0 * math.sin(0.35 * k), 1.25 - 0.4 * k, 1.0 if k < 14 else 0.0)
       for k in range(PATH_SAMPLES)]


@wg.graph
def wake_family() -> wg.Value:
    """The wake of a curving path (the uniform's default), the time pinned by the harness (1.25 s):
    height and slopes in rgb, foam in alpha."""
    uv = wg.screen_uv()
    xz = wg.vec2(-12.0 + 24.0 * uv.x, -12.0 + 24.0 * uv.y).named("world_xz")
    path = wg.uniform("boat_path", wg.array(wg.vec4, PATH_SAMPLES), ARC, doc="a curving run, newest first")
    wake = kelvin_wake(xz, wg.time(), path)
    return wg.vec4(wake.x * 4.0 + 0.5, wake.y * 2.0 + 0.5, wake.z * 2.0 + 0.5, wake.w)


_reference: dict[str, np.ndarray] = {}


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
def test_the_wake_renders_alike_on_every_backend(backend):
    size = (64, 64)
    if "image" not in _reference:
        _reference["image"] = render(wake_family, "numpy", size=size)
    reference = _reference["image"]
    assert reference[..., 3].max() > 0.5 and np.ptp(reference[..., 0]) > 0.2  # a wake is in the picture
    image = need(lambda: render(wake_family, backend, size=size), backend)
    assert failures(compare(reference, image), tolerance_for(wake_family.tolerance)) == []


@wg.material
def wake_sea():
    """A plane displaced by the wake of the curving default path (vertex stage), foam per fragment."""
    p = wg.vertex_position()
    path = wg.uniform("boat_path", wg.array(wg.vec4, PATH_SAMPLES), ARC, doc="a curving run, newest first")
    wake = kelvin_wake(p.xz, wg.time(), path)
    return {"position": p + wg.vec3(0.0, wake.x, 0.0), "normal": wake_normal(wake),
            "color": wg.vec4(wg.vec3(0.1, 0.3, 0.4) + wg.per_fragment(wake.w), 1.0)}


@pytest.mark.parametrize("backend", ["moderngl", "wgpu", "chromium-webgl2", "chromium-webgpu", "three-webgl2",
                                     "three-webgpu"])
def test_the_uniform_array_reaches_the_vertex_stage_on_every_backend(backend, gl_context, wgpu_device):
    from watergraph.backends.numpy_stages import evaluate_vertex_stage
    from watergraph.harness.mesh import mesh_inputs, plane_mesh

    from .test_mesh_render import PROBES

    program = wg.compile_graph(wake_sea)
    probe, convention = PROBES[backend]
    mesh = plane_mesh(24, 12.0)
    inputs = mesh_inputs((64, 48), convention, time=1.25)
    found = need(lambda: probe(program, inputs, mesh), backend)["position"]
    expected = evaluate_vertex_stage(program, mesh.attributes, inputs)["position"]
    assert np.abs(expected[:, 1]).max() > 0.02  # the wake really lifts the plane
    assert np.array_equal(found[:, [0, 2]], expected[:, [0, 2]])  # x and z pass through untouched
    # The height is a sum of at most 16 rings of amplitude 0.06 m, each times a cos whose GPU value
    # may be off by 2e-4 (SwiftShader's sin/cos; exp and sqrt are closer): at most 16 * 0.06 * 2e-4.
    assert np.abs(found[:, 1] - expected[:, 1]).max() < 16 * 0.06 * 2e-4, backend



TRACK = (1.0, 30.0, 2901)  # distances behind the boat along its track (m): from, to, samples (1 cm apart)


@wg.graph
def wake_along_the_track() -> wg.Value:
    """The wake's height along the track of a straight run in +x, the boat at the origin (screen x: distance)."""
    behind = TRACK[0] + (TRACK[1] - TRACK[0]) * (wg.screen_uv().x * TRACK[2] - 0.5) / (TRACK[2] - 1)
    wake = kelvin_wake(wg.vec2(-behind, 0.0), wg.time(), boat_path())
    return wg.vec4(wake.x, 0.0, 0.0, 1.0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_transverse_wavelength_is_two_pi_u_squared_over_g(backend):
    """Along the track the transverse waves are 2 pi U^2 / g long (16.01 m at 5 m/s): the deep-water
    waves that keep pace with the boat (c = U, k = g / U^2).

    On the track every ring's wave runs along the heading (cos theta = 1), and a ring emitted tau ago
    meets the point s behind the boat at d = U tau - s from its origin, with phase k d - omega tau = -g s / U^2
    for every tau: the height is cos(k s) times a positive envelope, so its zeros are those of
    cos(k s), whatever the envelope. Tolerance 0.05 m on the wavelength from 3 zero spacings: the node's
    c = U + 1e-3 m/s (its guard against c = 0) lengthens it by 0.04% (6e-3 m) and leaves a phase drift
    of 4e-4 rad per second of age (2e-2 m over the 24 m measured); float32 phases and GPU cosines (2e-4)
    move a zero by under 1e-3 m; linear interpolation between 1 cm samples, by less."""
    from watergraph.harness.render import render as render_graph

    inputs = {"boat_path": _straight_path(), "time": NOW}
    height = need(lambda: render_graph(wake_along_the_track, backend, inputs, (TRACK[2], 1)), backend)[0, :, 0]
    behind = np.linspace(*TRACK)
    sign = np.signbit(height)
    cross = np.flatnonzero(sign[1:] != sign[:-1])
    zeros = behind[cross] - height[cross] * (behind[cross + 1] - behind[cross]) / (height[cross + 1] - height[cross])
    expected = 2.0 * math.pi * SPEED**2 / 9.81
    print(f"{backend}: zeros at {np.round(zeros, 3)} m, expected every {expected / 2:.3f} m from {expected / 4:.3f}")
    assert np.abs(height).max() > 0.02  # a real wake on the track
    assert len(zeros) == 4, zeros  # at k s = pi/2 + n pi, n = 0..3, within 1..30 m
    wavelength = 2.0 * (zeros[-1] - zeros[0]) / (len(zeros) - 1)
    assert abs(wavelength - expected) < 0.05, wavelength
    assert abs(zeros[0] - expected / 4) < 0.05, zeros[0]


@pytest.mark.parametrize("age", [2.0, 5.0])
def test_a_live_ring_carries_its_deep_water_wave(age):
    """One live sample's height and slopes on its own ring against a cos(k d - omega tau) and its
    gradient (-a sin(k d - omega tau) k n plus the guard's term below), worked out here in float64 from
    the path: the velocity from the neighbours, c = max(U cos theta, 0.35 U) + 1e-3, k = g / c^2,
    omega = g / c, the closed-form fade and the hull filter smoothstep(0.25, 0.5, cos theta). On its
    ring the band is 1.

    Tolerance: float32 phase (k d and omega tau up to 12 rad, each rounded to ~1e-6 rad, and the mod
    by 2 pi) leaves the height within a * 1e-5; 2e-6 m absolute covers the float32 products of a 0.06 m wave."""
    k_sample = 4
    strengths = np.zeros(PATH_SAMPLES)
    strengths[k_sample] = 1.0
    path = _straight_path(strengths)
    origin = path[k_sample, :2]
    velocity = (path[k_sample - 1, :2] - path[k_sample + 1, :2]) / (path[k_sample - 1, 2] - path[k_sample + 1, 2])
    speed = float(np.linalg.norm(velocity))
    heading = velocity / speed
    radius = speed * age / 4.0

    @wg.graph
    def wake_at_point() -> wg.Value:
        return kelvin_wake(wg.uniform("point", wg.vec2, 0.0), wg.time(), boat_path())

    for angle in (0.3, 1.2, 2.0):  # on the ring, seen from the origin at theta = angle / 2
        turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        point = origin + radius * heading + radius * (turn @ heading)
        offset = point - origin
        distance = float(np.linalg.norm(offset))
        direction = offset / distance
        cos_theta = float(direction @ heading)
        c = max(speed * cos_theta, 0.35 * speed) + 1e-3
        wavenumber, omega = 9.81 / c**2, 9.81 / c
        phase = wavenumber * distance - omega * age
        edge = min(max((cos_theta - 0.25) / 0.25, 0.0), 1.0)
        amplitude = 0.06 * math.exp(-age / 8.0) * math.sqrt(0.8 / (0.8 + radius)) * edge * edge * (3 - 2 * edge)
        # the exact slope (tests/test_wake_slopes.py): on the ring's centre line the band's change is 0 and
        # the hull filter's too (cos theta >= 0.5 here); the phase's change with direction,
        # k (tau - 2 d / c) U d(cos theta), is 0 but for the guard, since d = U cos theta tau / 2 = (c - 1e-3) tau / 2
        d_cos = (heading - cos_theta * direction) / distance
        d_phase = wavenumber * direction + wavenumber * (age - 2.0 * distance / c) * speed * d_cos
        expected = np.array([amplitude * math.cos(phase), *(-amplitude * math.sin(phase) * d_phase)])
        found = wg.evaluate(wake_at_point, {"boat_path": path, "time": path[k_sample, 2] + age, "point": point},
                            (1, 1))[0, 0, :3]
        tolerance = amplitude * 1e-5 * np.array([1.0, wavenumber, wavenumber]) + 2e-6
        assert np.all(np.abs(found - expected) <= tolerance), (angle, found, expected)
