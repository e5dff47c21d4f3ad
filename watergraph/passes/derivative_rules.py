"""The derivative of each op: one rule per op, and the conventions where an op has no derivative.

A rule maps the tangents of an op's operands to the tangent of its result (forward mode: the
tangent ``dx`` of a value ``x`` is its derivative along one seed direction). ``None`` is a
*structural zero*: an operand that does not depend on the differentiated parameters. Rules drop
those terms instead of multiplying by a literal 0, which the folder rightly keeps (``x * 0`` is
NaN for an infinite ``x``); so ``d(sin(a) * uniform)`` is ``cos(a) * da * uniform`` and nothing more.

Conventions at kinks and jumps (the one table; ``tests/test_derivative.py`` checks each row):

=====================  ==========================  ===============================================
op                     where                       derivative used
=====================  ==========================  ===============================================
abs(x)                 x = 0                       0 (``sign(x) * dx``, and sign(0) = 0)
sign, floor, ceil      everywhere, jumps too       0
step(edge, x)          everywhere, the jump too    0 with respect to both
fract(x)               everywhere, jumps too       dx (the jump is ignored)
mod(x, y)              everywhere, jumps too       dx - floor(x / y) dy
min(a, b)              a = b                       da (the first operand)
max(a, b)              a = b                       da (the first operand)
clamp(x, lo, hi)       x = lo or x = hi            dx (as max(x, lo), then min(., hi): ties
                                                   keep the first operand)
saturate(x)            x = 0 or x = 1              dx
select(c, a, b)        the switch of c             da where c, else db (c's jump is ignored)
sqrt(x), inversesqrt   x = 0                       IEEE: dx / 0 (+-inf; NaN where dx = 0)
length, normalize,     the zero vector             IEEE: 0 / 0 = NaN
distance               (a = b for distance)
asin, acos             x = +-1                     IEEE: +-inf
atan2(y, x)            (0, 0)                      IEEE: 0 / 0 = NaN
log, log2              x = 0                       IEEE: dx / 0
pow(x, y)              x = 0                       d/dx: y pow(0, y - 1) (0 for y > 1);
                                                   d/dy: pow(0, y) log(0), NaN (only built where
                                                   y depends on the parameters)
refract                total reflection (k < 0)    0, as the value
x * c, c a constant 0  everywhere (a constant      0, even where dx is not finite: the product
(a float, or a         vector's 0 component too)   is constant (so vec3(a, 0, b) * h has the
component)                                         tangent vec3(a dh, 0, b dh), no 0 * dh terms)
=====================  ==========================  ===============================================

Ops with no derivative refuse the graph when a tangent reaches them (``NOT_DIFFERENTIABLE``): the
integer conversions, bit operations and packing, and texture reads (their filter's derivative is
not the texture's: a bilinear tap is piecewise linear in its coordinate, and the mip level and
edge mode make it target-dependent). ``to_float`` of an int and the comparisons carry no tangent:
their operands are integers or their results bools, constant along any float direction.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable
from typing import Any

from ..errors import GraphStructureError, NonFiniteConstantError
from ..ir import Node
from ..op_signatures import FLOATY, Mismatch
from ..ops import OPS
from ..types import FLOAT, Type, float_vector
from .fold import fold_node

_COMPONENTWISE = frozenset({"add", "sub", "mul", "div", "neg", "abs", "sign", "floor", "fract", "mod", "min", "max",
                            "step", "mix", "sqrt", "inversesqrt", "pow", "exp", "log", "sin", "cos", "normalize"})
"""Ops whose result has their operands' type when all are one float type (the op table's rule
for them, ``_sig_same`` over float and vecN, or mix of three equal types)."""
_NARROWED = frozenset({"add", "sub", "mul", "div", "neg"})
"""Componentwise ops whose one component is the op of the operands' components (exactly: each is
computed per component), so a tangent read by one component is built as a float."""
_FOLD_OPERANDS = frozenset({"const", "swizzle", "construct", "not"})
"""The operand ops :func:`~watergraph.passes.fold.fold_node` looks at: a node with none of them is its own fold."""

Tangent = Node | None
"""A tangent, or None for the structural zero."""


class Builder:
    """Builds the derivative's nodes: typed by the op table, folded as they are made (so a seed's
    constant components fold away at once), and shared when equal (op, operands, attrs), so each
    primal factor (the ``cos(x)`` of ``d sin``) exists once however many seed directions use it."""

    def __init__(self) -> None:
        self._made: dict[tuple[Any, ...], Node] = {}
        self._own: set[int] = set()  # ids of the nodes made here (kept alive by _made)

    def op(self, name: str, *args: Node, attrs: tuple[Any, ...] = (), like: Node | None = None) -> Node:
        key = (name, attrs, *map(id, args))
        made = self._made.get(key)
        if made is not None:
            return made
        loc = like.loc if like is not None else None
        if name == "swizzle" and len(attrs[0]) == 1 and id(args[0]) in self._own:
            narrowed = self._component_of(args[0], attrs[0][0], like)
            if narrowed is not None:
                self._made[key] = narrowed
                return narrowed
        first = args[0].type
        if name in _COMPONENTWISE and first in FLOATY and all(a.type is first for a in args):
            type_ = first  # what the op table's rule gives operands of one float type, without asking it
        else:
            try:
                type_ = OPS[name].infer(tuple(a.type for a in args), attrs)
            except Mismatch as mismatch:  # a rule's own mistake, never the user's: say which
                raise GraphStructureError(f"derivative rule built an ill-typed '{name}'", op=name, location=loc,
                                          expected=mismatch.expected, found=mismatch.found) from None
        node = Node(name, args, attrs, type_, None, loc)
        if name == "swizzle" or any(a.op in _FOLD_OPERANDS for a in args):  # else fold_node returns node
            with contextlib.suppress(NonFiniteConstantError):  # left to the compile's fold, which names the line
                node = fold_node(node)
        self._made[key] = node
        self._own.add(id(node))
        return node

    def _component_of(self, vector: Node, index: int, like: Node | None) -> Node | None:
        """One component of a componentwise op this builder made (a tangent), as that op of the
        operands' components: ``(dv * splat(k)).y`` is ``dv.y * k``, the same float operations on
        that component, so the other components are never built. None where it does not apply."""
        if vector.op not in _NARROWED or vector.type.kind != "vector":
            return None
        parts = []
        for arg in vector.args:
            if arg.op == "splat":
                parts.append(arg.args[0])
            elif arg.type is vector.type:
                parts.append(self.op("swizzle", arg, attrs=((index,),), like=like))
            else:
                return None
        return self.op(vector.op, *parts, like=like)

    def const(self, type_: Type, value: float) -> Node:
        return self.op_const(type_, (float(value),) * type_.components)

    def op_const(self, type_: Type, components: tuple[float, ...]) -> Node:
        key = ("const", type_.name, components)
        made = self._made.get(key)
        if made is None:
            made = self._made[key] = Node("const", (), (components,), type_, None, None)
        return made

    def zero(self, type_: Type) -> Node:
        return self.const(type_, 0.0)

    def like(self, node: Node, type_: Type, where: Node) -> Node:
        """``node`` splatted to ``type_`` when it is a float and ``type_`` a vector."""
        if node.type == type_ or type_.kind != "vector":
            return node
        return self.op("splat", node, attrs=(type_.size,), like=where)


def is_zero(node: Tangent) -> bool:
    return node is None or (node.op == "const" and all(v == 0.0 for v in node.attrs[0]))


def _scalar_parts(node: Node) -> bool:
    """A vector built from float scalars (``vec3(a, 0.0, c)``), the form the tangents of constant
    vectors take, so that adding two of them can stay per component."""
    return node.op == "construct" and all(a.type is FLOAT for a in node.args)


def _part(node: Node) -> Tangent:
    return None if is_zero(node) else node


def _has_zero_or_one(node: Node) -> bool:
    return (node.op == "const" and node.type.kind == "vector" and node.type.scalar == "float"
            and any(c in (0.0, 1.0) for c in node.attrs[0]))


def _matrix_columns(b: Builder, m: Node, where: Node) -> list[Node]:
    """The columns of a matrix, as products with the unit vectors (the IR reads no column directly)."""
    n = m.type.size
    units = [b.op_const(float_vector(n), tuple(1.0 if r == c else 0.0 for r in range(n))) for c in range(n)]
    return [b.op("matmul", m, unit, like=where) for unit in units]


class Algebra:
    """Tangent arithmetic with structural zeros, on one builder."""

    def __init__(self, builder: Builder) -> None:
        self.b = builder

    def add(self, x: Tangent, y: Tangent, at: Node) -> Tangent:
        if is_zero(x):
            return None if is_zero(y) else y
        if is_zero(y):
            return x
        assert x is not None and y is not None
        if x.type.kind == "matrix":
            return self._matrix_map(lambda cx, cy: self.b.op("add", cx, cy, like=at), at, x, y)
        if _scalar_parts(x) and _scalar_parts(y) and x.type is y.type:
            return self._componentwise(lambda cx, cy: self.add(cx, cy, at), at, x, y)
        return self.b.op("add", x, y, like=at)

    def neg(self, x: Tangent, at: Node) -> Tangent:
        if is_zero(x):
            return None
        assert x is not None
        if x.type.kind == "matrix":
            return self._matrix_map(lambda c: self.b.op("neg", c, like=at), at, x)
        return self.b.op("neg", x, like=at)

    def sub(self, x: Tangent, y: Tangent, at: Node) -> Tangent:
        if is_zero(x) or is_zero(y) or x.type.kind == "matrix":  # type: ignore[union-attr]
            return self.add(x, self.neg(y, at), at)
        assert x is not None and y is not None
        if _scalar_parts(x) and _scalar_parts(y) and x.type is y.type:
            return self._componentwise(lambda cx, cy: self.sub(cx, cy, at), at, x, y)
        return self.b.op("sub", x, y, like=at)

    def scale(self, x: Tangent, factor: Node, at: Node) -> Tangent:
        """``x * factor``, a float side splatted to the other's vector type."""
        if is_zero(x):
            return None
        assert x is not None
        if x.type.kind == "matrix":
            return self._matrix_map(lambda c: self.scale(c, factor, at), at, x)  # type: ignore[arg-type,return-value]
        scalar = x.args[0] if x.op == "splat" else x
        if scalar.type is FLOAT and _has_zero_or_one(factor):
            # a float tangent times a constant vector with 0 or 1 components (vec3(0, 1, 0) * h):
            # its components, the zeros structural (the product is constant along every direction)
            # and the ones the tangent itself, so the sums of such terms stay per component
            parts = [self.scale(scalar, self.b.op_const(FLOAT, (c,)), at) for c in factor.attrs[0]]
            return self.b.op("construct", *(self.materialise(t, FLOAT) for t in parts),
                             attrs=(factor.type.name,), like=at)
        if x.type.kind == "scalar" and factor.op == "const" and factor.type is FLOAT and factor.attrs[0][0] == 0.0:
            return None
        wide = x.type if x.type.kind == "vector" else factor.type
        return self.b.op("mul", self.b.like(x, wide, at), self.b.like(factor, wide, at), like=at)

    def _componentwise(self, f: Callable[[Tangent, Tangent], Tangent], at: Node, x: Node, y: Node) -> Node:
        """Two vectors of float components combined per component: a component that is zero on both
        sides stays a (literal) zero instead of a term of the vector sum."""
        parts = [f(_part(cx), _part(cy)) for cx, cy in zip(x.args, y.args, strict=True)]
        return self.b.op("construct", *(self.materialise(t, FLOAT) for t in parts), attrs=x.attrs, like=at)

    def divide(self, x: Tangent, divisor: Node, at: Node) -> Tangent:
        if is_zero(x):
            return None
        assert x is not None
        wide = x.type if x.type.kind == "vector" else divisor.type
        return self.b.op("div", self.b.like(x, wide, at), self.b.like(divisor, wide, at), like=at)

    def blend(self, first: Tangent, second: Tangent, weight: Node, at: Node) -> Tangent:
        """``first * weight + second * (1 - weight)`` for a 0/1 ``weight`` (a step)."""
        if is_zero(first) and is_zero(second):
            return None
        if is_zero(second):
            return self.scale(first, weight, at)
        if is_zero(first):
            return self.scale(second, self.b.op("sub", self.b.const(weight.type, 1.0), weight, like=at), at)
        assert first is not None and second is not None
        return self.b.op("mix", second, first, weight, like=at)

    def _matrix_map(self, f: Callable[..., Node], at: Node, *matrices: Node) -> Node:
        columns = [_matrix_columns(self.b, m, at) for m in matrices]
        return self.b.op("matrix", *(f(*cols) for cols in zip(*columns, strict=True)),
                         attrs=(matrices[0].type.size,), like=at)

    def materialise(self, x: Tangent, type_: Type) -> Node:
        return self.b.zero(type_) if x is None else x


