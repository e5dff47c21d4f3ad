"""Closed-form checks of the water physics, each evaluated by the NumPy reference evaluator.

Expected numbers come from formulas computed here in float64 (Snell and the Fresnel equations,
Beer-Lambert, mirror geometry, ray-plane intersections), never from the program's own output.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import watergraph as wg
from watergraph.harness.fixtures import Camera, window_depth
from watergraph.nodes.extinction import PURE_WATER_ABSORPTION, refraction
from watergraph.nodes.fresnel import WATER_IOR, f0_from_ior, fresnel_dielectric, fresnel_schlick
from watergraph.nodes.reflector import planar_reflection, reflection_uv
from watergraph.nodes.ssr import screen_reflection
from watergraph.nodes.waves import WAVE_TRAIN, wave_height, wave_normal

N = WATER_IOR


def evaluate(fn, inputs=None, size=(64, 1)):
    return wg.evaluate(wg.trace_graph(fn), inputs or {}, size)


def fresnel_equations(cos_i: np.ndarray, n: float) -> np.ndarray:
    """Unpolarised reflectance from Snell's law and the s/p amplitude coefficients."""
    sin_t = np.sqrt(1 - cos_i**2) / n
    cos_t = np.sqrt(1 - sin_t**2)
    rs = (cos_i - n * cos_t) / (cos_i + n * cos_t)
    rp = (n * cos_i - cos_t) / (n * cos_i + cos_t)
    return (rs**2 + rp**2) / 2


def test_f0_of_water():
    out = evaluate(lambda: wg.vec3(f0_from_ior(N + wg.screen_uv().x * 0.0)), size=(1, 1))
    assert out[0, 0, 0] == pytest.approx(((N - 1) / (N + 1)) ** 2, rel=1e-6)  # 0.02037


def test_schlick_over_a_ramp_of_angles():
    cos_theta = (np.arange(64) + 0.5) / 64
    out = evaluate(lambda: wg.vec3(fresnel_schlick(wg.screen_uv().x, 0.0204)))[0, :, 0]
    assert np.allclose(out, 0.0204 + (1 - 0.0204) * (1 - cos_theta) ** 5, atol=2e-7)


def test_exact_fresnel_matches_the_fresnel_equations():
    cos_theta = (np.arange(64) + 0.5) / 64
    out = evaluate(lambda: wg.vec3(fresnel_dielectric(wg.screen_uv().x, N)))[0, :, 0]
    assert np.allclose(out, fresnel_equations(cos_theta, N), atol=2e-6)


def test_water_ior_is_that_of_visible_light():
    """1.333: water at 20 degrees C, from 1.331 (red, 700 nm) to 1.337 (blue, 450 nm) across the visible."""
    assert 1.331 <= WATER_IOR <= 1.337


@pytest.mark.parametrize("ior", [1.5, 2.42])  # crown glass, diamond: F0 0.040 and 0.172
def test_f0_and_exact_fresnel_of_other_dielectrics(ior):
    """Beyond water's 1.333: the formulas hold for every medium denser than air, not just near n = 1.3
    (where ior - 1 and ior mod 1 agree, and so do n^2 - 1 and n^2 mod 1)."""
    f0 = evaluate(lambda: wg.vec3(f0_from_ior(ior + wg.screen_uv().x * 0.0)), size=(1, 1))[0, 0, 0]
    assert f0 == pytest.approx(((ior - 1) / (ior + 1)) ** 2, rel=1e-6)
    cos_theta = (np.arange(64) + 0.5) / 64
    out = evaluate(lambda: wg.vec3(fresnel_dielectric(wg.screen_uv().x, ior)))[0, :, 0]
    assert np.allclose(out, fresnel_equations(cos_theta, ior), atol=2e-6)


