"""The promotion table, swizzles, constructors, labels and source locations."""

from __future__ import annotations

from pathlib import Path

import pytest

import watergraph as wg
from watergraph import types as t
from watergraph.errors import GraphTypeError, SwizzleError


def trace(fn):
    return wg.trace_graph(fn)


def output_args(graph):
    return graph.output.args


def test_python_number_splats_to_the_vector_type():
    values = {}

    def body():
        v = wg.vec3(1.0, 2.0, 3.0)
        values["sum"] = v + 1
        values["scaled"] = 2.5 * v
        return values["sum"]

    trace(body)
    assert values["sum"].type == t.VEC3
    assert values["sum"].node.args[1].op == "const"
    assert values["sum"].node.args[1].attrs[0] == (1.0, 1.0, 1.0)
    assert values["scaled"].node.args[0].attrs[0] == (2.5, 2.5, 2.5)


def test_graph_float_splats_into_arithmetic_and_listed_builtins():
    seen = {}

    def body():
        v = wg.vec3(0.1, 0.2, 0.3)
        f = wg.screen_uv().x
        seen["add"] = v + f
        seen["clamp"] = wg.clamp(v, f, 1.0)
        seen["mix"] = wg.mix(v, v * 2.0, f)
        seen["step"] = wg.step(f, v)
        return seen["add"]

    trace(body)
    assert seen["add"].node.args[1].op == "splat"
    assert [a.op for a in seen["clamp"].node.args[1:]] == ["splat", "const"]
    assert seen["mix"].node.args[2].type == t.FLOAT  # mix keeps a scalar factor
    assert seen["step"].node.args[0].op == "splat"


def test_integer_literal_becomes_float_where_float_is_expected():
    seen = {}

    def body():
        seen["x"] = wg.screen_uv().x * 2
        return seen["x"]

    trace(body)
    assert seen["x"].node.args[1].type == t.FLOAT and seen["x"].node.args[1].attrs[0] == (2.0,)


@pytest.mark.parametrize("make", [
    lambda: wg.vec3(1.0, 2.0, 3.0) + wg.vec2(1.0, 2.0),
    lambda: wg.to_int(wg.screen_uv().x) + wg.screen_uv().y,
    lambda: wg.pow(wg.vec3(1.0, 1.0, 1.0), wg.screen_uv().x),
])
def test_nothing_else_is_implicit(make):
    with pytest.raises(GraphTypeError):
        trace(lambda: make())


def test_swizzles_read_any_order_and_rgba():
    seen = {}

    def body():
        v = wg.vec4(0.1, 0.2, 0.3, 0.4)
        seen["zyx"] = v.zyx
        seen["rg"] = v.rg
        seen["x"] = v.x
        return v

    trace(body)
    assert seen["zyx"].node.attrs[0] == (2, 1, 0) and seen["zyx"].type == t.VEC3
    assert seen["rg"].type == t.VEC2
    assert seen["x"].type == t.FLOAT


def test_mixing_xyzw_with_rgba_is_an_error():
    with pytest.raises(SwizzleError, match="a mix of xyzw and rgba"):
        trace(lambda: wg.vec4(0.0, 0.0, 0.0, 1.0).xg)


def test_constructors_and_conversions():
    seen = {}

    def body():
        v3 = wg.vec3(wg.vec2(1.0, 2.0), 3.0)
        seen["v4"] = wg.vec4(v3, 1.0)
        seen["splat"] = wg.vec3(wg.screen_uv().x)
        seen["float_from_int"] = wg.vec2(wg.ivec2(1, 2))
        seen["m"] = wg.mat3(v3, v3, v3)
        return seen["v4"]

    trace(body)
    assert seen["v4"].type == t.VEC4
    assert seen["splat"].node.op == "splat"
    assert seen["float_from_int"].node.op == "to_float"
    assert seen["m"].type == t.MAT3


def test_labels_and_source_lines_are_recorded():
    seen = {}

    def body():
        seen["v"] = (wg.screen_uv().x * 3.0).named("ramp")  # this line is recorded
        return seen["v"]

    trace(body)
    node = seen["v"].node
    assert node.label == "ramp"
    assert node.loc.file.endswith("tests/test_dsl_types.py")
    assert "named(\"ramp\")" in Path(__file__).read_text().splitlines()[node.loc.line - 1]


def test_function_parameters_label_their_nodes_and_function_is_emitted_once():
    @wg.function
    def brighten(color: wg.vec3, amount: wg.float) -> wg.vec3:
        # more operations than the inliner's MAX_INLINE_COST, so it stays a function
        lifted = wg.sqrt(color * amount + 0.01) * wg.clamp(amount, 0.0, 2.0)
        ripple = wg.fract(lifted) * 0.1 - wg.abs(wg.sin(lifted * 7.0)) * 0.05
        return wg.mix(color, lifted, wg.smoothstep(0.0, 1.0, amount)) + ripple

    def body():
        c = wg.vec3(wg.screen_uv(), 0.4)
        return brighten(brighten(c, 2.0), 0.5)

    graph = trace(body)
    (function,) = graph.functions()
    assert [p.label for p in function.params] == ["color", "amount"]
    from watergraph.passes.inline import MAX_INLINE_COST, body_cost

    assert body_cost(function) > MAX_INLINE_COST
    from watergraph.backends.glsl import emit_glsl

    text = emit_glsl(wg.compile_graph(graph))
    # `color` is a name three.js declares itself (a geometry attribute), so every target prints `color_`
    assert text.count("vec3 brighten(vec3 color_, float amount)") == 1
    assert text.count("brighten(") == 3  # the definition and two calls


def test_loop_returns_final_state_with_early_exit():
    def body():
        uv = wg.screen_uv()
        count, = wg.loop(10, (0.0,), lambda i, n: (n + 1.0,), until=lambda i, n: n >= uv.x * 10.0)
        return wg.vec3(count / 10.0)

    image = wg.evaluate(trace(body), {}, (10, 1))
    # pixel k has uv.x = (k + 0.5) / 10; it stops at the first n >= k + 0.5, i.e. n = k + 1
    assert [round(float(v) * 10) for v in image[0, :, 0]] == list(range(1, 11))


def test_is_type_name_answers_for_any_value_a_graph_file_may_hold():
    assert t.is_type_name("vec3") and t.is_type_name("vec4[16]")
    for value in (["vec3"], {"vec3": 1}, 3, None, "vec5", "vec4[0]"):
        assert t.is_type_name(value) is False, value
