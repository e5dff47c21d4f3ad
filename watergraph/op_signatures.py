"""The op table's signature rules: each takes the operand types (and the op's attributes) and returns
the result type or raises :class:`Mismatch` saying what was expected. Rules are shared by ops of one
shape (``sig_same`` for componentwise arithmetic, ...); :mod:`watergraph.ops` names one per row.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .types import (
    BOOL,
    FLOAT,
    INT,
    INTEGER_TYPES,
    MAT2,
    MAT3,
    MAT4,
    UINT,
    VEC2,
    VEC3,
    VEC4,
    Type,
    float_vector,
    vector_of,
)


class Mismatch(Exception):
    """Raised by a signature rule; the caller adds the node's label and location."""

    def __init__(self, expected: str, found: str) -> None:
        super().__init__(expected, found)
        self.expected = expected
        self.found = found


Infer = Callable[[tuple[Type, ...], tuple[Any, ...]], Type]


def _types(types: tuple[Type, ...]) -> str:
    return ", ".join(t.name for t in types)


# --- signature rules -----------------------------------------------------------------------------

FLOATY = (FLOAT, VEC2, VEC3, VEC4)
NUMERIC = (*INTEGER_TYPES, FLOAT, VEC2, VEC3, VEC4)
VECTORS = {t.name: t for t in (VEC2, VEC3, VEC4, *INTEGER_TYPES) if t.kind == "vector"}


