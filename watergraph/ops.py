"""The op table: per op, its signature rule, its NumPy semantics (float32) and whether it folds.

This is the single source of truth for what an op means. The NumPy column *is* the reference
semantics that every backend is diffed against, and constant folding calls the same function,
so a folded constant can never disagree with the evaluator.

NumPy value layout (shared with the evaluator): a scalar or vector value is an array of shape
``(N, C)`` (``C = 1`` for scalars), a matrix ``(N, cols, rows)`` (GLSL's ``m[col][row]``), a
uniform array ``(1, length, C)``, where N is the pixel count or 1 for a uniform. Floats are float32, ints int32.

Adding an op: one :class:`OpSpec` here, one line in each backend's implementation table. The test
``tests/test_backend_coverage.py`` fails while any backend lacks it. An elementwise op's row also
makes its DSL function ``wg.<name>`` (its :class:`DslFunction`), the export lists and, where GLSL has
the builtin, the GLSL importer's entry.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import packing
from .op_signatures import (
    FLOATY,
    NUMERIC,
    Infer,
    sig_bits,
    sig_bitwise,
    sig_compare,
    sig_construct,
    sig_cross,
    sig_equality,
    sig_exact,
    sig_float_scalar_result,
    sig_index,
    sig_leaf,
    sig_logic,
    sig_matmul,
    sig_matrix,
    sig_mix,
    sig_reflect,
    sig_refract,
    sig_same,
    sig_select,
    sig_shift,
    sig_splat,
    sig_swizzle,
    sig_texture_read,
    sig_texture_size,
    sig_to_float,
    sig_to_int,
    sig_to_uint,
    sig_transpose,
    sig_view_from_depth,
)
from .types import (
    FLOAT,
    INT,
    IVEC2,
    IVEC3,
    IVEC4,
    UINT,
    VEC2,
    VEC4,
    Type,
)

F32 = np.float32


Evaluate = Callable[..., np.ndarray]


@dataclass(frozen=True, slots=True)
class DslFunction:
    """The op's public DSL function, ``wg.<op name>``.

    With ``params``, :mod:`watergraph.dsl.builtin_functions` makes it from the row: it takes these
    parameters, promotes its operands to one type (``splat``: a float operand beside a vector is
    repeated to the vector's size) and its docstring is the op's ``doc``. Without, it is written by
    hand in the DSL (a promotion rule of its own, a docstring users read) and the row only exports it.
    ``glsl``: GLSL has a builtin of this name and meaning, which the GLSL importer calls it for.
    """

    params: tuple[str, ...] = ()
    splat: bool = False
    glsl: bool = True


def _wg(*params: str, splat: bool = False, glsl: bool = True) -> DslFunction:
    return DslFunction(params, splat, glsl)


WRITTEN = DslFunction()  # wg.<name> written by hand, a GLSL builtin too
WRITTEN_NOT_GLSL = DslFunction(glsl=False)


@dataclass(frozen=True, slots=True)
class OpSpec:
    name: str
    family: str
    arity: int | None  # None: variadic (construct, matrix)
    infer: Infer
    numpy: Evaluate | None  # None for structural ops the evaluator handles itself
    foldable: bool
    doc: str
    dsl: DslFunction | None = None  # None: no wg.<name> (an operator, a structural op, a watergraph.bits function)


# --- NumPy semantics -----------------------------------------------------------------------------


def _fract(x: np.ndarray) -> np.ndarray:
    return x - np.floor(x)


def _mod(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """GLSL mod: x - y * floor(x / y) (the sign follows y), not C's fmod."""
    return x - y * np.floor(x / y)


def _div(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    if x.dtype.kind in "iu":
        safe = np.where(y == 0, 1, y)
        return (np.trunc(x / safe)).astype(x.dtype)
    return x / y


def _step(edge: np.ndarray, x: np.ndarray) -> np.ndarray:
    return np.where(x < edge, F32(0), F32(1)).astype(np.float32)


def _smoothstep(e0: np.ndarray, e1: np.ndarray, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - e0) / (e1 - e0), F32(0), F32(1))
    return t * t * (F32(3) - F32(2) * t)


def _mix(a: np.ndarray, b: np.ndarray, t: np.ndarray) -> np.ndarray:
    return a * (F32(1) - t) + b * t


def _sum_in_order(terms: np.ndarray) -> np.ndarray:
    """The sum over the last axis, added left to right: ``((t0 + t1) + t2) + t3``.

    ``np.sum`` and ``einsum`` pick their order (pairwise, SIMD lanes, BLAS) by array shape, so the
    same dot product of a uniform and of a per-pixel value could differ in the last bit; an explicit
    order makes the reference depend on the values only (and is the order a shader compiler starts from).
    """
    total = terms[..., 0]
    for k in range(1, terms.shape[-1]):
        total = total + terms[..., k]
    return total


def _length(x: np.ndarray) -> np.ndarray:
    return np.sqrt(_sum_in_order(x * x)[..., None])


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return _sum_in_order(a * b)[..., None]


def _normalize(x: np.ndarray) -> np.ndarray:
    return x / _length(x)


def _reflect(i: np.ndarray, n: np.ndarray) -> np.ndarray:
    return i - F32(2) * _dot(n, i) * n


def _refract(i: np.ndarray, n: np.ndarray, eta: np.ndarray) -> np.ndarray:
    cos_i = _dot(n, i)
    k = F32(1) - eta * eta * (F32(1) - cos_i * cos_i)
    refracted = eta * i - (eta * cos_i + np.sqrt(np.maximum(k, F32(0)))) * n
    return np.where(k < 0, F32(0), refracted).astype(np.float32)


def _matmul(a: np.ndarray, b: np.ndarray, types: tuple[Type, ...]) -> np.ndarray:
    ta, tb = types
    # layout: a matrix is (N, column, row); every product sums its k terms in order (see _sum_in_order)
    if ta.kind == "matrix" and tb.kind == "matrix":  # (a b)[c][r] = sum_k a[k][r] * b[c][k]
        return _sum_in_order(a[:, None, :, :].swapaxes(2, 3) * b[:, :, None, :])
    if ta.kind == "matrix":  # (m v)[r] = sum_c m[c][r] * v[c]
        return _sum_in_order(a.swapaxes(1, 2) * b[:, None, :])
    return _sum_in_order(a[:, None, :] * b)  # (v m)[c] = sum_r v[r] * m[c][r]


def _select(c: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    if a.ndim == 3:
        return np.where(c[:, :, None], a, b)
    return np.where(c, a, b)


def _construct(*parts: np.ndarray) -> np.ndarray:
    n = max(p.shape[0] for p in parts)
    return np.concatenate([np.broadcast_to(p, (n, p.shape[1])) for p in parts], axis=1)


def _matrix(*columns: np.ndarray) -> np.ndarray:
    n = max(c.shape[0] for c in columns)
    return np.stack([np.broadcast_to(c, (n, c.shape[1])) for c in columns], axis=1)


def _to_uint(x: np.ndarray) -> np.ndarray:
    if x.dtype.kind == "f":  # GLSL: the float truncated (negative values are undefined; 0 here)
        return np.trunc(np.maximum(x, F32(0))).astype(np.uint32)
    return x.astype(np.int64).astype(np.uint32) if x.dtype.kind != "b" else x.astype(np.uint32)


def _to_int(x: np.ndarray) -> np.ndarray:
    if x.dtype.kind in "iub":  # a uint keeps its bits (GLSL int(uint)): 4294967295u is -1
        return x.astype(np.int64).astype(np.int32)
    return np.trunc(x).astype(np.int32)


def _index(array: np.ndarray, index: np.ndarray) -> np.ndarray:
    """Element ``clamp(index, 0, length - 1)`` of an array laid out as (1 or N, length, C)."""
    clamped = np.clip(index[:, 0].astype(np.int64), 0, array.shape[1] - 1)
    if array.shape[0] == 1:
        return array[0, clamped]
    return array[np.arange(array.shape[0]), clamped]


def _view_from_depth(uv: np.ndarray, depth: np.ndarray, inverse_projection: np.ndarray, depth_range: str) -> np.ndarray:
    """Unproject a window depth. ``depth_range`` is the convention: "gl" (NDC z in -1..1) or "zero_one"."""
    ndc_z = depth * F32(2) - F32(1) if depth_range == "gl" else depth
    n = max(uv.shape[0], depth.shape[0])
    clip = np.concatenate(
        [np.broadcast_to(uv * F32(2) - F32(1), (n, 2)), np.broadcast_to(ndc_z, (n, 1)), np.ones((n, 1), np.float32)],
        axis=1,
    )
    view = np.einsum("ncr,nc->nr", np.broadcast_to(inverse_projection, (n, 4, 4)), clip)
    return (view[:, :3] / view[:, 3:4]).astype(np.float32)


_TABLE: list[OpSpec] = []


def _op(
    name: str, family: str, arity: int | None, infer: Infer, numpy: Evaluate | None, doc: str, foldable: bool = True,
    dsl: DslFunction | None = None,
) -> None:
    if dsl is not None and dsl.params and len(dsl.params) != arity:
        raise AssertionError(f"op {name}: {len(dsl.params)} DSL parameters for arity {arity}")
    _TABLE.append(OpSpec(name, family, arity, infer, numpy, foldable, doc, dsl))


# Leaves and structure (the evaluator and the emitters treat these specially).
for _name, _doc in (
    ("const", "a literal value"),
    ("uniform", "a named uniform input with a default"),
    ("texture", "a texture input (colour or depth)"),
    ("builtin", "a value the renderer provides (screen_uv, time, camera matrices...)"),
    ("param", "a parameter of a @function"),
    ("loop_index", "the iteration counter of a loop (int, from 0)"),
    ("loop_state", "a loop-carried value inside the loop body"),
    ("varying", "a per-vertex value read per fragment, interpolated (made by the stage pass)"),
):
    _op(_name, "leaf", 0, sig_leaf, None, _doc, foldable=False)
_op("call", "structure", None, sig_leaf, None, "a call of a @function", foldable=False)
_op("loop", "structure", None, sig_leaf, None, "a bounded loop with carried state and early exit", foldable=False)
_op("loop_out", "structure", 1, sig_leaf, None, "the final value of one loop-carried state", foldable=False)

_arith = sig_same(NUMERIC, "int, uint, ivecN, uvecN, float, vecN")
_op("add", "arithmetic", 2, _arith, lambda a, b: a + b, "a + b, componentwise")
_op("sub", "arithmetic", 2, _arith, lambda a, b: a - b, "a - b, componentwise")
_op("mul", "arithmetic", 2, _arith, lambda a, b: a * b, "a * b, componentwise")
_op("div", "arithmetic", 2, _arith, _div, "a / b, componentwise; int division truncates toward zero")
_op("neg", "arithmetic", 1, _arith, lambda a: -a, "-a")
_op("matmul", "matrix", 2, sig_matmul, _matmul, "matrix product: mat*mat, mat*vec, vec*mat (row vector)",
    dsl=WRITTEN_NOT_GLSL)
_op("transpose", "matrix", 1, sig_transpose, lambda m: np.swapaxes(m, 1, 2), "matrix transpose", dsl=WRITTEN)
_op("matrix", "matrix", None, sig_matrix, _matrix, "a square matrix from its columns")
_op("inverse", "matrix", 1, sig_transpose, packing.inverse, "matrix inverse (NaN where singular)", dsl=WRITTEN)

_float1 = sig_same(FLOATY, "float, vecN")
_signed = sig_same((INT, IVEC2, IVEC3, IVEC4, *FLOATY), "int, ivecN, float, vecN")
_op("abs", "common", 1, _signed, np.abs, "absolute value", dsl=_wg("x"))
_op("sign", "common", 1, _signed, lambda x: np.sign(x).astype(x.dtype), "-1, 0 or 1", dsl=_wg("x"))
_op("floor", "common", 1, _float1, np.floor, "round toward -inf", dsl=_wg("x"))
_op("ceil", "common", 1, _float1, np.ceil, "round toward +inf", dsl=_wg("x"))
_op("fract", "common", 1, _float1, _fract, "x - floor(x)", dsl=_wg("x"))
_op("mod", "common", 2, _float1, _mod, "GLSL mod: x - y*floor(x/y); WGSL's % differs on negatives", dsl=WRITTEN)
_op("min", "common", 2, _float1, np.minimum, "componentwise minimum", dsl=_wg("a", "b", splat=True))
_op("max", "common", 2, _float1, np.maximum, "componentwise maximum", dsl=_wg("a", "b", splat=True))
_op("clamp", "common", 3, _float1, lambda x, lo, hi: np.minimum(np.maximum(x, lo), hi), "min(max(x, lo), hi)",
    dsl=_wg("x", "lo", "hi", splat=True))
_op("saturate", "common", 1, _float1, lambda x: np.clip(x, F32(0), F32(1)), "clamp(x, 0, 1)", dsl=_wg("x", glsl=False))
_op("mix", "common", 3, sig_mix, _mix, "a*(1-t) + b*t", dsl=WRITTEN)
_op("step", "common", 2, _float1, _step, "0 where x < edge, else 1; step(edge, x)", dsl=_wg("edge", "x", splat=True))
_op("smoothstep", "common", 3, _float1, _smoothstep, "Hermite 0..1 between edge0 and edge1",
    dsl=_wg("edge0", "edge1", "x", splat=True))

_op("sqrt", "exponential", 1, _float1, np.sqrt, "square root", dsl=_wg("x"))
_op("inversesqrt", "exponential", 1, _float1, lambda x: F32(1) / np.sqrt(x), "1 / sqrt(x)", dsl=_wg("x"))
_op("pow", "exponential", 2, _float1, np.power, "x^y (undefined for x < 0 on GPUs)", dsl=WRITTEN)
_op("exp", "exponential", 1, _float1, np.exp, "e^x", dsl=_wg("x"))
_op("exp2", "exponential", 1, _float1, np.exp2, "2^x", dsl=_wg("x"))
_op("log", "exponential", 1, _float1, np.log, "natural logarithm", dsl=_wg("x"))
_op("log2", "exponential", 1, _float1, np.log2, "base-2 logarithm", dsl=_wg("x"))

_op("sin", "trigonometry", 1, _float1, np.sin, "sine (radians)", dsl=_wg("x"))
_op("cos", "trigonometry", 1, _float1, np.cos, "cosine (radians)", dsl=_wg("x"))
_op("tan", "trigonometry", 1, _float1, np.tan, "tangent (radians)", dsl=_wg("x"))
_op("asin", "trigonometry", 1, _float1, np.arcsin, "arc sine", dsl=_wg("x"))
_op("acos", "trigonometry", 1, _float1, np.arccos, "arc cosine", dsl=_wg("x"))
_op("atan2", "trigonometry", 2, _float1, np.arctan2, "atan2(y, x): angle of (x, y); argument order differs per target",
    dsl=WRITTEN_NOT_GLSL)

_op("length", "geometry", 1, sig_float_scalar_result, _length, "Euclidean length", dsl=_wg("v"))
_op("distance", "geometry", 2, sig_float_scalar_result, lambda a, b: _length(a - b), "length(a - b)",
    dsl=_wg("a", "b"))
_op("dot", "geometry", 2, sig_float_scalar_result, _dot, "dot product", dsl=_wg("a", "b"))
_op("cross", "geometry", 2, sig_cross, lambda a, b: np.cross(a, b).astype(np.float32), "cross product of vec3",
    dsl=_wg("a", "b"))
_op("normalize", "geometry", 1, _float1, _normalize, "v / length(v)", dsl=_wg("v"))
_op("reflect", "geometry", 2, sig_reflect, _reflect, "I - 2 dot(N, I) N", dsl=_wg("incident", "normal"))
_op("refract", "geometry", 3, sig_refract, _refract, "refraction of I through N with ratio eta; 0 on total reflection",
    dsl=WRITTEN)

_op("lt", "comparison", 2, sig_compare, lambda a, b: a < b, "a < b")
_op("le", "comparison", 2, sig_compare, lambda a, b: a <= b, "a <= b")
_op("gt", "comparison", 2, sig_compare, lambda a, b: a > b, "a > b")
_op("ge", "comparison", 2, sig_compare, lambda a, b: a >= b, "a >= b")
_op("eq", "comparison", 2, sig_equality, lambda a, b: a == b, "a == b")
_op("ne", "comparison", 2, sig_equality, lambda a, b: a != b, "a != b")
_op("and", "logic", 2, sig_logic, np.logical_and, "a and b")
_op("or", "logic", 2, sig_logic, np.logical_or, "a or b")
_op("not", "logic", 1, sig_logic, np.logical_not, "not a")
_op("select", "logic", 3, sig_select, _select, "select(cond, a, b): a where cond is true, else b",
    dsl=WRITTEN_NOT_GLSL)

_op("splat", "construct", 1, sig_splat, lambda x, size: np.repeat(x, size, axis=1), "a float repeated into vecN")
_op("construct", "construct", None, sig_construct, _construct, "a vector from scalars and vectors")
_op("swizzle", "construct", 1, sig_swizzle, lambda x, indices: x[:, list(indices)], "components of a vector")
_op("to_float", "construct", 1, sig_to_float, lambda x: x.astype(np.float32), "int/uint/bool (vectors) to float",
    dsl=WRITTEN_NOT_GLSL)
_op("to_int", "construct", 1, sig_to_int, _to_int, "float/uint (vectors) to int: floats toward 0, uints keep bits",
    dsl=WRITTEN_NOT_GLSL)

_op("to_uint", "construct", 1, sig_to_uint, _to_uint, "int/float/bool (vectors) to uint (ints keep their bits)")
_op("bit_and", "bits", 2, sig_bitwise, np.bitwise_and, "a & b on int or uint")
_op("bit_or", "bits", 2, sig_bitwise, np.bitwise_or, "a | b on int or uint")
_op("bit_xor", "bits", 2, sig_bitwise, np.bitwise_xor, "a ^ b on int or uint")
_op("bit_not", "bits", 1, sig_bitwise, np.invert, "~a on int or uint")
_op("shl", "bits", 2, sig_shift, lambda a, b: np.left_shift(a, b.astype(a.dtype)).astype(a.dtype),
    "a << b (b below 32; int or uint)")
_op("shr", "bits", 2, sig_shift, lambda a, b: np.right_shift(a, b.astype(a.dtype)).astype(a.dtype),
    "a >> b (b below 32): arithmetic on int, logical on uint")
_op("float_bits_to_uint", "bits", 1, sig_bits("float", "uint"),
    lambda x: np.ascontiguousarray(x, np.float32).view(np.uint32), "the IEEE-754 bits of a float")
_op("uint_bits_to_float", "bits", 1, sig_bits("uint", "float"),
    lambda x: np.ascontiguousarray(x, np.uint32).view(np.float32), "the float with these IEEE-754 bits")

for _bits, _count, _vector in ((16, 2, VEC2), (8, 4, VEC4)):
    _layout = f"{_count}x{_bits}"
    _op(f"pack_unorm{_layout}", "packing", 1, sig_exact(_vector, UINT), packing.pack_unorm(_bits),
        f"{_vector} in [0, 1] to {_count} {_bits}-bit unorm fields of a uint (x lowest), rounding half up")
    _op(f"unpack_unorm{_layout}", "packing", 1, sig_exact(UINT, _vector), packing.unpack_unorm(_bits, _count),
        f"{_count} {_bits}-bit unorm fields of a uint to a {_vector} in [0, 1]")
    _op(f"pack_snorm{_layout}", "packing", 1, sig_exact(_vector, UINT), packing.pack_snorm(_bits),
        f"{_vector} in [-1, 1] to {_count} {_bits}-bit snorm fields of a uint, rounding half up")
    _op(f"unpack_snorm{_layout}", "packing", 1, sig_exact(UINT, _vector), packing.unpack_snorm(_bits, _count),
        f"{_count} {_bits}-bit snorm fields of a uint to a {_vector} in [-1, 1]")
_op("pack_half2x16", "packing", 1, sig_exact(VEC2, UINT), packing.pack_half2x16,
    "vec2 to two IEEE binary16 halves of a uint (x lowest), rounded to nearest even")
_op("unpack_half2x16", "packing", 1, sig_exact(UINT, VEC2), packing.unpack_half2x16,
    "two IEEE binary16 halves of a uint to a vec2")
_op("index", "array", 2, sig_index, _index,
    "element i of a uniform array, i clamped to 0..length-1 (the same on every target)")

_op("sample", "texture", 2, sig_texture_read(VEC2), None, "bilinear sample at a screen uv (clamp or repeat)")
_op("sample_level", "texture", 3, sig_texture_read(VEC2, (FLOAT,)), None, "sample at an explicit mip level")
_op("load", "texture", 2, sig_texture_read(IVEC2), None, "texel fetch at integer coordinates (origin bottom-left)")
_op("texture_size", "texture", 1, sig_texture_size, None, "texture size in texels, as vec2")
_op(
    "view_from_depth",
    "depth",
    3,
    sig_view_from_depth,
    None,
    "view-space position from screen uv and window depth, in the target's clip-space depth convention",
    dsl=WRITTEN_NOT_GLSL,
)

OPS: dict[str, OpSpec] = {spec.name: spec for spec in _TABLE}
LEAF_OPS = frozenset(name for name, spec in OPS.items() if spec.family == "leaf")
MATERIAL_ONLY_OPS = frozenset({"varying"})  # made by the stage pass from a material, never in a full-screen graph
ATTR_NUMPY_OPS = {"splat", "swizzle"}  # NumPy functions that take the node's attrs after the operands
TYPE_NUMPY_OPS = {"matmul"}  # NumPy functions that take the operand types
VIEW_FROM_DEPTH = _view_from_depth


def evaluate_op(name: str, arrays: list[np.ndarray], attrs: tuple[Any, ...], types: tuple[Type, ...]) -> np.ndarray:
    """Run one op's NumPy semantics (float32 throughout), as the evaluator and the folder both do."""
    spec = OPS[name]
    assert spec.numpy is not None, name
    with np.errstate(all="ignore"):
        if name in ATTR_NUMPY_OPS:
            return spec.numpy(*arrays, attrs[0])
        if name in TYPE_NUMPY_OPS:
            return spec.numpy(*arrays, types)
        return spec.numpy(*arrays)
