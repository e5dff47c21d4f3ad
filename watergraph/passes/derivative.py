"""Forward-mode differentiation of the IR: exact derivatives of any graph, built as more graph.

Design: *tangent propagation* (forward mode, the dual numbers' second half kept as nodes). Each
node gets one tangent per seed direction ("column"): the derivative of its value along that
direction, built from the per-op rules of :mod:`.derivative_rules` (the conventions at kinks and
jumps are the one table there). The primal values are the original nodes, reused where nothing
below them changed, so the derivative shares its value's computation and the compile's CSE, fold
and DCE make the result tight (tangents that fold to zero are dropped as they are made).

What a derivative returns. The IR has no tuples, so a derived function returns one typed value:

* :func:`derive` (``wg.derivative``): the value and every partial, packed as columns:
  a float ``f`` of parameters with ``k <= 3`` components in all gives ``vec(k+1)``
  ``(f, df/dw1, ..., df/dwk)``; a ``vecC`` ``f`` with ``k + 1 = C`` gives ``matC`` whose column 0
  is ``f`` and column ``j`` is ``df/dwj`` (a vec3 displacement of a vec2 rest point: the value and
  its two Jacobian columns). These are the shapes water asks for (a height's gradient, a
  displacement's Jacobian) and they need no new type; other shapes are refused, naming the way
  that always works:
* :func:`directional` (``wg.derivative(..., directional=True)``): the Jacobian-vector product.
  The function takes, after its own parameters, one direction ``d_<name>`` per differentiated
  parameter (same type) and returns ``f``'s own type: the derivative along that direction. Any
  shape fits; a column of the Jacobian is the call with a unit direction, which folds.
* :func:`gradient` (``wg.gradient``): inside a graph, the partials of a float value with respect to
  a float or vecN value it was computed from, as that value's type; :func:`partials`
  (``wg.partials``) the Jacobian's columns of a float or vecN value, each of its type, as a
  Python tuple. Both build in the caller's graph, so DCE drops what is not read (the packed
  form keeps the value column, and reading a matrix's column is a product with a unit vector):
  the derived normals in ``nodes/slopes.py`` use these.

Calls, by the cheapest of three routes (the derivative is linear in the direction, so all three
agree): with one column, the callee's directional derivative, made once per set of parameters that
carry a tangent (memoised) and called with the column's direction; with more columns than the
arguments have components (a scalar argument, two columns: ``sin_cos_turns(phase)`` under a vec2
gradient), the callee's partial by each component (memoised, one call each) and each column their
combination; otherwise the body's tangents are built at the call, its value once for all the
columns (a derived callee would compute it once per column). A function given its derivative by
hand (:func:`register_tangent`, ``wg.tangent_of``) is called through that instead of its body's on
every route. Loops: the tangents are more carried
state (one per float state and column) in a rebuilt loop, updated by the body's tangent rules.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Sequence

from ..errors import DerivativeError
from ..ir import Function, LoopBody, Node
from ..types import FLOAT, INT, Type, float_vector
from .derivative_rules import NOT_DIFFERENTIABLE, RULES, Algebra, Builder, Tangent, is_zero

_STRUCTURE = {"loop": "_loop", "loop_out": "_loop_out", "call": "_call"}
"""The ops with their own handler in :class:`_Deriver`; every other op goes through its rule."""
_LEAVES = frozenset({"const", "uniform", "texture", "builtin", "varying", "param", "loop_index", "loop_state"})


class _Shared:
    """What the derivers of one request share: the fresh loop ids and the differentiated callees."""

    def __init__(self, new_loop_id: Callable[[], int]) -> None:
        self.new_loop_id = new_loop_id
        self.directional: dict[tuple[int, tuple[bool, ...]], Function] = {}
        self.partials: dict[tuple[int, tuple[int, int]], Function] = {}


def _describe(node: Node) -> str:
    label = f" '{node.label}'" if node.label else ""
    where = f" at {node.loc}" if node.loc is not None else ""
    return f"{node.op}{label}{where}"


class _Deriver:
    """Tangents of ``columns`` seed directions for every node below some roots."""

    def __init__(self, columns: int, shared: _Shared) -> None:
        self.columns = columns
        self.shared = shared
        self.builder = Builder()
        self.alg = Algebra(self.builder)
        self.tangents: dict[int, tuple[Tangent, ...]] = {}
        self.primal: dict[int, Node] = {}
        self.via: dict[int, Node] = {}  # a node with a tangent -> the operand that brought it (for errors)
        self.loops: dict[int, tuple[Node, dict[tuple[int, int], int]]] = {}
        self.none: tuple[Tangent, ...] = (None,) * columns

    def seed(self, node: Node, primal: Node, tangents: tuple[Tangent, ...]) -> None:
        self.primal[id(node)] = primal
        self.tangents[id(node)] = tangents

    def tangent(self, node: Node) -> tuple[Tangent, ...]:
        self.run(node)
        return self.tangents[id(node)]

    def value(self, node: Node) -> Node:
        self.run(node)
        return self.primal[id(node)]

    def run(self, root: Node) -> None:
        """Visit ``root`` and what it depends on, operands first (iterative: no recursion limit)."""
        if id(root) in self.tangents:
            return
        stack = [(root, iter(root.args))]
        while stack:
            node, operands = stack[-1]
            for operand in operands:
                if id(operand) not in self.tangents:
                    stack.append((operand, iter(operand.args)))
                    break
            else:
                stack.pop()
                if id(node) not in self.tangents:
                    self._visit(node)

    def _visit(self, node: Node) -> None:
        if node.op in _LEAVES:  # a leaf not seeded: constant along every direction
            self.seed(node, node, self.none)
        else:
            getattr(self, _STRUCTURE.get(node.op, "_op"))(node)

    def _rebuilt(self, node: Node, args: tuple[Node, ...], attrs: tuple = ()) -> Node:
        if all(a is b for a, b in zip(args, node.args, strict=True)) and not attrs:
            return node
        return Node(node.op, args, attrs or node.attrs, node.type, node.label, node.loc)

    def _op(self, node: Node) -> None:
        args = tuple(self.primal[id(a)] for a in node.args)
        primal = self._rebuilt(node, args)
        arg_tangents = [self.tangents[id(a)] for a in node.args]
        carrier = next((a for a, ts in zip(node.args, arg_tangents, strict=True)
                        if any(t is not None for t in ts)), None)
        if carrier is None:
            self.seed(node, primal, self.none)
            return
        self.via[id(node)] = carrier
        if node.op == "stage_pin":  # a stage placement: the tangent is placed with the value
            self.seed(node, primal, arg_tangents[0])
            return
        rule = RULES.get(node.op)
        if node.op in NOT_DIFFERENTIABLE or rule is None:
            raise self._refusal(node)
        tangents = tuple(rule(self.alg, primal, args, tuple(ts[j] for ts in arg_tangents))
                         for j in range(self.columns))
        self.seed(node, primal, tuple(None if is_zero(t) else t for t in tangents))

    def _refusal(self, node: Node) -> DerivativeError:
        path = [node]
        while id(path[-1]) in self.via:
            path.append(self.via[id(path[-1])])
        chain = " -> ".join(_describe(n) for n in reversed(path))
        if node.op in ("sample", "sample_level", "load"):
            what, expected = ("a texture read has no derivative here",
                              "a coordinate that does not depend on the differentiated parameters")
        else:
            what, expected = (f"'{node.op}' has no derivative", "only float operations on the differentiated path")
        return DerivativeError(what, op=node.op, label=node.label, location=node.loc, expected=expected,
                               found=f"the path from the parameter: {chain}",
                               hint="differentiate a function that stops before it, or pass the value in "
                                    "as a parameter not in wrt=")

    # --- calls --------------------------------------------------------------------------------

    def _call(self, node: Node) -> None:
        function = node.function
        args = tuple(self.primal[id(a)] for a in node.args)
        primal = self._rebuilt(node, args)
        arg_tangents = [self.tangents[id(a)] for a in node.args]
        mask = tuple(any(t is not None for t in ts) for ts in arg_tangents)
        if not any(mask) or not function.return_type.is_float_based:
            self.seed(node, primal, self.none)
            return
        self.via[id(node)] = node.args[mask.index(True)]
        inputs = [(i, c) for i, m in enumerate(mask) if m for c in range(node.args[i].type.size)]
        if len(inputs) < self.columns:
            tangents = self._call_by_partials(node, primal, args, arg_tangents, inputs)
        elif self.columns > 1 and node.function not in TANGENTS:
            tangents = self._call_through_body(node, args, arg_tangents)
        else:
            tangents = self._call_by_directions(node, args, arg_tangents, mask)
        self.seed(node, primal, tuple(tangents))

    def _call_through_body(self, node: Node, args: tuple[Node, ...],
                           arg_tangents: list[tuple[Tangent, ...]]) -> list[Tangent]:
        """Several columns and as many argument components: the body's tangents at this call, built
        here (its value once for all the columns, where a derived callee would compute it per
        column); the body's value nodes are a copy the CSE after inlining merges with the call's."""
        function = node.function
        inner = _Deriver(self.columns, self.shared)
        inner.builder, inner.alg = self.builder, self.alg
        for param, arg, tangents in zip(function.params, args, arg_tangents, strict=True):
            inner.seed(param, arg, tangents)
        return list(inner.tangent(function.result))

    def _call_by_directions(self, node: Node, args: tuple[Node, ...], arg_tangents: list[tuple[Tangent, ...]],
                            mask: tuple[bool, ...]) -> list[Tangent]:
        """One call of the callee's directional derivative per column."""
        function = node.function
        callee = directional_of(function, mask, self.shared)
        tangents: list[Tangent] = []
        for j in range(self.columns):
            column = [ts[j] for ts, m in zip(arg_tangents, mask, strict=True) if m]
            if all(t is None for t in column):
                tangents.append(None)
                continue
            directions = [self.alg.materialise(t, a.type) for t, a in
                          zip(column, [a for a, m in zip(args, mask, strict=True) if m], strict=True)]
            tangents.append(Node("call", (*args, *directions), (callee,), function.return_type, None, node.loc))
        return tangents

    def _call_by_partials(self, node: Node, primal: Node, args: tuple[Node, ...],
                          arg_tangents: list[tuple[Tangent, ...]], inputs: list[tuple[int, int]]) -> list[Tangent]:
        """Fewer argument components than columns (a scalar argument, two columns): one call per
        component of the callee's partial, and each column a combination of them (the derivative is
        linear in the direction), instead of one call per column."""
        calls = [Node("call", args, (partial_of(node.function, i, c, self.shared),), node.type, None, node.loc)
                 for i, c in inputs]
        tangents: list[Tangent] = []
        for j in range(self.columns):
            total: Tangent = None
            for call, (i, c) in zip(calls, inputs, strict=True):
                direction = arg_tangents[i][j]
                if direction is not None and direction.type.kind == "vector":
                    direction = self.builder.op("swizzle", direction, attrs=((c,),), like=node)
                if not is_zero(direction):
                    assert direction is not None
                    total = self.alg.add(total, self.alg.scale(call, direction, primal), primal)
            tangents.append(total)
        return tangents

    # --- loops --------------------------------------------------------------------------------

    def _loop(self, node: Node) -> None:
        body = node.loop_body
        count = node.attrs[0]
        inits = [self.value(a) for a in node.args]
        init_tangents = [self.tangents[id(a)] for a in node.args]
        loop_id = self.shared.new_loop_id()
        index = Node("loop_index", (), (loop_id,), INT, body.index.label, body.index.loc)
        self.seed(body.index, index, self.none)
        states = [Node("loop_state", (), (loop_id, k), s.type, s.label, s.loc) for k, s in enumerate(body.states)]
        slots: dict[tuple[int, int], int] = {}  # (state, column) -> the tangent's state index
        tangent_states: list[Node] = []
        labels = list(body.state_labels)
        for k, state in enumerate(body.states):
            columns: list[Tangent] = []
            for j in range(self.columns):
                if not state.type.is_float_based:
                    columns.append(None)
                    continue
                slots[(k, j)] = len(states) + len(tangent_states)
                label = f"d_{body.state_labels[k]}" + (f"_{j}" if self.columns > 1 else "")
                tangent_states.append(Node("loop_state", (), (loop_id, slots[(k, j)]), state.type, label, state.loc))
                labels.append(label)
                columns.append(tangent_states[-1])
            self.seed(state, states[k], tuple(columns))
        next_values = [self.value(n) for n in body.next_states]
        next_tangents = [self.tangents[id(n)] for n in body.next_states]
        stop = self.value(body.stop) if body.stop is not None else None
        tangent_inits, tangent_nexts = [], []
        for (k, j), _slot in slots.items():
            tangent_inits.append(self.alg.materialise(init_tangents[k][j], body.states[k].type))
            tangent_nexts.append(self.alg.materialise(next_tangents[k][j], body.states[k].type))
        new_body = LoopBody(loop_id, index, (*states, *tangent_states), (*next_values, *tangent_nexts), stop,
                            tuple(labels))
        loop = Node("loop", (*inits, *tangent_inits), (count, new_body), node.type, node.label, node.loc)
        self.loops[id(node)] = (loop, slots)
        self.seed(node, loop, self.none)
        carrier = next((a for a, ts in zip(node.args, init_tangents, strict=True) if any(t is not None for t in ts)),
                       None)
        if carrier is not None:
            self.via[id(node)] = carrier

    def _loop_out(self, node: Node) -> None:
        (source,) = node.args
        loop, slots = self.loops[id(source)]
        k = node.attrs[0]
        primal = Node("loop_out", (loop,), (k,), node.type, node.label, node.loc)
        tangents = tuple(
            Node("loop_out", (loop,), (slots[(k, j)],), node.type, None, node.loc) if (k, j) in slots else None
            for j in range(self.columns))
        self.seed(node, primal, tangents)
        self.via[id(node)] = source


