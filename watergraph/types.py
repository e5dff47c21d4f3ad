"""The type lattice and THE promotion table: the one place that decides what converts to what.

Promotion table (nothing else is implicit):

=====================================  =======================================================
operands                               result
=====================================  =======================================================
Python number  with  float / vecN       the number becomes a float constant splatted to vecN
Python int     with  int                an int constant
Python int     where float is expected  a float constant (``2`` means ``2.0``)
Python float   where int is expected    error
float (graph)  with  vecN (graph)       the float splats to vecN, for arithmetic and for the
                                        scalar parameters of mix, clamp, min, max, step,
                                        smoothstep (as GLSL allows); likewise an int with an
                                        ivecN and a uint with a uvecN (arithmetic, bit ops)
vecN with vecM (N != M)                 error
int (graph)    with  float (graph)      error: convert explicitly with ``wg.to_float``
=====================================  =======================================================
"""

from __future__ import annotations

import re
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Type:
    """A value type. ``size`` is the component count (rows of a square matrix for matrices)."""

    name: str
    kind: str  # "scalar", "vector", "matrix", "texture", "loop", "array"
    scalar: str  # "float", "int", "bool", or "" for non-numeric types
    size: int  # an array's element count
    element: Type | None = None  # an array's element type (see :func:`array_of`)

    def __str__(self) -> str:
        return self.name

    def __eq__(self, other: object) -> bool:
        # Identity first: types are module constants, compared several times per traced and
        # checked node, and the generated field-by-field comparison built two tuples each time.
        if self is other:
            return True
        if other.__class__ is not Type:
            return NotImplemented
        return (self.name, self.kind, self.scalar, self.size) == (other.name, other.kind, other.scalar, other.size)

    @property
    def is_float_based(self) -> bool:
        return self.scalar == "float" and self.kind in ("scalar", "vector", "matrix")

    @property
    def is_numeric(self) -> bool:
        return self.kind in ("scalar", "vector", "matrix") and self.scalar in ("float", "int", "uint")

    @property
    def components(self) -> int:
        if self.kind == "array":
            assert self.element is not None
            return self.size * self.element.components
        return self.size * self.size if self.kind == "matrix" else self.size


BOOL = Type("bool", "scalar", "bool", 1)
INT = Type("int", "scalar", "int", 1)
UINT = Type("uint", "scalar", "uint", 1)
FLOAT = Type("float", "scalar", "float", 1)
VEC2 = Type("vec2", "vector", "float", 2)
VEC3 = Type("vec3", "vector", "float", 3)
VEC4 = Type("vec4", "vector", "float", 4)
IVEC2 = Type("ivec2", "vector", "int", 2)
IVEC3 = Type("ivec3", "vector", "int", 3)
IVEC4 = Type("ivec4", "vector", "int", 4)
UVEC2 = Type("uvec2", "vector", "uint", 2)
UVEC3 = Type("uvec3", "vector", "uint", 3)
UVEC4 = Type("uvec4", "vector", "uint", 4)
MAT2 = Type("mat2", "matrix", "float", 2)
MAT3 = Type("mat3", "matrix", "float", 3)
MAT4 = Type("mat4", "matrix", "float", 4)
COLOR_TEXTURE = Type("texture2d", "texture", "", 4)
DEPTH_TEXTURE = Type("depth2d", "texture", "", 1)
LOOP = Type("loop", "loop", "", 0)

