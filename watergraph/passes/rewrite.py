"""The one graph-rebuilding walk that fold, cse and dce share.

``rewrite`` visits every node operands-first (iteratively: 100k-node chains are fine), rebuilds a
node when an operand changed, then lets the pass replace it. Loop parameters are never replaced
(the loop body refers to them by identity); function bodies are rewritten once each.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

from ..ir import WALKS, Function, Graph, LoopBody, Node, new_mark, post_order, topological_order

Visit = Callable[[Node], Node]
_PARAMETERS = frozenset({"loop_index", "loop_state", "param"})


@dataclass
class PassResult:
    """A pass's output graph and how many edits it made (MaterialX-style reporting)."""

    graph: Graph
    changes: int


class Rewriter:
    """The walk, with its memo in a dict: calls of :meth:`node` may come in any order, with walks (or
    other passes) between them, and ``visit`` may walk the graph itself."""

    def __init__(self, visit: Visit) -> None:
        self.visit = visit
        # Keyed by the node itself, not id(node): nodes hash by identity in C and compare by ``is``,
        # so a lookup reads no separately allocated int key (on 100k-node graphs those scattered
        # int objects made every lookup a further cache miss).
        self.memo: dict[Node, Node] = {}
        self.functions: dict[int, Function] = {}
        self.changes = 0

    def function(self, function: Function) -> Function:
        done = self.functions.get(id(function))
        if done is not None:
            return done
        result = self.node(function.result, self.body_order(function))
        rebuilt = function if result is function.result else Function(
            function.name, function.params, function.param_names, result, function.loc, function.doc
        )
        self.functions[id(function)] = rebuilt
        return rebuilt

    def body_order(self, function: Function) -> list[Node] | None:
        """``function``'s body in topological order, if known (None: :meth:`node` walks it)."""
        return None

    def rebuilt(self, node: Node, args: tuple[Node, ...], rewritten: Callable[[Node], Node]) -> Node:
        """``node`` with operands ``args`` (for a loop, its body roots ``rewritten``; for a call, its
        function rewritten): ``node`` itself if nothing changed."""
        attrs = node.attrs
        if node.op == "loop":
            body = node.loop_body
            next_states = tuple(rewritten(n) for n in body.next_states)
            stop = rewritten(body.stop) if body.stop is not None else None
            if next_states != body.next_states or stop is not body.stop:
                attrs = (attrs[0], LoopBody(body.loop_id, body.index, body.states, next_states, stop,
                                            body.state_labels))
        elif node.op == "call":
            function = self.function(node.function)
            if function is not node.function:
                attrs = (function,)
        # tuples compare their items by identity first, and nodes compare by identity only
        if attrs is not node.attrs or args != node.args:
            return Node(node.op, args, attrs, node.type, node.label, node.loc)
        return node

    def node(self, root: Node, order: list[Node] | None = None) -> Node:
        """``root`` rewritten; ``order`` is ``root``'s topological order when the caller has it."""
        memo = self.memo
        visit = self.visit
        for node in topological_order([root]) if order is None else order:
            if node in memo:
                continue
            op = node.op
            if op in _PARAMETERS:
                memo[node] = node
                continue
            args = tuple([memo[a] for a in node.args])
            if op == "loop" or op == "call":
                rebuilt = self.rebuilt(node, args, memo.__getitem__)
            elif args != node.args:
                rebuilt = Node(op, args, node.attrs, node.type, node.label, node.loc)
            else:
                rebuilt = node
            replaced = visit(rebuilt)
            if replaced is not rebuilt:
                self.changes += 1
            memo[node] = replaced
        return memo[root]


class _NotedRewriter(Rewriter):
    """:func:`rewrite`'s walk: the memo is each node's note (``ir.new_mark``), which on 100k-node
    graphs costs a third less than the dict. Notes are void after any walk, so every body's order
    is walked before the first note is written, and ``visit`` must not walk."""

    def __init__(self, visit: Visit, functions: list[Function], mark: int | None = None) -> None:
        super().__init__(visit)
        self.bodies = {id(f): topological_order([f.result]) for f in functions}
        self.mark = new_mark() if mark is None else mark

    def body_order(self, function: Function) -> list[Node] | None:
        return self.bodies[id(function)]

    def clear_notes(self, main: list[Node]) -> None:
        """Drop every note written (the memo): left on the input's nodes, they kept the rewritten graph
        alive as long as the input was kept, and a later compile of the same input filled its
        allocations into the gaps between those scattered survivors (see schedule's notes)."""
        for order in (main, *self.bodies.values()):
            for node in order:
                node._note = None

    def noted(self, node: Node) -> Node:
        assert node._visit == self.mark, "a node's operand is rewritten before it"
        return node._note

    def node(self, root: Node, order: Iterable[Node] | None = None, kept: list[Node] | None = None) -> Node:
        """As :meth:`Rewriter.node`; ``kept`` (for a ``visit`` that only merges) collects the nodes
        ``visit`` kept, in order: then the output's own topological order (see :func:`rewrite`)."""
        assert order is not None, "a walk here would void the notes already written"
        # ``order`` may be a walk still under way (ir.post_order, whose finished mark is this one)
        mark = self.mark
        visit = self.visit
        for node in order:
            if node._visit == mark:
                continue
            op = node.op
            if op in _PARAMETERS:
                node._visit = mark
                node._note = node
                if kept is not None:
                    kept.append(node)
                continue
            args = tuple([a._note for a in node.args])
            if op == "loop" or op == "call":
                rebuilt = self.rebuilt(node, args, self.noted)
            elif args != node.args:
                rebuilt = Node(op, args, node.attrs, node.type, node.label, node.loc)
            else:
                rebuilt = node
            replaced = visit(rebuilt)
            if replaced is not rebuilt:
                self.changes += 1
            elif kept is not None:
                kept.append(rebuilt)
            node._visit = mark
            node._note = replaced
        return root._note


