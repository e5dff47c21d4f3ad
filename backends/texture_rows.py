"""The row flip of a texture read, folded into the coordinate expression where that is exact.

watergraph's texture coordinates have their origin at the bottom-left (GLSL's); WebGPU and three.js
put row 0 at the top, so those targets read a colour texture at ``(u, 1 - v)``. Printed as a helper
around the coordinate, that is a multiply and an add per read that hand-written code for those
targets does not have. :func:`row_flipped` writes the flip into the coordinate's own expression
instead, only by rewrites that give the same float32 value, bit for bit, as the helper would:

* A texture that wraps with REPEAT reads the texel under ``fract(v)``, and ``fract(-v)`` is
  ``fract(1 - v)``: its flip is ``v -> -v``, which is exact where ``1 - v`` rounds. A negation
  passes exactly through sums, differences and products (round-to-nearest is symmetric about 0),
  so it ends in a constant factor or term, whose sign is flipped here: ``xz * vec2(s, t)`` is read
  at ``xz * vec2(s, -t)``, at no cost in the shader.
* A clamped texture is read at ``(u, 1 - v)``: ``vec2(a, b)`` becomes ``vec2(a, 1.0 - b)`` (the
  helper's own arithmetic on ``b`` alone), and an expression whose ``v`` negates for free becomes
  that negation plus ``vec2(0, 1)`` (``-v + 1`` is ``1 - v``, ``u + 0`` is ``u``).

What cannot be folded (a temporary, a call) is left to the target's helper. The NumPy reference and
GLSL read bottom-up and never flip; the conformance tests compare them with these targets.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from watergraph.program import Expr
from watergraph.types import Type

PRODUCTS = ("mul", "div")


def row_flipped(uv: Expr, wrap: str) -> Expr | None:
    """``uv`` as the top-row-first coordinate of a texture with this wrap mode, or None where only
    the helper's ``(u, 1 - v)`` can say it."""
    if wrap == "repeat":
        negated = _negated_v(uv)
        return negated if negated is not None else _binary("mul", uv, _constant(uv.type, (1.0, -1.0)))
    if uv.op == "construct" and _two_floats(uv):
        first, second = uv.args
        return replace(uv, args=(first, _binary("sub", _constant(second.type, (1.0,)), second)))
    if uv.op == "const":
        u, v = uv.attrs[0]
        return replace(uv, attrs=((u, float(np.float32(1.0) - np.float32(v))),))
    negated = _negated_v(uv)
    return None if negated is None else _binary("add", negated, _constant(uv.type, (0.0, 1.0)))


def _negated_v(e: Expr) -> Expr | None:
    """The vec2 ``e`` with its second component negated, exactly and without an extra vector
    operation, or None."""
    if e.type.name != "vec2":
        return None
    if e.op == "const":
        u, v = e.attrs[0]
        return replace(e, attrs=((u, -v),))
    if e.op in ("add", "sub") and all(a.type == e.type for a in e.args):
        left, right = (_negated_v(a) for a in e.args)
        return None if left is None or right is None else replace(e, args=(left, right))
    if e.op in PRODUCTS and all(a.type == e.type for a in e.args):
        for index in _factors_cheapest_first(e):  # -(a * b) is (-a) * b and a * (-b); so for a / b
            negated = _negated_v(e.args[index])
            if negated is not None:
                return _with_arg(e, index, negated)
        return None
    if e.op == "neg":
        inner = _negated_v(e.args[0])
        return None if inner is None else replace(e, args=(inner,))
    if e.op == "construct" and _two_floats(e):
        first, second = e.args
        return replace(e, args=(first, _negated_scalar(second)))
    return None


def _negated_scalar(e: Expr) -> Expr:
    """The float ``-e``, folded into a constant or a difference where that is exact, else a negation."""
    if e.op == "const":
        return replace(e, attrs=((-e.attrs[0][0],),))
    if e.op == "neg":
        return e.args[0]
    if e.op == "sub" and all(a.type == e.type for a in e.args):
        return replace(e, args=(e.args[1], e.args[0]))
    if e.op in PRODUCTS and all(a.type == e.type for a in e.args):
        constant = next((i for i in _factors_cheapest_first(e) if e.args[i].op == "const"), None)
        if constant is not None:
            return _with_arg(e, constant, _negated_scalar(e.args[constant]))
    return Expr("neg", (e,), (), e.type, label=e.label, loc=e.loc)


def _factors_cheapest_first(e: Expr) -> list[int]:
    """The operand indices of a product, a constant first (its sign flips at emit time), then right, left."""
    return sorted((1, 0), key=lambda index: e.args[index].op != "const")


def _with_arg(e: Expr, index: int, arg: Expr) -> Expr:
    args = list(e.args)
    args[index] = arg
    return replace(e, args=tuple(args))


def _two_floats(e: Expr) -> bool:
    return len(e.args) == 2 and all(a.type.name == "float" for a in e.args)


def _constant(type_: Type, values: tuple[float, ...]) -> Expr:
    return Expr("const", (), (values,), type_)


def _binary(op: str, left: Expr, right: Expr) -> Expr:
    return Expr(op, (left, right), (), left.type, label=left.label, loc=left.loc)
