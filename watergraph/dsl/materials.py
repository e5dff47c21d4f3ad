"""Materials: shaders with a vertex and a fragment stage (``@wg.material``), and the stage pins.

A material function takes no arguments and returns a dict naming its stage outputs::

    @wg.material
    def ocean():
        p = wg.vertex_position()
        return {"position": p + offset(p), "normal": n, "color": shade(...)}

``position`` (vec3, required) is the displaced vertex position in **object (model) space**, the
space of ``wg.vertex_position()`` and of three.js's ``material.positionNode``; the renderer maps
it to clip space as ``projection * view * model_matrix * vec4(position, 1)``. ``normal`` (vec3,
optional, object space; default the mesh's ``vertex_normal``) is what ``view_normal`` and three.js's
``normalNode`` are made from. ``color`` (float/vec2/vec3/vec4, required) is padded to RGBA as a
graph's output is. Which values run per vertex is decided by :mod:`watergraph.passes.stages`.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

from .. import types as t
from ..errors import GraphTypeError, SourceLocation, StageError, WatergraphError
from ..ir import STAGE_PIN, Material, Node, display_path, user_location
from .scopes import _check_scope, _counted, _Scope, _tracing, collector_paused
from .values import Value, _literal_like, _make, constant

MATERIAL_OUTPUTS = ("position", "normal", "color")


def _pin(value: Any, stage: str) -> Value:
    if not isinstance(value, Value):
        raise StageError(f"wg.per_{stage} needs a graph value", location=user_location(), expected="a traced value",
                         found=type(value).__name__)
    scope = _check_scope([value], STAGE_PIN)
    node = _counted(Node(STAGE_PIN, (value.node,), (stage,), value.type, None, user_location()))
    return Value(node, scope)


def per_vertex(value: Any) -> Value:
    """Compute ``value`` per vertex (and interpolate it where fragments read it), even if it is uniform."""
    return _pin(value, "vertex")


def per_fragment(value: Any) -> Value:
    """Compute ``value``'s own operation per fragment; its operands still follow the placement rule."""
    return _pin(value, "fragment")


def _output(outputs: dict[str, Any], key: str, expected: t.Type, name: str, loc: SourceLocation) -> Value:
    value = outputs[key]
    if not isinstance(value, Value):
        try:
            value = _literal_like(value, expected)
        except WatergraphError:
            raise GraphTypeError(f"material '{name}' {key} is not a graph value", location=loc,
                                 expected=str(expected), found=type(value).__name__) from None
    if value.type != expected:
        raise GraphTypeError(f"material '{name}' {key} has the wrong type", op=value.node.op, label=value.node.label,
                             location=value.node.loc or loc, expected=f"{expected} (object-space {key})",
                             found=str(value.type))
    return value


def trace_material(fn: Callable[[], Any], name: str | None = None,
                   tolerance: dict[str, float] | None = None) -> Material:
    """Trace a zero-argument function returning ``{"position": ..., "normal": ..., "color": ...}``."""
    material_name = name or fn.__name__
    code = fn.__code__
    loc = SourceLocation(display_path(code.co_filename), code.co_firstlineno)
    if code.co_argcount:
        raise WatergraphError(f"material '{material_name}' takes parameters", location=loc,
                              expected="a function of no arguments", found=f"{code.co_argcount} parameter(s)")
    scope = _Scope("graph", None, material_name)
    start = _tracing.count
    _tracing.scopes.append(scope)
    try:
        with collector_paused():
            outputs = fn()
        if not isinstance(outputs, dict):
            raise WatergraphError(f"material '{material_name}' did not return its stage outputs", location=loc,
                                  expected='a dict {"position": vec3, "color": ..., "normal": vec3 (optional)}',
                                  found=type(outputs).__name__)
        unknown = sorted(set(outputs) - set(MATERIAL_OUTPUTS))
        missing = [k for k in ("position", "color") if k not in outputs]
        if unknown or missing:
            raise WatergraphError(f"material '{material_name}' names the wrong outputs", location=loc,
                                  expected="position and color, optionally normal",
                                  found=("missing " + ", ".join(missing) if missing else "")
                                  + ("; " if missing and unknown else "")
                                  + ("unknown " + ", ".join(map(repr, unknown)) if unknown else ""))
        position = _output(outputs, "position", t.VEC3, material_name, loc)
        normal = _output(outputs, "normal", t.VEC3, material_name, loc) if outputs.get("normal") is not None \
            else None
        color = _padded_color(outputs["color"], material_name, loc)
    finally:
        _tracing.scopes.pop()
    return Material(material_name, position.node, normal.node if normal is not None else None, color.node,
                    inspect.getdoc(fn), loc, _tracing.count - start, dict(tolerance or {}))


def _padded_color(value: Any, name: str, loc: SourceLocation) -> Value:
    if not isinstance(value, Value):
        raise GraphTypeError(f"material '{name}' color is not a graph value", location=loc,
                             expected="float, vec2, vec3 or vec4", found=type(value).__name__)
    out = value.type
    if out == t.FLOAT:
        return _make("construct", [value, value, value, constant(1.0)], ("vec4",))
    if out == t.VEC2:
        return _make("construct", [value, constant(0.0), constant(1.0)], ("vec4",))
    if out == t.VEC3:
        return _make("construct", [value, constant(1.0)], ("vec4",))
    if out == t.VEC4:
        return value
    raise GraphTypeError(f"material '{name}' color has the wrong type", op=value.node.op, label=value.node.label,
                         location=value.node.loc, expected="float, vec2, vec3 or vec4 (padded to RGBA)",
                         found=str(out))


def material(fn: Callable[[], Any] | None = None, *, name: str | None = None,
             tolerance: dict[str, float] | None = None) -> Any:
    """Decorate a zero-argument function to trace it into a :class:`~watergraph.ir.Material` right away."""
    if fn is None:
        return lambda f: trace_material(f, name, tolerance)
    return trace_material(fn, name, tolerance)


__all__ = ["MATERIAL_OUTPUTS", "material", "per_fragment", "per_vertex", "trace_material"]
