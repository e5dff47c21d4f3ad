"""Per-node notes (``ir.new_mark``): the rewrite walk and the scheduler keep their per-node facts on
the nodes themselves; these check that a note never outlives a walk and that the results are those
of the dict-keyed walk, however many times a graph is compiled."""

from __future__ import annotations

import dataclasses
import sys

import pytest

import watergraph as wg
from watergraph.backends.glsl import emit_glsl
from watergraph.errors import GraphStructureError
from watergraph.ir import Graph, Node, new_mark, nodes_and_functions, topological_order
from watergraph.passes.cse import cse, cse_while_walking
from watergraph.passes.fold import fold_node
from watergraph.passes.rewrite import rewrite
from watergraph.program import expr_nodes, walk_exprs
from watergraph.serialize import dumps

from .conftest import ROOT
from .fuzzing.generator import RandomChooser, generate
from .fuzzing.oracles import build
from .op_graphs import OP_FAMILY_GRAPHS

sys.path.insert(0, str(ROOT / "examples"))
import mirror_lake
import ssr_pond


@wg.function
def ripple(x: wg.float) -> wg.float:
    """A loop in the body: called from two sites, it stays a function (the cost rule)."""
    pulse = wg.sin(wg.time() * 2.0)  # also in the main body: one node there and here after CSE
    return wg.loop(3, [x], lambda i, s: [wg.sin(s * 2.0) + pulse * (0.5 * 2.0)])[0]


def body() -> wg.Value:
    uv = wg.screen_uv()
    pulse = wg.sin(wg.time() * 2.0)
    doubled = ripple(uv.y) * 1.0
    return wg.vec3(ripple(pulse) + doubled, pulse * (3.0 - 1.0), wg.cos(uv.x) + pulse)


def test_a_walk_voids_the_notes_on_every_node_it_visits() -> None:
    graph = wg.trace_graph(body, name="notes")
    nodes = topological_order([graph.output])
    mark = new_mark()
    for node in nodes:
        node._visit = mark
        node._note = "stale"
    topological_order([graph.output])
    assert all(node._visit != mark for node in nodes)
    assert new_mark() > mark


def _sin_to_cos(node: Node) -> Node:
    if node.op == "sin":
        return Node("cos", node.args, node.attrs, node.type, node.label, node.loc)
    return fold_node(node)


def test_the_noted_rewrite_gives_the_graph_the_dict_memo_gives() -> None:
    graph = cse(wg.trace_graph(body, name="notes")).graph  # fold's input: nodes shared across bodies
    main = topological_order([graph.output])
    function = next(n.function for n in main if n.op == "call")
    assert {id(n) for n in main if n.op == "sin"} & {id(n) for n in topological_order([function.result])}
    for visit in (fold_node, _sin_to_cos):
        noted = rewrite(graph, visit)
        with_dict = rewrite(graph, visit, visit_walks=True)
        assert noted.changes == with_dict.changes > 0
        assert dumps(noted.graph) == dumps(with_dict.graph)
        # and again, over nodes that carry the first rewrite's notes
        assert dumps(rewrite(graph, visit).graph) == dumps(with_dict.graph)


def test_compiling_again_gives_the_same_program() -> None:
    graph = wg.trace_graph(body, name="notes")
    first = emit_glsl(wg.compile_graph(graph))
    assert "ripple" in first  # the function survived, so its body and the main one shared nodes
    again = emit_glsl(wg.compile_graph(graph))  # every node still carries the first compile's notes
    fresh = emit_glsl(wg.compile_graph(wg.trace_graph(body, name="notes")))
    assert first == again == fresh


def _loop_and_duplicates() -> wg.Value:
    uv = wg.screen_uv()
    a = wg.sin(uv.x * 3.0) + wg.sin(uv.x * 3.0)  # merged by CSE: the second copy's subtree goes
    total = wg.loop(4, [a], lambda i, s: [s * 0.5 + wg.sin(uv.x * 3.0)])[0]
    return wg.vec3(total + a, wg.cos(uv.y) * wg.cos(uv.y), wg.fract(total))


def test_cse_output_order_is_the_walk_of_its_output() -> None:
    """CSE hands the next pass its output's topological order instead of a walk: it must be the
    walk's order exactly (the statement order of every program follows it)."""
    graphs = [wg.trace_graph(_loop_and_duplicates, name="dups"), *OP_FAMILY_GRAPHS, mirror_lake.mirror_lake,
              ssr_pond.ssr_pond]
    adopted = 0
    for graph in graphs:
        result = cse(graph).graph
        if result._walk is None:  # a graph with calls, or one CSE did not change, is walked as before
            assert result is graph or result.functions()
            continue
        adopted += 1
        nodes, main, functions = result.reachable()
        assert main == topological_order([result.output])
        result._walk = None
        assert result.reachable() == (nodes, main, functions)
    assert adopted >= 2