def rewrite(graph: Graph, visit: Visit, visit_walks: bool = False, merges_only: bool = False) -> PassResult:
    """Apply ``visit`` bottom-up to every node of ``graph`` (and of the functions it calls).

    ``visit_walks``: ``visit`` walks the graph (topological_order) itself, so the walk keeps its memo
    in a dict rather than in the nodes' notes, which a walk would void.

    ``merges_only``: ``visit`` returns the node it is given or a node it returned earlier with the
    same operands (CSE). Then, in a graph without calls, the nodes it kept, in the input's order,
    are the output's topological order, and the output graph takes it instead of being walked again
    (on 100k nodes that walk was a twentieth of the passes, and grew faster than they do). Why it is
    that order: an input node's operands come first in the input, so each kept node follows what
    its operands became; and a node merged away adds nothing, since everything under it became
    what is under its earlier twin.
    """
    with WALKS:  # the walks and the notes below must not interleave with another thread's
        return _rewrite(graph, visit, visit_walks, merges_only)


def _rewrite(graph: Graph, visit: Visit, visit_walks: bool, merges_only: bool) -> PassResult:
    _, main, functions = graph.reachable()
    rewriter = Rewriter(visit) if visit_walks else _NotedRewriter(visit, functions)
    # (a function body is rewritten where its first call is met, so a node it shares with the main
    # body would be missing from the main body's kept nodes: with calls, the output is walked)
    kept: list[Node] | None = [] if merges_only and not visit_walks and not functions else None
    try:
        if kept is not None:
            assert isinstance(rewriter, _NotedRewriter)  # kept is only made for a noted rewrite
            output = rewriter.node(graph.output, main, kept)
        else:
            output = rewriter.node(graph.output, main)
    finally:  # a pass that refuses the graph (fold: a constant that is not finite) leaves none either
        if isinstance(rewriter, _NotedRewriter):
            rewriter.clear_notes(main)
    if output is graph.output:
        # nothing changed (a changed operand or function body rebuilds every user up to the output):
        # the input graph is the result, and the passes after this one keep its walk
        return PassResult(graph, rewriter.changes)
    new_graph = Graph(graph.name, output, graph.doc, graph.loc, graph.traced_node_count, graph.tolerance)
    if kept is not None:
        new_graph.adopt_main_order(kept)
    return PassResult(new_graph, rewriter.changes)


def merge_while_walking(graph: Graph, visit: Visit) -> PassResult | None:
    """:func:`rewrite` with ``merges_only``, done in the walk that finds the graph's nodes: each node is
    rewritten as the walk finishes it, while it and its operands are still in the cache. None if the
    graph calls a function (a body is rewritten where its first call is met, and walking it then
    would void the notes already written): the walk is finished without rewriting and kept on
    ``graph`` for the passes that follow, so it is not made twice.

    Why: the traced graph's nodes lie in the heap in the order they were traced, which the walk's
    order (operands first) does not follow; each pass that swept them in the walk's order read the
    heap at random, and on 100k-node graphs that grew faster than the graph. Merging in the walk
    leaves one such sweep: the passes after it read the merged graph, made in the walk's order.
    The walk is :func:`ir.topological_order`'s (``ir.post_order``: same order, same cycle error), and
    the rewrite is :func:`rewrite`'s, fed each node as the walk finishes it.
    """
    if graph._walk is not None:
        return None  # already walked: a second walk here would cost what merging in it saves
    with WALKS:
        return _merge_while_walking(graph, visit)


def _merge_while_walking(graph: Graph, visit: Visit) -> PassResult | None:
    order: list[Node] = []
    calls: list[Node] = []
    walk = new_mark()
    rewriter = _NotedRewriter(visit, [], mark=-walk)  # a finished node's mark: notes count from then
    kept: list[Node] = []
    try:
        output = rewriter.node(graph.output, _until_a_call(post_order([graph.output], walk=walk), order, calls), kept)
    finally:  # as rewrite: no note outlives the pass, refused or not
        rewriter.clear_notes(order)
    graph.adopt_main_order(order, calls=bool(calls))
    if calls:
        return None
    if output is graph.output:
        return PassResult(graph, rewriter.changes)
    merged = Graph(graph.name, output, graph.doc, graph.loc, graph.traced_node_count, graph.tolerance)
    merged.adopt_main_order(kept, calls=False)
    return PassResult(merged, rewriter.changes)


def _until_a_call(walk: Iterator[Node], order: list[Node], calls: list[Node]) -> Iterator[Node]:
    """The nodes of ``walk``, each also added to ``order``, until the first call, which goes to
    ``calls``: then the rest of the walk is added to ``order`` and nothing more is yielded."""
    for node in walk:
        order.append(node)
        if node.op == "call":
            calls.append(node)
            order.extend(walk)
            return
        yield node
