"""Exact derivatives in the DSL: ``wg.derivative`` (of a function) and ``wg.gradient`` (in a graph).

Both run the forward-mode pass :mod:`watergraph.passes.derivative` on the traced IR; the packing
rule of what a derived function returns is argued there.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from ..errors import DerivativeError
from ..ir import Function, user_location
from ..passes import derivative as forward
from .functions import ShaderFunction, _loop_ids
from .scopes import _check_scope, collector_paused
from .values import Value


def _new_loop_id() -> int:
    return next(_loop_ids)


_pending: list[tuple[ShaderFunction, ShaderFunction]] = []


def _register_pending() -> None:
    """Trace and register the hand-given derivatives (:func:`tangent_of`) before a derivative is taken:
    decorating traces nothing, like ``@wg.function`` itself."""
    while _pending:
        function, tangent = _pending.pop(0)
        forward.register_tangent(function.traced(), tangent.traced())


def tangent_of(function: Any) -> Callable[[ShaderFunction], ShaderFunction]:
    """Decorate a ``@wg.function`` as ``function``'s derivative along a direction, used wherever a
    derivative reaches a call of ``function`` instead of the derivative of its body: it takes
    ``function``'s parameters, then a direction ``d_<name>`` for each float-based one, and returns
    ``function``'s type. For a function approximating one whose derivative it already computes (a
    polynomial sine and cosine), where the derivative of the body would be a second approximation."""
    if not isinstance(function, ShaderFunction):
        raise DerivativeError("wg.tangent_of names a @wg.function", location=user_location(),
                              expected="a function decorated with @wg.function", found=type(function).__name__)

    def register(tangent: ShaderFunction) -> ShaderFunction:
        if not isinstance(tangent, ShaderFunction):
            raise DerivativeError("wg.tangent_of decorates a @wg.function", location=user_location(),
                                  expected="@wg.tangent_of(f) above @wg.function", found=type(tangent).__name__)
        _pending.append((function, tangent))
        return tangent

    return register


class DerivedFunction(ShaderFunction):
    """A ``@wg.function`` made by differentiating another: called, sampled and emitted like one."""

    def __init__(self, source: ShaderFunction, wrt: tuple[str, ...], directional: bool) -> None:
        super().__init__(source.fn, source.name)
        self.source = source
        self.wrt = wrt
        self.directional = directional
        self.name = ""
        self.name = self.traced().name

    def traced(self) -> Function:
        if self._traced is None:
            function = self.source.traced()
            _register_pending()
            make = forward.directional if self.directional else forward.derive
            with collector_paused():  # the pass allocates like tracing does (see collector_paused)
                self._traced = make(function, self.wrt, _new_loop_id)
        return self._traced


def derivative(function: Any, wrt: str | Sequence[str], *, directional: bool = False) -> DerivedFunction:
    """The derivative of a ``@wg.function`` with respect to the parameters named in ``wrt``.

    By default the new function returns the value and the partials packed as columns: a float
    ``f`` gives ``vec(k+1)`` = (f, df/dw1, ...) for k parameter components (a vecN parameter gives
    N columns, one per component), a vecC ``f`` with C - 1 components gives ``matC`` with f in column
    0. ``directional=True``: the new function takes ``d_<name>`` after the parameters (a direction
    per differentiated parameter) and returns the derivative along it, of ``f``'s own type.
    """
    if not isinstance(function, ShaderFunction):
        raise DerivativeError("wg.derivative differentiates a @wg.function", location=user_location(),
                              expected="a function decorated with @wg.function", found=type(function).__name__)
    names = (wrt,) if isinstance(wrt, str) else tuple(wrt)
    return DerivedFunction(function, names, directional)


def _found(x: Any) -> str:
    return str(x.type) if isinstance(x, Value) else type(x).__name__


def _in_graph(what: str, value: Any, wrt: Any, vectors: bool) -> tuple[Any, Any]:
    """Check ``value`` (a float, or with ``vectors`` a float or vecN) and ``wrt`` (a float or vecN)
    of ``wg.<what>``; returns their scope and the hand-given derivatives registered."""
    location = user_location()
    kinds = ("scalar", "vector") if vectors else ("scalar",)
    if not isinstance(value, Value) or value.type.scalar != "float" or value.type.kind not in kinds:
        expected = "a float or vecN graph value" if vectors else "a float"
        raise DerivativeError(f"wg.{what} differentiates {'a float or vecN' if vectors else 'a float'} value",
                              location=location, expected=expected, found=_found(value))
    if not isinstance(wrt, Value) or wrt.type.scalar != "float" or wrt.type.kind not in ("scalar", "vector"):
        raise DerivativeError(f"wg.{what} is taken with respect to a float or vecN value", location=location,
                              expected="a float or vecN graph value", found=_found(wrt))
    scope = _check_scope([value, wrt], what)
    _register_pending()
    return scope, collector_paused()


def partials(value: Any, wrt: Any) -> tuple[Value, ...]:
    """The partial derivatives of ``value`` (a float or vecN) by each component of ``wrt`` (a float or
    vecN value ``value`` was computed from), each of ``value``'s type: the Jacobian's columns. They
    are built in the current graph, so a column nobody reads costs nothing."""
    scope, paused = _in_graph("partials", value, wrt, vectors=True)
    with paused:  # the pass allocates like tracing does (see collector_paused)
        nodes = forward.partials(value.node, wrt.node, _new_loop_id)
    return tuple(Value(node, scope) for node in nodes)


def gradient(value: Any, wrt: Any) -> Value:
    """The partial derivatives of the float ``value`` with respect to ``wrt`` (a float or vecN value
    ``value`` was computed from), as ``wrt``'s type: ``wg.gradient(h, xz)`` is (dh/dx, dh/dz)."""
    scope, paused = _in_graph("gradient", value, wrt, vectors=False)
    with paused:
        node = forward.gradient(value.node, wrt.node, _new_loop_id)
    return Value(node, scope)