def test_a_compiled_graph_keeps_no_note_of_its_compile() -> None:
    """After compiling, no node of the input graph (main body and function bodies) holds a note: the
    rewrites' memos and the scheduler's expressions are dropped when each pass ends, so a graph kept
    by its user does not keep its last program alive (nor scatter it through the heap, where the
    next compile of the same graph allocated into the gaps: measured on 100k nodes, 15% slower)."""
    for make in (lambda: wg.trace_graph(body, name="notes"), lambda: wg.trace_graph(_loop_and_duplicates, name="dups")):
        graph = make()
        wg.compile_graph(graph)
        nodes, _, functions = graph.reachable()
        assert all(node._note is None for node in nodes)
        for function in functions:
            assert all(node._note is None for node in topological_order([function.result]))


def test_a_refused_compile_keeps_no_note_either() -> None:
    """fold refuses a constant that is not finite midway through its walk: the notes it wrote until
    then are dropped all the same."""
    def refused() -> wg.Value:
        uv = wg.screen_uv()
        return wg.vec3(wg.sin(uv.x) + 1.0, uv.y, 0.0) + wg.normalize(wg.vec3(0.0, 0.0, 0.0))

    graph = wg.trace_graph(refused, name="refused")
    try:
        wg.compile_graph(graph)
    except wg.WatergraphError as error:
        assert "not finite" in str(error)
    else:
        raise AssertionError("normalize(vec3(0)) was not refused")
    assert all(node._note is None for node in topological_order([graph.output]))



def _call_free_graphs() -> list[Graph]:
    """Graphs of every op family, loops, labels and twins, and random ones, that call no function."""
    graphs = [wg.trace_graph(_loop_and_duplicates, name="dups"), *OP_FAMILY_GRAPHS]
    for seed in range(120):
        try:
            graphs.append(build(generate(RandomChooser(seed))))
        except wg.WatergraphError:
            continue
    return [g for g in graphs if not nodes_and_functions([g.output])[1]]


def test_merging_in_the_walk_gives_the_graph_cse_gives() -> None:
    """``cse_while_walking`` (the first pass of a graph that calls no function) against ``cse`` run
    on the walked graph: the same merges, survivors, labels lent and order, and the walks it leaves
    on its input and output are the walks a fresh traversal makes."""
    graphs = _call_free_graphs()
    assert len(graphs) >= 60
    merged = 0
    for graph in graphs:
        walking, walked = dataclasses.replace(graph), dataclasses.replace(graph)  # fresh: not yet walked
        expected = cse(walked)
        result = cse_while_walking(walking)
        assert result is not None
        assert result.changes == expected.changes
        assert dumps(result.graph) == dumps(expected.graph)
        assert (result.graph is walking) == (expected.graph is walked)
        assert walking.reachable()[1] == topological_order([graph.output])
        assert result.graph.reachable()[1] == topological_order([result.graph.output])
        assert all(node._note is None for node in walking.reachable()[1])
        merged += result.changes > 0
    assert merged >= 20


def test_a_graph_that_calls_a_function_is_walked_and_left_to_cse_after_inlining() -> None:
    graph = wg.trace_graph(body, name="notes")
    assert cse_while_walking(graph) is None
    nodes, main, functions = graph.reachable()  # the walk made there, kept
    assert main == topological_order([graph.output])
    assert [f.name for f in functions] == ["ripple"] and len(nodes) > len(main)
    assert all(node._note is None for node in main)
    assert cse_while_walking(graph) is None  # walked already: nothing is gained by walking again


def test_merging_in_the_walk_refuses_a_cycle_and_keeps_no_note() -> None:
    """A cycle can only come from nodes built by hand (the JSON loader refuses one on load)."""
    def cyclic() -> wg.Value:
        uv = wg.screen_uv()
        return wg.vec3(wg.sin(uv.x) + wg.sin(uv.x), uv.y, 0.0)

    graph = wg.trace_graph(cyclic, name="cyclic")
    add = next(n for n in topological_order([graph.output]) if n.op == "add")
    fract = Node("fract", (add,), (), add.type)
    first_sin = add.args[0]
    first_sin.args = (fract,)  # sin(fract(sin(...) + sin(...))): a cycle through the first sin
    with pytest.raises(GraphStructureError, match="cycle in graph"):
        cse_while_walking(dataclasses.replace(graph))
    assert all(node._note is None for node in (add, fract, first_sin, *add.args))


def test_twins_that_stripping_pins_makes_are_merged() -> None:
    """A full-screen graph's ``per_fragment`` pins are stripped after the merge in the walk: two values
    that differ only by a pin become twins then, and CSE runs again to merge them."""
    def pinned() -> wg.Value:
        uv = wg.screen_uv()
        return wg.vec3(wg.per_fragment(uv.x) * 3.0, uv.x * 3.0, 0.0)

    program = wg.compile_graph(wg.trace_graph(pinned, name="pinned"))
    stage = program.fragment
    products = [e for root in [*walk_exprs(stage.body), stage.result] for e in expr_nodes(root) if e.op == "mul"]
    assert len(products) == 1, products
    assert program.pass_report["cse"] >= 1
