"""The built-in math functions (``wg.sin``, ``wg.mix``, ``wg.reflect``, ...), one op each."""

from __future__ import annotations

from typing import Any

from .. import types as t
from .values import Value, _elementwise, _literal_like, _make, _promoted, _splat

# --- builtin functions ----------------------------------------------------------------------------


def abs(x: Any) -> Value:
    return _elementwise("abs", x)


def sign(x: Any) -> Value:
    return _elementwise("sign", x)


def floor(x: Any) -> Value:
    return _elementwise("floor", x)


def ceil(x: Any) -> Value:
    return _elementwise("ceil", x)


def fract(x: Any) -> Value:
    return _elementwise("fract", x)


def min(a: Any, b: Any) -> Value:
    return _elementwise("min", a, b, splat=True)


def max(a: Any, b: Any) -> Value:
    return _elementwise("max", a, b, splat=True)


def clamp(x: Any, lo: Any, hi: Any) -> Value:
    return _elementwise("clamp", x, lo, hi, splat=True)


def saturate(x: Any) -> Value:
    return _elementwise("saturate", x)


def mix(a: Any, b: Any, factor: Any) -> Value:
    """a*(1-factor) + b*factor; a float factor with vector ends stays a float (all targets allow it)."""
    ends = _promoted([a, b], True, "mix")
    factor_value = _literal_like(factor, t.FLOAT if not isinstance(factor, Value) else factor.type)
    if factor_value.type != t.FLOAT and factor_value.type != ends[0].type:
        ends = _promoted([ends[0], ends[1], factor_value], True, "mix")[:2]
        factor_value = _splat(factor_value, ends[0].type) if factor_value.type == t.FLOAT else factor_value
    return _make("mix", (ends[0], ends[1], factor_value))


def step(edge: Any, x: Any) -> Value:
    return _elementwise("step", edge, x, splat=True)


def smoothstep(edge0: Any, edge1: Any, x: Any) -> Value:
    return _elementwise("smoothstep", edge0, edge1, x, splat=True)


def sqrt(x: Any) -> Value:
    return _elementwise("sqrt", x)


def inversesqrt(x: Any) -> Value:
    return _elementwise("inversesqrt", x)


def exp(x: Any) -> Value:
    return _elementwise("exp", x)


def exp2(x: Any) -> Value:
    return _elementwise("exp2", x)


def log(x: Any) -> Value:
    return _elementwise("log", x)


def log2(x: Any) -> Value:
    return _elementwise("log2", x)


def sin(x: Any) -> Value:
    return _elementwise("sin", x)


def cos(x: Any) -> Value:
    return _elementwise("cos", x)


def tan(x: Any) -> Value:
    return _elementwise("tan", x)


def asin(x: Any) -> Value:
    return _elementwise("asin", x)


def acos(x: Any) -> Value:
    return _elementwise("acos", x)


def atan2(y: Any, x: Any) -> Value:
    """The angle of (x, y), in (-pi, pi]. Note the order: y first, as GLSL's atan(y, x)."""
    return _elementwise("atan2", y, x)


def length(v: Any) -> Value:
    return _elementwise("length", v)


def distance(a: Any, b: Any) -> Value:
    return _elementwise("distance", a, b)


def dot(a: Any, b: Any) -> Value:
    return _elementwise("dot", a, b)


def cross(a: Any, b: Any) -> Value:
    return _elementwise("cross", a, b)


def normalize(v: Any) -> Value:
    return _elementwise("normalize", v)


def reflect(incident: Any, normal: Any) -> Value:
    return _elementwise("reflect", incident, normal)


def refract(incident: Any, normal: Any, eta: Any) -> Value:
    i, n = _promoted([incident, normal], False, "refract")
    return _make("refract", (i, n, _literal_like(eta, t.FLOAT)))


def select(condition: Any, if_true: Any, if_false: Any) -> Value:
    """``if_true`` where ``condition`` holds, else ``if_false``; both sides are evaluated."""
    a, b = _promoted([if_true, if_false], True, "select")
    return _make("select", (_literal_like(condition, t.BOOL), a, b))


def transpose(m: Any) -> Value:
    return _make("transpose", (m,))


def inverse(m: Any) -> Value:
    """The inverse of a mat2, mat3 or mat4 (NaN components where the matrix is singular)."""
    return _make("inverse", (m,))


def to_float(x: Any) -> Value:
    """int -> float, ivec2 -> vec2, bool -> 0.0/1.0: the one explicit way across the int/float wall."""
    return _make("to_float", (x,))


def to_int(x: Any) -> Value:
    """float -> int, vec2 -> ivec2, truncating toward zero."""
    return _make("to_int", (x,))


def view_from_depth(uv: Any, depth: Any, inverse_projection_matrix: Any) -> Value:
    """The view-space position seen at ``uv`` with window depth ``depth`` (in [0, 1]).

    Each target applies its own clip-space depth convention (GL: NDC z in [-1, 1]; WebGPU: [0, 1]),
    so the same graph reconstructs the same position everywhere from that target's depth buffer.
    """
    return _make(
        "view_from_depth",
        (_literal_like(uv, t.VEC2), _literal_like(depth, t.FLOAT), inverse_projection_matrix),
    )

