"""Structural common-subexpression elimination by hash-consing.

Two nodes with the same op, the same (already merged) operands, the same attributes and the same
type become one. The first node met keeps its label and source line; a later duplicate lends its
label only if the first had none. Constants compare by their exact bits (``0.0`` and ``-0.0`` stay
apart). Loop parameters are unique by construction and never merge.

A label is lent without writing into the graph the user passed in: a node this pass made takes it
at once, and a node of the input is replaced by a labelled copy after the merge (a rewrite that only
runs when a label was lent to such a node).
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from typing import Any

from ..ir import Graph, Node
from ..types import Type
from .rewrite import PassResult, Rewriter, merge_while_walking, rewrite

_PARAMETERS = frozenset({"loop_index", "loop_state", "param"})


def _attr_key(value: Any) -> Any:
    if isinstance(value, float):
        return ("f", struct.pack("<d", value))
    if isinstance(value, tuple):
        return tuple(_attr_key(v) for v in value)
    if isinstance(value, bool | int | str) or value is None:
        return (type(value).__name__, value)
    return ("id", id(value))  # LoopBody, Function: identity


def _type_key(type_: Any) -> Any:
    """A node's type as CSE compares it: by name (hashing or comparing the Type dataclass runs Python
    code). CSE may run before typecheck (see ``cse_while_walking``), so a hand-built node's type may be
    anything: such a node is its own class, and typecheck names the problem."""
    return type_.name if type_.__class__ is Type else ("unchecked", id(type_))


def _same_apart_from_operands(first: Node, second: Node) -> bool:
    """Whether two nodes of the same operands are one value: op, type (see _type_key) and attributes
    (floats by their bits, see _attr_key)."""
    if first.op != second.op or _type_key(first.type) != _type_key(second.type):
        return False
    a, b = first.attrs, second.attrs
    return a is b or _attr_key(a) == _attr_key(b)


def cse(graph: Graph) -> PassResult:
    """Merge structurally identical nodes; reports how many were merged away."""
    visit, lent = _merger()
    result = rewrite(graph, visit, merges_only=True)
    return _with_labels_lent(graph, result, lent)


def cse_while_walking(graph: Graph) -> PassResult | None:
    """:func:`cse` done in the walk that first finds the graph's nodes (``rewrite.merge_while_walking``),
    for a graph not walked yet; the same merges, survivors and labels. None, with the graph walked,
    if it calls a function: then :func:`cse` runs where it always did, after inlining."""
    visit, lent = _merger()
    result = merge_while_walking(graph, visit)
    return None if result is None else _with_labels_lent(graph, result, lent)


def _with_labels_lent(graph: Graph, result: PassResult, lent: dict[Node, str]) -> PassResult:
    if lent:
        result.graph = _lend_labels(graph, result.graph, lent)
    return result


def _merger() -> tuple[Callable[[Node], Node], dict[Node, str]]:
    """The rewrite's ``visit`` that merges, and what it records: survivor -> the label lent to it."""
    leaves: dict[tuple[Any, ...], Node] = {}
    # Nodes with operands are found by their operand tuple, the one the node already holds (tuples of
    # nodes hash and compare by the nodes' identity, in C), and then compared with the few nodes of
    # the same operands. A key tuple made per node (op, operands, attributes, type) cost a further
    # object per node, kept for the whole pass: on 100k-node graphs those 8 MB of keys were most of
    # what made the pass grow faster than the graph.
    by_operands: dict[tuple[Node, ...], Node | list[Node]] = {}
    lent: dict[Node, str] = {}  # survivor -> the label its first labelled twin lends it

    def merged(existing: Node, node: Node) -> Node:
        if existing.label is None and node.label is not None and existing not in lent:
            lent[existing] = node.label
        return existing

    def visit(node: Node) -> Node:
        op = node.op
        if op in _PARAMETERS:
            return node
        args = node.args
        if not args:
            attrs = node.attrs
            key = (op, _attr_key(attrs) if attrs else (), _type_key(node.type))
            existing = leaves.setdefault(key, node)
            return node if existing is node else merged(existing, node)
        entry = by_operands.setdefault(args, node)  # one hash of the operands, one probe
        if entry is node:
            return node
        if entry.__class__ is Node:
            if _same_apart_from_operands(entry, node):
                return merged(entry, node)
            by_operands[args] = [entry, node]
            return node
        for candidate in entry:  # type: ignore[union-attr]  # mypy does not narrow on ``__class__ is``
            if _same_apart_from_operands(candidate, node):
                return merged(candidate, node)
        entry.append(node)  # type: ignore[union-attr]  # as above
        return node

    return visit, lent


def _lend_labels(original: Graph, merged: Graph, lent: dict[Node, str]) -> Graph:
    """``merged`` with each survivor in ``lent`` labelled. A survivor this pass made is labelled in
    place (nothing else holds it yet); one from ``original``, the user's, gets a labelled copy, and
    its users are rebuilt to read the copy."""
    inputs = {id(node) for node in original.reachable()[0]}
    theirs = {node: label for node, label in lent.items() if id(node) in inputs}
    for node, label in lent.items():
        if node not in theirs:
            node.label = label
    if not theirs:
        return merged

    def relabel(node: Node) -> Node:
        label = theirs.get(node)
        return node if label is None else Node(node.op, node.args, node.attrs, node.type, label, node.loc)

    rewriter = Rewriter(relabel)  # keeps its memo in a dict: the walk below is its own
    output = rewriter.node(merged.output)
    for node, label in theirs.items():
        # a survivor whose operand was relabelled came out rebuilt, a node this rewrite made: label it
        copy = rewriter.memo.get(node)
        if copy is not None and copy is not node and copy.label is None:
            copy.label = label
    return Graph(merged.name, output, merged.doc, merged.loc, merged.traced_node_count, merged.tolerance)
