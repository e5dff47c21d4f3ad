"""Inlining small ``@wg.function`` s, so that CSE and folding work across function boundaries.

A call hides its arguments from the caller's common-subexpression elimination: the same point
projected in two functions is computed twice, which a GPU compiler may or may not undo. This pass
replaces calls by a copy of the callee's body (parameters bound to the call's arguments); the CSE
that runs next merges what the copies share with each other and with the caller.

The cost rule (:func:`should_inline`), applied to every function, callees first:

* the **cost** of a function is the number of operations in its body once its own callees are
  inlined: every node except parameters, constants, uniforms, textures and builtins (a call that
  stays a call counts one);
* a function with exactly **one call site** in the whole program is inlined: its body exists once
  either way, so inlining adds no code, and what it computes meets its caller's values in CSE;
* a function called from several sites is inlined when its cost is at most
  :data:`MAX_INLINE_COST` (a call, its parameter passing and, in TSL, its layout object cost
  about as much as that many operations) and its body holds **no loop**: a loop's parameters and
  identity must stay unique in the program, which one copy keeps and two would not.

Provenance: every node copied out of a body gets an :class:`~watergraph.ir.InlinedLocation` (the
same file and line, plus the function's name and definition line) so emitters can say where
inlined code came from; a copy of a node that was itself inlined keeps its innermost origin. The
copy of the result is labelled (so it is a named temporary, as the call's result was): with the
call's label, else the body's, else ``<function>_out``. Types never change: each copy has its original's
type, and a call is replaced by its callee's result, whose type the typecheck pass already matched.
"""

from __future__ import annotations

from collections.abc import Callable

from ..errors import SourceLocation
from ..ir import Function, Graph, InlinedLocation, LoopBody, Node, nodes_and_functions, topological_order
from .rewrite import PassResult

MAX_INLINE_COST = 12
_LEAVES = frozenset({"param", "const", "uniform", "texture", "builtin"})


def body_cost(function: Function) -> int:
    """Operations in ``function``'s body as it stands (a call counts one)."""
    return sum(1 for node in topological_order([function.result]) if node.op not in _LEAVES)


def has_loop(function: Function) -> bool:
    return any(node.op == "loop" for node in topological_order([function.result]))


def should_inline(cost: int, call_sites: int, loop: bool) -> bool:
    """The cost rule: a single call site always; several only for a small body without a loop."""
    return call_sites == 1 or (not loop and cost <= MAX_INLINE_COST)


def call_sites(graph: Graph) -> dict[int, int]:
    """How many call nodes refer to each function (by identity), in the main body and all bodies."""
    nodes, _, _ = graph.reachable()
    counts: dict[int, int] = {}
    for node in nodes:
        if node.op == "call":
            counts[id(node.function)] = counts.get(id(node.function), 0) + 1
    return counts


