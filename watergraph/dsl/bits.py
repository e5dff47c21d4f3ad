"""Integer bit operations and ``uint``: the DSL functions for the op table's "bits" and "packing" families.

GLSL hash functions (PCG, xxhash, Jarzynski & Olano) are written with ``uint``, ``& | ^ ~ << >>``
and ``floatBitsToUint``; these build the same ops for graphs (the GLSL importer uses them).
Operands are int or uint graph values of one type, or Python ints, which take the other
operand's type. Shifts take any int or uint amount below 32.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .. import types as t
from ..errors import GraphTypeError
from ..ir import user_location
from ..ops import OPS, OpSpec
from .values import Value, _make, constant


def uint(value: Any) -> Value:
    """A uint: a Python int in 0..2**32-1, or an int / float / bool graph value converted (a vector
    converts componentwise to a uvecN)."""
    if isinstance(value, Value):
        return value if value.type.scalar == "uint" else _make("to_uint", (value,))
    low, high = t.INTEGER_RANGES["uint"]
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise GraphTypeError("not a uint", location=user_location(), expected=f"an int in {low}..{high}",
                             found=repr(value))
    return constant(value, t.UINT)


def _integers(*values: Any) -> list[Value]:
    """The operands as graph values of one integer type: Python ints take the widest graph operand's
    type, and an int or uint scalar beside a vector of its kind is splatted (as GLSL allows)."""
    graph = [v.type for v in values if isinstance(v, Value)]
    like = next((g for g in graph if g.kind == "vector"), graph[0] if graph else t.INT)
    if like not in t.INTEGER_TYPES:
        raise GraphTypeError("bit operations need ints or uints", location=user_location(),
                             expected="int, uint, ivecN or uvecN", found=str(like))
    result = []
    for v in values:
        if not isinstance(v, Value):
            v = uint(v) if like.scalar == "uint" else constant(v, t.vector_of("int", 1))
        if v.type != like and v.type == t.vector_of(like.scalar, 1):
            v = _make("splat", (v,), (like.size,))
        result.append(v)
    return result


def bit_and(a: Any, b: Any) -> Value:
    """a & b, componentwise on int, uint, ivecN or uvecN."""
    return _make("bit_and", _integers(a, b))


def bit_or(a: Any, b: Any) -> Value:
    """a | b, componentwise."""
    return _make("bit_or", _integers(a, b))


def bit_xor(a: Any, b: Any) -> Value:
    """a ^ b, componentwise."""
    return _make("bit_xor", _integers(a, b))


def bit_not(a: Any) -> Value:
    """~a, componentwise."""
    return _make("bit_not", _integers(a))


def _shift(op: str, a: Any, amount: Any) -> Value:
    (value,) = _integers(a)
    if not isinstance(amount, Value):
        amount = constant(amount, value.type if value.type.kind == "vector" else t.INT)
    elif amount.type.kind == "scalar" and value.type.kind == "vector" and amount.type in (t.INT, t.UINT):
        amount = _make("splat", (amount,), (value.type.size,))  # GLSL's v << s: one amount per component
    return _make(op, [value, amount])


def shift_left(a: Any, amount: Any) -> Value:
    """a << amount (amount below 32; a scalar amount shifts every component of a vector)."""
    return _shift("shl", a, amount)


def shift_right(a: Any, amount: Any) -> Value:
    """a >> amount: arithmetic on ints, logical on uints (amount below 32)."""
    return _shift("shr", a, amount)


def float_bits_to_uint(x: Any) -> Value:
    """The IEEE-754 bits of a float (or of each component of a vecN, as a uvecN)."""
    return _make("float_bits_to_uint", (x if isinstance(x, Value) else constant(float(x)),))


def uint_bits_to_float(x: Any) -> Value:
    """The float with these IEEE-754 bits (componentwise on a uvecN)."""
    return _make("uint_bits_to_float", (x if isinstance(x, Value) and x.type.kind == "vector" else uint(x),))


def is_nan(x: Any) -> Value:
    """Whether a float is a NaN, decided on its IEEE-754 bits (exponent all ones, mantissa not zero).

    A bit test rather than ``x != x``: shader compilers that assume no NaNs (fast math) may fold
    ``x != x`` to false, but not an integer comparison of the stored bits. A target whose arithmetic
    never produces a NaN (WGSL leaves ``0.0 / 0.0`` indeterminate) still yields a NaN's bits from
    ``uint_bits_to_float`` and from textures and buffers, which is what this sees."""
    return bit_and(float_bits_to_uint(x), t.FLOAT_MAGNITUDE_BITS) > uint(t.FLOAT_INFINITY_BITS)


def is_inf(x: Any) -> Value:
    """Whether a float is +inf or -inf, on its IEEE-754 bits (see :func:`is_nan`)."""
    return bit_and(float_bits_to_uint(x), t.FLOAT_MAGNITUDE_BITS) == uint(t.FLOAT_INFINITY_BITS)


def _glsl_name(op: str) -> str:
    """``pack_unorm2x16`` -> ``packUnorm2x16``: the GLSL builtin each packing op is."""
    first, *rest = op.split("_")
    return first + "".join(part.capitalize() for part in rest)


def _packing(spec: OpSpec) -> Callable[[Any], Value]:
    """``bits.<op>`` for a packing row: a pack takes its vector as it is, an unpack a uint (a Python
    int is made one)."""
    op = spec.name

    def pack(v: Any) -> Value:
        return _make(op, (v,))

    def unpack(p: Any) -> Value:
        return _make(op, (uint(p),))

    function = unpack if op.startswith("unpack_") else pack
    function.__name__ = function.__qualname__ = op
    function.__doc__ = f"{spec.doc} (GLSL {_glsl_name(op)})."
    return function


PACKING: dict[str, Callable[[Any], Value]] = {
    name: _packing(spec) for name, spec in OPS.items() if spec.family == "packing"}
"""The packing functions by op name, one per row of the op table's "packing" family."""
PACKING_BY_GLSL_NAME = {_glsl_name(name): function for name, function in PACKING.items()}
"""The same by GLSL builtin name (``packUnorm2x16``), for the GLSL importer."""
globals().update(PACKING)


__all__ = sorted(name for name, value in list(globals().items())
                 if not name.startswith("_") and getattr(value, "__module__", None) == __name__)
