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
    """A uint: a Python int in 0..2**32-1, or an int / float / bool graph value converted."""
    if isinstance(value, dsl.Value):
        return value if value.type == t.UINT else _make("to_uint", (value,))
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < 2**32:
        raise GraphTypeError("not a uint", location=user_location(), expected="an int in 0..4294967295",
                             found=repr(value))
    return dsl.constant(value, t.UINT)


def _integers(*values: Any) -> list[dsl.Value]:
    like = next((v.type for v in values if isinstance(v, dsl.Value)), t.INT)
    if like not in (t.INT, t.UINT):
        raise GraphTypeError("bit operations need ints or uints", location=user_location(), expected="int or uint",
                             found=str(like))
    return [v if isinstance(v, dsl.Value) else (uint(v) if like == t.UINT else dsl.constant(v, t.INT))
            for v in values]


def bit_and(a: Any, b: Any) -> dsl.Value:
    return _make("bit_and", _integers(a, b))


def bit_or(a: Any, b: Any) -> dsl.Value:
    return _make("bit_or", _integers(a, b))


def bit_xor(a: Any, b: Any) -> dsl.Value:
    return _make("bit_xor", _integers(a, b))


def bit_not(a: Any) -> dsl.Value:
    return _make("bit_not", _integers(a))


def shift_left(a: Any, amount: Any) -> dsl.Value:
    value = _integers(a)[0]
    return _make("shl", [value, amount if isinstance(amount, dsl.Value) else _integers(amount)[0]])


def shift_right(a: Any, amount: Any) -> dsl.Value:
    value = _integers(a)[0]
    return _make("shr", [value, amount if isinstance(amount, dsl.Value) else _integers(amount)[0]])


def float_bits_to_uint(x: Any) -> dsl.Value:
    return _make("float_bits_to_uint", (x if isinstance(x, dsl.Value) else dsl.constant(float(x)),))


def uint_bits_to_float(x: Any) -> dsl.Value:
    return _make("uint_bits_to_float", (uint(x),))
