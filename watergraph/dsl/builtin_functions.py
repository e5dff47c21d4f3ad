"""The built-in math functions (``wg.sin``, ``wg.mix``, ``wg.reflect``, ...), one op each.

An elementwise op's function is made from its row of the op table (its :class:`~watergraph.ops.DslFunction`
names the parameters), so adding such an op to :mod:`watergraph.ops` adds ``wg.<name>``; the ones
below are written by hand because they promote their operands by a rule of their own or carry a
docstring users need. :data:`OP_FUNCTIONS` is every op's function by name: the export lists of
``watergraph`` and ``watergraph.dsl`` and the GLSL importer's builtin table read it.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from .. import types as t
from ..ops import OPS, OpSpec
from .values import Value, _elementwise, _literal_like, _make, _promoted, _splat, matmul, mod, pow

# --- written by hand ------------------------------------------------------------------------------

_IN_VALUES = (matmul, mod, pow)  # written beside Value, whose @, % and ** call them


def mix(a: Any, b: Any, factor: Any) -> Value:
    """a*(1-factor) + b*factor; a float factor with vector ends stays a float (all targets allow it)."""
    ends = _promoted([a, b], True, "mix")
    factor_value = _literal_like(factor, t.FLOAT if not isinstance(factor, Value) else factor.type)
    if factor_value.type != t.FLOAT and factor_value.type != ends[0].type:
        ends = _promoted([ends[0], ends[1], factor_value], True, "mix")[:2]
        factor_value = _splat(factor_value, ends[0].type) if factor_value.type == t.FLOAT else factor_value
    return _make("mix", (ends[0], ends[1], factor_value))


def atan2(y: Any, x: Any) -> Value:
    """The angle of (x, y), in (-pi, pi]. Note the order: y first, as GLSL's atan(y, x)."""
    return _elementwise("atan2", y, x)


def refract(incident: Any, normal: Any, eta: Any) -> Value:
    """The refraction of ``incident`` through ``normal`` with index ratio ``eta`` (a float); 0 on total
    internal reflection. Both vectors are unit length, as GLSL's refract expects."""
    i, n = _promoted([incident, normal], False, "refract")
    return _make("refract", (i, n, _literal_like(eta, t.FLOAT)))


def select(condition: Any, if_true: Any, if_false: Any) -> Value:
    """``if_true`` where ``condition`` holds, else ``if_false``; both sides are evaluated."""
    a, b = _promoted([if_true, if_false], True, "select")
    return _make("select", (_literal_like(condition, t.BOOL), a, b))


def transpose(m: Any) -> Value:
    """The transpose of a mat2, mat3 or mat4."""
    return _make("transpose", (m,))


def inverse(m: Any) -> Value:
    """The inverse of a mat2, mat3 or mat4 (NaN components where the matrix is singular)."""
    return _make("inverse", (m,))


def to_float(x: Any) -> Value:
    """int -> float, ivec2 -> vec2, bool -> 0.0/1.0: the one explicit way across the int/float wall."""
    return _make("to_float", (x,))


def to_int(x: Any) -> Value:
    """float -> int, vec2 -> ivec2, truncating toward zero."""
    return _make("to_int", (x,))


def view_from_depth(uv: Any, depth: Any, inverse_projection_matrix: Any) -> Value:
    """The view-space position seen at ``uv`` with window depth ``depth`` (in [0, 1]).

    Each target applies its own clip-space depth convention (GL: NDC z in [-1, 1]; WebGPU: [0, 1]),
    so the same graph reconstructs the same position everywhere from that target's depth buffer.
    """
    return _make(
        "view_from_depth",
        (_literal_like(uv, t.VEC2), _literal_like(depth, t.FLOAT), inverse_projection_matrix),
    )



# --- made from the op table -----------------------------------------------------------------------


def _made(spec: OpSpec) -> Callable[..., Value]:
    """``wg.<spec.name>``: its operands promoted to one type (a float beside a vector splatted where
    the row says ``splat``), then the op. Positional calls take the fast path; keywords and a wrong
    count go through the signature, so they bind or fail as a written function's would."""
    assert spec.dsl is not None and spec.dsl.params
    op, splat, count = spec.name, spec.dsl.splat, len(spec.dsl.params)
    signature = inspect.Signature(
        [inspect.Parameter(p, inspect.Parameter.POSITIONAL_OR_KEYWORD, annotation=Any) for p in spec.dsl.params],
        return_annotation=Value,
    )

    def function(*args: Any, **kwargs: Any) -> Value:
        if kwargs or len(args) != count:
            args = tuple(signature.bind(*args, **kwargs).arguments.values())
        return _elementwise(op, *args, splat=splat)

    function.__name__ = function.__qualname__ = op
    function.__module__ = __name__
    function.__doc__ = f"{spec.doc}.{' A float operand beside vectors is repeated to their size.' if splat else ''}"
    function.__signature__ = signature  # type: ignore[attr-defined]
    function.__annotations__ = {**{p: Any for p in spec.dsl.params}, "return": Value}
    return function


def _op_functions() -> dict[str, Callable[..., Value]]:
    written = globals()
    functions = {}
    for name, spec in OPS.items():
        if spec.dsl is None:
            continue
        if not spec.dsl.params and name not in written:
            raise AssertionError(f"op {name!r}: its row says wg.{name} is written by hand; it is not in {__name__}")
        functions[name] = _made(spec) if spec.dsl.params else written[name]
    return functions


OP_FUNCTIONS: dict[str, Callable[..., Value]] = _op_functions()
"""Every op's DSL function by op name (``"sin"``: ``wg.sin``), in op-table order."""
globals().update(OP_FUNCTIONS)

if TYPE_CHECKING:  # the made functions by name, for a type checker, which cannot run the update above
    # (tests/test_backend_coverage.py checks the names against the op table)
    (abs, sign, floor, ceil, fract, min, max, clamp, saturate, step, smoothstep, sqrt, inversesqrt, exp, exp2, log,
     log2, sin, cos, tan, asin, acos, length, distance, dot, cross, normalize, reflect) = list(OP_FUNCTIONS.values())
