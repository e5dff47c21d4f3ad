"""Graphs: tracing a zero-argument Python function into a :class:`~watergraph.ir.Graph`."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

from .. import types as t
from ..errors import GraphTypeError, SourceLocation, WatergraphError
from ..ir import Graph, display_path
from .scopes import _Scope, _tracing, collector_paused
from .values import Value, _make, constant

# --- graphs ---------------------------------------------------------------------------------------


def trace_graph(
    fn: Callable[[], Any], name: str | None = None, tolerance: dict[str, float] | None = None
) -> Graph:
    """Run a zero-argument Python function with tracing on; its return value is the output colour."""
    graph_name = name or fn.__name__
    code = fn.__code__
    loc = SourceLocation(display_path(code.co_filename), code.co_firstlineno)
    if code.co_argcount:
        raise WatergraphError(f"graph '{graph_name}' takes parameters", location=loc,
                              expected="a function of no arguments (inputs come from wg.uniform/texture/builtins)",
                              found=f"{code.co_argcount} parameter(s)")
    scope = _Scope("graph", None, graph_name)
    start = _tracing.count
    _tracing.scopes.append(scope)
    try:
        with collector_paused():
            result = fn()
    finally:
        _tracing.scopes.pop()
    if not isinstance(result, Value):
        raise WatergraphError(f"graph '{graph_name}' did not return a graph value", location=loc,
                              expected="a float, vec2, vec3 or vec4 value", found=type(result).__name__)
    out = result.type
    if out not in (t.FLOAT, t.VEC2, t.VEC3, t.VEC4):
        raise GraphTypeError(f"graph '{graph_name}' returns a {out}", op=result.node.op, label=result.node.label,
                             location=result.node.loc, expected="float, vec2, vec3 or vec4 (padded to RGBA)",
                             found=str(out))
    _tracing.scopes.append(scope)
    try:
        if out == t.FLOAT:
            result = _make("construct", [result, result, result, constant(1.0)], ("vec4",))
        elif out == t.VEC2:
            result = _make("construct", [result, constant(0.0), constant(1.0)], ("vec4",))
        elif out == t.VEC3:
            result = _make("construct", [result, constant(1.0)], ("vec4",))
    finally:
        _tracing.scopes.pop()
    return Graph(graph_name, result.node, inspect.getdoc(fn), loc, _tracing.count - start, dict(tolerance or {}))


def graph(fn: Callable[[], Any] | None = None, *, name: str | None = None,
          tolerance: dict[str, float] | None = None) -> Any:
    """Decorate a zero-argument function to trace it into a :class:`~watergraph.ir.Graph` right away."""
    if fn is None:
        return lambda f: trace_graph(f, name, tolerance)
    return trace_graph(fn, name, tolerance)
