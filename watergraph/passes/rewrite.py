"""The one graph-rebuilding walk that fold, cse and dce share.

``rewrite`` visits every node operands-first (iteratively: 100k-node chains are fine), rebuilds a
node when an operand changed, then lets the pass replace it. Loop parameters are never replaced
(the loop body refers to them by identity); function bodies are rewritten once each.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ..ir import Function, Graph, LoopBody, Node, topological_order

Visit = Callable[[Node], Node]
_PARAMETERS = frozenset({"loop_index", "loop_state", "param"})


@dataclass
class PassResult:
    """A pass's output graph and how many edits it made (MaterialX-style reporting)."""

    graph: Graph
    changes: int


class Rewriter:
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
        result = self.node(function.result)
        rebuilt = function if result is function.result else Function(
            function.name, function.params, function.param_names, result, function.loc, function.doc
        )
        self.functions[id(function)] = rebuilt
        return rebuilt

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
            attrs = node.attrs
            if op == "loop":
                body = node.loop_body
                next_states = tuple(memo[n] for n in body.next_states)
                stop = memo[body.stop] if body.stop is not None else None
                if next_states != body.next_states or stop is not body.stop:
                    attrs = (attrs[0], LoopBody(body.loop_id, body.index, body.states, next_states, stop,
                                                body.state_labels))
            elif op == "call":
                function = self.function(node.function)
                if function is not node.function:
                    attrs = (function,)
            rebuilt = node
            # tuples compare their items by identity first, and nodes compare by identity only
            if attrs is not node.attrs or args != node.args:
                rebuilt = Node(op, args, attrs, node.type, node.label, node.loc)
            replaced = visit(rebuilt)
            if replaced is not rebuilt:
                self.changes += 1
            memo[node] = replaced
        return memo[root]


def rewrite(graph: Graph, visit: Visit) -> PassResult:
    """Apply ``visit`` bottom-up to every node of ``graph`` (and of the functions it calls)."""
    rewriter = Rewriter(visit)
    output = rewriter.node(graph.output, graph.reachable()[1])
    if output is graph.output:
        # nothing changed (a changed operand or function body rebuilds every user up to the output):
        # the input graph is the result, and the passes after this one keep its walk
        return PassResult(graph, rewriter.changes)
    new_graph = Graph(graph.name, output, graph.doc, graph.loc, graph.traced_node_count, graph.tolerance)
    return PassResult(new_graph, rewriter.changes)