TANGENTS: weakref.WeakKeyDictionary[Function, Function] = weakref.WeakKeyDictionary()
"""Directional derivatives given by hand (:func:`register_tangent`), used in place of the body's."""


def register_tangent(function: Function, tangent: Function) -> None:
    """Use ``tangent`` as ``function``'s directional derivative: its parameters are ``function``'s,
    then a direction for each float, vecN or matN parameter (same types, in order), and it returns
    ``function``'s type. For a function that approximates one with a known derivative (a polynomial
    sine whose derivative is the cosine it computes anyway), where the body's own derivative would
    be a second polynomial."""
    floats = [p.type for p in function.params if p.type.is_float_based]
    expected = [*function.param_types, *floats]
    if list(tangent.param_types) != expected or tangent.return_type != function.return_type:
        raise DerivativeError(f"'{tangent.name}' cannot be the derivative of '{function.name}'", location=tangent.loc,
                              expected=f"({', '.join(map(str, expected))}) -> {function.return_type}",
                              found=f"({', '.join(map(str, tangent.param_types))}) -> {tangent.return_type}")
    TANGENTS[function] = tangent


def _body_tangent(deriver: _Deriver, function: Function, params: list[Node], seeds: list[Tangent]) -> Node:
    """The tangent of ``function``'s result, its parameters seeded (and replaced by ``params``)."""
    custom = TANGENTS.get(function)
    if custom is not None:
        directions = [deriver.alg.materialise(seed, p.type) for p, seed in zip(params, seeds, strict=True)
                      if p.type.is_float_based]
        return Node("call", (*params, *directions), (custom,), function.return_type, None, function.result.loc)
    for old, new, seed in zip(function.params, params, seeds, strict=True):
        deriver.seed(old, new, (seed,))
    return deriver.alg.materialise(deriver.tangent(function.result)[0], function.return_type)


