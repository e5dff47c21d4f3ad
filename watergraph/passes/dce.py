"""Dead-code elimination: unreachable nodes and loop-carried state that nothing reads.

A traced graph may hold nodes no output depends on (they simply vanish: counted, not kept), and a
loop may carry a state value that neither the code after the loop nor the body itself reads: that
state (its init, its update and every node only it used) is removed.
"""

from __future__ import annotations

from ..ir import Graph, LoopBody, Node, topological_order
from .rewrite import PassResult, rewrite


def _states_read(roots: list[Node], loop_id: int) -> set[int]:
    return {n.attrs[1] for n in topological_order(roots) if n.op == "loop_state" and n.attrs[0] == loop_id}


def live_states(loop: Node, used_outside: set[int]) -> list[int]:
    """Positions of the loop's states that are live: read after the loop, or by a live update/stop."""
    body = loop.loop_body
    keys = [s.attrs[1] for s in body.states]
    live = set(used_outside)
    if body.stop is not None:
        live |= _states_read([body.stop], body.loop_id)
    frontier = set(live)
    while frontier:
        roots = [body.next_states[keys.index(k)] for k in frontier]
        reached = _states_read(roots, body.loop_id) - live
        live |= reached
        frontier = reached
    return [position for position, key in enumerate(keys) if key in live]


def dce(graph: Graph) -> PassResult:
    """Remove dead loop state; reports removed states plus traced nodes that were unreachable."""
    reachable, _, _ = graph.reachable()
    used: dict[int, set[int]] = {}
    for node in reachable:
        if node.op == "loop_out":
            used.setdefault(node.args[0].loop_body.loop_id, set()).add(node.attrs[0])
    removed_states = 0

    def visit(node: Node) -> Node:
        nonlocal removed_states
        if node.op != "loop":
            return node
        body = node.loop_body
        keep = live_states(node, used.get(body.loop_id, set()))
        if len(keep) == len(body.states):
            return node
        removed_states += len(body.states) - len(keep)
        new_body = LoopBody(
            body.loop_id,
            body.index,
            tuple(body.states[p] for p in keep),
            tuple(body.next_states[p] for p in keep),
            body.stop,
            tuple(body.state_labels[p] for p in keep),
        )
        return Node("loop", tuple(node.args[p] for p in keep), (node.attrs[0], new_body), node.type, node.label,
                    node.loc)

    unreachable = max(0, graph.traced_node_count - len(reachable)) if graph.traced_node_count else 0
    if not any(node.op == "loop" for node in reachable):
        # no loop state to remove: the graph stays as it is, only its traced count changes
        new_graph = Graph(graph.name, graph.output, graph.doc, graph.loc, len(reachable), graph.tolerance)
        new_graph._walk = graph._walk
        return PassResult(new_graph, unreachable)
    result = rewrite(graph, visit, visit_walks=True)  # live_states walks each loop's body
    new_graph = result.graph
    new_graph.traced_node_count = len(reachable)  # what is traced from now on is what survived
    return PassResult(new_graph, removed_states + unreachable)