ALL_TYPES: dict[str, Type] = {
    t.name: t
    for t in (BOOL, INT, UINT, FLOAT, VEC2, VEC3, VEC4, IVEC2, IVEC3, IVEC4, UVEC2, UVEC3, UVEC4, MAT2, MAT3, MAT4,
              COLOR_TEXTURE, DEPTH_TEXTURE, LOOP)
}
FLOAT_VECTORS = {2: VEC2, 3: VEC3, 4: VEC4}
INT_VECTORS = {2: IVEC2, 3: IVEC3, 4: IVEC4}
UINT_VECTORS = {2: UVEC2, 3: UVEC3, 4: UVEC4}
INTEGER_TYPES = (INT, UINT, IVEC2, IVEC3, IVEC4, UVEC2, UVEC3, UVEC4)
"""The int and uint scalars and vectors: what the bit operations and integer arithmetic take."""
INTEGER_RANGES: dict[str, tuple[int, int]] = {"int": (-(2**31), 2**31 - 1), "uint": (0, 2**32 - 1)}
"""The values of each integer scalar kind, inclusive: every target's int and uint are 32 bits."""
FLOAT_MAGNITUDE_BITS = 0x7FFFFFFF
"""The bits of a float32 other than its sign: ``bits & FLOAT_MAGNITUDE_BITS`` is the bits of ``abs(x)``."""
FLOAT_INFINITY_BITS = 0x7F800000
"""The bits of float32 +inf (exponent all ones, mantissa zero); a magnitude above it is a NaN."""


def float_vector(size: int) -> Type:
    """The float type with ``size`` components (1 gives float)."""
    return FLOAT if size == 1 else FLOAT_VECTORS[size]


def vector_of(scalar: str, size: int) -> Type:
    """The scalar or vector type with the given scalar kind and width."""
    if size == 1:
        return {"float": FLOAT, "int": INT, "uint": UINT, "bool": BOOL}[scalar]
    vectors = {"float": FLOAT_VECTORS, "int": INT_VECTORS, "uint": UINT_VECTORS}.get(scalar, {})
    if size not in vectors:
        raise KeyError(f"{scalar} x {size}")
    return vectors[size]


ARRAY_ELEMENTS = ("float", "vec2", "vec3", "vec4")
"""The element types a uniform array may have. Every target stores each element in 16 bytes (GLSL's
std140 array stride, WGSL's rule for arrays in the uniform address space, three.js's padded
``uniformArray``); WGSL declares the array of vec4f and reads the element's leading components."""
MAX_ARRAY_LENGTH = 128
"""The longest uniform array: 128 vec4s (2 KiB) stay well inside GLSL ES 3.00's minimum of 224
fragment uniform vectors, with room for the graph's other uniforms."""
_ARRAY_NAME = re.compile(r"([a-z0-9]+)\[([0-9]{1,4})\]\Z")


def array_of(element: Type, length: int) -> Type:
    """The fixed-size array type ``element[length]`` (``vec4[16]``); raises ValueError outside the rules."""
    if element.name not in ARRAY_ELEMENTS:
        raise ValueError(f"array elements are {', '.join(ARRAY_ELEMENTS)}, not {element}")
    if isinstance(length, bool) or not isinstance(length, int) or not 1 <= length <= MAX_ARRAY_LENGTH:
        raise ValueError(f"an array length is an int in 1..{MAX_ARRAY_LENGTH}, not {length!r}")
    return Type(f"{element.name}[{length}]", "array", element.scalar, length, element)


def type_by_name(name: str) -> Type:
    """Look a type up by its watergraph name, arrays (``vec4[16]``) included (raises KeyError)."""
    found = ALL_TYPES.get(name)
    if found is not None:
        return found
    match = _ARRAY_NAME.match(name) if isinstance(name, str) else None
    if match is None or match.group(1) not in ALL_TYPES:
        raise KeyError(name)
    try:
        return array_of(ALL_TYPES[match.group(1)], int(match.group(2)))
    except ValueError:
        raise KeyError(name) from None


def is_type_name(name: object) -> bool:
    """Whether ``name`` is the name of a watergraph type (what a graph file may write)."""
    if not isinstance(name, str):  # (a list or dict from a graph file: not a name, not a TypeError)
        return False
    try:
        type_by_name(name)
    except KeyError:
        return False
    return True


def splat_result(a: Type, b: Type) -> Type | None:
    """The common type of two graph operands under the table above, or None if they do not combine.

    A scalar splats to a vector of its own kind only; int never meets float (or uint) implicitly.
    """
    if a == b:
        return a
    if a.kind == "scalar" and b.kind == "vector" and a.scalar == b.scalar and a.scalar != "bool":
        return b
    if b.kind == "scalar" and a.kind == "vector" and a.scalar == b.scalar and a.scalar != "bool":
        return a
    return None