def test_exact_fresnel_seen_from_under_water_reflects_all_beyond_the_critical_angle():
    """Relative index 1 / 1.333 (looking up at the surface from below): total internal reflection (F = 1)
    beyond the critical angle, sin = 1 / 1.333, and the Fresnel equations inside it. A band of 0.01 in
    cos theta about the critical angle is left out: there the reflectance falls with infinite slope."""
    n = 1.0 / N
    cos_critical = math.sqrt(1.0 - n * n)
    cos_theta = (np.arange(256) + 0.5) / 256
    out = evaluate(lambda: wg.vec3(fresnel_dielectric(wg.screen_uv().x, n)), size=(256, 1))[0, :, 0]
    beyond, inside = cos_theta < cos_critical - 0.01, cos_theta > cos_critical + 0.01
    assert np.all(out[beyond] == 1.0), out[beyond]
    assert np.allclose(out[inside], fresnel_equations(cos_theta[inside], n), atol=2e-6)


def gl_projection(aspect: float = 1.0) -> np.ndarray:
    return Camera(fov_y_degrees=60.0, near=0.1, far=100.0).projection(aspect, "gl")


def straight_down_inputs(water_depth: float, sky: bool = False) -> dict:
    """Camera looking straight at a surface 1 m away, the backdrop ``water_depth`` further."""
    projection = gl_projection()
    depth = 1.0 if sky else float(window_depth(np.array([[1.0 + water_depth]]), projection, "gl")[0, 0])
    return {
        "scene_color": np.ones((4, 4, 4), np.float32),
        "scene_depth": np.full((4, 4), depth, np.float32),
        "projection": projection,
        "inverse_projection": np.linalg.inv(projection),
    }


def refraction_graph():
    def body():
        surface = wg.vec3(0.0, 0.0, -1.0) + wg.screen_uv().x * 0.0
        sigma = wg.uniform("sigma", wg.vec3, PURE_WATER_ABSORPTION)
        return refraction(surface, wg.vec3(0.0, 1.0, 0.0), 0.05, sigma, wg.vec3(0.0, 0.0, 0.0))

    return body


@pytest.mark.parametrize("water_depth", [0.5, 2.0, 6.0])
def test_beer_lambert_through_a_known_depth_over_a_white_floor(water_depth):
    out = evaluate(refraction_graph(), straight_down_inputs(water_depth), (1, 1))[0, 0, :3]
    expected = np.exp(-np.array(PURE_WATER_ABSORPTION) * water_depth)
    assert np.allclose(out, expected, rtol=2e-4)  # float32 depth-buffer unprojection
    assert out[0] < out[1] < out[2]  # red dies first


def test_red_dies_within_metres_while_blue_persists():
    red, _, blue = np.exp(-np.array(PURE_WATER_ABSORPTION) * 3.0)
    assert red < 0.4 and blue > 0.95


def test_the_sky_is_not_fogged():
    out = evaluate(refraction_graph(), straight_down_inputs(0.0, sky=True), (1, 1))[0, 0, :3]
    assert np.array_equal(out, [1.0, 1.0, 1.0])


def test_refraction_guard_rejects_offsets_landing_in_front_of_the_water():
    inputs = straight_down_inputs(2.0)
    depth = inputs["scene_depth"]
    near = float(window_depth(np.array([[0.5]]), inputs["projection"], "gl")[0, 0])  # 0.5 m: in front
    depth[:, :] = near
    colour = inputs["scene_color"]
    colour[...] = 0.0
    colour[:, :, 3] = 1.0
    out = evaluate(refraction_graph(), inputs, (1, 1))[0, 0, :3]
    # every sample lands in front of the surface: the guard keeps the unoffset uv, which also lies in
    # front; path length is then |0.5 - 1| = 0.5 m of "water" between surface and backdrop
    assert np.allclose(out, 0.0)


def test_zero_distortion_for_a_flat_normal():
    projection = gl_projection()

    def body():
        point = wg.vec3((wg.screen_uv() - 0.5) * 2.0, -4.0)
        return wg.vec3(reflection_uv(point, wg.vec3(0.0, 1.0, 0.0), 1.0), 0.0)

    out = evaluate(body, {"projection": projection}, (8, 8))[:, :, :2]
    points = np.stack(np.meshgrid((np.arange(8) + 0.5) / 8, 1 - (np.arange(8) + 0.5) / 8), axis=-1)
    clip_x = projection[0, 0] * (points[..., 0] - 0.5) * 2
    clip_y = projection[1, 1] * (points[..., 1] - 0.5) * 2
    expected_u = 1.0 - (clip_x / 4.0 * 0.5 + 0.5)
    expected_v = clip_y / 4.0 * 0.5 + 0.5
    assert np.allclose(out[..., 0], expected_u, atol=1e-6) and np.allclose(out[..., 1], expected_v, atol=1e-6)


