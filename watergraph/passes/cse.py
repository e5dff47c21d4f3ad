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

_PARAMETERS = frozenset({"loop_index", "loop_state", "param"})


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
        op = node.op
        if op in _PARAMETERS:
            return node
        # One flat tuple per node: the op, the operands (nodes hash and compare by identity, in C), the
        # attributes, the type's name (types are identified by their name; hashing the Type dataclass
        # runs Python code).
        attrs = node.attrs
        key = (op, *node.args, _attr_key(attrs) if attrs else (), node.type.name)
        existing = table.get(key)
        if existing is None:
            table[key] = node
            return node
        if existing.label is None and node.label is not None:
            existing.label = node.label
        return existing

    return rewrite(graph, visit, merges_only=True)
