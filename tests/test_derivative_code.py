"""What the derivative pass builds, not only what it computes: the derived Gerstner Jacobian and
normal (nodes/slopes.py) are made per component, as the hand-written nodes are.

The values are checked elsewhere (tests/test_slopes.py against the float64 closed form); here the
compiled graph's shape: a tangent read by one component is built as a float (the other
components never exist), and a constant vector's zero components add no terms (the tangent of
``vec3(a, 0, b) * h`` is ``vec3(a dh, 0, b dh)``, and a sum of such stays one sum per component).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Any

import watergraph as wg
from watergraph.nodes import slopes, waves
from watergraph.program import Let, Program


def _on_screen(value_of) -> wg.Graph:
    def body() -> wg.Value:
        value = value_of(wg.screen_uv() * 10.0)
        return wg.vec4(value, 1.0) if value.type.kind == "vector" else wg.vec4(value, 0.0, 0.0, 1.0)

    return wg.trace_graph(body, name="derived")


def _below(roots: list[Any]) -> Iterator[Any]:
    """Every expression under ``roots`` (IR nodes or scheduled expressions: both have op and args)."""
    seen: set[int] = set()
    stack = list(roots)
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        yield node
        stack.extend(node.args)


def _statement_roots(body: list[Any]) -> Iterator[Any]:
    for statement in body:
        if isinstance(statement, Let):
            yield statement.value
        else:
            yield from (*statement.inits, *statement.updates, *([statement.stop] if statement.stop else []))
            yield from _statement_roots(statement.body)


def _main_exprs(program: Program) -> list[Any]:
    """The fragment stage's scheduled expressions (main(), not the functions it calls)."""
    return list(_below([*_statement_roots(program.fragment.body), program.fragment.result]))


def _compiled_nodes(graph: wg.Graph) -> list[Any]:
    """Every scheduled expression of the compiled graph, its functions' too."""
    program = wg.compile_graph(graph)
    roots = [*_statement_roots(program.fragment.body), program.fragment.result]
    for function in program.functions:
        roots += [*_statement_roots(function.body), function.result]
    return list(_below(roots))


def _zero_component_products(nodes: Iterable[Any]) -> list[Any]:
    return [n for n in nodes if n.op == "mul"
            and any(a.op == "const" and a.type.kind == "vector" and 0.0 in a.attrs[0] for a in n.args)]


def test_the_derived_jacobian_builds_no_column():
    """J reads dDx/dx, dDz/dz, dDx/dz and dDz/dx: four float sums, no vec3 column (the hand-written
    gerstner_jacobian builds one vec3 sum)."""
    graph = _on_screen(lambda xz: slopes.displacement_jacobian(waves.gerstner_offset, xz, wg.time(), 1.0))
    vectors = sorted({n.type.name for n in _compiled_nodes(graph) if n.type.kind == "vector"})
    assert "vec3" not in vectors, vectors
    # and each call's vec2 partial is read per component: (d * splat(k)).y is built as d.y * k
    products = [n for n in _main_exprs(wg.compile_graph(graph)) if n.op == "mul" and n.type.kind == "vector"]
    assert [n.args[1].attrs for n in products] == [((10.0, 10.0),)]  # only _on_screen's own screen_uv * 10


def test_the_derived_normal_adds_no_zero_terms():
    """Each wave's offset is vec3(Q dx, 0, Q dz) * (A cos) + vec3(0, 1, 0) * (A sin): its tangents
    become the components' products, none multiplies a constant vector with a zero component."""
    graph = _on_screen(lambda xz: slopes.normal_from_displacement(waves.gerstner_offset, xz, wg.time(), 1.0))
    assert _zero_component_products(_compiled_nodes(graph)) == []
    # the function differentiated has those products, two a wave (so the check can see them)
    offset = waves.gerstner_offset.traced()
    assert len(_zero_component_products(_below([offset.result]))) == 2 * len(waves.gerstner_constants())