def _copied_params(function: Function) -> list[Node]:
    return [Node("param", (), (i, name), p.type, name, p.loc)
            for i, (p, name) in enumerate(zip(function.params, function.param_names, strict=True))]


def directional_of(function: Function, mask: Sequence[bool], shared: _Shared) -> Function:
    """``function``'s directional derivative along the parameters ``mask`` marks (memoised)."""
    key = (id(function), tuple(mask))
    found = shared.directional.get(key)
    if found is not None:
        return found
    deriver = _Deriver(1, shared)
    params = _copied_params(function)
    names = list(function.param_names)
    directions: list[Node] = []
    seeds: list[Tangent] = []
    for old, name, marked in zip(function.params, function.param_names, mask, strict=True):
        direction = None
        if marked:
            direction = Node("param", (), (len(params) + len(directions), f"d_{name}"), old.type, f"d_{name}", old.loc)
            directions.append(direction)
            names.append(f"d_{name}")
        seeds.append(direction)
    tangent = _body_tangent(deriver, function, params, seeds)
    marked_names = [n for n, m in zip(function.param_names, mask, strict=True) if m]
    result = Function(f"{function.name}_d_{'_'.join(marked_names)}", (*params, *directions), tuple(names), tangent,
                      function.loc, f"The derivative of {function.name} along d_{', d_'.join(marked_names)}.")
    shared.directional[key] = result
    return result


