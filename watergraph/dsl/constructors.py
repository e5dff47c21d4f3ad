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

    def __init__(self, type_: Type) -> None:
        self.type = type_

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
                return _make("to_float" if target.scalar == "float" else "to_int", (source,))
        if len(parts) == 1:
            part = parts[0]
            if isinstance(part, Value):
                if part.type == target:
                    return part
                if part.type == t.FLOAT and target.scalar == "float":
                    return _splat(part, target)
            elif not isinstance(part, list | tuple):
                return _literal_like(part, target)
        if all(not isinstance(p, Value) for p in parts):
            return constant([float(p) if target.scalar == "float" else p for p in parts], target)
        scalar = t.vector_of(target.scalar, 1)
        values = [_literal_like(p, scalar) for p in parts]
        return _make("construct", values, (target.name,))


def _scalar_conversion(target: Type, parts: tuple[Any, ...]) -> Value:
    if len(parts) != 1:
        raise ArityError(f"{target}() takes one value", location=user_location(), expected="1", found=str(len(parts)))
    (part,) = parts
    if not isinstance(part, Value):
        return _literal_like(part, target)
    if part.type == target:
        return part
    if target == t.FLOAT:
        return _make("to_float", (part,))
    if target == t.INT:
        return _make("to_int", (part,))
    raise GraphTypeError(f"cannot convert {part.type} to {target}", location=user_location(),
                         expected="float or int", found=str(part.type))


def _matrix(target: Type, columns: tuple[Any, ...]) -> Value:
    column_type = t.float_vector(target.size)
    values = [_literal_like(c, column_type) for c in columns]
    return _make("matrix", values, (target.size,))


bool_ = TypeConstructor(t.BOOL)
int_ = TypeConstructor(t.INT)
float_ = TypeConstructor(t.FLOAT)
vec2 = TypeConstructor(t.VEC2)
vec3 = TypeConstructor(t.VEC3)
vec4 = TypeConstructor(t.VEC4)
ivec2 = TypeConstructor(t.IVEC2)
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

