"""Reusable shader functions (``@wg.function``) and bounded loops (``wg.loop``)."""

from __future__ import annotations

import ast
import inspect
import itertools
import textwrap
from collections.abc import Callable, Sequence
from typing import Any, overload

from .. import types as t
from ..errors import ArityError, FunctionError, GraphTypeError, LoopError, SourceLocation, WatergraphError
from ..ir import Function, LoopBody, Node, display_path, user_location
from ..types import Type
from .constructors import TypeConstructor
from .scopes import _check_scope, _counted, _current_scope, _Scope, _tracing, collector_paused
from .values import Value, _literal_like, _new_node, constant

MAX_LOOP_COUNT = 4096

_tracing_functions: list[ShaderFunction] = []
_loop_ids = itertools.count(1)


# --- functions ------------------------------------------------------------------------------------


class ShaderFunction:
    """A ``@watergraph.function``: traced once from its annotations, emitted once per target."""

    def __init__(self, fn: Callable[..., Any], name: str | None = None) -> None:
        self.fn = fn
        self.name = name or fn.__name__
        self.doc = inspect.getdoc(fn)
        code = fn.__code__
        self.loc = SourceLocation(display_path(code.co_filename), code.co_firstlineno)
        self._traced: Function | None = None
        self.__doc__ = fn.__doc__
        self.__name__ = fn.__name__
        self.__wrapped__ = fn

    def _signature(self) -> tuple[list[str], list[Type], Type]:
        try:
            annotations = inspect.get_annotations(self.fn, eval_str=True)
        except Exception as error:
            raise FunctionError(f"cannot read the annotations of function '{self.name}'", location=self.loc,
                                expected="wg types as annotations", found=f"{type(error).__name__}: {error}") from None
        names = list(inspect.signature(self.fn).parameters)
        param_types = []
        for pname in names:
            if pname not in annotations:
                raise FunctionError(f"parameter '{pname}' of function '{self.name}' has no type annotation",
                                    location=self.loc, expected=f"{pname}: wg.float (or another wg type)",
                                    found="no annotation")
            param_types.append(_annotation_type(annotations[pname], f"parameter '{pname}'", self))
        if "return" not in annotations:
            raise FunctionError(f"function '{self.name}' has no return annotation", location=self.loc,
                                expected="-> wg.vec3 (or another wg type)", found="no annotation")
        return names, param_types, _annotation_type(annotations["return"], "the return annotation", self)

    def traced(self) -> Function:
        """The traced body, traced on first use; recursion is reported, not looped on."""
        if self._traced is not None:
            return self._traced
        if self in _tracing_functions:
            chain = " -> ".join(f.name for f in [*_tracing_functions[_tracing_functions.index(self):], self])
            raise FunctionError(
                f"recursion in function '{self.name}'",
                location=user_location(),
                expected="no function calling itself (shaders cannot recurse)",
                found=chain,
            )
        names, param_types, return_type = self._signature()
        scope = _Scope("function", _current_scope(), self.name)
        params = tuple(
            _counted(Node("param", (), (index, pname), ptype, pname, self.loc))
            for index, (pname, ptype) in enumerate(zip(names, param_types, strict=True))
        )
        _tracing_functions.append(self)
        _tracing.scopes.append(scope)
        try:
            with collector_paused():
                result = self.fn(*(Value(p, scope) for p in params))
        finally:
            _tracing.scopes.pop()
            _tracing_functions.pop()
        if not isinstance(result, Value):
            try:
                result = _literal_like(result, return_type)
            except WatergraphError:
                returns = _return_lines(self.fn)
                lines = ", ".join(str(first) for first, _ in returns)
                raise FunctionError(f"function '{self.name}' returned something that is not a graph value",
                                    location=self._return_location(None), expected=str(return_type),
                                    found=type(result).__name__,
                                    hint=f"one of its returns, at lines {lines}" if len(returns) > 1 else None
                                    ) from None
        if result.type != return_type:
            where = self._return_location(result.node.loc)
            made = result.node.loc if result.node.op != "param" else None  # a parameter: the def line
            raise FunctionError(f"function '{self.name}' returns the wrong type", op=result.node.op,
                                label=result.node.label, location=where, expected=str(return_type),
                                found=str(result.type),
                                hint=f"the value was made at {made}" if made is not None and made != where else None)
        if result.scope is not None and result.scope is not scope:
            raise FunctionError(f"function '{self.name}' returns a value traced outside it",
                                location=self._return_location(result.node.loc),
                                expected="a value computed from its parameters", found=result.node.op)
        self._traced = Function(self.name, params, tuple(names), result.node, self.loc, self.doc)
        return self._traced

    def _return_location(self, made: SourceLocation | None) -> SourceLocation:
        """The ``return`` a wrong result came from: the one whose expression made it (``made``, the
        result node's location), else the only one; with several and no match, where the value was
        made (the ``def`` line for a parameter returned as it is)."""
        returns = _return_lines(self.fn)
        line = made.line if made is not None and made.file == self.loc.file else None
        for first, last in returns:
            if line is not None and first <= line <= last:
                return SourceLocation(self.loc.file, first)
        if len(returns) == 1:
            return SourceLocation(self.loc.file, returns[0][0])
        return made if line is not None and made is not None else self.loc

    def __call__(self, *args: Any) -> Value:
        function = self.traced()
        if len(args) != len(function.params):
            raise ArityError(f"function '{self.name}' called with the wrong number of arguments", op="call",
                             location=user_location(), expected=str(len(function.params)), found=str(len(args)))
        values = []
        for pname, param, arg in zip(function.param_names, function.params, args, strict=True):
            value = _literal_like(arg, param.type)
            if value.type != param.type:
                raise GraphTypeError(
                    f"argument '{pname}' of function '{self.name}' has the wrong type",
                    op="call",
                    label=value.node.label,
                    location=user_location(),
                    expected=str(param.type),
                    found=str(value.type),
                )
            values.append(value)
        scope = _check_scope(values, "call")
        node = _new_node("call", tuple(v.node for v in values), (function,), function.return_type)
        return Value(node, scope)


