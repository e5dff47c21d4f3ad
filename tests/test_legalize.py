"""backends/legalize: WGSL's uniform-control-flow rule as a Program rewrite (CONVENTIONS uniform_control_flow).

Programs are built by hand here so that every place a colour read can stand is reached, including
ones the scheduler never makes today (a read directly in a loop's initial state: it bakes every
texture read into a temporary first): the rule is about positions, and must hold at each of them.
"""

from __future__ import annotations

from watergraph.backends.wgsl import legalize
from watergraph.program import Expr, FunctionDef, Let, LoopStmt, Program, Temp, make_stage
from watergraph.types import COLOR_TEXTURE, FLOAT, INT, VEC2, VEC4

TEXTURE = Expr("texture", (), ("albedo", "", "clamp", False), COLOR_TEXTURE)
UV = Expr("const", (), ((0.5, 0.5),), VEC2)


def read() -> Expr:
    return Expr("sample", (TEXTURE, UV), (), VEC4)


def let(name: str, value: Expr) -> Let:
    return Let(Temp(value.type, name, "let", name=name), value, None)


def loop(init: Expr, body: list) -> LoopStmt:
    state = Temp(VEC4, "s", "state", name="s")
    return LoopStmt(2, Temp(INT, "i", "index", name="i"), [state], [init], body, [Expr.ref(state)], None, "l", None)


def ops_of(stmts: list) -> list[str]:
    """The op of each Let value and loop init, in order, recursing into loop bodies."""
    found = []
    for stmt in stmts:
        if isinstance(stmt, Let):
            found.append(stmt.value.op)
        else:
            found += [e.op for e in stmt.inits] + ops_of(stmt.body)
    return found


def program(stages: list, functions: list | None = None) -> Program:
    return Program("probe", stages, functions or [], [], [], None, None)


def test_reads_before_the_first_loop_of_a_fragment_stage_keep_their_derivatives():
    body = [let("a", read()), loop(read(), [let("b", read())]), let("c", read())]
    stage = make_stage("fragment", body, {"color": read()}, [])
    legal = legalize(program([stage])).fragment
    # a: before the loop; the loop's init: evaluated before it starts; b: inside; c and the colour: after it
    assert ops_of(legal.body) == ["sample", "sample", "sample_level", "sample_level"]
    assert legal.result.op == "sample_level"
    assert ops_of(stage.body) == ["sample"] * 4  # the input Program is not touched


def test_a_stage_without_a_loop_keeps_every_read():
    stage = make_stage("fragment", [let("a", read())], {"color": read()}, [])
    legal = legalize(program([stage])).fragment
    assert ops_of(legal.body) == ["sample"] and legal.result.op == "sample"


def test_no_read_in_a_function_or_a_vertex_stage_keeps_its_derivatives():
    """Not even in the first loop's initial state, which is uniform only at a fragment stage's top."""
    function = FunctionDef("f", [], [loop(read(), []), let("x", read())], read(), VEC4, None, None, name="f")
    call = Expr("call", (), (function,), VEC4)
    vertex = make_stage("vertex", [loop(read(), [])], {"clip": read(), "position": read()}, [])
    fragment = make_stage("fragment", [let("y", call)], {"color": Expr("const", (), ((1.0,),), FLOAT)}, [function])
    legal = legalize(program([vertex, fragment], [function]))
    (legal_function,) = legal.functions
    assert ops_of(legal_function.body) == ["sample_level", "sample_level"]
    assert legal_function.result.op == "sample_level"
    assert ops_of(legal.vertex.body) == ["sample_level"]
    assert {e.op for e in legal.vertex.outputs.values()} == {"sample_level"}
    assert legal.fragment.body[0].value.attrs[0] is legal_function  # the call follows its rewritten callee
