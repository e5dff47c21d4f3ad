"""The analytic sky (nodes/sky.py): closed forms, an independent float64 model, and every backend.

Expected numbers come from formulas evaluated here in float64 (the phase functions and their
integrals, Kasten's air mass, the scattering coefficients from their physical definitions, the
float64 model in ``tests/sky_model.py``), never from the node's own output. The node runs through
``watergraph.sample`` (the NumPy reference's float32 arithmetic) except in the conformance test.
The comparison with three.js's own SkyMesh is ``tests/test_sky_skymesh.py``.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import watergraph as wg
from watergraph.conformance.metrics import compare, failures, tolerance_for
from watergraph.errors import BackendUnavailable
from watergraph.harness.fixtures import Camera
from watergraph.harness.render import BACKENDS, render
from watergraph.nodes.sky import (
    MIE_CONSTANT,
    SUN_DISC_COS,
    TOTAL_RAYLEIGH,
    analytic_sky,
    henyey_greenstein_phase,
    optical_length,
    rayleigh_phase,
    sky_radiance,
    sun_intensity,
)

from . import sky_model
from .conftest import ROOT, need

SKYMESH_JS = ROOT / "node_modules" / "three" / "examples" / "jsm" / "objects" / "SkyMesh.js"
FLOAT32_RELATIVE = 2e-5
"""The node (float32) against the float64 model, relative: the longest chain (exp of the optical
depth, a 1.5 power, a square root) amplifies float32's 6e-8 rounding a few dozen times; measured
largest 8e-6 with g <= 0.8, away from the sun disc's rim."""


def mie_conditioning(cos_theta: np.ndarray, g: float) -> np.ndarray:
    """Relative error the Henyey-Greenstein term adds: its denominator 1 - 2 g cos + g^2 cancels
    towards the sun (to (1 - g)^2), and a rounding of 1.2e-7 in cos theta (2 ulp at 1) moves its
    1.5 power by 1.5 * 2 g * 1.2e-7 / (1 - 2 g cos + g^2); the tone curve raises the in-scattering
    to the power 1.5 and its sunset factor adds 0.5 more: twice that, 2e-4 at g = 0.95 facing the sun."""
    return 7.2e-7 * g / (1 - 2 * g * cos_theta + g * g)


def radiance(direction, sun, turbidity=2.0, rayleigh=1.0, mie=0.005, g=0.8, disc=1.0) -> np.ndarray:
    return wg.sample(sky_radiance, direction=np.asarray(direction, np.float32), sun_direction=np.asarray(sun),
                     turbidity=turbidity, rayleigh=rayleigh, mie_coefficient=mie, mie_directional_g=g, sun_disc=disc)