def test_flat_mirror_reflection_lands_at_the_mirrored_pixel():
    width, height = 16, 8
    rng = np.random.default_rng(7)
    reflection = rng.random((height, width, 4)).astype(np.float32)
    projection = gl_projection(width / height)
    # view positions on a plane 5 m ahead, one per pixel centre (what a G-buffer would hold)
    u = (np.arange(width) + 0.5) / width
    v = 1 - (np.arange(height) + 0.5) / height
    uu, vv = np.meshgrid(u, v)
    z = -5.0
    x = (uu * 2 - 1) * -z / projection[0, 0]
    y = (vv * 2 - 1) * -z / projection[1, 1]
    positions = np.stack([x, y, np.full_like(x, z)], axis=-1).astype(np.float32)

    def body():
        return planar_reflection(wg.view_position(), wg.vec3(0.0, 1.0, 0.0), 0.7)

    out = evaluate(body, {"reflection": reflection, "projection": projection, "view_position": positions},
                   (width, height))
    assert np.allclose(out[..., :3], reflection[:, ::-1, :3], atol=1e-5)


def test_wave_height_on_the_cpu_matches_the_sum_of_sines():
    points = np.array([[0.0, 0.0], [1.3, -2.1], [-4.0, 0.7]])
    t = 2.5

    def body():
        k = wg.to_int(wg.frag_coord().x)
        xz = wg.select(k == 0, wg.vec2(0.0, 0.0), wg.select(k == 1, wg.vec2(1.3, -2.1), wg.vec2(-4.0, 0.7)))
        return wg.vec3(wave_height(xz, t, 1.0), 0.0, 0.0)

    out = evaluate(body, size=(3, 1))[0, :, 0]
    expected = []
    for px, pz in points:
        h = 0.0
        for amplitude, wavelength, angle, phase in WAVE_TRAIN:
            k = 2 * math.pi / wavelength
            h += amplitude * math.sin(k * (math.cos(angle) * px + math.sin(angle) * pz) - math.sqrt(9.81 * k) * t
                                      + phase)
        expected.append(h)
    assert np.allclose(out, expected, atol=2e-6)


def test_flat_waves_give_the_up_normal():
    out = evaluate(lambda: wave_normal(wg.screen_uv() * 10.0, 3.0, 0.0), size=(4, 4))
    assert np.array_equal(out[..., :3], np.broadcast_to([0.0, 1.0, 0.0], (4, 4, 3)))


# --- screen-space reflection on an analytic scene ------------------------------------------------

SSR_SIZE = 256
FLOOR_Y = -1.0
WALL_Z = -6.0