def _return_lines(fn: Callable[..., Any]) -> list[tuple[int, int]]:
    """(first line, last line) of each ``return`` in ``fn``'s own body (not a nested function's),
    read from its source; empty when the source cannot be read (a function made by ``exec``)."""
    try:
        lines, start = inspect.getsourcelines(fn)
        tree = ast.parse(textwrap.dedent("".join(lines)))
    except (OSError, TypeError, SyntaxError):
        return []
    definition = tree.body[0] if tree.body else None
    if not isinstance(definition, ast.FunctionDef | ast.AsyncFunctionDef):
        return []
    found = []
    pending: list[ast.AST] = list(definition.body)
    while pending:
        statement = pending.pop()
        if isinstance(statement, ast.Return):
            last = statement.end_lineno or statement.lineno
            found.append((statement.lineno + start - 1, last + start - 1))
        elif not isinstance(statement, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda | ast.ClassDef):
            pending.extend(ast.iter_child_nodes(statement))
    return sorted(found)


def _annotation_type(annotation: Any, what: str, fn: ShaderFunction) -> Type:
    if isinstance(annotation, TypeConstructor):
        return annotation.type
    if isinstance(annotation, Type) and annotation.kind not in ("texture", "array"):
        return annotation
    hint = " (a function reads a uniform array directly, as a global input)" if isinstance(annotation, Type) else ""
    raise FunctionError(f"{what} of function '{fn.name}' is not a watergraph value type{hint}", location=fn.loc,
                        expected="wg.bool, wg.int, wg.uint, wg.float, wg.vecN, wg.ivecN, wg.uvecN, wg.mat2/3/4",
                        found=repr(annotation))


@overload
def function(fn: Callable[..., Any]) -> ShaderFunction: ...
@overload
def function(*, name: str | None = None) -> Callable[[Callable[..., Any]], ShaderFunction]: ...
def function(fn: Callable[..., Any] | None = None, *, name: str | None = None) -> Any:
    """Decorate a Python function with wg-typed annotations to make it a reusable shader function."""
    if fn is None:
        return lambda f: ShaderFunction(f, name)
    return ShaderFunction(fn, name)


# --- loops ----------------------------------------------------------------------------------------


