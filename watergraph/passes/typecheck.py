"""Type inference and checking: re-derive every node's type from the op table and compare.

Traced graphs are checked while they are built; this pass is what guards graphs that arrive as
data (JSON) or are produced by other passes, so it checks every structural rule as well.
"""

from __future__ import annotations

from ..builtins import BUILTINS
from ..conversion_hints import mixed_numbers_hint, mixed_numbers_summary
from ..errors import ArityError, GraphStructureError, GraphTypeError, LoopError
from ..ir import Graph, Node
from ..op_signatures import Mismatch
from ..ops import OPS
from ..types import BOOL
from .rewrite import PassResult


def _fail(node: Node, summary: str, expected: str, found: str, kind: type = GraphTypeError) -> None:
    raise kind(summary, op=node.op, label=node.label, location=node.loc, expected=expected, found=found)


def check_node(node: Node) -> None:
    """Raise a WatergraphError if ``node`` is not well typed given its operands."""
    spec = OPS.get(node.op)
    if spec is None:
        _fail(node, "unknown op", "an op of the op table", repr(node.op), GraphStructureError)
        return
    if spec.arity is not None and node.op != "loop" and len(node.args) != spec.arity:
        _fail(node, f"wrong number of operands for {node.op}", str(spec.arity), str(len(node.args)), ArityError)
    if spec.family == "leaf":
        if node.op == "builtin" and (node.attrs[0] not in BUILTINS or BUILTINS[node.attrs[0]] != node.type):
            _fail(node, "unknown builtin", ", ".join(BUILTINS), f"{node.attrs[0]}: {node.type}")
        if node.op == "uniform" and len(node.attrs[1]) != node.type.components:
            _fail(node, "uniform default has the wrong number of components", str(node.type.components),
                  str(len(node.attrs[1])))
        if node.op == "const" and len(node.attrs[0]) != node.type.components:
            _fail(node, "constant has the wrong number of components", str(node.type.components),
                  str(len(node.attrs[0])))
        return
    if node.op == "loop":
        body = node.loop_body
        if len(node.args) != len(body.states):
            _fail(node, "loop init count differs from its state count", str(len(body.states)), str(len(node.args)),
                  LoopError)
        for init, state, nxt in zip(node.args, body.states, body.next_states, strict=True):
            if not (init.type == state.type == nxt.type):
                _fail(node, f"loop state '{state.label}' changes type", str(state.type),
                      f"init {init.type}, next {nxt.type}", LoopError)
        if body.stop is not None and body.stop.type != BOOL:
            _fail(node, "loop stop condition is not a bool", "bool", str(body.stop.type), LoopError)
        if not isinstance(node.attrs[0], int) or node.attrs[0] < 1:
            _fail(node, "loop bound is not a positive constant", "an int >= 1", repr(node.attrs[0]), LoopError)
        return
    if node.op == "loop_out":
        (loop,) = node.args
        keys = [s.attrs[1] for s in loop.loop_body.states] if loop.op == "loop" else []
        if loop.op != "loop" or node.attrs[0] not in keys:
            _fail(node, "loop_out does not name a state of a loop", "a loop and one of its states",
                  f"{loop.op} state {node.attrs[0]}", GraphStructureError)
        state = loop.loop_body.states[keys.index(node.attrs[0])]
        if state.type != node.type:
            _fail(node, "loop_out has the wrong type", str(state.type), str(node.type))
        return
    if any(a.type.kind == "array" for a in node.args) and node.op != "index":
        # an array is a uniform read by index; it is never copied into a value, a parameter or a state
        _fail(node, f"a uniform array is an operand of {node.op}", "a uniform array only as index's array operand",
              ", ".join(str(a.type) for a in node.args))
    if node.op == "index" and node.args and node.args[0].op != "uniform":
        _fail(node, "index reads a uniform array", "a uniform node as index's first operand", node.args[0].op)
    if node.op == "call":
        function = node.function
        found = tuple(a.type for a in node.args)
        if found != function.param_types:
            _fail(node, f"call of '{function.name}' with the wrong argument types",
                  ", ".join(map(str, function.param_types)), ", ".join(map(str, found)))
        if node.type != function.return_type:
            _fail(node, "call has the wrong result type", str(function.return_type), str(node.type))
        return
    try:
        inferred = spec.infer(tuple(a.type for a in node.args), node.attrs)
    except Mismatch as mismatch:
        types, labels = [a.type for a in node.args], [a.label for a in node.args]
        raise GraphTypeError(mixed_numbers_summary(node.op, types, labels), op=node.op, label=node.label,
                             location=node.loc, expected=mismatch.expected, found=", ".join(map(str, types)),
                             hint=mixed_numbers_hint(node.op, types, labels)) from None
    except (TypeError, ValueError, IndexError, KeyError, AttributeError):
        # the op table's rules read the attributes the DSL and the loader always give; a node built
        # by hand may carry anything there (a swizzle of an object), which the rule cannot even read
        _fail(node, f"malformed attributes for {node.op}", "the attributes the op table gives the op",
              repr(node.attrs), GraphStructureError)
        return
    if inferred != node.type:
        _fail(node, f"{node.op} node has the wrong recorded type", str(inferred), str(node.type))


def typecheck(graph: Graph) -> PassResult:
    """Check every node of the graph and of its functions; changes nothing (reports 0 edits)."""
    nodes, _, _ = graph.reachable()
    for node in nodes:
        check_node(node)
    return PassResult(graph, 0)
