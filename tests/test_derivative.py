"""Forward-mode derivatives (watergraph.passes.derivative): every op's rule against float64 central
differences of the op's own formula written here in NumPy, closed forms, the conventions table at
kinks and jumps, refusals, and a derived graph rendered on the GPU backends.

Tolerance of the op checks (``rtol=1e-4, atol=1e-5``): the derived expression is evaluated in float32
(a few ops, each within 6e-8 relative, on domains chosen away from every singularity, where the
ops' condition numbers stay below ~30: about 2e-5 relative at worst); the central difference runs in
float64 with h = 1e-5, so its truncation error is h^2 |f'''| / 6 < 1e-9 and its rounding 1e-16 / h =
1e-11 on these domains: the reference is exact to far below the tolerance.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import watergraph as wg
from watergraph import bits
from watergraph.errors import DerivativeError
from watergraph.harness.render import render
from watergraph.nodes import waves

from .conftest import need
from .derivative_vocabulary import NP, PROBES, SMOOTH_BINARY, SMOOTH_UNARY, WG

RNG = np.random.default_rng(28)
POINTS = RNG.uniform(0.2, 0.8, size=(64, 3))
STEP = 1e-5
RTOL, ATOL = 1e-4, 1e-5


def probe_function(name):
    probe = PROBES[name]

    def body(p: wg.vec3) -> wg.float:
        return probe(WG(), p.x, p.y, p.z)

    return wg.function(body, name=f"probe_{name}")


def central_differences(name, points):
    probe = PROBES[name]
    columns = []
    for axis in range(3):
        offset = np.zeros(3)
        offset[axis] = STEP
        plus, minus = points + offset, points - offset
        columns.append((probe(NP, *plus.T) - probe(NP, *minus.T)) / (2 * STEP))
    return np.stack(columns, -1)


def away_from_jumps(points):
    """Points where no probe's jump (3x or 3x + y at an integer, x = y, 3x = y k) lies within 1e-3."""
    x, y, z = points.T
    near = lambda v: np.abs(v - np.round(v)) < 1e-3  # noqa: E731
    bad = near(3 * x) | near(3 * x + y) | near(3 * x / y) | (np.abs(x - y) < 1e-3) | (np.abs(x * z - y) < 1e-3)
    return points[~bad]


@pytest.mark.parametrize("name", sorted(PROBES))
def test_each_ops_derivative_matches_central_differences(name):
    points = away_from_jumps(POINTS)
    derived = wg.sample(wg.derivative(probe_function(name), "p"), p=points.astype(np.float32))
    expected_value = PROBES[name](NP, *points.T)
    np.testing.assert_allclose(derived[:, 0], expected_value, rtol=RTOL, atol=ATOL)
    np.testing.assert_allclose(derived[:, 1:], central_differences(name, points), rtol=RTOL, atol=ATOL)


# --- closed forms ---------------------------------------------------------------------------------


@wg.function
def sine(x: wg.float) -> wg.float:
    return wg.sin(x)


@wg.function
def product(x: wg.float, y: wg.float) -> wg.float:
    return wg.exp(x) * wg.sin(y) * x


@wg.function
def chained(x: wg.float) -> wg.float:
    return sine(x * x)  # a call: the callee is differentiated once, as its directional derivative


