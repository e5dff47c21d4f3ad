"""No expression printed twice: every op-family graph and example, on every target.

The stated size: a repeated subexpression longer than :data:`MIN_LENGTH` characters fails the test
(8 characters: anything longer than ``a * b`` between one-letter names). Names, swizzles of names
and constants are exempt (see ``tests/duplication.py`` for why), and so is an expression the IR
itself holds twice in one body (none do after CSE, which the last test checks).
"""

from __future__ import annotations

import sys

import pytest

import watergraph as wg
from watergraph.backends.registry import TARGETS, emit_all

from .conftest import ROOT
from .duplication import duplicated, function_bodies, ir_copies
from .op_graphs import OP_FAMILY_GRAPHS, convention_probe

sys.path.insert(0, str(ROOT / "examples"))
import mirror_lake
import ssr_pond

MIN_LENGTH = 8
GRAPHS = [*OP_FAMILY_GRAPHS, convention_probe, mirror_lake.mirror_lake, ssr_pond.ssr_pond]


@pytest.fixture(scope="module")
def programs():
    return {graph.name: wg.compile_graph(graph) for graph in GRAPHS}


@pytest.mark.parametrize("graph", GRAPHS, ids=lambda g: g.name)
def test_no_subexpression_is_printed_twice_in_one_body(graph, programs):
    program = programs[graph.name]
    texts = emit_all(program, sorted(TARGETS))
    for target, source in texts.items():
        emitter = TARGETS[target].emitter(program)
        allowed = {emitter.expr(e) for group in ir_copies(program) for e in group}
        assert function_bodies(source), f"{target}: no function body found (the checker would see nothing)"
        assert duplicated(source, MIN_LENGTH, allowed) == [], target


def test_the_checker_finds_a_repeated_argument_in_every_dialect():
    """The lowering this test exists for: GLSL ``mod`` spelled out repeats ``x``."""
    glsl = "vec2 f(vec2 a) {\n    return a - 6.28 * floor(a / 6.28) + sin(dot(a, a));\n}\n"
    spelled_out = "vec2 f(vec2 a) {\n    return sin(dot(a, a)) - 6.28 * floor(sin(dot(a, a)) / 6.28);\n}\n"
    tsl = ("const f = Fn( ( [ a ] ) => {\n\treturn sub( cos( a.x ), mul( float( 6.28 ), floor( div( cos( a.x ), "
           "float( 6.28 ) ) ) ) );\n}, { name: 'f', type: 'float', inputs: [ { name: 'a', type: 'vec2' } ] } );\n")
    wgsl = "fn g(p: vec2f) -> f32 {\n    let t: f32 = length(p * 2.0);\n    return t + length(p * 2.0);\n}\n"
    assert duplicated(glsl, MIN_LENGTH) == []
    assert sorted(duplicated(spelled_out, MIN_LENGTH)) == [("dot(a, a)", 2), ("sin(dot(a, a))", 2)]
    assert ("cos( a.x )", 2) in duplicated(tsl, MIN_LENGTH)
    assert ("length(p * 2.0)", 2) in duplicated(wgsl, MIN_LENGTH)


def test_constants_and_names_may_repeat_and_bodies_are_separate():
    source = ("vec3 f(vec3 long_name) {\n    return long_name * vec3(0.25, 0.5, 0.75) + vec3(0.25, 0.5, 0.75) "
              "* long_name.xyz + long_name.xyz;\n}\n"
              "vec3 g(vec3 q) {\n    return normalize(q * 3.0);\n}\n"
              "vec3 h(vec3 q) {\n    return normalize(q * 3.0);\n}\n")
    assert len(function_bodies(source)) == 3
    assert duplicated(source, MIN_LENGTH) == []


def test_after_cse_no_body_holds_two_copies_of_an_expression(programs):
    assert {name: len(ir_copies(p)) for name, p in programs.items()} == dict.fromkeys(programs, 0)
