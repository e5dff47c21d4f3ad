"""The NumPy reference evaluator against independent computations (float64 formulas, by hand)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import watergraph as wg


def trace(fn):
    return wg.trace_graph(fn)


def ramp(width: int = 16) -> np.ndarray:
    return (np.arange(width) + 0.5) / width


def test_screen_uv_origin_is_bottom_left_and_rows_are_top_first():
    image = wg.evaluate(trace(lambda: wg.vec3(wg.screen_uv(), 0.0)), {}, (4, 2))
    assert np.allclose(image[0, :, 0], ramp(4))  # x grows to the right
    assert np.allclose(image[:, 0, 1], [0.75, 0.25])  # first row is the top: v = 0.75


def test_frag_coord_and_resolution():
    image = wg.evaluate(trace(lambda: wg.vec3(wg.frag_coord() / 10.0, wg.resolution().x / 10.0)), {}, (3, 2))
    assert np.allclose(image[1, 2, :3], [0.25, 0.05, 0.3])


@pytest.mark.parametrize("x, y", [(-1.0, 3.0), (5.5, -2.0), (-7.25, -2.0), (2.0, 2.0)])
def test_mod_follows_glsl_not_c(x, y):
    image = wg.evaluate(trace(lambda: wg.vec3(wg.mod(wg.constant(x) + wg.screen_uv().x * 0.0, y))), {}, (1, 1))
    assert image[0, 0, 0] == pytest.approx(x - y * math.floor(x / y), abs=1e-6)


def test_atan2_argument_order_is_y_then_x():
    image = wg.evaluate(trace(lambda: wg.vec3(wg.atan2(1.0 + wg.screen_uv().x * 0.0, -1.0))), {}, (1, 1))
    assert image[0, 0, 0] == pytest.approx(3 * math.pi / 4, rel=1e-6)


def test_select_picks_the_true_side():
    image = wg.evaluate(trace(lambda: wg.vec3(wg.select(wg.screen_uv().x < 0.5, 0.25, 0.75))), {}, (2, 1))
    assert list(image[0, :, 0]) == [0.25, 0.75]


def test_float32_arithmetic_like_a_gpu():
    # 16777216 + 1 is not representable in float32: a float64 evaluator would answer 16777217.
    graph = trace(lambda: wg.vec3((wg.constant(16777216.0) + wg.screen_uv().x * 0.0 + 1.0) - 16777216.0))
    assert wg.evaluate(graph, {}, (1, 1))[0, 0, 0] == 0.0


def test_smoothstep_step_mix_against_formulas():
    x = ramp(32)

    def body():
        u = wg.screen_uv().x
        return wg.vec3(wg.smoothstep(0.2, 0.8, u), wg.step(0.5, u), wg.mix(0.1, 0.9, u))

    image = wg.evaluate(trace(body), {}, (32, 1))[0]
    t = np.clip((x - 0.2) / 0.6, 0, 1)
    assert np.allclose(image[:, 0], t * t * (3 - 2 * t), atol=1e-6)
    assert np.array_equal(image[:, 1], (x >= 0.5).astype(np.float32))
    assert np.allclose(image[:, 2], 0.1 * (1 - x) + 0.9 * x, atol=1e-6)


def test_refract_and_reflect_against_snell():
    def body():
        incident = wg.normalize(wg.vec3(1.0, -1.0, 0.0))
        normal = wg.vec3(0.0, 1.0, 0.0)
        return wg.refract(incident, normal, 1.0 / 1.333) * 0.5 + 0.5

    out = (wg.evaluate(trace(body), {}, (1, 1))[0, 0, :3] - 0.5) * 2
    sin_t = math.sin(math.radians(45)) / 1.333
    assert out[0] == pytest.approx(sin_t, abs=1e-6)
    assert out[1] == pytest.approx(-math.sqrt(1 - sin_t * sin_t), abs=1e-6)


def test_matrix_vector_products_are_column_major():
    def body():
        m = wg.mat3(wg.vec3(1.0, 2.0, 3.0), wg.vec3(4.0, 5.0, 6.0), wg.vec3(7.0, 8.0, 9.0))
        v = wg.vec3(1.0, 0.0, 0.0) + wg.screen_uv().x * 0.0
        return (m * v) / 10.0  # the first column

    assert np.allclose(wg.evaluate(trace(body), {}, (1, 1))[0, 0, :3], [0.1, 0.2, 0.3])


def test_matrix_uniform_input_is_row_major_like_numpy():
    matrix = np.arange(16, dtype=float).reshape(4, 4) / 100.0

    def body():
        return (wg.uniform("m", wg.mat4, 1.0) * wg.vec4(0.0, 1.0, 0.0, 0.0)).xyz

    out = wg.evaluate(trace(body), {"m": matrix}, (1, 1))[0, 0, :3]
    assert np.allclose(out, matrix[:3, 1])  # M @ e1 is the second column


def test_bilinear_sampling_with_texel_centres_and_clamp_to_edge():
    data = np.zeros((2, 4, 4), np.float32)
    data[1, :, 0] = [0.0, 1.0, 2.0, 3.0]  # bottom row (second in memory)
    data[0, :, 0] = [10.0, 11.0, 12.0, 13.0]  # top row
    data[..., 3] = 1.0

    def body():
        u = wg.uniform("u", wg.float, 0.0)
        v = wg.uniform("v", wg.float, 0.0)
        return wg.texture("t").sample(wg.vec2(u, v)).rgb

    graph = wg.compile_graph(trace(body))

    def at(u, v):
        return float(wg.evaluate(graph, {"t": data, "u": u, "v": v}, (1, 1))[0, 0, 0])

    assert at(0.125, 0.25) == pytest.approx(0.0)  # centre of the bottom-left texel
    assert at(0.25, 0.25) == pytest.approx(0.5)  # half-way between texels 0 and 1
    assert at(0.125, 0.75) == pytest.approx(10.0)  # top row is the first in memory
    assert at(0.125, 0.5) == pytest.approx(5.0)
    assert at(-3.0, 0.25) == pytest.approx(0.0)  # clamped to the edge
    assert at(0.99, 0.9) == pytest.approx(13.0)


def test_repeat_wrap_tiles_and_blends_across_the_seam():
    data = np.zeros((1, 4, 4), np.float32)
    data[0, :, 0] = [0.0, 1.0, 2.0, 3.0]
    data[..., 3] = 1.0

    def body():
        u = wg.uniform("u", wg.float, 0.0)
        return wg.texture("t", wrap="repeat").sample(wg.vec2(u, 0.5)).rgb

    graph = wg.compile_graph(wg.trace_graph(body))

    def at(u):
        return float(wg.evaluate(graph, {"t": data, "u": u}, (1, 1))[0, 0, 0])

    assert at(0.125 + 1.0) == pytest.approx(0.0)  # one tile over: the same texel
    assert at(-0.875) == pytest.approx(0.0)
    assert at(0.0) == pytest.approx(1.5)  # the left edge blends texel 3 (wrapped) with texel 0
    assert at(1.0) == pytest.approx(1.5)


def test_depth_textures_cannot_repeat():
    with pytest.raises(wg.WatergraphError, match="unsupported texture wrap mode"):
        wg.trace_graph(lambda: wg.vec3(wg.texture("d", "depth", wrap="repeat").sample(wg.screen_uv())))


def test_depth_is_read_at_the_nearest_texel():
    depth = np.array([[0.9, 0.8], [0.1, 0.2]], np.float32)  # top row first

    def body():
        uv = wg.screen_uv()
        return wg.vec3(wg.texture("d", "depth").sample(uv))

    out = wg.evaluate(trace(body), {"d": depth}, (4, 4))[:, :, 0]
    assert np.allclose(out[0], [0.9, 0.9, 0.8, 0.8]) and np.allclose(out[3], [0.1, 0.1, 0.2, 0.2])


def test_load_uses_bottom_left_origin():
    data = np.zeros((2, 2, 4), np.float32)
    data[1, 0] = [0.25, 0, 0, 1]  # bottom-left texel

    graph = trace(lambda: wg.texture("t").load(wg.ivec2(0, 0)).rgb)
    assert wg.evaluate(graph, {"t": data}, (1, 1))[0, 0, 0] == 0.25


def test_view_from_depth_inverts_a_gl_projection():
    from watergraph.harness.fixtures import Camera

    projection = Camera().projection(1.0, "gl")
    point = np.array([0.3, -0.2, -4.0, 1.0])
    clip = projection @ point
    ndc = clip[:3] / clip[3]
    uv = ndc[:2] * 0.5 + 0.5
    depth = ndc[2] * 0.5 + 0.5

    def body():
        return wg.view_from_depth(wg.vec2(float(uv[0]), float(uv[1])), float(depth), wg.inverse_projection()) * -0.1

    out = wg.evaluate(trace(body), {"inverse_projection": np.linalg.inv(projection)}, (1, 1))[0, 0, :3]
    assert np.allclose(out / -0.1, point[:3], atol=2e-4)


def test_loop_masks_finished_pixels_and_stops_early():
    def body():
        limit = wg.screen_uv().x * 100.0

        def step(i, total):
            return total + 1.0

        return wg.vec3(wg.loop(64, 0.0, step, until=lambda i, total: total >= limit) / 100.0)

    out = wg.evaluate(trace(body), {}, (4, 1))[0, :, 0] * 100
    assert np.allclose(out, np.minimum(np.ceil(ramp(4) * 100), 64))  # the last pixel hits the 64 cap


def test_functions_evaluate_like_inline_code():
    @wg.function
    def square(x: wg.float) -> wg.float:
        return x * x

    image = wg.evaluate(trace(lambda: wg.vec3(square(wg.screen_uv().x))), {}, (8, 1))
    assert np.allclose(image[0, :, 0], ramp(8) ** 2, atol=1e-7)


def test_the_image_is_a_fresh_writable_array():
    # a per-pixel result used to come back as a read-only broadcast view (the fuzzer's material tier
    # writes NaN into its reference image, and a user may well edit what evaluate returns)
    image = wg.evaluate(wg.trace_graph(lambda: wg.vec4(wg.screen_uv(), 0.0, 1.0)), {}, (4, 3))
    assert image.flags.writeable and image.flags.c_contiguous and image.shape == (3, 4, 4)
    image[0, 0] = 0.0
