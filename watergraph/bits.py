"""Integer bit operations and ``uint``: the DSL functions for the op table's "bits" family.

GLSL hash functions (PCG, xxhash, Jarzynski & Olano) are written with ``uint``, ``& | ^ ~ << >>``
and ``floatBitsToUint``; these build the same ops for graphs (the GLSL importer uses them).
Operands are int or uint graph values of one type, or Python ints, which take the other
operand's type. Shifts take any int or uint amount below 32.
"""

from __future__ import annotations

from typing import Any

from . import dsl
from . import types as t
from .dsl.values import _make
from .errors import GraphTypeError
from .ir import user_location


def uint(value: Any) -> dsl.Value:
    """A uint: a Python int in 0..2**32-1, or an int / float / bool graph value converted (a vector
    converts componentwise to a uvecN)."""
    if isinstance(value, dsl.Value):
        return value if value.type.scalar == "uint" else _make("to_uint", (value,))
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < 2**32:
        raise GraphTypeError("not a uint", location=user_location(), expected="an int in 0..4294967295",
                             found=repr(value))
    return dsl.constant(value, t.UINT)


def _integers(*values: Any) -> list[dsl.Value]:
    """The operands as graph values of one integer type: Python ints take the widest graph operand's
    type, and an int or uint scalar beside a vector of its kind is splatted (as GLSL allows)."""
    graph = [v.type for v in values if isinstance(v, dsl.Value)]
    like = next((g for g in graph if g.kind == "vector"), graph[0] if graph else t.INT)
    if like not in t.INTEGER_TYPES:
        raise GraphTypeError("bit operations need ints or uints", location=user_location(),
                             expected="int, uint, ivecN or uvecN", found=str(like))
    result = []
    for v in values:
        if not isinstance(v, dsl.Value):
            v = uint(v) if like.scalar == "uint" else dsl.constant(v, t.vector_of("int", 1))
        if v.type != like and v.type == t.vector_of(like.scalar, 1):
            v = _make("splat", (v,), (like.size,))
        result.append(v)
    return result


def bit_and(a: Any, b: Any) -> dsl.Value:
    """a & b, componentwise on int, uint, ivecN or uvecN."""
    return _make("bit_and", _integers(a, b))


def bit_or(a: Any, b: Any) -> dsl.Value:
    """a | b, componentwise."""
    return _make("bit_or", _integers(a, b))


def bit_xor(a: Any, b: Any) -> dsl.Value:
    """a ^ b, componentwise."""
    return _make("bit_xor", _integers(a, b))


def bit_not(a: Any) -> dsl.Value:
    """~a, componentwise."""
    return _make("bit_not", _integers(a))


def _shift(op: str, a: Any, amount: Any) -> dsl.Value:
    (value,) = _integers(a)
    if not isinstance(amount, dsl.Value):
        amount = dsl.constant(amount, value.type if value.type.kind == "vector" else t.INT)
    elif amount.type.kind == "scalar" and value.type.kind == "vector" and amount.type in (t.INT, t.UINT):
        amount = _make("splat", (amount,), (value.type.size,))  # GLSL's v << s: one amount per component
    return _make(op, [value, amount])


def shift_left(a: Any, amount: Any) -> dsl.Value:
    """a << amount (amount below 32; a scalar amount shifts every component of a vector)."""
    return _shift("shl", a, amount)


def shift_right(a: Any, amount: Any) -> dsl.Value:
    """a >> amount: arithmetic on ints, logical on uints (amount below 32)."""
    return _shift("shr", a, amount)


def float_bits_to_uint(x: Any) -> dsl.Value:
    """The IEEE-754 bits of a float (or of each component of a vecN, as a uvecN)."""
    return _make("float_bits_to_uint", (x if isinstance(x, dsl.Value) else dsl.constant(float(x)),))


def uint_bits_to_float(x: Any) -> dsl.Value:
    """The float with these IEEE-754 bits (componentwise on a uvecN)."""
    return _make("uint_bits_to_float", (x if isinstance(x, dsl.Value) and x.type.kind == "vector" else uint(x),))