def partial_of(function: Function, index: int, component: int, shared: _Shared) -> Function:
    """``function``'s partial derivative by component ``component`` of parameter ``index`` (memoised):
    its own parameters, its own type."""
    key = (id(function), (index, component))
    found = shared.partials.get(key)
    if found is not None:
        return found
    deriver = _Deriver(1, shared)
    params = _copied_params(function)
    seeds = [_unit_columns(deriver.builder, old.type)[component] if i == index else None
             for i, old in enumerate(function.params)]
    partial = _body_tangent(deriver, function, params, seeds)
    name = function.param_names[index] + ("" if function.params[index].type.size == 1 else "xyzw"[component])
    result = Function(f"{function.name}_d_{name}", tuple(params), function.param_names, partial, function.loc,
                      f"The partial derivative of {function.name} by {name}.")
    shared.partials[key] = result
    return result


def _wrt_params(function: Function, wrt: Sequence[str], location: object) -> list[int]:
    indices = []
    for name in wrt:
        if name not in function.param_names:
            raise DerivativeError(f"function '{function.name}' has no parameter '{name}'", location=function.loc,
                                  expected=", ".join(function.param_names), found=name)
        index = function.param_names.index(name)
        param = function.params[index]
        if param.type.kind not in ("scalar", "vector") or param.type.scalar != "float":
            raise DerivativeError(f"parameter '{name}' of function '{function.name}' is not differentiable",
                                  label=name, location=function.loc, expected="a float or vecN parameter",
                                  found=str(param.type))
        if index in indices:
            raise DerivativeError(f"parameter '{name}' named twice in wrt=", location=function.loc,
                                  expected="each parameter once", found=", ".join(wrt))
        indices.append(index)
    if not indices:
        raise DerivativeError(f"no parameter to differentiate function '{function.name}' by", location=function.loc,
                              expected="wrt= naming one or more float or vecN parameters", found="wrt=()")
    return indices