def ssr_scene(occluder: bool = False) -> dict:
    """Camera at the origin looking down -z; a mirror floor at y = -1; a wall at z = -6 facing the
    camera, whose colour is its own screen uv (so the reflected colour says where the hit landed)."""
    size = SSR_SIZE
    projection = gl_projection()
    centres = (np.arange(size) + 0.5) / size
    uu, vv = np.meshgrid(centres, 1 - centres)
    dirs = np.stack([(uu * 2 - 1) / projection[0, 0], (vv * 2 - 1) / projection[1, 1], -np.ones_like(uu)], axis=-1)
    with np.errstate(divide="ignore"):
        t_floor = np.where(dirs[..., 1] < 0, FLOOR_Y / dirs[..., 1], np.inf)
    t_wall = WALL_Z / dirs[..., 2]
    t_scene = np.minimum(t_floor, t_wall)
    color = np.stack([uu, vv, np.zeros_like(uu), np.ones_like(uu)], axis=-1)
    if occluder:
        # a thin board 2 m in front of the wall, hiding the wall's lower middle from the camera
        t_board = (WALL_Z + 2.0) / dirs[..., 2]
        board_point = dirs * t_board[..., None]
        on_board = (np.abs(board_point[..., 0]) < 0.6) & (board_point[..., 1] > -1.0) & (board_point[..., 1] < 0.2)
        t_scene = np.where(on_board & (t_board < t_scene), t_board, t_scene)
        color[on_board] = [1.0, 0.0, 1.0, 1.0]
    view_depth = t_scene * 1.0  # dirs have z = -1, so t is the view depth
    surface = (t_floor < t_wall)
    position = np.where(surface[..., None], dirs * t_floor[..., None], 0.0).astype(np.float32)
    normal = np.where(surface[..., None], [0.0, 1.0, 0.0], 0.0).astype(np.float32)
    return {
        "scene_color": color.astype(np.float32),
        "scene_depth": window_depth(view_depth, projection, "gl"),
        "projection": projection,
        "inverse_projection": np.linalg.inv(projection),
        "camera_near": 0.1,
        "view_position": position,
        "view_normal": normal,
    }


def ssr_graph():
    def body():
        up = wg.vec3(0.0, 1.0, 0.0)
        traced = screen_reflection(wg.view_position(), wg.normalize(wg.view_normal() + up * 0.0), up, 40.0, 1.0,
                                   3.0, 0.02)
        return wg.vec4(traced.rgb, traced.a)

    return wg.trace_graph(body)


def reflected_direction(position: np.ndarray, normal: tuple[float, float, float]) -> np.ndarray:
    n = np.array(normal) / np.linalg.norm(normal)
    view = position / np.linalg.norm(position)
    return view - 2 * np.dot(view, n) * n


def predicted_hit(position: np.ndarray, projection: np.ndarray,
                  normal: tuple[float, float, float] = (0.0, 1.0, 0.0)) -> tuple[np.ndarray, bool]:
    """Where the reflected ray meets the wall plane, and whether that point is on screen."""
    n = np.array(normal) / np.linalg.norm(normal)
    view = position / np.linalg.norm(position)
    direction = view - 2 * np.dot(view, n) * n
    if direction[2] >= 0 or direction[1] <= 0:  # towards the camera, or down into the floor itself
        return np.zeros(2), False
    hit = position + direction * (WALL_Z - position[2]) / direction[2]
    clip = projection @ np.append(hit, 1.0)
    return clip[:2] / clip[3] * 0.5 + 0.5, bool(abs(clip[0] / clip[3]) < 1 and abs(clip[1] / clip[3]) < 1)


@pytest.fixture(scope="module")
def ssr_result():
    inputs = ssr_scene()
    return inputs, wg.evaluate(ssr_graph(), inputs, (SSR_SIZE, SSR_SIZE))


def test_ssr_hits_land_on_the_predicted_pixel_including_far_ones(ssr_result):
    inputs, out = ssr_result
    projection = inputs["projection"]
    checked = far = 0
    for row in range(150, 250, 7):
        for col in range(20, 240, 13):
            position = inputs["view_position"][row, col].astype(float)
            if position[2] == 0.0:
                continue
            uv, on_screen = predicted_hit(position, projection)
            if not on_screen or min(uv[0], 1 - uv[0], uv[1], 1 - uv[1]) < 0.03:
                continue
            confidence = out[row, col, 3]
            assert confidence > 0, (row, col)
            error_pixels = np.abs(out[row, col, :2] - uv) * SSR_SIZE
            assert np.all(error_pixels <= 1.0), (row, col, error_pixels)
            start = np.array([col + 0.5, SSR_SIZE - row - 0.5])
            far += np.max(np.abs(uv * SSR_SIZE - start)) > 64
            checked += 1
    assert checked > 40
    assert far > 10  # hits more than 64 pixels from their start: one pixel per step could not reach them


