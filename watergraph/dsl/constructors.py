"""Type constructors: ``wg.vec3`` is both the vec3 type (annotations, uniforms) and its constructor."""

from __future__ import annotations

from typing import Any

from .. import types as t
from ..errors import ArityError, GraphTypeError
from ..ir import user_location
from ..types import Type
from .values import Value, _literal_like, _make, _splat, constant

# --- type constructors (also the annotations of @function parameters) ------------------------------


class TypeConstructor:
    """``wg.vec3`` is both the vec3 type (for annotations and uniforms) and its constructor."""

    def __init__(self, type_: Type, doc: str = "") -> None:
        self.type = type_
        if doc:
            self.__doc__ = doc

    def __repr__(self) -> str:
        return f"watergraph.{self.type.name}"

    def __call__(self, *parts: Any) -> Value:
        target = self.type
        if target.kind == "matrix":
            return _matrix(target, parts)
        if target.kind == "scalar":
            return _scalar_conversion(target, parts)
        if len(parts) == 1 and isinstance(parts[0], Value) and parts[0].type.kind == "vector":
            source = parts[0]
            if source.type.size == target.size and source.type.scalar != target.scalar:
                return _make(CONVERSIONS[target.scalar], (source,))
        if len(parts) == 1:
            part = parts[0]
            if isinstance(part, Value):
                if part.type == target:
                    return part
                if part.type == t.vector_of(target.scalar, 1):
                    return _splat(part, target)
            elif not isinstance(part, list | tuple):
                return _literal_like(part, target)
        if all(not isinstance(p, Value) for p in parts):
            return constant([float(p) if target.scalar == "float" else p for p in parts], target)
        scalar = t.vector_of(target.scalar, 1)
        values = [_literal_like(p, scalar) for p in parts]
        values = [_converted(v, target.scalar) for v in values]  # a constructor converts each part, like GLSL's
        return _make("construct", values, (target.name,))


def _converted(value: Value, scalar: str) -> Value:
    """``value`` with ``scalar`` components (a bool becomes 0 / 1; a vector converts componentwise)."""
    if value.type.scalar == scalar or value.type.kind not in ("scalar", "vector") or scalar not in CONVERSIONS:
        return value
    return _make(CONVERSIONS[scalar], (value,))


def _scalar_conversion(target: Type, parts: tuple[Any, ...]) -> Value:
    if len(parts) != 1:
        raise ArityError(f"{target}() takes one value", location=user_location(), expected="1", found=str(len(parts)))
    (part,) = parts
    if not isinstance(part, Value):
        return _literal_like(part, target)
    if part.type == target:
        return part
    if target.scalar in CONVERSIONS and part.type.kind == "scalar":
        return _make(CONVERSIONS[target.scalar], (part,))
    raise GraphTypeError(f"cannot convert {part.type} to {target}", location=user_location(),
                         expected="float, int, uint or bool", found=str(part.type))


def _matrix(target: Type, columns: tuple[Any, ...]) -> Value:
    column_type = t.float_vector(target.size)
    values = [_literal_like(c, column_type) for c in columns]
    return _make("matrix", values, (target.size,))


CONVERSIONS = {"float": "to_float", "int": "to_int", "uint": "to_uint"}
"""The conversion op to each scalar kind (componentwise on vectors)."""

_INTEGER_VECTOR = ("{name}: {n} {kind}s. ``wg.{name}(x)`` splats an {kind} (or a Python int); ``wg.{name}(v)`` "
                   "converts a vector of {n} floats{other} componentwise ({rule}); ``wg.{name}(a, b, ...)`` builds "
                   "one from {kind}s and {kind} vectors. Arithmetic wraps modulo 2**32; ``watergraph.bits`` has the "
                   "bit operations.")
bool_ = TypeConstructor(t.BOOL)
int_ = TypeConstructor(t.INT)
float_ = TypeConstructor(t.FLOAT)
vec2 = TypeConstructor(t.VEC2)
vec3 = TypeConstructor(t.VEC3)
vec4 = TypeConstructor(t.VEC4)
ivec2 = TypeConstructor(t.IVEC2)
ivec3, ivec4 = (TypeConstructor(t.vector_of("int", n), _INTEGER_VECTOR.format(
    name=f"ivec{n}", n=n, kind="int", other=" or uints", rule="floats truncate toward 0, uints keep their bits"))
    for n in (3, 4))
uvec2, uvec3, uvec4 = (TypeConstructor(t.vector_of("uint", n), _INTEGER_VECTOR.format(
    name=f"uvec{n}", n=n, kind="uint", other=" or ints", rule="floats truncate toward 0 and must not be "
    "negative, ints keep their bits")) for n in (2, 3, 4))
uint = TypeConstructor(t.UINT, "uint: a 32-bit unsigned integer, the type of GLSL hash functions. ``wg.uint(n)`` "
                       "is a constant (0..4294967295), ``wg.uint(x)`` converts an int (keeping its bits), a float "
                       "(truncated; negative values are undefined on GPUs) or a bool. Arithmetic wraps modulo "
                       "2**32; ``watergraph.bits`` has the bit operations and ``float_bits_to_uint``.")
mat2 = TypeConstructor(t.MAT2, "mat2: a 2x2 float matrix, from two vec2 columns (``wg.mat2(c0, c1)``), as GLSL "
                       "stores it; ``m * v`` and ``v * m`` are the products, ``wg.transpose`` transposes.")
mat3 = TypeConstructor(t.MAT3)
mat4 = TypeConstructor(t.MAT4)
color2d = t.COLOR_TEXTURE
depth2d = t.DEPTH_TEXTURE


def array(element: Any, length: int) -> Type:
    """The type of a fixed-size uniform array, for ``wg.uniform``: ``wg.array(wg.vec4, 16)``.

    Elements are float, vec2, vec3 or vec4; the length is 1..128. Each element takes 16 bytes on
    every target (std140 / WGSL uniform arrays), so pack small values into vec4 where it matters.
    """
    element_type = _as_type(element)
    try:
        return t.array_of(element_type, length)
    except ValueError as error:
        raise GraphTypeError("unsupported uniform array type", location=user_location(),
                             expected=f"wg.array(float | vec2 | vec3 | vec4, 1..{t.MAX_ARRAY_LENGTH})",
                             found=f"wg.array({element_type}, {length!r}): {error}") from None


def _as_type(x: Any) -> Type:
    if isinstance(x, TypeConstructor):
        return x.type
    if isinstance(x, Type):
        return x
    raise GraphTypeError("not a watergraph type", location=user_location(),
                         expected="wg.float, wg.vec3, ... or wg.color2d / wg.depth2d", found=repr(x))