def loop(
    count: int,
    init: Any,
    body: Callable[..., Any],
    *,
    until: Callable[..., Any] | None = None,
    name: str = "loop",
    labels: Sequence[str] | None = None,
) -> Any:
    """A bounded loop carrying state, with optional early exit.

    ``body(i, *state)`` returns the next state (same types); ``until(i, *next_state)``, if given,
    returns a bool that ends the loop after that iteration. ``count`` must be a Python int: an
    unbounded loop cannot be expressed. Returns the final state (a tuple, or one value). ``labels``
    names the state values (default: the body's parameter names).
    """
    location = user_location()
    if isinstance(count, Value) or not isinstance(count, int) or isinstance(count, bool):
        raise LoopError("loop bound is not a compile-time constant", op="loop", label=name, location=location,
                        expected=f"a Python int in 1..{MAX_LOOP_COUNT}",
                        found=f"a graph value ({count.type})" if isinstance(count, Value) else repr(count))
    if not 1 <= count <= MAX_LOOP_COUNT:
        raise LoopError("loop bound out of range", op="loop", label=name, location=location,
                        expected=f"1..{MAX_LOOP_COUNT}", found=str(count))
    single = not isinstance(init, tuple | list)
    init_values = [init] if single else list(init)
    if not init_values:
        raise LoopError("a loop needs at least one state value", op="loop", label=name, location=location,
                        expected="init=(value, ...)", found="()")
    initial = []
    for v in init_values:
        if isinstance(v, bool):
            initial.append(constant(v, t.BOOL))
        elif isinstance(v, Value) and v.type.kind == "array":
            raise LoopError("a uniform array cannot be loop state", op="loop", label=name, location=location,
                            expected="a scalar, vector or matrix (read the array by index inside the body)",
                            found=str(v.type))
        elif isinstance(v, Value):
            initial.append(v)
        else:
            initial.append(_literal_like(v, t.FLOAT if not isinstance(v, list | tuple) else t.float_vector(len(v))))
    labels = list(labels) if labels is not None else _state_labels(body, len(initial), name)
    if len(labels) != len(initial):
        raise LoopError("loop labels do not match its state", op="loop", label=name, location=location,
                        expected=f"{len(initial)} labels", found=str(len(labels)))
    outer = _current_scope()
    _check_scope(initial, "loop")
    loop_id = next(_loop_ids)
    scope = _Scope("loop", outer, name)
    index = _counted(Node("loop_index", (), (loop_id,), t.INT, "i", location))
    states = tuple(
        _counted(Node("loop_state", (), (loop_id, k), v.type, labels[k], location)) for k, v in enumerate(initial)
    )
    _tracing.scopes.append(scope)
    try:
        result = body(Value(index, scope), *(Value(s, scope) for s in states))
        next_values = [result] if single and not isinstance(result, tuple | list) else list(result)
        if len(next_values) != len(states):
            raise LoopError("loop body returns the wrong number of state values", op="loop", label=name,
                            location=location, expected=str(len(states)), found=str(len(next_values)))
        next_nodes = []
        for k, (value, state) in enumerate(zip(next_values, states, strict=True)):
            value = _literal_like(value, state.type)
            if value.type != state.type:
                raise LoopError(f"loop state '{labels[k]}' changes type in the body", op="loop", label=name,
                                location=location, expected=str(state.type), found=str(value.type))
            _check_scope([value], "loop")
            next_nodes.append(value)
        stop_node = None
        if until is not None:
            stop = _literal_like(until(Value(index, scope), *next_nodes), t.BOOL)
            if stop.type != t.BOOL:
                raise LoopError("loop until= must return a bool", op="loop", label=name, location=location,
                                expected="bool", found=str(stop.type))
            _check_scope([stop], "loop")
            stop_node = stop.node
    finally:
        _tracing.scopes.pop()
    loop_body = LoopBody(loop_id, index, states, tuple(v.node for v in next_nodes), stop_node, tuple(labels))
    loop_node = _counted(Node("loop", tuple(v.node for v in initial), (count, loop_body), t.LOOP, name, location))
    outputs = tuple(
        Value(_counted(Node("loop_out", (loop_node,), (k,), s.type, labels[k], location)), outer)
        for k, s in enumerate(states)
    )
    return outputs[0] if single else outputs


def _state_labels(body: Callable[..., Any], count: int, name: str) -> list[str]:
    try:
        params = list(inspect.signature(body).parameters)
    except (TypeError, ValueError):
        params = []
    labels = params[1 : 1 + count]
    while len(labels) < count:
        labels.append(f"{name}_state{len(labels)}")
    return labels