def test_ssr_ray_leaving_the_screen_is_a_miss():
    tilted = (0.3, 1.0, 0.0)  # rippled water: reflections veer right, many leave through the screen edge
    inputs = ssr_scene()
    water = inputs["view_normal"][..., 1] != 0
    inputs["view_normal"] = np.where(water[..., None], np.array(tilted) / np.linalg.norm(tilted), 0.0)
    inputs["view_normal"] = inputs["view_normal"].astype(np.float32)
    out = wg.evaluate(ssr_graph(), inputs, (SSR_SIZE, SSR_SIZE))
    misses = hits = 0
    for row in range(140, SSR_SIZE, 6):
        for col in range(0, SSR_SIZE, 11):
            position = inputs["view_position"][row, col].astype(float)
            if position[2] == 0.0:
                continue
            uv, on_screen = predicted_hit(position, inputs["projection"], tilted)
            if reflected_direction(position, tilted)[1] <= 0:
                continue  # a facet tilted away from the camera reflects into the floor: not this test
            if not on_screen:
                assert out[row, col, 3] == 0.0, (row, col)
                misses += 1
            elif min(uv[0], 1 - uv[0], uv[1], 1 - uv[1]) > 0.03:
                landed = np.all(np.abs(out[row, col, :2] - uv) * SSR_SIZE <= 1.0)
                grazing = reflected_direction(position, tilted)[1] < 0.15
                # never a false hit; and a hit wherever the ray clears the bed by a safe angle
                assert landed or (grazing and out[row, col, 3] == 0.0), (row, col)
                hits += int(landed and out[row, col, 3] > 0)
    assert misses > 20 and hits > 20


def test_ssr_hidden_point_is_a_miss_not_a_false_hit():
    inputs = ssr_scene(occluder=True)
    out = wg.evaluate(ssr_graph(), inputs, (SSR_SIZE, SSR_SIZE))
    projection = inputs["projection"]
    hidden = 0
    for row in range(140, 256, 5):
        for col in range(60, 200, 9):
            position = inputs["view_position"][row, col].astype(float)
            if position[2] == 0.0:
                continue
            uv, on_screen = predicted_hit(position, projection)
            if not on_screen:
                continue
            px = np.clip((uv * SSR_SIZE).astype(int), 0, SSR_SIZE - 1)
            seen = inputs["scene_color"][SSR_SIZE - 1 - px[1], px[0]]
            # The true hit on the wall is behind the board, and the ray passes behind the board too
            # (not through it): the camera never saw the point, so anything but a miss is a false hit.
            if tuple(seen[:3]) == (1.0, 0.0, 1.0) and not _ray_meets_board(position):
                assert out[row, col, 3] == 0.0, (row, col, out[row, col])
                hidden += 1
    assert hidden > 5


def _ray_meets_board(position: np.ndarray) -> bool:
    """Whether the reflected ray itself passes through the board (then the board is a true hit)."""
    eye = np.array([0.0, 2 * FLOOR_Y, 0.0])
    s = (WALL_Z + 2.0 - eye[2]) / (position[2] - eye[2])
    point = eye + (position - eye) * s
    return bool(abs(point[0]) < 0.6 and -1.0 < point[1] < 0.2)


def test_a_dark_reflection_stays_dark_in_the_composed_water():
    """The composition is linear in the reflection target: no brightness-weighted sky fallback."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "examples"))
    import mirror_lake

    from watergraph.harness.fixtures import scene_inputs

    program = wg.compile_graph(mirror_lake.mirror_lake)
    inputs = scene_inputs(program, (64, 48))
    target = inputs["reflection"].copy()
    black = dict(inputs, reflection=np.where(np.arange(64)[None, :, None] < 32, 0.0, target).astype(np.float32))
    half = dict(inputs, reflection=(black["reflection"] * 0.5).astype(np.float32))
    out_black = wg.evaluate(program, black, (64, 48))
    out_half = wg.evaluate(program, half, (64, 48))
    zero = dict(inputs, reflection=np.zeros_like(target))
    out_zero = wg.evaluate(program, zero, (64, 48))
    assert np.allclose(out_half, (out_zero + out_black) / 2, atol=2e-6)
    water = inputs["view_normal"][..., 1] != 0
    assert water.sum() > 500