class _Inliner:
    def __init__(self, sites: dict[int, int]) -> None:
        self.sites = sites
        self.done: dict[int, Function] = {}  # original function id -> its body with callees inlined
        self.inline: dict[int, bool] = {}
        self.inlined_calls = 0

    def function(self, function: Function) -> Function:
        """``function`` with its own inlinable calls expanded (memoised); decides its fate too."""
        done = self.done.get(id(function))
        if done is not None:
            return done
        result = self.rebuild(function.result, {}, None)
        expanded = function if result is function.result else Function(
            function.name, function.params, function.param_names, result, function.loc, function.doc)
        self.done[id(function)] = expanded
        self.inline[id(function)] = self.decide(expanded, function)
        return expanded

    def decide(self, expanded: Function, original: Function) -> bool:
        """Whether calls of ``original`` (its body now ``expanded``) are inlined: the cost rule."""
        return should_inline(body_cost(expanded), self.sites.get(id(original), 0), has_loop(expanded))

    def rebuild(self, root: Node, bindings: dict[int, Node], origin: Function | None) -> Node:
        """Rebuild ``root`` with inlinable calls expanded. With ``origin`` set, this is a copy of
        that function's body: parameters come from ``bindings`` and every operation is copied with
        an inlined location; without it, nodes are rebuilt only where an operand changed."""
        memo: dict[int, Node] = {}
        for node in topological_order([root]):
            op = node.op
            if op == "param":
                memo[id(node)] = bindings.get(id(node), node)
                continue
            if op in _LEAVES or op in ("loop_index", "loop_state"):
                memo[id(node)] = node
                continue
            args = tuple(memo[id(a)] for a in node.args)
            attrs = node.attrs
            if op == "loop":
                body = node.loop_body
                next_states = tuple(memo[id(n)] for n in body.next_states)
                stop = memo[id(body.stop)] if body.stop is not None else None
                if next_states != body.next_states or stop is not body.stop:
                    attrs = (attrs[0], LoopBody(body.loop_id, body.index, body.states, next_states, stop,
                                                body.state_labels))
            elif op == "call":
                callee = self.function(node.function)
                if self.inline[id(node.function)]:
                    self.inlined_calls += 1
                    memo[id(node)] = self.expand(node, callee, args, origin)
                    continue
                if callee is not node.function:
                    attrs = (callee,)
            changed = attrs is not node.attrs or any(a is not b for a, b in zip(args, node.args, strict=True))
            if origin is None and not changed:
                memo[id(node)] = node
            else:
                memo[id(node)] = Node(op, args, attrs, node.type, node.label, _located(node, origin))
        return memo[id(root)]

    def expand(self, call: Node, callee: Function, args: tuple[Node, ...], origin: Function | None) -> Node:
        bindings = {id(p): a for p, a in zip(callee.params, args, strict=True)}
        result = self.rebuild(callee.result, bindings, callee)
        assert result.type == call.type, "inlining must not change a value's type"
        if result.op in _LEAVES or any(result is a for a in args):
            return result  # the result is an argument or a leaf: shared, so it is not relabelled
        label = call.label or result.label or f"{callee.name}_out"
        loc = result.loc if origin is None else _located(result, origin)
        return Node(result.op, result.args, result.attrs, result.type, label, loc)


def _located(node: Node, origin: Function | None) -> SourceLocation | None:
    """``node``'s location in a copy of ``origin``'s body (the innermost origin wins)."""
    loc = node.loc
    if origin is None or loc is None or isinstance(loc, InlinedLocation):
        return loc
    return InlinedLocation(loc.file, loc.line, loc.column, origin.name, origin.loc)


def inline(graph: Graph) -> PassResult:
    """Inline every call the cost rule selects; reports how many call sites were replaced."""
    sites = call_sites(graph)
    if not sites:
        return PassResult(graph, 0)
    inliner = _Inliner(sites)
    output = inliner.rebuild(graph.output, {}, None)
    traced = graph.traced_node_count
    if traced and inliner.inlined_calls:
        # Copies are new nodes: count them as traced, so dce's "unreachable" figure stays honest.
        traced += len(nodes_and_functions([output])[0]) - len(graph.reachable()[0])
    new_graph = Graph(graph.name, output, graph.doc, graph.loc, traced, graph.tolerance)
    return PassResult(new_graph, inliner.inlined_calls)


class _SelectedInliner(_Inliner):
    def __init__(self, select: Callable[[Function], bool]) -> None:
        super().__init__({})
        self.select = select

    def decide(self, expanded: Function, original: Function) -> bool:
        return self.select(expanded)


def inline_where(roots: list[Node], select: Callable[[Function], bool]) -> list[Node]:
    """``roots`` with every call of a function ``select`` picks inlined (decided on the function's
    body after its own selected callees were inlined into it), the rest rebuilt only where changed."""
    inliner = _SelectedInliner(select)
    return [inliner.rebuild(root, {}, None) for root in roots]