def test_closed_forms_of_sine_the_product_and_the_chain_rule():
    x = np.linspace(-3, 3, 41).astype(np.float32)
    np.testing.assert_allclose(wg.sample(wg.derivative(sine, "x"), x=x)[:, 1], np.cos(x.astype(np.float64)),
                               atol=2e-7)
    y = np.linspace(-1, 2, 41).astype(np.float32)
    got = wg.sample(wg.derivative(product, ("x", "y")), x=x, y=y)
    x64, y64 = x.astype(np.float64), y.astype(np.float64)
    np.testing.assert_allclose(got[:, 1], np.exp(x64) * np.sin(y64) * (1 + x64), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(got[:, 2], np.exp(x64) * np.cos(y64) * x64, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(wg.sample(wg.derivative(chained, "x"), x=x)[:, 1], 2 * x64 * np.cos(x64 * x64),
                               rtol=1e-5, atol=2e-5)


@wg.function
def unit(v: wg.vec3) -> wg.vec3:
    return wg.normalize(v)


def test_normalize_jacobian_is_identity_minus_n_n_over_length():
    v = RNG.normal(size=(16, 3))
    directions = np.eye(3)
    along = wg.derivative(unit, "v", directional=True)
    for column in range(3):
        got = wg.sample(along, v=v.astype(np.float32), d_v=directions[column])
        n = v / np.linalg.norm(v, axis=1, keepdims=True)
        expected = (directions[column] - n * n[:, column:column + 1]) / np.linalg.norm(v, axis=1, keepdims=True)
        np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("n", [1, 5, 12])
def test_a_loop_computing_x_to_the_n_gives_n_x_to_the_n_minus_1(n):
    @wg.function
    def power(x: wg.float) -> wg.float:
        return wg.loop(n, 1.0, lambda i, acc: acc * x)

    x = np.linspace(0.5, 1.5, 11).astype(np.float32)
    got = wg.sample(wg.derivative(power, "x"), x=x)
    np.testing.assert_allclose(got[:, 1], n * x.astype(np.float64) ** (n - 1), rtol=1e-5)


def test_a_loop_with_an_early_exit_carries_the_tangent_to_its_exit():
    @wg.function
    def newton_sqrt(a: wg.float) -> wg.float:  # x <- (x + a / x) / 2 until x^2 is a to 1e-6
        return wg.loop(40, 1.0, lambda i, x: (x + a / x) * 0.5, until=lambda i, x: wg.abs(x * x - a) < 1e-6 * a)

    a = np.linspace(0.5, 50.0, 25).astype(np.float32)
    got = wg.sample(wg.derivative(newton_sqrt, "a"), a=a)
    np.testing.assert_allclose(got[:, 0], np.sqrt(a.astype(np.float64)), rtol=1e-6)
    # at convergence the iteration's tangent is its fixed point's, d sqrt(a) = 1 / (2 sqrt(a))
    np.testing.assert_allclose(got[:, 1], 0.5 / np.sqrt(a.astype(np.float64)), rtol=1e-5)


def test_gradient_inside_a_graph_is_the_partials():
    @wg.function
    def field(p: wg.vec2) -> wg.vec2:
        h = wg.sin(p.x * 2.0) * p.y * p.y
        return wg.gradient(h, p)

    p = RNG.uniform(-1, 1, size=(16, 2))
    got = wg.sample(field, p=p.astype(np.float32))
    np.testing.assert_allclose(got[:, 0], 2 * np.cos(2 * p[:, 0]) * p[:, 1] ** 2, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(got[:, 1], 2 * np.sin(2 * p[:, 0]) * p[:, 1], rtol=1e-5, atol=1e-6)


@wg.function
def bumps(p: wg.vec2, scale: wg.float) -> wg.float:
    """A callee with a loop: sum over n < 4 of sin((n + 1) p.x) cos(p.y) scale."""
    return wg.loop(4, 0.0, lambda i, total: total + wg.sin((wg.to_float(i) + 1.0) * p.x) * wg.cos(p.y) * scale)


def bumps_partials(p, scale):
    n = np.arange(1, 5)[:, None]
    dx = np.sum(n * np.cos(n * p[:, 0]), 0) * np.cos(p[:, 1]) * scale
    dy = -np.sum(np.sin(n * p[:, 0]), 0) * np.sin(p[:, 1]) * scale
    ds = np.sum(np.sin(n * p[:, 0]), 0) * np.cos(p[:, 1])
    return dx, dy, ds


@wg.function
def calls_through_the_body(p: wg.vec2) -> wg.float:  # two columns, two argument components
    return bumps(p * 2.0, 1.5)


@wg.function
def calls_by_partials(p: wg.vec2) -> wg.float:  # two columns, one argument component
    return bumps(wg.vec2(0.3, 0.2), p.x * p.y)


@wg.function
def calls_by_directions(x: wg.float) -> wg.float:  # one column
    return bumps(wg.vec2(x, x * x), 1.5)


def test_calls_are_differentiated_by_each_of_the_three_routes():
    p = RNG.uniform(-1, 1, size=(16, 2))
    got = wg.sample(wg.derivative(calls_through_the_body, "p"), p=p.astype(np.float32))
    dx, dy, _ = bumps_partials(2 * p, 1.5)
    np.testing.assert_allclose(got[:, 1:], np.stack([2 * dx, 2 * dy], -1), rtol=1e-5, atol=1e-5)
    got = wg.sample(wg.derivative(calls_by_partials, "p"), p=p.astype(np.float32))
    _, _, ds = bumps_partials(np.tile([0.3, 0.2], (16, 1)), 0.0)
    np.testing.assert_allclose(got[:, 1:], np.stack([ds * p[:, 1], ds * p[:, 0]], -1), rtol=1e-5, atol=1e-5)
    x = p[:, 0]
    got = wg.sample(wg.derivative(calls_by_directions, "x"), x=x.astype(np.float32))
    dx, dy, _ = bumps_partials(np.stack([x, x * x], -1), 1.5)
    np.testing.assert_allclose(got[:, 1], dx + dy * 2 * x, rtol=1e-5, atol=1e-5)


def test_partials_are_columns_of_the_jacobian():
    @wg.function
    def columns(p: wg.vec2) -> wg.vec3:
        value = wg.vec3(p.x * p.y, wg.sin(p.x), p.y * p.y)
        by_x, by_y = wg.partials(value, p)
        return by_x + by_y * 10.0

    p = RNG.uniform(-1, 1, size=(16, 2))
    got = wg.sample(columns, p=p.astype(np.float32))
    by_x = np.stack([p[:, 1], np.cos(p[:, 0]), 0 * p[:, 0]], -1)
    by_y = np.stack([p[:, 0], 0 * p[:, 0], 2 * p[:, 1]], -1)
    np.testing.assert_allclose(got, by_x + by_y * 10, rtol=1e-6, atol=1e-6)


@wg.function
def square(x: wg.float) -> wg.float:
    return x * x


@wg.tangent_of(square)
@wg.function
def _square_tangent(x: wg.float, d_x: wg.float) -> wg.float:
    return 7.0 * d_x  # deliberately not 2 x d_x: the results show which derivative was used


@wg.function
def dot_self(p: wg.vec2) -> wg.float:
    return wg.dot(p, p)


@wg.tangent_of(dot_self)
@wg.function
def _dot_self_tangent(p: wg.vec2, d_p: wg.vec2) -> wg.float:
    return 7.0 * (d_p.x + d_p.y)


def test_a_hand_given_derivative_replaces_the_body_on_every_route():
    @wg.function
    def one_column(x: wg.float) -> wg.float:
        return square(x * 3.0)

    @wg.function
    def by_partials(p: wg.vec2) -> wg.float:
        return square(p.x * p.y)

    @wg.function
    def through_the_body(p: wg.vec2) -> wg.float:
        return dot_self(p)

    p = np.float32([[0.5, 2.0], [-1.0, 3.0]])
    np.testing.assert_array_equal(wg.sample(wg.derivative(one_column, "x"), x=p[:, 0])[:, 1], [21.0, 21.0])
    np.testing.assert_allclose(wg.sample(wg.derivative(by_partials, "p"), p=p)[:, 1:], 7.0 * p[:, ::-1])
    np.testing.assert_array_equal(wg.sample(wg.derivative(through_the_body, "p"), p=p)[:, 1:], 7.0)


def test_a_hand_given_derivative_of_the_wrong_signature_is_refused():
    @wg.function
    def wrong(x: wg.float) -> wg.vec2:
        return wg.vec2(x, x)

    wg.tangent_of(square)(wrong)
    with pytest.raises(DerivativeError) as error:
        wg.derivative(calls_by_directions, "x")  # any derivative registers what is pending
    assert "'wrong' cannot be the derivative of 'square'" in str(error.value)
    assert "expected: (float, float) -> float" in str(error.value) and "found:    (float) -> vec2" in str(error.value)


# --- Gerstner ---------------------------------------------------------------------------------------


def gerstner_closed_form(rest, time):
    """The exact surface point's partials in float64 from the wave table: P = (x + sum Q A dx cos, sum A sin,
    z + sum Q A dz cos), theta = 2 pi (x / px + z / pz - t / pt + phase)."""
    dpdx, dpdz = np.zeros((*rest.shape[:-1], 3)), np.zeros((*rest.shape[:-1], 3))
    dpdx[..., 0], dpdz[..., 2] = 1.0, 1.0
    for amplitude, px, pz, pt, phase, q, _k, dx, dz in waves.gerstner_constants():
        theta = 2 * math.pi * (rest[..., 0] / px + rest[..., 1] / pz - time / pt + phase)
        ktx, ktz = 2 * math.pi / px, 2 * math.pi / pz  # d theta / dx, dz (= k dx, k dz)
        s, c = np.sin(theta), np.cos(theta)
        for grad, kt in ((dpdx, ktx), (dpdz, ktz)):
            grad[..., 0] += -q * amplitude * dx * s * kt
            grad[..., 1] += amplitude * c * kt
            grad[..., 2] += -q * amplitude * dz * s * kt
    return dpdx, dpdz


def test_gerstner_jacobian_and_normal_from_the_derived_offset():
    rest = RNG.uniform(-20, 20, size=(256, 2))
    time = 3.7
    derived = wg.sample(wg.derivative(waves.gerstner_offset, "rest_xz"), rest_xz=rest.astype(np.float32), time=time,
                        amplitude_scale=1.0)
    dpdx, dpdz = derived[..., 1] + [1.0, 0.0, 0.0], derived[..., 2] + [0.0, 0.0, 1.0]
    exact_x, exact_z = gerstner_closed_form(rest, time)
    np.testing.assert_allclose(dpdx, exact_x, atol=2e-5)  # float32 phases of |x| < 20 m: ~1e-6 cycles
    np.testing.assert_allclose(dpdz, exact_z, atol=2e-5)
    # The hand-written Jacobian determinant is the derived one's horizontal 2x2 determinant.
    determinant = dpdx[:, 0] * dpdz[:, 2] - dpdz[:, 0] * dpdx[:, 2]
    hand = wg.sample(waves.gerstner_jacobian, rest_xz=rest.astype(np.float32), time=time, amplitude_scale=1.0)
    np.testing.assert_allclose(determinant, hand, atol=2e-5)
    # The hand-written normal drops the second-order terms of cross(dP/dz, dP/dx) (GPU Gems' form):
    # it is within (sum Q k A)^2 of the exact normal, which the derived one is within float32 of.
    exact = np.cross(exact_z, exact_x)
    exact /= np.linalg.norm(exact, axis=1, keepdims=True)
    normal = np.cross(dpdz, dpdx)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    np.testing.assert_allclose(normal, exact, atol=2e-5)
    hand_normal = wg.sample(waves.gerstner_normal, rest_xz=rest.astype(np.float32), time=time, amplitude_scale=1.0)
    assert np.abs(hand_normal - exact).max() <= waves.gerstner_lipschitz() ** 2


# --- conventions at kinks and jumps (the table in watergraph/passes/derivative_rules.py) -----------


def partials(body, x, y=0.0):
    def two(x: wg.float, y: wg.float) -> wg.float:
        return body(x, y)

    with np.errstate(all="ignore"):
        return wg.sample(wg.derivative(wg.function(two, name="convention"), ("x", "y")), x=x, y=y)[..., 1:]


CONVENTIONS = [  # (name, f(x, y), x, y, (df/dx, df/dy))
    ("abs at 0", lambda x, y: wg.abs(x), 0.0, 0.0, (0.0, 0.0)),
    ("sign at 0", lambda x, y: wg.sign(x) + x * 0.0, 0.0, 0.0, (0.0, 0.0)),
    ("floor at a jump", lambda x, y: wg.floor(x), 1.0, 0.0, (0.0, 0.0)),
    ("ceil at a jump", lambda x, y: wg.ceil(x), 1.0, 0.0, (0.0, 0.0)),
    ("step at its edge", lambda x, y: wg.step(y, x), 0.5, 0.5, (0.0, 0.0)),
    ("fract at a jump", lambda x, y: wg.fract(x), 1.0, 0.0, (1.0, 0.0)),
    ("mod at a jump", lambda x, y: wg.mod(x, y), 3.0, 1.5, (1.0, -2.0)),
    ("min at a tie", lambda x, y: wg.min(x, y), 0.5, 0.5, (1.0, 0.0)),
    ("max at a tie", lambda x, y: wg.max(x, y), 0.5, 0.5, (1.0, 0.0)),
    ("clamp at its lower bound", lambda x, y: wg.clamp(x, y, 1.0), 0.25, 0.25, (1.0, 0.0)),
    ("clamp at its upper bound", lambda x, y: wg.clamp(x, 0.0, y), 0.75, 0.75, (1.0, 0.0)),
    ("saturate at 0", lambda x, y: wg.saturate(x), 0.0, 0.0, (1.0, 0.0)),
    ("saturate at 1", lambda x, y: wg.saturate(x), 1.0, 0.0, (1.0, 0.0)),
    ("select at its switch", lambda x, y: wg.select(x < y, x * 2.0, y * 3.0), 0.5, 0.5, (0.0, 3.0)),
    ("sqrt at 0", lambda x, y: wg.sqrt(x), 0.0, 0.0, (math.inf, 0.0)),
    ("log at 0", lambda x, y: wg.log(x), 0.0, 0.0, (math.inf, 0.0)),
    ("asin at 1", lambda x, y: wg.asin(x), 1.0, 0.0, (math.inf, 0.0)),
    ("pow at x = 0", lambda x, y: wg.pow(x, 2.0 + y), 0.0, 0.0, (0.0, math.nan)),
    ("length of the zero vector", lambda x, y: wg.length(wg.vec2(x, y)), 0.0, 0.0, (math.nan, math.nan)),
    ("atan2 at the origin", lambda x, y: wg.atan2(y, x), 0.0, 0.0, (math.nan, math.nan)),
    ("distance of equal points", lambda x, y: wg.distance(wg.vec2(x, y), wg.vec2(y, x)), 0.5, 0.5,
     (math.nan, math.nan)),
    ("normalize of the zero vector", lambda x, y: wg.normalize(wg.vec2(x, y)).x, 0.0, 0.0, (math.nan, math.nan)),
    ("refract on total reflection", lambda x, y: wg.refract(wg.normalize(wg.vec2(x, -1.0)), wg.vec2(0.0, 1.0),
                                                            1.5 + y).x, 1.0, 0.0, (0.0, 0.0)),
    ("a constant zero factor", lambda x, y: wg.sqrt(x) * 0.0 + y, 0.0, 0.0, (0.0, 1.0)),
    ("a constant vector's zero component", lambda x, y: (wg.vec2(0.0, 2.0) * wg.sqrt(x)).x + y, 0.0, 0.0,
     (0.0, 1.0)),
]


@pytest.mark.parametrize(("name", "body", "x", "y", "expected"), CONVENTIONS, ids=[c[0] for c in CONVENTIONS])
def test_conventions_at_kinks_and_jumps(name, body, x, y, expected):
    np.testing.assert_array_equal(partials(body, np.float32([x]), np.float32([y]))[0], np.float64(expected))


# --- refusals ----------------------------------------------------------------------------------------


@wg.function
def truncated(x: wg.float) -> wg.float:
    doubled = (x * 2.0).named("doubled")
    return wg.to_float(wg.to_int(doubled))


@wg.function
def bitwise(x: wg.float) -> wg.float:
    return bits.uint_bits_to_float(bits.bit_and(bits.float_bits_to_uint(x), bits.uint(0xFFFFFF00)))


@wg.function
def textured(x: wg.float) -> wg.float:
    return wg.texture("ripples").sample(wg.vec2(x, 0.5)).x


def test_an_integer_conversion_is_refused_naming_the_op_and_the_path():
    with pytest.raises(DerivativeError) as error:
        wg.derivative(truncated, "x")
    text = str(error.value)
    assert "'to_int' has no derivative ('to_int' node at tests/test_derivative.py:" in text
    assert "the path from the parameter: param 'x'" in text and "-> mul 'doubled' at tests/test_derivative.py:" in text


def test_a_bit_operation_is_refused():
    with pytest.raises(DerivativeError, match=r"'float_bits_to_uint' has no derivative"):
        wg.derivative(bitwise, "x")


def test_a_texture_read_is_refused_naming_it():
    with pytest.raises(DerivativeError) as error:
        wg.derivative(textured, "x")
    assert "a texture read has no derivative here ('sample' node at tests/test_derivative.py:" in str(error.value)
    assert "-> construct at" in str(error.value)


def test_a_parameter_that_is_not_there_or_not_float_is_refused():
    @wg.function
    def counted(x: wg.float, n: wg.int) -> wg.float:
        return x * wg.to_float(n)

    with pytest.raises(DerivativeError, match=r"function 'counted' has no parameter 'y'(.|\n)*expected: x, n"):
        wg.derivative(counted, "y")
    with pytest.raises(DerivativeError, match=r"parameter 'n' of function 'counted' is not differentiable"
                                              r"(.|\n)*expected: a float or vecN parameter\n  found:    int"):
        wg.derivative(counted, ("x", "n"))
    with pytest.raises(DerivativeError, match=r"wg.gradient differentiates a float value"):
        wg.trace_graph(lambda: wg.vec4(wg.gradient(wg.screen_uv(), wg.screen_uv()), 0.0, 1.0))


def test_a_result_that_does_not_pack_is_refused_naming_the_directional_form():
    with pytest.raises(DerivativeError, match=r"directional=True"):
        wg.derivative(unit, "v")


# --- on the GPU backends --------------------------------------------------------------------------


@wg.function
def ripple_height(xz: wg.vec2, time: wg.float) -> wg.float:
    return 0.1 * wg.sin(xz.x * 6.0 + time) * wg.cos(xz.y * 4.0) + 0.05 * wg.length(xz)


@wg.graph
def derived_normals() -> wg.vec4:
    uv = wg.screen_uv()
    packed = wg.derivative(ripple_height, "xz")(uv * 2.0 - 1.0, 0.7)
    normal = wg.normalize(wg.vec3(-packed.y, 1.0, -packed.z))
    return wg.vec4(normal * 0.5 + 0.5, packed.x + 0.5)


# llvmpipe's and lavapipe's sin/cos (moderngl, wgpu) are within ~1e-6 of float32's on |argument| < 8;
# SwiftShader's (under Chromium: the raw pages and three.js) within ~2e-4 (measured, nodes/waves.py's
# sin_cos_turns), and the slopes (< 0.7) and the 0.5 of the colour scale only shrink that.
GPU_TOLERANCE = {"moderngl": 2e-5, "wgpu": 2e-5, "chromium-webgl2": 3e-4, "chromium-webgpu": 3e-4,
                 "three-webgl2": 3e-4, "three-webgpu": 3e-4}


@pytest.mark.parametrize("backend", sorted(GPU_TOLERANCE))
def test_a_derived_graph_renders_on_every_backend_as_in_numpy(backend):
    reference = render(derived_normals, "numpy", size=(32, 32))
    image = need(lambda: render(derived_normals, backend, size=(32, 32)), backend)
    np.testing.assert_allclose(image, reference, atol=GPU_TOLERANCE[backend])
    # and the reference is the closed form
    y, x = np.mgrid[0:32, 0:32]
    u, v = (x + 0.5) / 32 * 2 - 1, ((31 - y) + 0.5) / 32 * 2 - 1
    dx = 0.6 * np.cos(u * 6 + 0.7) * np.cos(v * 4) + 0.05 * u / np.hypot(u, v)
    dz = -0.4 * np.sin(u * 6 + 0.7) * np.sin(v * 4) + 0.05 * v / np.hypot(u, v)
    n = np.stack([-dx, np.ones_like(dx), -dz], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    np.testing.assert_allclose(reference[..., :3], n * 0.5 + 0.5, atol=2e-6)


# --- random differentiable graphs -----------------------------------------------------------------

def random_recipe(seed, size=24):
    rng = np.random.default_rng(seed)
    steps = []
    for count in range(3, size):
        if rng.random() < 0.4:
            steps.append((str(rng.choice(sorted(SMOOTH_UNARY))), int(rng.integers(count)), 0))
        else:
            steps.append((str(rng.choice(sorted(SMOOTH_BINARY))), int(rng.integers(count)), int(rng.integers(count))))
    return steps


def run_recipe(m, steps, x, y, z):
    values = [x, y, z]
    for name, first, second in steps:
        if name in SMOOTH_UNARY:
            values.append(SMOOTH_UNARY[name](m, values[first]))
        else:
            values.append(SMOOTH_BINARY[name](m, values[first], values[second]))
    return values[-1] + values[-2]


@pytest.mark.parametrize("seed", range(12))
def test_random_differentiable_graphs_against_central_differences(seed):
    steps = random_recipe(seed)

    def body(p: wg.vec3) -> wg.float:
        return run_recipe(WG(), steps, p.x, p.y, p.z)

    points = RNG.uniform(-1, 1, size=(32, 3))
    derived = wg.sample(wg.derivative(wg.function(body, name=f"random_{seed}"), "p"), p=points.astype(np.float32))

    def differences(h):
        columns = []
        for axis in range(3):
            offset = np.zeros(3)
            offset[axis] = h
            columns.append((run_recipe(NP, steps, *(points + offset).T) - run_recipe(NP, steps, *(points - offset).T))
                           / (2 * h))
        return np.stack(columns, -1)

    # The reference: central differences at h = 1e-4 in float64; their truncation error h^2 f''' / 6
    # is estimated from the curvature itself, by the change from h = 2e-4 (4x the error at 1e-4).
    # The tolerance adds the float32 evaluation of the derived graph: 24 ops of ~6e-8 relative error
    # each, amplified by the chain's condition, bounded by 1e-4 of the largest partial.
    fine, coarse = differences(1e-4), differences(2e-4)
    truncation = np.abs(coarse - fine) / 3
    scale = max(1.0, np.abs(fine).max())
    assert np.all(np.abs(derived[:, 1:] - fine) <= 1e-4 * scale + 2 * truncation), (
        steps, np.abs(derived[:, 1:] - fine).max())