def directional(function: Function, wrt: Sequence[str], new_loop_id: Callable[[], int]) -> Function:
    """The directional derivative of ``function`` (see the module docstring): its parameters, then
    ``d_<name>`` for each name of ``wrt``; returns ``function``'s type."""
    indices = _wrt_params(function, wrt, None)
    mask = [i in indices for i in range(len(function.params))]
    return directional_of(function, mask, _Shared(new_loop_id))


def _unit_columns(builder: Builder, type_: Type) -> list[Node]:
    if type_ == FLOAT:
        return [builder.const(FLOAT, 1.0)]
    return [builder.op_const(type_, tuple(1.0 if r == c else 0.0 for r in range(type_.size)))
            for c in range(type_.size)]


def derive(function: Function, wrt: Sequence[str], new_loop_id: Callable[[], int]) -> Function:
    """``function``'s value and its partials with respect to ``wrt``, packed as columns (see the
    module docstring for the packing rule); refused, naming :func:`directional`, where it does not fit."""
    indices = _wrt_params(function, wrt, None)
    columns = sum(function.params[i].type.size for i in indices)
    result_type = function.return_type
    fits = (result_type == FLOAT and columns <= 3) or (
        result_type.kind == "vector" and result_type.scalar == "float" and columns + 1 == result_type.size)
    if not fits:
        raise DerivativeError(
            f"the partials of function '{function.name}' do not pack into one watergraph type",
            location=function.loc,
            expected="a float of at most 3 parameter components (vec(k+1)), or a vecC of C - 1 components (matC)",
            found=f"{result_type} of {columns} component(s) ({', '.join(wrt)})",
            hint="wg.derivative(f, wrt=..., directional=True) gives the derivative along a direction, any shape")
    deriver = _Deriver(columns, _Shared(new_loop_id))
    params = _copied_params(function)
    column = 0
    for index, (old, new) in enumerate(zip(function.params, params, strict=True)):
        tangents: list[Tangent] = [None] * columns
        if index in indices:
            for unit in _unit_columns(deriver.builder, old.type):
                tangents[column] = unit
                column += 1
        deriver.seed(old, new, tuple(tangents))
    value = deriver.value(function.result)
    parts = [value, *(deriver.alg.materialise(t, result_type) for t in deriver.tangent(function.result))]
    if result_type == FLOAT:
        packed = Node("construct", tuple(parts), (float_vector(len(parts)).name,), float_vector(len(parts)), None,
                      function.result.loc)
    else:
        packed = deriver.builder.op("matrix", *parts, attrs=(result_type.size,), like=function.result)
    return Function(f"{function.name}_derivative_{'_'.join(wrt)}", tuple(params), function.param_names, packed,
                    function.loc, f"{function.name} and its partials by {', '.join(wrt)}, as columns.")


def partials(value: Node, wrt: Node, new_loop_id: Callable[[], int]) -> list[Node]:
    """The partials of ``value`` by each component of the float or vecN ``wrt`` it was computed from,
    each of ``value``'s type (nodes of the same trace: what no one reads, DCE drops)."""
    deriver = _Deriver(wrt.type.size, _Shared(new_loop_id))
    units = _unit_columns(deriver.builder, wrt.type)
    deriver.seed(wrt, wrt, tuple(units))  # column c: the unit vector e_c
    return [deriver.alg.materialise(t, value.type) for t in deriver.tangent(value)]


def gradient(value: Node, wrt: Node, new_loop_id: Callable[[], int]) -> Node:
    """The partials of the float ``value`` with respect to the float or vecN ``wrt`` below it, as
    ``wrt``'s type (a node of the same trace)."""
    if value.type != FLOAT:
        raise DerivativeError("a gradient is taken of a float value", op=value.op, label=value.label,
                              location=value.loc, expected="float", found=str(value.type))
    tangents = partials(value, wrt, new_loop_id)
    if len(tangents) == 1:
        return tangents[0]
    return Node("construct", tuple(tangents), (wrt.type.name,), wrt.type, None, value.loc)