Rule = Callable[[Algebra, Node, tuple[Node, ...], tuple[Tangent, ...]], Tangent]
"""(algebra, the primal result, the primal operands, their tangents) -> the result's tangent."""

RULES: dict[str, Rule] = {}


def _rule(*names: str) -> Callable[[Rule], Rule]:
    def register(rule: Rule) -> Rule:
        for name in names:
            RULES[name] = rule
        return rule

    return register


def _zero_rule(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return None


for _name in ("sign", "floor", "ceil", "step", "lt", "le", "gt", "ge", "eq", "ne", "and", "or", "not",
              "to_float", "texture_size", "index"):
    RULES[_name] = _zero_rule

NOT_DIFFERENTIABLE = frozenset({"to_int", "to_uint", "bit_and", "bit_or", "bit_xor", "bit_not", "shl", "shr",
                                "float_bits_to_uint", "uint_bits_to_float", "sample", "sample_level", "load",
                                "view_from_depth", "varying"}
                               | {name for name, spec in OPS.items() if spec.family == "packing"})


@_rule("add")
def _add(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return alg.add(d[0], d[1], u)


@_rule("sub")
def _sub(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return alg.sub(d[0], d[1], u)


@_rule("neg")
def _neg(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return alg.neg(d[0], u)


@_rule("mul")
def _mul(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return alg.add(alg.scale(d[0], x[1], u), alg.scale(d[1], x[0], u), u)


@_rule("div")
def _div(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    # (da - u db) / b: the quotient's own value, not a / b^2, so no square can overflow
    return alg.divide(alg.sub(d[0], alg.scale(d[1], u, u), u), x[1], u)


def _product(op: str, alg: Algebra, u: Node, a: Node, b: Node, da: Tangent, db: Tangent) -> Tangent:
    """A bilinear product's rule, d(a . b) = da . b + a . db (dot, cross, matmul)."""
    left = None if is_zero(da) else alg.b.op(op, da, b, like=u)  # type: ignore[arg-type]
    right = None if is_zero(db) else alg.b.op(op, a, db, like=u)  # type: ignore[arg-type]
    return alg.add(left, right, u)


@_rule("matmul", "cross", "dot")
def _bilinear(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return _product(u.op, alg, u, x[0], x[1], d[0], d[1])


@_rule("transpose")
def _transpose(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return None if is_zero(d[0]) else alg.b.op("transpose", d[0], like=u)  # type: ignore[arg-type]


@_rule("inverse")
def _inverse(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    if is_zero(d[0]):  # d(A^-1) = -A^-1 dA A^-1
        return None
    return alg.neg(alg.b.op("matmul", alg.b.op("matmul", u, d[0], like=u), u, like=u), u)  # type: ignore[arg-type]


@_rule("matrix", "construct")
def _columns(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    if all(is_zero(t) for t in d):
        return None
    return alg.b.op(u.op, *(alg.materialise(t, a.type) for t, a in zip(d, x, strict=True)), attrs=u.attrs, like=u)


@_rule("splat", "swizzle")
def _rearrange(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return None if is_zero(d[0]) else alg.b.op(u.op, d[0], attrs=u.attrs, like=u)  # type: ignore[arg-type]


@_rule("select")
def _select(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    if is_zero(d[1]) and is_zero(d[2]):
        return None
    return alg.b.op("select", x[0], alg.materialise(d[1], u.type), alg.materialise(d[2], u.type), like=u)


@_rule("abs")
def _abs(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return alg.scale(d[0], alg.b.op("sign", x[0], like=u), u)


@_rule("fract")
def _fract(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return d[0]


@_rule("mod")
def _mod(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    if is_zero(d[1]):
        return d[0]
    quotient = alg.b.op("floor", alg.b.op("div", x[0], x[1], like=u), like=u)
    return alg.sub(d[0], alg.scale(d[1], quotient, u), u)


def _first_where(alg: Algebra, u: Node, a: Node, b: Node, da: Tangent, db: Tangent, first_lower: bool) -> Tangent:
    """min (``first_lower``) or max: the first operand's tangent where it wins or ties."""
    weight = alg.b.op("step", a, b, like=u) if first_lower else alg.b.op("step", b, a, like=u)
    return alg.blend(da, db, weight, u)


@_rule("min")
def _min(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return _first_where(alg, u, x[0], x[1], d[0], d[1], True)


@_rule("max")
def _max(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return _first_where(alg, u, x[0], x[1], d[0], d[1], False)


@_rule("clamp")
def _clamp(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    lower = alg.b.op("max", x[0], x[1], like=u)
    d_lower = _first_where(alg, u, x[0], x[1], d[0], d[1], False)
    return _first_where(alg, u, lower, x[2], d_lower, d[2], True)


@_rule("saturate")
def _saturate(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    inside = alg.b.op("mul", alg.b.op("step", alg.b.zero(u.type), x[0], like=u),
                      alg.b.op("step", x[0], alg.b.const(u.type, 1.0), like=u), like=u)
    return alg.scale(d[0], inside, u)


@_rule("mix")
def _mix(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    a, b, t = x
    one_minus = alg.b.op("sub", alg.b.const(t.type, 1.0), t, like=u)
    ends = alg.add(alg.scale(d[0], one_minus, u), alg.scale(d[1], t, u), u)
    return alg.add(ends, alg.scale(d[2], alg.b.op("sub", b, a, like=u), u), u)


@_rule("smoothstep")
def _smoothstep(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    e0, e1, v = x
    b = alg.b
    width = b.op("sub", e1, e0, like=u)
    s = b.op("div", b.op("sub", v, e0, like=u), width, like=u)
    inside = b.op("mul", b.op("step", b.zero(u.type), s, like=u), b.op("step", s, b.const(u.type, 1.0), like=u),
                  like=u)
    # ds = (dv - de0 - s (de1 - de0)) / width, zero outside [0, 1]; du = 6 s (1 - s) ds
    ds = alg.divide(alg.sub(alg.sub(d[2], d[0], u), alg.scale(alg.sub(d[1], d[0], u), s, u), u), width, u)
    slope = b.op("mul", b.op("mul", b.const(u.type, 6.0), s, like=u),
                 b.op("sub", b.const(u.type, 1.0), s, like=u), like=u)
    return alg.scale(alg.scale(ds, slope, u), inside, u)


def _unary(factor: Callable[[Builder, Node, Node], Node]) -> Rule:
    def rule(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
        return None if is_zero(d[0]) else alg.scale(d[0], factor(alg.b, u, x[0]), u)

    return rule


def _c(b: Builder, like: Node, value: float) -> Node:
    return b.const(like.type, value)


RULES["sin"] = _unary(lambda b, u, x: b.op("cos", x, like=u))
RULES["cos"] = _unary(lambda b, u, x: b.op("neg", b.op("sin", x, like=u), like=u))
RULES["tan"] = _unary(lambda b, u, x: b.op("add", _c(b, u, 1.0), b.op("mul", u, u, like=u), like=u))
RULES["asin"] = _unary(lambda b, u, x: b.op("inversesqrt", b.op("sub", _c(b, u, 1.0), b.op("mul", x, x, like=u),
                                                              like=u), like=u))
RULES["acos"] = _unary(lambda b, u, x: b.op("neg", b.op("inversesqrt", b.op(
    "sub", _c(b, u, 1.0), b.op("mul", x, x, like=u), like=u), like=u), like=u))
RULES["exp"] = _unary(lambda b, u, x: u)
RULES["exp2"] = _unary(lambda b, u, x: b.op("mul", u, _c(b, u, math.log(2.0)), like=u))
RULES["log"] = _unary(lambda b, u, x: b.op("div", _c(b, u, 1.0), x, like=u))
RULES["log2"] = _unary(lambda b, u, x: b.op("div", _c(b, u, 1.0 / math.log(2.0)), x, like=u))
RULES["sqrt"] = _unary(lambda b, u, x: b.op("div", _c(b, u, 0.5), u, like=u))
RULES["inversesqrt"] = _unary(lambda b, u, x: b.op("div", b.op("mul", _c(b, u, -0.5), u, like=u), x, like=u))


@_rule("pow")
def _pow(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    base, exponent = x
    b = alg.b
    # d/dx: y x^(y-1), not y u / x, so that x = 0 gives 0 (y > 1) rather than 0 / 0
    d_base = None if is_zero(d[0]) else alg.scale(d[0], b.op("mul", exponent, b.op(
        "pow", base, b.op("sub", exponent, _c(b, u, 1.0), like=u), like=u), like=u), u)
    d_exponent = None if is_zero(d[1]) else alg.scale(d[1], b.op("mul", u, b.op("log", base, like=u), like=u), u)
    return alg.add(d_base, d_exponent, u)


@_rule("atan2")
def _atan2(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    y, xx = x  # d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
    b = alg.b
    radius2 = b.op("add", b.op("mul", xx, xx, like=u), b.op("mul", y, y, like=u), like=u)
    return alg.divide(alg.sub(alg.scale(d[0], xx, u), alg.scale(d[1], y, u), u), radius2, u)


def _dot(alg: Algebra, u: Node, a: Node, b: Node, da: Tangent, db: Tangent) -> Tangent:
    return _product("dot", alg, u, a, b, da, db)


@_rule("length")
def _length(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    return alg.divide(_dot(alg, u, x[0], x[0], d[0], None), u, u)


@_rule("distance")
def _distance(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    difference = alg.b.op("sub", x[0], x[1], like=u)
    return alg.divide(_dot(alg, u, difference, difference, alg.sub(d[0], d[1], u), None), u, u)


@_rule("normalize")
def _normalize(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    if is_zero(d[0]):  # (dv - n dot(n, dv)) / |v|
        return None
    along = _dot(alg, u, u, x[0], None, d[0])
    assert along is not None
    return alg.divide(alg.sub(d[0], alg.scale(alg.b.like(u, u.type, u), along, u), u),
                      alg.b.op("length", x[0], like=u), u)


@_rule("reflect")
def _reflect(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    i, n = x  # i - 2 dot(n, i) n
    b = alg.b
    twice = b.op("mul", b.const(FLOAT, 2.0), b.op("dot", n, i, like=u), like=u)
    d_twice = alg.scale(_dot(alg, u, n, i, d[1], d[0]), b.const(FLOAT, 2.0), u)
    return alg.sub(d[0], alg.add(alg.scale(n, d_twice, u) if d_twice is not None else None,
                                 alg.scale(d[1], twice, u), u), u)


@_rule("refract")
def _refract(alg: Algebra, u: Node, x: tuple[Node, ...], d: tuple[Tangent, ...]) -> Tangent:
    i, n, eta = x
    di, dn, deta = d
    b = alg.b
    one = b.const(FLOAT, 1.0)
    cos_i = b.op("dot", n, i, like=u)
    d_cos = _dot(alg, u, n, i, dn, di)
    sin2 = b.op("sub", one, b.op("mul", cos_i, cos_i, like=u), like=u)
    eta2 = b.op("mul", eta, eta, like=u)
    k = b.op("sub", one, b.op("mul", eta2, sin2, like=u), like=u)
    root = b.op("sqrt", b.op("max", k, b.zero(FLOAT), like=u), like=u)
    # dk = -2 eta deta sin2 + 2 eta^2 cos dcos
    dk = alg.add(alg.scale(deta, b.op("mul", b.const(FLOAT, -2.0), b.op("mul", eta, sin2, like=u), like=u), u),
                 alg.scale(d_cos, b.op("mul", b.const(FLOAT, 2.0), b.op("mul", eta2, cos_i, like=u), like=u), u), u)
    # d(eta cos + sqrt k) = deta cos + eta dcos + dk / (2 sqrt k)
    d_bend = alg.add(alg.add(alg.scale(deta, cos_i, u), alg.scale(d_cos, eta, u), u),
                     alg.divide(dk, b.op("mul", b.const(FLOAT, 2.0), root, like=u), u), u)
    bend = b.op("add", b.op("mul", eta, cos_i, like=u), root, like=u)
    tangent = alg.sub(alg.add(alg.scale(deta, i, u), alg.scale(di, eta, u), u),
                      alg.add(alg.scale(n, d_bend, u) if d_bend is not None else None, alg.scale(dn, bend, u), u), u)
    if tangent is None:
        return None
    return b.op("select", b.op("lt", k, b.zero(FLOAT), like=u), b.zero(u.type), tangent, like=u)