def hemisphere(count: int, seed: int) -> np.ndarray:
    """Random unit directions, a fifth of them just below the horizon."""
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(count, 3))
    v[:, 1] = np.abs(v[:, 1])
    v[: count // 5, 1] *= -0.05
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def test_rayleigh_phase_at_known_angles():
    degrees = np.array([0.0, 30.0, 60.0, 90.0, 120.0, 180.0])
    cos_theta = np.cos(np.radians(degrees))
    out = wg.sample(rayleigh_phase, cos_theta=cos_theta.astype(np.float32))
    assert np.allclose(out, 3 / (16 * np.pi) * (1 + cos_theta**2), rtol=1e-6)
    assert out[3] == pytest.approx(3 / (16 * np.pi), rel=1e-6)  # 90 degrees: the minimum, half the forward value
    assert out[0] == pytest.approx(2 * out[3], rel=1e-6) and out[5] == pytest.approx(out[0], rel=1e-6)


@pytest.mark.parametrize("g", [0.0, 0.5, 0.8, 0.95])
def test_phase_functions_are_normalised_and_henyey_greenstein_has_mean_cosine_g(g):
    """Integral over the sphere 2 pi int p(mu) dmu = 1 (midpoint rule on the float32 values, in
    float64; 400k points resolve the g = 0.95 peak, whose width in mu is (1 - g)^2 = 0.0025)."""
    count = 400_000
    mu = (np.arange(count) + 0.5) / count * 2 - 1
    hg = wg.sample(henyey_greenstein_phase, cos_theta=mu.astype(np.float32), g=g).astype(np.float64)
    assert 2 * np.pi * np.sum(hg) * (2 / count) == pytest.approx(1.0, abs=2e-5)
    assert 2 * np.pi * np.sum(hg * mu) * (2 / count) == pytest.approx(g, abs=2e-5)
    rayleigh = wg.sample(rayleigh_phase, cos_theta=mu.astype(np.float32)).astype(np.float64)
    assert 2 * np.pi * np.sum(rayleigh) * (2 / count) == pytest.approx(1.0, abs=1e-6)


def test_scattering_coefficients_are_the_physical_formulas_and_skymesh_literals():
    assert np.allclose(TOTAL_RAYLEIGH, sky_model.total_rayleigh(), rtol=1e-14, atol=0)
    assert np.allclose(MIE_CONSTANT, sky_model.mie_constant(), rtol=1e-14, atol=0)
    # three.js writes the same coefficients as precomputed literals: the node is SkyMesh's model
    source = need(lambda: SKYMESH_JS.read_text() if SKYMESH_JS.exists() else (_ for _ in ()).throw(
        BackendUnavailable("three.js is not installed", hint="npm ci")), "three.js sources")

    def literal(name: str) -> np.ndarray:
        match = re.search(rf"const {name} = (?:vec3|float)\( ([^)]*) \)", source)
        assert match, name
        return np.array([float(v) for v in match.group(1).split(",")])

    assert np.allclose(literal("totalRayleigh"), TOTAL_RAYLEIGH, rtol=1e-12)
    assert np.allclose(literal("MieConst"), MIE_CONSTANT, rtol=1e-12)
    assert literal("sunAngularDiameterCos")[0] == pytest.approx(SUN_DISC_COS, rel=1e-12)
    assert literal("cutoffAngle")[0] == pytest.approx(math.pi / 1.95, rel=1e-12)


def test_air_mass_is_one_at_the_zenith_and_kastens_value_at_the_horizon():
    up_cos = np.array([1.0, math.cos(math.radians(60.0)), 0.0, -0.3], np.float32)
    out = wg.sample(optical_length, up_cos=up_cos)
    kasten = [1 / (math.cos(math.radians(z)) + 0.15 * (93.885 - z) ** -1.253) for z in (0.0, 60.0, 90.0)]
    assert out[0] == pytest.approx(kasten[0], rel=1e-5) and out[0] == pytest.approx(1.0, abs=1e-3)
    assert out[1] == pytest.approx(kasten[1], rel=1e-5) and out[1] == pytest.approx(2.0, rel=5e-3)  # ~ sec z
    assert out[2] == pytest.approx(kasten[2], rel=1e-5) and 36 < out[2] < 37  # 0.15 * 3.885^-1.253
    assert out[3] == out[2]  # below the horizon the ray is held at 90 degrees


def test_zenith_is_blue_and_dark_the_horizon_bright_and_whiter():
    """Optical depth grows with the air mass: along the horizon more of the sunlight is scattered
    in (brighter) and the blue excess is spent (the colour whitens) -- and the ratio of the
    transmittances is exp(-beta (L_h - L_z)) per channel, exactly."""
    sun = sky_model.sun_vector(40.0)
    zenith, horizon = radiance([[0, 1, 0], [1, 0.02, 0]], sun)
    assert zenith[2] > zenith[1] > zenith[0]
    assert horizon.sum() > zenith.sum()
    assert horizon[2] / horizon[0] < zenith[2] / zenith[0]
    mass = sky_model.relative_air_mass(np.array([1.0, 0.02 / math.hypot(1.0, 0.02)]))
    beta = sky_model.total_rayleigh() * 8.4e3 + 0.434 * 0.4e-17 * sky_model.mie_constant() * 0.005 * 1.25e3
    night = radiance([[0, 1, 0], [1, 0.02, 0]], sky_model.sun_vector(-10.0))  # sun gone: 0.004 F_ex + floor
    floor = np.array([0.0, 0.0003, 0.00075])
    expected = 0.004 * np.exp(-beta * mass[:, None]) + floor
    assert np.allclose(night, expected, rtol=1e-5)


@pytest.mark.parametrize("elevation", [5.0, 25.0, 60.0])
def test_the_node_matches_the_float64_model_over_the_sky(elevation):
    directions = hemisphere(2000, seed=int(elevation))
    sun = sky_model.sun_vector(elevation, 30.0)
    for turbidity, rayleigh, mie, g in ((2.0, 1.0, 0.005, 0.8), (10.0, 3.0, 0.05, 0.95), (1.0, 0.2, 0.001, 0.3)):
        out = radiance(directions, sun, turbidity, rayleigh, mie, g)
        expected = sky_model.sky(directions, sun, turbidity, rayleigh, mie, g)
        bound = FLOAT32_RELATIVE + mie_conditioning(directions @ sun, g)[:, None]
        assert np.all(np.abs(out - expected) / expected < bound), (turbidity, rayleigh, mie, g)


def test_sun_at_the_zenith_gives_a_sky_symmetric_around_the_sun_axis():
    """With the sun overhead, the radiance depends on the angle from the zenith only: rotating a
    direction about the vertical (the sun axis) changes nothing beyond float32 rounding."""
    rng = np.random.default_rng(7)
    base = hemisphere(300, seed=7)
    angles = rng.uniform(0, 2 * np.pi, 300)
    c, s = np.cos(angles), np.sin(angles)
    rotated = np.stack([c * base[:, 0] - s * base[:, 2], base[:, 1], s * base[:, 0] + c * base[:, 2]], axis=1)
    a, b = radiance(base, [0.0, 1.0, 0.0]), radiance(rotated, [0.0, 1.0, 0.0])
    assert np.max(np.abs(a - b) / a) < FLOAT32_RELATIVE


def test_sky_is_mirror_symmetric_about_the_sun_vertical():
    """Any sun: directions at azimuth +phi and -phi from the sun's azimuth see the same sky."""
    sun = sky_model.sun_vector(20.0)  # in the y-z plane: mirror x
    base = hemisphere(300, seed=11)
    mirrored = base * np.array([-1.0, 1.0, 1.0])
    a, b = radiance(base, sun), radiance(mirrored, sun)
    assert np.max(np.abs(a - b) / a) < FLOAT32_RELATIVE


def test_sun_disc_radius_and_radiance():
    """Within 32 arcminutes of the sun's centre the disc adds 760 min(E F_ex, 80) times its rim
    ramp, clamp(50000 (cos theta - cos 32'), 0, 1): full inside 0.391 degrees, fading to 0 at
    0.533 degrees; nothing beyond; sun_disc = 0 removes it."""
    sun = sky_model.sun_vector(30.0)
    right = np.cross(sun, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    offsets = np.radians(np.array([0.0, 0.3, 0.5, 0.7, 2.0]))
    directions = np.cos(offsets)[:, None] * sun + np.sin(offsets)[:, None] * right
    with_disc, without = radiance(directions, sun, disc=1.0), radiance(directions, sun, disc=0.0)
    added = with_disc - without
    e = 1000 * (1 - math.exp(-(math.pi / 1.95 - math.radians(60.0)) / 1.5))
    transmittance = np.exp(-(sky_model.total_rayleigh() * 8.4e3 + 0.434 * 0.4e-17 * sky_model.mie_constant()
                             * 0.005 * 1.25e3) * sky_model.relative_air_mass(np.array([sun[1]]))[0])
    rim = np.clip((np.cos(offsets) - math.cos(math.radians(32 / 60))) * 50000, 0, 1)
    assert list(rim[[0, 1, 3, 4]]) == [1.0, 1.0, 0.0, 0.0] and 0.2 < rim[2] < 0.3
    expected = 760 * np.minimum(e * transmittance, 80)[None, :] * rim[:, None]
    # float32 cos theta is off by up to 1.2e-7 near 1, which moves the rim ramp by 50000 x that
    assert np.allclose(added, expected, rtol=1e-5, atol=760 * 80 * 50000 * 1.2e-7)
    assert np.all(added[3:] == 0) and np.allclose(without, sky_model.sky(directions, sun, sun_disc=0), rtol=2e-5)


def test_sun_intensity_fades_to_zero_past_the_cutoff():
    z = np.radians(np.array([0.0, 80.0, 90.0, 92.0, 93.0, 120.0]))
    out = wg.sample(sun_intensity, sun_up_cos=np.cos(z).astype(np.float32))
    expected = 1000 * np.maximum(0, 1 - np.exp(-(np.pi / 1.95 - z) / 1.5))
    assert np.allclose(out, expected, rtol=1e-4, atol=1e-3) and out[-1] == 0 and out[-2] == 0


@wg.graph
def sky_dome() -> wg.Value:
    """The analytic sky over azimuth (screen x, 360 degrees) and elevation (screen y, -5 to 90
    degrees), exposed by 1 - exp(-L / 4) into [0, 1) (the sky's radiance is HDR)."""
    uv = wg.screen_uv()
    azimuth = (uv.x - 0.5) * (2.0 * math.pi)
    elevation = uv.y * math.radians(95.0) - math.radians(5.0)
    direction = wg.vec3(wg.sin(azimuth) * wg.cos(elevation), wg.sin(elevation), -wg.cos(azimuth) * wg.cos(elevation))
    return wg.vec4(1.0 - wg.exp(-analytic_sky(direction) * 0.25), 1.0)


def test_sky_dome_reference_is_the_float64_model():
    width, height = 64, 48
    image = wg.evaluate(sky_dome, {}, (width, height))
    u, v = (np.arange(width) + 0.5) / width, (np.arange(height)[::-1] + 0.5) / height
    azimuth, elevation = np.meshgrid((u - 0.5) * 2 * np.pi, v * np.radians(95) - np.radians(5))
    directions = np.stack([np.sin(azimuth) * np.cos(elevation), np.sin(elevation),
                           -np.cos(azimuth) * np.cos(elevation)], axis=-1)
    from watergraph.nodes.sky import DEFAULT_SUN_DIRECTION
    expected = 1 - np.exp(-sky_model.sky(directions, np.array(DEFAULT_SUN_DIRECTION)) * 0.25)
    assert np.max(np.abs(image[..., :3] - expected)) < 1e-5


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
def test_sky_dome_agrees_on_every_backend_at_the_default_tolerance(backend):
    size = (64, 48)
    expected = render(sky_dome, "numpy", size=size)
    image = need(lambda: render(sky_dome, backend, size=size), backend)
    assert failures(compare(expected, image), tolerance_for(sky_dome.tolerance)) == []


INVERSE_VIEW = np.array([[0.8, 0.0, 0.6, 1.0], [0.0, 1.0, 0.0, 2.0], [-0.6, 0.0, 0.8, -3.0], [0.0, 0.0, 0.0, 1.0]])
"""A camera 2 m up, turned about y (a rotation with a translation: the ray must ignore the latter)."""
TILTED_NORMAL = np.array([0.1, 1.0, 0.2]) / np.linalg.norm([0.1, 1.0, 0.2])


def screen_view_points(width: int, height: int) -> np.ndarray:
    u, v = (np.arange(width) + 0.5) / width, (np.arange(height)[::-1] + 0.5) / height
    uu, vv = np.meshgrid(u, v)
    return np.stack([uu - 0.5, vv - 0.8, -np.ones_like(uu)], axis=-1)  # mostly below the horizon: water


def test_reflected_sky_is_the_sky_along_the_mirrored_world_ray():
    from watergraph.nodes.sky import DEFAULT_SUN_DIRECTION, reflected_sky

    def graph() -> wg.Value:
        uv = wg.screen_uv()
        view_point = wg.vec3(uv.x - 0.5, uv.y - 0.8, -1.0)
        return wg.vec4(1.0 - wg.exp(-reflected_sky(view_point, wg.vec3(*TILTED_NORMAL)) * 0.25), 1.0)

    out = wg.evaluate(wg.trace_graph(graph), {"inverse_view": INVERSE_VIEW}, (16, 12))
    ray = screen_view_points(16, 12) @ INVERSE_VIEW[:3, :3].T
    ray /= np.linalg.norm(ray, axis=-1, keepdims=True)
    mirrored = ray - 2 * (ray @ TILTED_NORMAL)[..., None] * TILTED_NORMAL
    expected = 1 - np.exp(-sky_model.sky(mirrored, np.array(DEFAULT_SUN_DIRECTION)) * 0.25)
    assert np.max(np.abs(out[..., :3] - expected)) < 1e-5


def test_mirror_over_sky_shows_the_sky_where_the_mirror_saw_nothing():
    """Premultiplied composite: alpha 1 keeps the mirror image exactly, alpha 0 (a transparent
    clear) shows the sky, a half-covered texel (filtered across a silhouette) both halves."""
    from watergraph.nodes.reflector import planar_reflection_over_sky

    sky = (0.3, 0.5, 0.9)

    def graph() -> wg.Value:
        view_point = wg.vec3(0.0, -0.5, -2.0)  # projects to the centre column of the mirror image
        return wg.vec4(planar_reflection_over_sky(view_point, wg.vec3(0.0, 1.0, 0.0), 0.0, wg.vec3(*sky)), 1.0)

    projection = Camera(fov_y_degrees=60.0, near=0.1, far=100.0).projection(1.0, "gl")
    for rgb, alpha in (((0.2, 0.1, 0.05), 1.0), ((0.0, 0.0, 0.0), 0.0), ((0.1, 0.05, 0.025), 0.5)):
        texture = np.broadcast_to(np.array([*rgb, alpha], np.float32), (8, 8, 4)).copy()
        out = wg.evaluate(wg.trace_graph(graph), {"reflection": texture, "projection": projection}, (1, 1))
        assert np.allclose(out[0, 0, :3], np.array(rgb) + np.array(sky) * (1 - alpha), atol=1e-6)


def test_water_sky_option_keeps_an_opaque_mirror_and_replaces_the_ssr_sky_colour():
    from watergraph.harness.fixtures import scene_inputs
    from watergraph.nodes.water import water_or_scene

    size = (48, 32)
    planar = wg.compile_graph(wg.trace_graph(lambda: water_or_scene("planar"), name="planar"))
    planar_sky = wg.compile_graph(wg.trace_graph(lambda: water_or_scene("planar", sky="analytic"), name="sky"))
    inputs = scene_inputs(planar, size)  # the fixture's mirror image is opaque: sky baked in, alpha 1
    assert np.all(inputs["reflection"][..., 3] == 1)
    assert np.array_equal(wg.evaluate(planar, inputs, size),
                          wg.evaluate(planar_sky, dict(scene_inputs(planar_sky, size)), size))
    ssr = wg.compile_graph(wg.trace_graph(lambda: water_or_scene("ssr", sky="analytic"), name="ssr_sky"))
    names = {u.name for u in ssr.uniforms}
    assert "sky_color" not in names and {"sun_direction", "sky_turbidity", "sky_mie_directional_g"} <= names
    with pytest.raises(wg.WatergraphError, match="unknown sky mode"):
        water_or_scene("ssr", sky="preetham")


def _exposed_water(reflection: str) -> wg.Graph:
    """The water of the standard scene with the analytic sky, exposed by 1 - exp(-L) into [0, 1).

    Exposed because the reflected sky is HDR (SkyMesh's units: about 8 along grazing reflections
    near the horizon) and is meant to be tone-mapped: compared raw, SwiftShader's transcendentals
    (about 6e-4 relative off the NumPy reference on this model, measured) move such values by more
    than 1/255 in absolute terms, which says nothing about what a display shows."""
    from watergraph.nodes.water import water_or_scene

    def graph() -> wg.Value:
        return wg.vec4(1.0 - wg.exp(-water_or_scene(reflection, sky="analytic").rgb), 1.0)

    return wg.trace_graph(graph, name=f"{reflection}_water_analytic_sky")


SKY_WATER = {mode: _exposed_water(mode) for mode in ("ssr", "planar")}


def mirror_with_holes(program, size, convention):
    """The standard scene, its mirror image fading from transparent ((0, 0, 0, 0), nothing drawn)
    at the left edge to opaque at the right, premultiplied (as a filtered read of a transparent
    clear is), so the planar mirror shows the analytic sky on the left. A ramp, not a hard-edged
    hole: GPUs filter with 8-bit weights (up to contrast / 512 off at an edge; the fuzzer's bound
    is 1.5/255), and a hard edge between the mirror image and the bright sky turns that into more
    than 1/255 on a few pixels of any backend, which is the filter's, not the sky's."""
    from watergraph.harness.fixtures import scene_inputs

    inputs = dict(scene_inputs(program, size, convention))
    if "reflection" in inputs:
        mirror = np.array(inputs["reflection"], np.float32)
        coverage = np.linspace(0.0, 1.0, mirror.shape[1], dtype=np.float32)[None, :, None]
        # rgb and alpha premultiplied, in 8-bit steps as every GPU backend uploads colour textures
        inputs["reflection"] = (np.round(mirror * coverage * 255) / 255).astype(np.float32)
    return inputs


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
@pytest.mark.parametrize("mode", sorted(SKY_WATER))
def test_water_with_the_analytic_sky_agrees_on_every_backend(mode, backend):
    size = (64, 48)
    graph = SKY_WATER[mode]
    expected = render(graph, "numpy", inputs=mirror_with_holes, size=size)
    image = need(lambda: render(graph, backend, inputs=mirror_with_holes, size=size), backend)
    assert failures(compare(expected, image), tolerance_for(graph.tolerance)) == []


def test_the_mirror_shows_the_sky_through_its_holes():
    size = (64, 48)
    holes = render(SKY_WATER["planar"], "numpy", inputs=mirror_with_holes, size=size)
    from watergraph.harness.fixtures import scene_inputs
    opaque = render(SKY_WATER["planar"], "numpy", inputs=scene_inputs, size=size)
    assert np.any(np.abs(holes - opaque) > 0.01)  # the sky, not the fixture's mirror image, shows there


@pytest.mark.parametrize("graph", [sky_dome, *SKY_WATER.values()], ids=lambda g: g.name)
def test_the_sky_graphs_print_no_expression_twice(graph):
    """As tests/test_emitted_duplication.py checks the examples (its stated size: 8 characters)."""
    from watergraph.backends.registry import TARGETS, emit_all

    from .duplication import duplicated, ir_copies

    program = wg.compile_graph(graph)
    assert ir_copies(program) == []
    for target, source in emit_all(program, sorted(TARGETS)).items():
        assert duplicated(source, 8) == [], target


def test_the_js_target_computes_the_same_sky(tmp_path):
    """The emitted dependency-free ES module (float64 arithmetic on the graph's float32 constants),
    called in Node, against the float64 model: the constants' float32 rounding (6e-8 relative)
    stays within the float32 bound."""
    from watergraph.backends.js import write_js_module

    from .test_js_target import call_in_node

    module = tmp_path / "sky.js"
    write_js_module([sky_radiance], str(module))
    directions = hemisphere(200, seed=5)
    sun = sky_model.sun_vector(12.0, -40.0)
    js = np.array(call_in_node(module, [("sky_radiance", [d.tolist(), sun.tolist(), 3.0, 1.5, 0.01, 0.8, 1.0])
                                        for d in directions]))
    expected = sky_model.sky(directions, sun, 3.0, 1.5, 0.01, 0.8)
    assert np.max(np.abs(js - expected) / expected) < FLOAT32_RELATIVE