def sig_same(allowed: tuple[Type, ...], what: str) -> Infer:
    allowed_ids = frozenset(map(id, allowed))  # the type constants themselves: no comparison needed

    def infer(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
        first = types[0]
        if (id(first) not in allowed_ids and first not in allowed) or any(
                t is not first and t != first for t in types):
            raise Mismatch(f"{len(types)} operand(s) of one type among {what}", _types(types))
        return first

    return infer


def sig_float_scalar_result(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    if types[0] not in FLOATY or any(t != types[0] for t in types):
        raise Mismatch("float or vecN operands of one type", _types(types))
    return FLOAT


def sig_compare(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    a, b = types
    if a != b or a not in (FLOAT, INT, UINT):
        raise Mismatch("two scalars of one type (float, int or uint); compare vectors with step()", _types(types))
    return BOOL


def sig_equality(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    a, b = types
    if a != b or a not in (FLOAT, INT, UINT, BOOL):
        raise Mismatch("two scalars of one type (float, int, uint or bool)", _types(types))
    return BOOL


def sig_logic(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    if any(t != BOOL for t in types):
        raise Mismatch("bool operands", _types(types))
    return BOOL


def sig_mix(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    a, b, t = types
    if a not in FLOATY or b != a or t not in (a, FLOAT):
        raise Mismatch("mix(T, T, T or float) with T float or vecN", _types(types))
    return a


def sig_refract(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    i, n, eta = types
    if i not in (VEC2, VEC3, VEC4) or n != i or eta != FLOAT:
        raise Mismatch("refract(vecN, vecN, float)", _types(types))
    return i


def sig_cross(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    if types != (VEC3, VEC3):
        raise Mismatch("cross(vec3, vec3)", _types(types))
    return VEC3


def sig_reflect(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    i, n = types
    if i not in (VEC2, VEC3, VEC4) or n != i:
        raise Mismatch("reflect(vecN, vecN)", _types(types))
    return i


def sig_select(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    c, a, b = types
    if c != BOOL or a != b or a.kind not in ("scalar", "vector", "matrix"):
        raise Mismatch("select(bool, T, T)", _types(types))
    return a


def sig_matmul(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    a, b = types
    if a.kind == "matrix" and b == a:
        return a
    if a.kind == "matrix" and b == float_vector(a.size):
        return b
    if b.kind == "matrix" and a == float_vector(b.size):
        return a
    raise Mismatch("matN * matN, matN * vecN or vecN * matN", _types(types))


def sig_transpose(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    if types[0] not in (MAT2, MAT3, MAT4):
        raise Mismatch("mat2, mat3 or mat4", _types(types))
    return types[0]


def sig_splat(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    (size,) = attrs
    if types[0] not in (FLOAT, INT, UINT) or size not in (2, 3, 4):
        raise Mismatch("a float, int or uint splatted to 2, 3 or 4 components", _types(types))
    return vector_of(types[0].scalar, size)


def sig_construct(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    (result_name,) = attrs
    result = VECTORS.get(result_name)
    if result is None:
        raise Mismatch("vecN, ivecN or uvecN", result_name)
    if any(t.kind not in ("scalar", "vector") or t.scalar != result.scalar for t in types):
        raise Mismatch(f"{result.scalar} scalars or vectors to build a {result}", _types(types))
    if sum(t.size for t in types) != result.size:
        raise Mismatch(f"{result.size} components in total", f"{sum(t.size for t in types)} ({_types(types)})")
    return result


def sig_matrix(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    (size,) = attrs
    if size not in (2, 3, 4):
        raise Mismatch("a 2x2, 3x3 or 4x4 matrix", f"size {size}")
    column = float_vector(size)
    if len(types) != size or any(t != column for t in types):
        raise Mismatch(f"{size} {column} columns", _types(types))
    return {2: MAT2, 3: MAT3, 4: MAT4}[size]


def sig_swizzle(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    (indices,) = attrs
    (source,) = types
    if source.kind not in ("vector", "scalar") or any(i >= source.size for i in indices) or not 1 <= len(indices) <= 4:
        raise Mismatch(f"components of a {source}", str(indices))
    if source.scalar not in ("float", "int", "uint"):
        raise Mismatch("components of a float, int or uint vector", source.name)
    return vector_of(source.scalar, len(indices))


def sig_conversion(result_scalar: str, sources: tuple[str, ...]) -> Infer:
    """A componentwise conversion to ``result_scalar``: a scalar or vector of one of ``sources`` kinds
    (a bool converts as a scalar only: the IR has no bool vectors)."""

    def infer(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
        (t,) = types
        if (t.kind == "scalar" and t.scalar in (*sources, "bool")) or (t.kind == "vector" and t.scalar in sources):
            return vector_of(result_scalar, t.size)
        names = " / ".join(f"{s} or its vectors" for s in sources)
        raise Mismatch(f"{names} (or a bool)", t.name)

    return infer


sig_to_float = sig_conversion("float", ("int", "uint"))
sig_to_int = sig_conversion("int", ("float", "uint"))
sig_to_uint = sig_conversion("uint", ("int", "float"))


def sig_bitwise(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    if types[0] not in INTEGER_TYPES or any(t != types[0] for t in types):
        raise Mismatch(f"{len(types)} operand(s) of one type among int, uint, ivecN, uvecN", _types(types))
    return types[0]


def sig_shift(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    value, amount = types
    if value not in INTEGER_TYPES or amount not in INTEGER_TYPES or amount.size != value.size:
        raise Mismatch("(int, uint, ivecN or uvecN) shifted by an int or uint amount of as many components",
                       _types(types))
    return value


def sig_bits(source: str, result: str) -> Infer:
    """A bit cast, componentwise: ``source`` scalar or vector to the ``result`` one of the same width."""

    def infer(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
        (t,) = types
        if t.scalar != source or t.kind not in ("scalar", "vector"):
            raise Mismatch(f"{source} or a {source} vector", _types(types))
        return vector_of(result, t.size)

    return infer


def sig_exact(source: Type, result: Type) -> Infer:
    def infer(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
        if types != (source,):
            raise Mismatch(source.name, _types(types))
        return result

    return infer


def sig_texture_read(coordinate: Type, extra: tuple[Type, ...] = ()) -> Infer:
    def infer(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
        texture = types[0]
        if texture.kind != "texture" or types[1:] != (coordinate, *extra):
            expected = ", ".join(["texture", coordinate.name, *[e.name for e in extra]])
            raise Mismatch(f"({expected})", _types(types))
        return VEC4 if texture.name == "texture2d" else FLOAT

    return infer


def sig_texture_size(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    if len(types) != 1 or types[0].kind != "texture":
        raise Mismatch("a texture", _types(types))
    return VEC2


def sig_view_from_depth(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    if types != (VEC2, FLOAT, MAT4):
        raise Mismatch("(vec2 screen uv, float depth in [0, 1], mat4 inverse projection)", _types(types))
    return VEC3


def sig_index(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:
    array, index = types
    if array.kind != "array" or index != INT:
        raise Mismatch("(a uniform array, an int index)", _types(types))
    assert array.element is not None
    return array.element


def sig_leaf(types: tuple[Type, ...], attrs: tuple[Any, ...]) -> Type:  # pragma: no cover - never called
    raise AssertionError("leaves carry their own type")
