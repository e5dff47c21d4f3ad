"""The inlining pass: its cost rule, CSE across inlined bodies, provenance, and unchanged results."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.glsl import emit_glsl
from watergraph.backends.numpy_reference import evaluate_program
from watergraph.backends.registry import emit_all
from watergraph.harness.fixtures import scene_inputs
from watergraph.ir import InlinedLocation, nodes_and_functions
from watergraph.passes import cse, dce, fold, inline, name_program, schedule, typecheck
from watergraph.passes.inline import MAX_INLINE_COST, body_cost, call_sites, should_inline
from watergraph.program import expr_nodes, walk_exprs
from watergraph.types import VEC3

from .conftest import ROOT

sys.path.insert(0, str(ROOT / "examples"))
import mirror_lake
import ssr_pond


def _line() -> int:
    return sys._getframe(1).f_lineno


def compile_without_inlining(graph: wg.Graph) -> wg.Program:
    """The pipeline as it was before the inlining pass (the independent side of the comparison)."""
    graph = typecheck(graph).graph
    for run in (cse, fold, cse, dce):
        graph = run(graph).graph
    program = schedule(graph)
    name_program(program)
    return program


def program_ops(program: wg.Program) -> list[str]:
    roots = [*walk_exprs(program.fragment.body), program.fragment.result]
    for function in program.functions:
        roots += [*walk_exprs(function.body), function.result]
    return [e.op for root in roots for e in expr_nodes(root)]


@wg.function
def tiny(x: wg.float) -> wg.float:
    """Three operations: sin, mul, add (the constant and the uniform are leaves)."""
    return wg.sin(x) * 2.0 + wg.uniform("bias", wg.float, 0.1)


@wg.function
def chunky(x: wg.float) -> wg.float:
    """Fifteen operations (5 for ``a``, 2 for ``fract(a * a)``, 3 for the root term, 3 for the
    exponential one, the difference and the sum): more than MAX_INLINE_COST, so it is inlined only
    at a single call site."""
    a = wg.sin(x) * 0.5 + wg.cos(x * 3.0)
    return wg.fract(a * a) - wg.sqrt(wg.abs(a)) * 0.25 + wg.exp2(-a) * 0.125


@wg.function
def looping(x: wg.float) -> wg.float:
    """Small, but its body holds a loop: inlined only where it has a single call site."""
    return wg.loop(3, [x], lambda i, s: [s * 0.5])[0]


def test_cost_counts_operations_and_not_leaves():
    @wg.graph
    def both() -> wg.Value:
        return wg.vec4(tiny(wg.screen_uv().x), chunky(wg.screen_uv().y), 0.0, 1.0)

    costs = {f.name: body_cost(f) for f in both.functions()}
    assert costs == {"tiny": 3, "chunky": 15}
    assert MAX_INLINE_COST < 15


@pytest.mark.parametrize(("cost", "sites", "loop", "expected"), [
    (MAX_INLINE_COST, 4, False, True),       # small: everywhere
    (MAX_INLINE_COST + 1, 2, False, False),  # big and shared: stays a function
    (500, 1, False, True),                   # one call site: inlining adds no code
    (500, 1, True, True),                    # ... even with a loop: its one copy stays unique
    (1, 2, True, False),                     # a loop called twice: never copied
])
def test_the_cost_rule(cost, sites, loop, expected):
    assert should_inline(cost, sites, loop) is expected


def test_small_and_single_call_functions_are_inlined_big_shared_and_looping_ones_kept():
    @wg.graph
    def mixed() -> wg.Value:
        uv = wg.screen_uv()
        return wg.vec4(tiny(uv.x) + tiny(uv.y), chunky(uv.x) + chunky(uv.y), looping(uv.x) + looping(uv.y), 1.0)

    assert {f.name: n for f, n in ((f, call_sites(mixed)[id(f)]) for f in mixed.functions())} == {
        "tiny": 2, "chunky": 2, "looping": 2}
    program = wg.compile_graph(mixed)
    assert sorted(f.label for f in program.functions) == ["chunky", "looping"]
    assert program.pass_report["inline"] == 2

    @wg.graph
    def once() -> wg.Value:
        return wg.vec4(chunky(wg.screen_uv().x), looping(wg.screen_uv().y), 0.0, 1.0)

    assert wg.compile_graph(once).functions == []


def test_cse_merges_what_two_inlined_bodies_share():
    """The same point projected in two functions: computed once after inlining."""

    @wg.function
    def screen_x(p: wg.vec3) -> wg.float:
        clip = wg.projection() @ wg.vec4(p, 1.0)
        return clip.x / clip.w

    @wg.function
    def screen_y(p: wg.vec3) -> wg.float:
        clip = wg.projection() @ wg.vec4(p, 1.0)
        return clip.y / clip.w

    @wg.graph
    def projected() -> wg.Value:
        p = wg.view_position()
        return wg.vec4(screen_x(p), screen_y(p), 0.0, 1.0)

    assert program_ops(compile_without_inlining(projected)).count("matmul") == 2
    assert program_ops(wg.compile_graph(projected)).count("matmul") == 1


def test_inlining_keeps_types_labels_and_points_back_at_the_function():
    @wg.function
    def shade(x: wg.float) -> wg.vec3:
        glow = (wg.vec3(x, x * x, 1.0 - x) * 0.5).named("glow")
        return glow + wg.smoothstep(0.2, 0.8, x)

    definition_line = _line() - 5

    @wg.graph
    def shaded() -> wg.Value:
        return wg.vec4(shade(wg.screen_uv().x).named("shaded_colour"), 1.0)

    inlined = inline(typecheck(shaded).graph)
    assert inlined.changes == 1
    assert typecheck(inlined.graph).changes == 0  # every node still has the type its op infers
    nodes, functions = nodes_and_functions([inlined.graph.output])
    assert functions == []
    by_label = {n.label: n for n in nodes if n.label}
    assert isinstance(by_label["glow"].loc, InlinedLocation)
    assert by_label["glow"].loc.function == "shade"
    assert by_label["glow"].loc.function_loc.line == definition_line
    assert str(by_label["glow"].loc) == f"{by_label['glow'].loc.file}:{definition_line + 2}"  # the body line
    assert by_label["shaded_colour"].type == VEC3  # the call's type
    text = emit_glsl(wg.compile_graph(shaded))
    assert f"// inlined shade (defined at tests/test_inline.py:{definition_line})" in text
    assert "vec3 glow = " in text and "vec3 shaded_colour = " in text


@pytest.mark.parametrize("graph", [mirror_lake.mirror_lake, ssr_pond.ssr_pond], ids=lambda g: g.name)
def test_inlined_examples_compute_the_same_image_bit_for_bit(graph):
    """CSE merges identical computations and fold is exact, so the image cannot change at all."""
    size = (40, 30)
    before = compile_without_inlining(graph)
    after = wg.compile_graph(graph)
    assert len(after.functions) < len(before.functions)
    switched_off = wg.compile_graph(graph, disable=frozenset({"inline"}))
    assert [f.label for f in switched_off.functions] == [f.label for f in before.functions]
    inputs = scene_inputs(after, size)
    assert np.array_equal(evaluate_program(before, inputs, size), evaluate_program(after, inputs, size),
                          equal_nan=True)


def test_constant_arguments_inlined_with_fold_off_still_print_a_vector_sum():
    """Inlining can put two constant splats side by side (found by the fuzzer with cse and fold
    off): ``vec2(-2) + vec2(-2)`` may print one side as a scalar, never both."""

    @wg.function
    def twice(v: wg.vec2) -> wg.vec2:
        return v + v

    @wg.graph
    def doubled() -> wg.Value:
        return wg.vec4(twice(wg.vec2(-2.0, -2.0)) * 0.1 + 0.5, 0.0, 1.0)

    program = wg.compile_graph(doubled, disable=frozenset({"cse", "fold"}))
    assert program.functions == []
    texts = emit_all(program, ["glsl", "wgsl", "tsl"])
    assert "-2.0 + vec2(-2.0)" in texts["glsl"]
    assert "-2.0 + vec2f(-2.0)" in texts["wgsl"]
    assert "add( float( -2.0 ), vec2( -2.0 ) )" in texts["tsl"]
