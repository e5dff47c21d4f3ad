"""Structural common-subexpression elimination by hash-consing.

Two nodes with the same op, the same (already merged) operands, the same attributes and the same
type become one. The first node met keeps its label and source line; a later duplicate lends its
label only if the first had none. Constants compare by their exact bits (``0.0`` and ``-0.0`` stay
apart). Loop parameters are unique by construction and never merge.
"""

from __future__ import annotations

import struct
from typing import Any

from ..ir import Graph, Node
from .rewrite import PassResult, rewrite


def _attr_key(value: Any) -> Any:
    if isinstance(value, float):
        return ("f", struct.pack("<d", value))
    if isinstance(value, tuple):
        return tuple(_attr_key(v) for v in value)
    if isinstance(value, bool | int | str) or value is None:
        return (type(value).__name__, value)
    return ("id", id(value))  # LoopBody, Function: identity


def cse(graph: Graph) -> PassResult:
    """Merge structurally identical nodes; reports how many were merged away."""
    table: dict[tuple[Any, ...], Node] = {}

    def visit(node: Node) -> Node:
        if node.op in ("loop_index", "loop_state", "param"):
            return node
        key = (node.op, tuple(id(a) for a in node.args), _attr_key(node.attrs), node.type)
        existing = table.get(key)
        if existing is None:
            table[key] = node
            return node
        if existing.label is None and node.label is not None:
            existing.label = node.label
        return existing

    return rewrite(graph, visit)
