"""Constant folding and a few exact algebraic simplifications.

Folding calls the op table's NumPy semantics (float32), so a folded constant is bit-identical to
what the reference evaluator would compute. Simplifications are only those exact in IEEE float:
``x * 1``, ``x + 0`` (not ``x * 0``: NaN and inf must survive), identity and nested swizzles,
``select`` on a constant condition, double negation of bools.
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import array_components, constant_array
from ..errors import NonFiniteConstantError
from ..ir import Graph, Node
from ..ops import OPS, evaluate_op
from .rewrite import PassResult, rewrite


def _const_value(node: Node) -> tuple | None:
    return node.attrs[0] if node.op == "const" else None


def _is_all(node: Node, value: float) -> bool:
    values = _const_value(node)
    return values is not None and all(v == value and math.copysign(1, v) == math.copysign(1, value) for v in values)


def _constant_result(node: Node, arrays: list[np.ndarray]) -> np.ndarray:
    """``node``'s op of constant operands, by the reference's semantics; refused if not finite:
    normalize(vec3(0)) or exp(100.0). No target can spell the literal, and leaving the op in does not
    help (WGSL evaluates constant expressions when the shader is created and refuses this one; GLSL
    leaves it undefined), so the graph is refused, with its line."""
    result = evaluate_op(node.op, arrays, node.attrs, tuple(a.type for a in node.args))
    if result.dtype.kind == "f" and not np.isfinite(result).all():
        raise NonFiniteConstantError(
            f"'{node.op}' of constant operands is not finite for any pixel", op=node.op, label=node.label,
            location=node.loc, expected="a finite value (every target refuses or leaves undefined a NaN/inf)",
            found=", ".join(str(v) for v in np.asarray(result).reshape(-1)[:4]))
    return result


def _foldable(node: Node) -> bool:
    spec = OPS[node.op]
    return spec.foldable and bool(node.args) and spec.numpy is not None


def fold_node(node: Node) -> Node:
    if _foldable(node) and all(a.op == "const" for a in node.args):
        result = _constant_result(node, [constant_array(a.type, a.attrs[0]) for a in node.args])
        return Node("const", (), (array_components(node.type, result),), node.type, node.label, node.loc)
    op, args = node.op, node.args
    if op == "swizzle":
        (source,) = args
        indices = node.attrs[0]
        if source.op == "swizzle":
            inner = source.attrs[0]
            source, indices = source.args[0], tuple(inner[i] for i in indices)
            if source.type == node.type and indices == tuple(range(source.type.size)):
                return source
            return Node("swizzle", (source,), (indices,), node.type, node.label, node.loc)
        if source.type == node.type and indices == tuple(range(source.type.size)):
            return source
        if source.op == "construct" and len(indices) == 1 and all(a.type.kind == "scalar" for a in source.args):
            return source.args[indices[0]]  # vec3(a, b, c).y is b
    elif op == "select" and args[0].op == "const":
        return args[1] if args[0].attrs[0][0] else args[2]
    elif op == "mul" and node.type.scalar == "float":
        if _is_all(args[1], 1.0) and args[0].type == node.type:
            return args[0]
        if _is_all(args[0], 1.0) and args[1].type == node.type:
            return args[1]
    elif op == "add" and node.type.scalar == "float":
        # x + (-0.0) is exact for every x; x + 0.0 turns -0.0 into +0.0, which is harmless to shade
        # but not exact, so only the -0.0 form would be; accept +0.0 like every GPU compiler does.
        if _is_all(args[1], 0.0) and args[0].type == node.type:
            return args[0]
        if _is_all(args[0], 0.0) and args[1].type == node.type:
            return args[1]
    elif op == "sub" and node.type.scalar == "float" and _is_all(args[1], 0.0):
        return args[0]
    elif op == "div" and node.type.scalar == "float" and _is_all(args[1], 1.0):
        return args[0]
    elif op == "not" and args[0].op == "not":
        return args[0].args[0]
    return node


def fold(graph: Graph) -> PassResult:
    """Fold constants everywhere; reports the number of nodes replaced."""
    return rewrite(graph, fold_node)


def check_constants(graph: Graph) -> None:
    """What :func:`fold` refuses, without folding: an expression of constants only that is not finite,
    anywhere in the graph (its functions too). With fold switched off such an expression would reach
    WGSL as a constant expression, which the shader's creation refuses ("Float literal is NaN": seed
    202709, a dead ``normalize(c - c)`` argument that DCE removes with the passes on)."""
    nodes, _, _ = graph.reachable()  # main body and function bodies, each in topological order
    values: dict[Node, np.ndarray] = {}
    for node in nodes:
        if node.op == "const":
            values[node] = constant_array(node.type, node.attrs[0])
        elif _foldable(node) and all(a in values for a in node.args):
            values[node] = _constant_result(node, [values[a] for a in node.args])
