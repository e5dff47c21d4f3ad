"""Foam: the Gerstner Jacobian against finite differences and its closed form, crest and shoreline foam
against formulas, and the procedural foam texture.

Expected numbers come from float64 NumPy computed here: an independent Gerstner displacement
(np.cos of the full phase, no exact reductions) differentiated by central differences, the
one-wave closed form J = 1 - Q k A sin(theta), and smoothstep written out.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

import watergraph as wg
from watergraph.conformance.metrics import compare, failures, tolerance_for
from watergraph.harness.fixtures import Camera, primary_rays, scene_inputs, window_depth
from watergraph.harness.foam_texture import foam_intensity, foam_texture, foam_texture_rgba8
from watergraph.harness.mesh import mesh_inputs, plane_mesh, render_material_moderngl, render_material_wgpu
from watergraph.harness.render import BACKENDS, render
from watergraph.nodes.foam import (
    SKY_DEPTH,
    crest_foam,
    crest_foam_coverage,
    foam_pattern,
    shore_foam,
    shore_foam_coverage,
    surface_foam,
    water_depth_below,
    with_foam,
)
from watergraph.nodes.projection import view_to_world_point
from watergraph.nodes.waves import (
    GERSTNER_WAVES,
    gerstner_jacobian,
    gerstner_jacobian_of,
    gerstner_offset,
)
from watergraph.serialize import dumps

from .conftest import ROOT, need


def numpy_gerstner_offset(xz: np.ndarray, time: float, scale: float, waves=GERSTNER_WAVES) -> np.ndarray:
    """(dx, height, dz) in float64, from the wave table alone (the formula in nodes/waves.py's comment)."""
    out = np.zeros((len(xz), 3))
    for amplitude, period_x, period_z, period_t, phase, steepness in waves:
        kx, kz = 2 * math.pi / period_x, 2 * math.pi / period_z
        k = math.hypot(kx, kz)
        theta = kx * xz[:, 0] + kz * xz[:, 1] - 2 * math.pi * time / period_t + 2 * math.pi * phase
        a = scale * amplitude
        out[:, 0] += steepness * kx / k * a * np.cos(theta)
        out[:, 1] += a * np.sin(theta)
        out[:, 2] += steepness * kz / k * a * np.cos(theta)
    return out


def finite_difference_jacobian(xz: np.ndarray, time: float, scale: float, waves=GERSTNER_WAVES,
                               h: float = 1e-4) -> np.ndarray:
    """det d(x + Dx, z + Dz)/d(x, z) by central differences of :func:`numpy_gerstner_offset`."""
    def moved(dx: float, dz: float) -> np.ndarray:
        p = xz + np.array([dx, dz])
        return p + numpy_gerstner_offset(p, time, scale, waves)[:, [0, 2]]

    d_dx = (moved(h, 0) - moved(-h, 0)) / (2 * h)
    d_dz = (moved(0, h) - moved(0, -h)) / (2 * h)
    return d_dx[:, 0] * d_dz[:, 1] - d_dz[:, 0] * d_dx[:, 1]


POINTS = np.random.default_rng(16).uniform(-60.0, 60.0, (512, 2))


def test_the_independent_offset_is_the_nodes_offset():
    """Guards the finite-difference test below: it differentiates the same displacement."""
    found = wg.sample(gerstner_offset, rest_xz=POINTS, time=7.5, amplitude_scale=1.0)
    assert np.abs(found - numpy_gerstner_offset(POINTS, 7.5, 1.0)).max() < 2e-5  # float32 sums of ~1 m


@pytest.mark.parametrize("scale", [1.0, 3.5])
def test_jacobian_matches_central_differences(scale):
    """Tolerance 2e-5: float32 evaluation (~1e-7 per term, four waves) plus the differences' own
    truncation, h^2/6 |d^3| ~ 1e-8 * k^3 A < 1e-7 for these waves, and rounding 1e-16 / 1e-4."""
    found = wg.sample(gerstner_jacobian, rest_xz=POINTS, time=7.5, amplitude_scale=scale)
    expected = finite_difference_jacobian(POINTS, 7.5, scale)
    assert np.abs(found - expected).max() < 2e-5
    assert expected.max() - expected.min() > 0.2 * scale  # the waves really squeeze and stretch


def one_wave(amplitude: float, steepness: float) -> tuple:
    """A wave of 10 m along the x axis and 12.8 m along z, period 2.5 s (exact binary fractions)."""
    return (amplitude, 10.0, 12.8, 2.5, 0.125, steepness)


def one_wave_jacobian(wave: tuple):
    """A graph function of the Jacobian of ``wave`` alone, through the node's own closed form."""
    amplitude, period_x, period_z, period_t, phase, steepness = wave
    kx, kz = 2 * math.pi / period_x, 2 * math.pi / period_z
    k = math.hypot(kx, kz)
    constants = [(amplitude, period_x, period_z, period_t, phase, steepness, k, kx / k, kz / k)]

    @wg.function
    def single_jacobian(rest_xz: wg.vec2, time: wg.float) -> wg.float:
        """The Jacobian of one wave."""
        return gerstner_jacobian_of(rest_xz, time, 1.0, constants)

    return single_jacobian


@pytest.mark.parametrize("qka", [0.6, 1.3])
def test_one_wave_is_the_closed_form_and_folds_exactly_when_qka_exceeds_one(qka):
    k = math.hypot(2 * math.pi / 10.0, 2 * math.pi / 12.8)
    wave = one_wave(0.5, qka / (k * 0.5))
    function = one_wave_jacobian(wave)
    found = wg.sample(function, rest_xz=POINTS, time=3.0)
    theta = (2 * math.pi * (POINTS[:, 0] / 10.0 + POINTS[:, 1] / 12.8 - 3.0 / 2.5 + 0.125))
    closed_form = 1.0 - qka * np.sin(theta)
    # float32: the phase sum reaches ~3 cycles, one ulp of it is 2.4e-7 cycles = 1.5e-6 rad, times Q k A
    assert np.abs(found - closed_form).max() < 2.4e-6 * qka * 2
    assert np.abs(found - finite_difference_jacobian(POINTS, 3.0, 1.0, [wave])).max() < 2e-5
    clear = np.abs(closed_form) > 1e-4  # away from J = 0 itself, where float32 may round either way
    assert np.array_equal((found < 0)[clear], (closed_form < 0)[clear])
    if qka > 1.0:
        assert (found < 0).mean() > 0.1  # sin(theta) > 1 / 1.3 on about 22% of the phase
    else:
        assert found.min() >= 1.0 - qka - 1e-6


def test_still_water_is_undistorted():
    found = wg.sample(gerstner_jacobian, rest_xz=POINTS[:16], time=2.0, amplitude_scale=0.0)
    assert np.array_equal(found, np.ones(16, np.float32))


def smoothstep(edge0, edge1, x):
    t = np.clip((x - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def test_crest_coverage_is_the_documented_ramp():
    jacobian = np.linspace(0.4, 1.2, 64)
    found = wg.sample(crest_foam_coverage, jacobian=jacobian, threshold=0.9, softness=0.15)
    assert np.abs(found - (1.0 - smoothstep(0.75, 0.9, jacobian))).max() < 1e-6
    assert found[jacobian >= 0.9].max() == 0.0 and found[jacobian <= 0.75].min() == 1.0


def constant_foam(value: int) -> np.ndarray:
    """A foam texture of one 8-bit value everywhere (uint8: normalised by 1/255 on every backend)."""
    return np.full((8, 8, 4), value, np.uint8)


def points_as_pixels(points: np.ndarray) -> np.ndarray:
    """Points (N, 2) as a (1, N, 3) view_position map, x and z in its x and z: one point per pixel."""
    return np.stack([points[:, 0], np.zeros(len(points)), points[:, 1]], axis=-1)[None].astype(np.float32)


def test_crest_foam_follows_the_finite_difference_jacobian():
    """crest_foam = texture x ramp(J), with J from the independent float64 displacement. A steep sea
    (amplitude x 3.5) so that the ramp is crossed. Tolerance 2e-4: the ramp's slope is at most 1.5 /
    softness = 10 and J agrees to 2e-5 (test above). The rest points ride in on view_position."""
    points = POINTS[:64].astype(np.float32).astype(np.float64)
    graph = wg.trace_graph(lambda: wg.vec3(crest_foam(wg.view_position().xz, wg.vec2(0.0, 0.0), wg.time(), 3.5,
                                                      0.9, 0.15, 4.0)))
    found = wg.evaluate(graph, {"foam_texture": constant_foam(200), "time": 7.5,
                                "view_position": points_as_pixels(points)}, (64, 1))[0, :, 0]
    expected = 200 / 255 * (1.0 - smoothstep(0.75, 0.9, finite_difference_jacobian(points, 7.5, 3.5)))
    assert np.abs(found - expected).max() < 2e-4
    assert expected.max() > 0.5 and expected.min() == 0.0  # foamed and clear points both


SHORE_CAMERA = Camera(position=(0.0, 6.0, 4.0), target=(0.0, 0.0, -4.0), fov_y_degrees=50.0, near=0.1, far=100.0)


def flat_bottom_inputs(bottom_depth: float, size=(32, 24)) -> tuple[dict, np.ndarray]:
    """Every pixel sees the water plane y = 0 over a flat bottom at y = -bottom_depth; the right
    quarter of the columns sees sky behind the water (depth 1). Also returns the path length
    along each view ray between surface and bottom."""
    width, height = size
    origin, direction = primary_rays(SHORE_CAMERA, width, height)
    assert direction[:, 1].max() < 0  # every ray goes down to the water
    t_water = -origin[:, 1] / direction[:, 1]
    t_bottom = (-bottom_depth - origin[:, 1]) / direction[:, 1]
    view = SHORE_CAMERA.view_matrix()
    projection = SHORE_CAMERA.projection(width / height, "gl")
    surface = (origin + direction * t_water[:, None]) @ view[:3, :3].T + view[:3, 3]
    bottom = (origin + direction * t_bottom[:, None]) @ view[:3, :3].T + view[:3, 3]
    depth = window_depth(-bottom[:, 2].reshape(height, width), projection, "gl")
    depth[:, width * 3 // 4:] = 1.0
    inputs = {"view_position": surface.reshape(height, width, 3).astype(np.float32), "scene_depth": depth,
              "projection": projection, "inverse_projection": np.linalg.inv(projection), "view": view,
              "inverse_view": np.linalg.inv(view)}
    return inputs, (t_bottom - t_water).reshape(height, width)


def test_water_depth_is_vertical_the_same_from_every_view_angle():
    """A flat bottom 0.8 m down reads 0.8 m at every pixel, though the view rays cross 0.9 to 4.1 m of
    water. Tolerance 1e-3 m: float32 window depth (ulp 6e-8, dz/d(depth) ~ 1000 at 10 m) unprojected."""
    inputs, ray_length = flat_bottom_inputs(0.8)
    found = wg.evaluate(wg.trace_graph(lambda: wg.vec3(water_depth_below(wg.view_position()))), inputs,
                        (32, 24))[..., 0]
    water = found[:, :24]
    assert np.abs(water - 0.8).max() < 1e-3
    assert ray_length[:, :24].max() > 1.5 * ray_length[:, :24].min()  # along the ray would not be constant
    assert np.all(found[:, 24:] == np.float32(SKY_DEPTH))


@pytest.mark.parametrize("bottom_depth", [0.15, 0.3, 0.45, 0.9])
def test_shore_foam_is_the_band_times_the_texture(bottom_depth):
    inputs, _ = flat_bottom_inputs(bottom_depth)
    inputs["foam_texture"] = constant_foam(180)
    graph = wg.trace_graph(lambda: wg.vec3(shore_foam(wg.view_position(), wg.vec2(0.0, 0.0), 0.6, 4.0)))
    found = wg.evaluate(graph, inputs, (32, 24))[..., 0]
    expected = 180 / 255 * (1.0 - smoothstep(0.0, 0.6, bottom_depth))
    assert np.abs(found[:, :24] - expected).max() < 5e-3  # ramp slope <= 1.5 / 0.6 times 1e-3 m, then some
    assert np.all(found[:, 24:] == 0.0)  # sky behind: no shore


def test_shore_coverage_is_zero_above_the_water_and_one_at_the_waterline():
    depth = np.array([-0.5, -1e-3, 0.0, 0.2, 0.6, 3.0])
    found = wg.sample(shore_foam_coverage, water_depth=depth, band_width=0.6)
    assert np.abs(found - np.where(depth < 0, 0.0, 1.0 - smoothstep(0.0, 0.6, depth))).max() < 1e-6


# --- the required foam texture ------------------------------------------------------------------------


def foam_probe() -> wg.Value:
    """Foam texture at the pixel (uv * 4 m, one tile): what the required-texture tests render."""
    return wg.vec3(foam_pattern(wg.screen_uv() * 4.0, 4.0))


FOAM_PROBE = wg.trace_graph(foam_probe, name="foam_probe")


def test_a_missing_foam_texture_is_an_error_naming_it_and_the_graph():
    with pytest.raises(wg.WatergraphError) as info:
        wg.evaluate(FOAM_PROBE, {}, (4, 4))
    assert "required texture 'foam_texture' was not given to graph 'foam_probe'" in str(info.value)
    with pytest.raises(wg.WatergraphError, match="texture 'foam_texture' is not numeric"):
        wg.evaluate(FOAM_PROBE, {"foam_texture": None}, (4, 4))


def test_the_test_scene_gives_the_procedural_foam_and_no_stand_in_for_another_required_texture():
    image = render(FOAM_PROBE, "numpy", size=(16, 16))
    texture = foam_texture()
    # screen_uv * 4 m over a 4 m tile: pixel (r, c)'s centre lies halfway between texels 16 r + 7 and
    # 16 r + 8 (and likewise in c), both arrays top row first: bilinear filtering averages those four.
    expected = texture[:, :, 0].reshape(16, 16, 16, 16)[:, 7:9, :, 7:9].mean(axis=(1, 3))
    assert np.abs(image[..., 0] - expected).max() < 2e-3  # filtering weights in float32 / 8-bit fixed point
    assert image[..., 0].std() > 0.05  # a pattern, not a flat stand-in

    def other() -> wg.Value:
        return wg.texture("sea_lace", required=True).sample(wg.screen_uv())

    with pytest.raises(wg.WatergraphError, match="required texture 'sea_lace' was not given to graph 'other'"):
        render(wg.trace_graph(other, name="other"), "numpy", size=(4, 4))
    sea_lace = np.full((2, 2, 4), 128, np.uint8)  # given, it is used (the scene gives everything else)
    given = render(wg.trace_graph(other, name="other"), "numpy", size=(4, 4),
                   inputs=lambda program, size, convention: {**scene_inputs(program, size, convention),
                                                             "sea_lace": sea_lace})
    assert np.all(given == np.float32(128 / 255))

    def optional() -> wg.Value:  # not required: the scene's own image stands in, as before
        return wg.texture("sea_lace").sample(wg.screen_uv())

    assert render(wg.trace_graph(optional, name="optional"), "numpy", size=(4, 4)).shape == (4, 4, 4)


def test_mesh_renderers_refuse_a_missing_foam_texture_before_drawing():
    def foamy_plane():
        """A flat plane showing the foam texture at its world xz."""
        p = wg.vertex_position()
        return {"position": p, "color": wg.vec3(foam_pattern(wg.per_fragment(p.xz), 4.0))}

    program = wg.compile_graph(wg.material(foamy_plane))
    inputs = mesh_inputs((8, 8), "gl")
    for render_material in (render_material_moderngl, render_material_wgpu):
        with pytest.raises(wg.WatergraphError, match="required texture 'foam_texture' was not given to graph"):
            render_material(program, inputs, (8, 8), plane_mesh(2))


def test_required_survives_json_and_must_agree_between_declarations():
    loaded = wg.loads(dumps(FOAM_PROBE))
    assert [t.required for t in wg.compile_graph(loaded).textures] == [True]

    import json

    record = json.loads(dumps(FOAM_PROBE))
    texture = next(node for node in record["nodes"] if node["op"] == "texture")
    assert texture["attrs"][3] is True
    texture["attrs"] = texture["attrs"][:3]  # a file written before `required`: loads as not required
    assert [t.required for t in wg.compile_graph(wg.loads(json.dumps(record))).textures] == [False]
    texture["attrs"] = [*texture["attrs"], "yes"]
    with pytest.raises(wg.WatergraphError, match="texture 'required' is not a boolean"):
        wg.loads(json.dumps(record))

    def twice() -> wg.Value:
        a = wg.texture("foam_texture", wrap="repeat", required=True).sample(wg.screen_uv())
        return a + wg.texture("foam_texture", wrap="repeat").sample(wg.screen_uv())

    with pytest.raises(wg.WatergraphError, match="declared twice with different settings"):
        wg.trace_graph(twice)


# --- the procedural foam texture ----------------------------------------------------------------------


def test_the_foam_pattern_wraps_at_its_edges():
    """The texel after the last column (row) is the first one: the generator has period 1 in u and v,
    exactly; and the step across each edge is no larger than the steps inside the image."""
    size = 64
    centres = (np.arange(size) + 0.5) / size
    beyond = 1.0 + 0.5 / size  # where texel `size` would be: the first texel's centre plus one period
    assert np.array_equal(foam_intensity(np.full(size, beyond), centres), foam_intensity(np.full(size, 0.5 / size),
                                                                                          centres))
    assert np.array_equal(foam_intensity(centres, np.full(size, beyond)), foam_intensity(centres,
                                                                                          np.full(size, 0.5 / size)))
    texture = foam_texture_rgba8()[..., 0].astype(np.int32)
    inner_columns = np.abs(np.diff(texture, axis=1)).max(axis=0)
    inner_rows = np.abs(np.diff(texture, axis=0)).max(axis=1)
    assert np.abs(texture[:, -1] - texture[:, 0]).max() <= inner_columns.max()
    assert np.abs(texture[-1] - texture[0]).max() <= inner_rows.max()
    assert np.abs(texture[:, -1] - texture[:, 0]).mean() <= 2 * np.abs(np.diff(texture, axis=1)).mean()
    assert np.abs(texture[-1] - texture[0]).mean() <= 2 * np.abs(np.diff(texture, axis=0)).mean()


def test_the_foam_pattern_is_deterministic_and_foam_like():
    texture = foam_texture_rgba8()
    assert np.array_equal(texture, foam_texture_rgba8())
    cover = texture[..., 0] / 255.0
    assert 0.1 < cover.mean() < 0.4 and (cover > 0.5).mean() > 0.05  # a web of foam, mostly open water
    assert np.all(texture[..., 0] == texture[..., 1]) and np.all(texture[..., 3] == 255)


def test_the_committed_png_is_the_scripts_output(tmp_path):
    from PIL import Image

    out = tmp_path / "foam.png"
    run = subprocess.run([sys.executable, str(ROOT / "examples" / "web" / "make_foam_texture.py"), str(out)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    written = np.asarray(Image.open(out).convert("RGBA"))
    committed = np.asarray(Image.open(ROOT / "examples" / "web" / "foam.png").convert("RGBA"))
    assert np.array_equal(written, foam_texture_rgba8())
    assert np.array_equal(committed, written)


def test_the_tsl_factory_throws_naming_the_texture_and_the_graph(tmp_path):
    """In Node, with the pinned three.js: missing, a file name, a bare THREE.Texture are refused with the
    message; a texture node holding a texture is accepted and builds a colour node."""
    from watergraph.backends.tsl import emit_tsl

    from .three_in_node import run_with_three

    (tmp_path / "foam_probe.tsl.js").write_text(emit_tsl(wg.compile_graph(FOAM_PROBE)))
    result = run_with_three(tmp_path, """
const THREE = await import( 'three/webgpu' );
const { texture } = await import( 'three/tsl' );
const m = await import( new URL( './foam_probe.tsl.js', import.meta.url ).href );
const attempt = ( inputs ) => { try { m.createFoamProbe( inputs ); return 'ok'; } catch ( e ) { return e.message; } };
const map = new THREE.DataTexture( new Uint8Array( 16 ), 2, 2 );
console.log( JSON.stringify( { missing: attempt( {} ), undefined: attempt( { foamTexture: undefined } ),
	file: attempt( { foamTexture: 'foam.png' } ), bare: attempt( { foamTexture: map } ),
	given: attempt( { foamTexture: texture( map ) } ), wrap: map.wrapS === THREE.RepeatWrapping } ) );
""")
    prefix = ("createFoamProbe: graph 'foam_probe' requires the texture `foamTexture` (tiling foam pattern, foam "
              "cover in red): pass foamTexture: texture( yourTexture ) (three/tsl), a texture node holding a "
              "THREE.Texture; found ")
    assert result == {"missing": prefix + "nothing", "undefined": prefix + "nothing",
                      "file": prefix + "a string (a file name? load the texture first)",
                      "bare": prefix + "a THREE.Texture, not a node: wrap it in texture( ... )",
                      "given": "ok", "wrap": True}


def test_a_required_scene_texture_loses_its_three_js_default():
    from watergraph.backends.tsl import emit_tsl

    def backdrop(required: bool):
        return lambda: wg.texture("scene_color", required=required).sample(wg.screen_uv())

    optional = emit_tsl(wg.compile_graph(wg.trace_graph(backdrop(False), name="plain")))
    required = emit_tsl(wg.compile_graph(wg.trace_graph(backdrop(True), name="strict")))
    assert "sceneColor = viewportSharedTexture()" in optional and "wgHoldsTexture" not in optional
    assert "\tsceneColor,  // color texture node" in required and "sceneColor =" not in required
    assert "if ( ! wgHoldsTexture( sceneColor ) ) throw" in required
    from watergraph.backends.tsl_types import emit_tsl_types

    declared = emit_tsl_types(wg.compile_graph(wg.trace_graph(backdrop(True), name="strict")))
    assert "\tsceneColor: TextureNode;" in declared and "createStrict( options: Options )" in declared


# --- conformance: crest and shore foam on all seven backends ---------------------------------------


@wg.graph
def foam_family() -> wg.Value:
    """Crest and shore foam over the test scene's water (crest red, shore green, foamed water blue).

    The rest points are the water's world xz times 6, so that the scene's few metres of water cross
    many crests of a steep sea (amplitude x 3); the foam texture is the scene's procedural one.
    """
    surface = wg.view_position()
    world = view_to_world_point(surface).named("world")
    amplitude = wg.uniform("wave_amplitude", wg.float, 3.0, doc="a steep sea, so that crests foam", range=(0.0, 4.0))
    crest = crest_foam(world.xz * 6.0, world.xz, wg.time(), amplitude, 0.9, 0.15, 1.0).named("crest")
    shore = shore_foam(surface, world.xz, 0.6, 1.0).named("shore")
    covered = wg.length(wg.view_normal()) > 0.5
    foamed = with_foam(wg.vec3(0.05, 0.2, 0.3), wg.max(crest, shore), wg.vec3(0.9, 0.95, 1.0))
    return wg.select(covered, wg.vec4(crest, shore, foamed.b, 1.0), wg.vec4(0.0, 0.0, 0.0, 1.0))


FAMILY_SIZE = (64, 48)


@pytest.fixture(scope="module")
def foam_reference() -> np.ndarray:
    image = render(foam_family, "numpy", size=FAMILY_SIZE)
    assert (image[..., 0] > 0.05).mean() > 0.03 and (image[..., 1] > 0.05).mean() > 0.005  # both kinds of foam
    return image


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
def test_foam_agrees_on_every_backend(backend, foam_reference):
    image = need(lambda: render(foam_family, backend, size=FAMILY_SIZE), backend)
    assert failures(compare(foam_reference, image), tolerance_for(foam_family.tolerance)) == []


@pytest.mark.browser
def test_the_demo_loads_the_foam_texture_texel_for_texel():
    """examples/web/foam.js in Chromium, served as the demo serves examples/web: the loader resolves to
    a texture node whose texture repeats, has no colour-space conversion, and holds the PNG's texels."""
    import base64

    from watergraph import webdemo
    from watergraph.harness import browser

    chromium = need(browser.session, "headless Chromium").browser
    server = need(lambda: webdemo.start_server(ROOT / "examples" / "web"), "three.js for the demo")
    page = chromium.new_page()
    try:
        origin = f"http://127.0.0.1:{server.server_port}"
        blank = ('<!doctype html><script type="importmap">{ "imports": { "three": "/three/build/three.webgpu.js",'
                 ' "three/webgpu": "/three/build/three.webgpu.js", "three/tsl": "/three/build/three.tsl.js" } }'
                 '</script>')  # the demo page's import map, on a page of the demo's origin
        page.route(f"{origin}/foam_check.html", lambda route: route.fulfill(body=blank, content_type="text/html"))
        page.goto(f"{origin}/foam_check.html")
        result = page.evaluate("""async () => {
            const THREE = await import( 'three/webgpu' );
            const { loadFoamTexture } = await import( '/foam.js' );
            const node = await loadFoamTexture();
            const image = node.value.image;
            const canvas = document.createElement( 'canvas' );
            canvas.width = image.width; canvas.height = image.height;
            const context = canvas.getContext( '2d' );
            context.drawImage( image, 0, 0 );
            const data = context.getImageData( 0, 0, image.width, image.height ).data;
            let text = '';
            for ( let i = 0; i < data.length; i ++ ) text += String.fromCharCode( data[ i ] );
            return { node: node.isTextureNode === true, repeat: node.value.wrapS === THREE.RepeatWrapping &&
                node.value.wrapT === THREE.RepeatWrapping, colorSpace: node.value.colorSpace === THREE.NoColorSpace,
                width: image.width, height: image.height, pixels: btoa( text ) };
        }""")
    finally:
        page.close()
        server.shutdown()
    pixels = np.frombuffer(base64.b64decode(result.pop("pixels")), np.uint8).reshape(256, 256, 4)
    assert result == {"node": True, "repeat": True, "colorSpace": True, "width": 256, "height": 256}
    assert np.array_equal(pixels, foam_texture_rgba8())


def foam_sea():
    """Gerstner waves displacing a plane, foamed where the Jacobian at each vertex is low (a varying)."""
    p = wg.vertex_position()
    scale = wg.uniform("wave_amplitude", wg.float, 3.0, doc="a steep sea, so that crests foam", range=(0.0, 4.0))
    offset = gerstner_offset(p.xz, wg.time(), scale).named("offset")
    jacobian = gerstner_jacobian(p.xz, wg.time(), scale).named("jacobian")
    foam = crest_foam_coverage(jacobian, 0.9, 0.15) * foam_pattern(wg.per_fragment(p.xz + offset.xz), 8.0)
    return {"position": p + offset, "color": with_foam(wg.vec3(0.02, 0.12, 0.2), foam, wg.vec3(0.9, 0.95, 1.0))}




@pytest.mark.browser
def test_a_foamed_gerstner_material_renders_alike_on_every_gpu_backend():
    """The textured material on the mesh harness. Tolerance as tests/test_mesh_render.py's (at most
    0.5% of the pixels over 2/255: rasterisers differ on silhouette coverage). The foam texture is
    the generator's at 16 x 16 texels over 8 m, so that no pixel minifies it: unfiltered by
    mipmaps, a finer texture aliases, and then the rasterisers' slightly different varyings pick
    visibly different texels (measured: 3% of the pixels at 256 texels over 2 m)."""
    from .test_mesh_render import RENDERERS, image_disagreement

    program = wg.compile_graph(wg.material(foam_sea))
    # the Jacobian (and the ramp of it, whose edges are constants) per vertex, interpolated
    assert "v_crest_foam_coverage" in [v.name for v in program.vertex.varyings]
    size, mesh = (160, 120), plane_mesh(128, 16.0)
    images = {backend: need(lambda r=render_material, c=convention: r(
        program, mesh_inputs(size, c, extra={"foam_texture": foam_texture(16)}), size, mesh), backend)
        for backend, (render_material, convention) in RENDERERS.items()}
    reference = images["moderngl"]
    assert (reference[..., 0] > 0.1).mean() > 0.003  # foam on the crests (the water itself has red 0.02)
    for backend, image in images.items():
        assert image_disagreement(image, reference)[0] <= 0.005, backend


def test_no_foam_expression_is_printed_twice():
    """tests/test_emitted_duplication.py's rule, on foam_family and the surface_foam node's graph."""
    from watergraph.backends.registry import TARGETS, emit_all

    from .duplication import duplicated, function_bodies, ir_copies
    from .test_emitted_duplication import MIN_LENGTH

    def surface() -> wg.Value:
        world = view_to_world_point(wg.view_position())
        return wg.vec3(surface_foam(world.xz, wg.view_position(), world.xz, 1.0))

    for graph in (foam_family, wg.trace_graph(surface, name="surface")):
        program = wg.compile_graph(graph)
        assert ir_copies(program) == []
        for target, source in emit_all(program, sorted(TARGETS)).items():
            assert function_bodies(source), target
            assert duplicated(source, MIN_LENGTH) == [], target


def test_the_cli_refuses_a_missing_required_texture_and_takes_a_given_one(tmp_path):
    (tmp_path / "lace.py").write_text("import watergraph as wg\n\n\n@wg.graph\ndef lace():\n"
                                      "    return wg.texture('sea_lace', required=True).sample(wg.screen_uv())\n")
    np.savez(tmp_path / "in.npz", sea_lace=np.full((2, 2, 4), 64, np.uint8))

    def run(*extra: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "watergraph", "eval", str(tmp_path / "lace.py"), "--size", "4x4",
                               "--out", str(tmp_path / "out.png"), *extra], capture_output=True, text=True,
                              timeout=120)

    missing = run()
    assert missing.returncode != 0 and "required texture 'sea_lace' was not given to graph 'lace'" in missing.stderr
    assert "Traceback" not in missing.stderr and not (tmp_path / "out.png").exists()
    assert run("--inputs", str(tmp_path / "in.npz")).returncode == 0 and (tmp_path / "out.png").exists()
