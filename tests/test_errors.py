"""Bad input: each case asserts the error class and what the message names (node, label, file and
line, expected, found). None may leak a raw traceback from inside the compiler."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import watergraph as wg
from watergraph import errors
from watergraph.serialize import dumps, loads

THIS_FILE = "tests/test_errors.py"


def trace(fn):
    return wg.trace_graph(fn)


def line_of(marker: str) -> int:
    for number, text in enumerate(Path(__file__).read_text().splitlines(), 1):
        if marker in text and "line_of(" not in text:
            return number
    raise AssertionError(marker)


def check(error: Exception, *fragments: str) -> None:
    text = str(error)
    for fragment in fragments:
        assert fragment in text, f"{fragment!r} not in:\n{text}"


def test_01_vector_size_mismatch_names_both_types_and_the_line():
    def body():
        a = wg.vec3(1.0, 2.0, 3.0).named("albedo")
        return a + wg.vec2(0.0, 1.0)  # MARK-01

    with pytest.raises(errors.GraphTypeError) as info:
        trace(body)
    check(info.value, "type mismatch in add", "'add' node", f"{THIS_FILE}:{line_of('MARK-01')}",
          "found:    vec3 'albedo', vec2", "expected:")


def test_02_int_plus_float_between_graph_values():
    with pytest.raises(errors.GraphTypeError) as info:
        trace(lambda: wg.vec3(wg.to_float(wg.to_int(wg.screen_uv().x) + wg.screen_uv().y)))
    check(info.value, "type mismatch in add", "int, float")


def test_03_python_float_where_int_is_expected():
    with pytest.raises(errors.GraphTypeError) as info:
        trace(lambda: wg.vec3(wg.to_float(wg.to_int(wg.screen_uv().x) + 0.5)))
    check(info.value, "Python float where an int is expected", "found:    0.5")


def test_04_swizzle_past_the_end():
    with pytest.raises(errors.SwizzleError) as info:
        trace(lambda: wg.vec2(1.0, 2.0).xyz)  # MARK-04
    check(info.value, "reads past the end of a vec2", "components among 'xy'", f"{THIS_FILE}:{line_of('MARK-04')}")


def test_05_swizzle_mixing_sets():
    with pytest.raises(errors.SwizzleError) as info:
        trace(lambda: wg.vec4(0.0, 0.0, 0.0, 0.0).xyba)
    check(info.value, "bad swizzle '.xyba'", "a mix of xyzw and rgba")


def test_06_swizzle_on_a_scalar():
    with pytest.raises(errors.SwizzleError) as info:
        trace(lambda: wg.screen_uv().x.x)
    check(info.value, "'.x' on a float", "expected: a vector")


def test_07_wrong_arity_of_a_function_call():
    @wg.function
    def twice(x: wg.float) -> wg.float:
        return x * 2.0

    with pytest.raises(errors.ArityError) as info:
        trace(lambda: wg.vec3(twice(1.0, 2.0)))
    check(info.value, "function 'twice' called with the wrong number of arguments", "expected: 1", "found:    2")


def test_08_wrong_argument_type_of_a_function():
    @wg.function
    def shade(color: wg.vec3) -> wg.vec3:
        return color

    with pytest.raises(errors.GraphTypeError) as info:
        trace(lambda: shade(wg.screen_uv()))
    check(info.value, "argument 'color' of function 'shade' has the wrong type", "expected: vec3", "found:    vec2")


def test_09_non_constant_loop_bound():
    def body():
        n = wg.to_int(wg.screen_uv().x * 10.0)
        return wg.vec3(wg.loop(n, 0.0, lambda i, s: s + 1.0))  # MARK-09

    with pytest.raises(errors.LoopError) as info:
        trace(body)
    check(info.value, "loop bound is not a compile-time constant", "a graph value (int)",
          f"{THIS_FILE}:{line_of('MARK-09')}")


def test_10_loop_state_changes_type():
    with pytest.raises(errors.LoopError) as info:
        trace(lambda: wg.vec3(wg.loop(4, 0.0, lambda i, s: wg.vec2(s, s)).x))
    check(info.value, "loop state 's' changes type", "expected: float", "found:    vec2")


def test_11_recursion_in_a_function():
    @wg.function
    def forever(x: wg.float) -> wg.float:
        return forever(x) + 1.0

    with pytest.raises(errors.FunctionError) as info:
        trace(lambda: wg.vec3(forever(1.0)))
    check(info.value, "recursion in function 'forever'", "forever -> forever")


def test_12_function_capturing_an_outer_value():
    def body():
        outer = (wg.screen_uv().x * 2.0).named("outer")

        @wg.function
        def leak(x: wg.float) -> wg.float:
            return x + outer

        return wg.vec3(leak(1.0))

    with pytest.raises(errors.FunctionError) as info:
        trace(body)
    check(info.value, "function 'leak' uses a value traced outside it", "'outer'", "pass the value in as a parameter")


def test_13_function_without_annotations():
    @wg.function
    def bare(x):
        return x

    with pytest.raises(errors.FunctionError) as info:
        trace(lambda: wg.vec3(bare(1.0)))
    check(info.value, "parameter 'x' of function 'bare' has no type annotation")


def test_14_function_returning_the_wrong_type():
    @wg.function
    def lies(x: wg.float) -> wg.vec3:
        return x

    with pytest.raises(errors.FunctionError) as info:
        trace(lambda: lies(1.0))
    check(info.value, "function 'lies' returns the wrong type", "expected: vec3", "found:    float")


def test_14b_a_wrong_return_is_reported_at_the_return_not_the_decorator():
    @wg.function
    def passes_through(x: wg.vec3) -> wg.float:
        doubled = x * 2.0  # noqa: F841  (a statement between the def and the return)
        return x  # MARK-14b-param

    @wg.function
    def made_earlier(x: wg.vec3) -> wg.float:
        scaled = x * 2.0  # MARK-14b-made
        return scaled  # MARK-14b-named

    @wg.function
    def two_ways(x: wg.vec3) -> wg.float:
        if x is None:
            return x.x
        return x * 3.0  # MARK-14b-second

    @wg.function
    def tuple_back(x: wg.vec3) -> wg.float:
        return (  # MARK-14b-tuple
            1.0, 2.0)

    @wg.function
    def tuple_either_way(x: wg.vec3) -> wg.float:  # MARK-14b-def
        if x is None:
            return 0.0  # MARK-14b-first-of-two
        return 1.0, 2.0  # MARK-14b-second-of-two

    with pytest.raises(errors.FunctionError) as info:
        trace(lambda: wg.vec3(passes_through(wg.vec3(1.0, 2.0, 3.0))))
    check(info.value, "function 'passes_through' returns the wrong type", "'param' node labelled 'x'",
          f"at {THIS_FILE}:{line_of('MARK-14b-param')})", "found:    vec3")
    with pytest.raises(errors.FunctionError) as info:
        trace(lambda: wg.vec3(made_earlier(wg.vec3(1.0, 2.0, 3.0))))
    check(info.value, f"('mul' node at {THIS_FILE}:{line_of('MARK-14b-named')})",
          f"hint:     the value was made at {THIS_FILE}:{line_of('MARK-14b-made')}")
    with pytest.raises(errors.FunctionError) as info:  # two returns: the one whose expression made it
        trace(lambda: wg.vec3(two_ways(wg.vec3(1.0, 2.0, 3.0))))
    check(info.value, f"('mul' node at {THIS_FILE}:{line_of('MARK-14b-second')})")
    with pytest.raises(errors.FunctionError) as info:
        trace(lambda: wg.vec3(tuple_back(wg.vec3(1.0, 2.0, 3.0))))
    check(info.value, "function 'tuple_back' returned something that is not a graph value",
          f"at {THIS_FILE}:{line_of('MARK-14b-tuple')})", "found:    tuple")
    with pytest.raises(errors.FunctionError) as info:  # a literal from one of two returns: both are named
        trace(lambda: wg.vec3(tuple_either_way(wg.vec3(1.0, 2.0, 3.0))))
    check(info.value, f"at {THIS_FILE}:{line_of('MARK-14b-def') - 1})",
          f"one of its returns, at lines {line_of('MARK-14b-first-of-two')}, {line_of('MARK-14b-second-of-two')}")


def test_15_python_truth_value_of_a_graph_value():
    def body():
        if wg.screen_uv().x > 0.5:  # MARK-15
            return wg.vec3(1.0)
        return wg.vec3(0.0)

    with pytest.raises(errors.GraphTypeError) as info:
        trace(body)
    check(info.value, "no Python truth value", "wg.select", f"{THIS_FILE}:{line_of('MARK-15')}")


def test_16_vector_comparison():
    with pytest.raises(errors.GraphTypeError) as info:
        trace(lambda: wg.vec3(wg.to_float(wg.screen_uv() < wg.vec2(0.5, 0.5))))
    check(info.value, "type mismatch in lt", "compare vectors with step()")


def test_17_unknown_builtin_and_bad_uniform_name():
    with pytest.raises(errors.InputError) as info:
        trace(lambda: wg.vec3(wg.builtin("sun_direction").x))
    check(info.value, "unknown builtin", "found:    'sun_direction'")
    with pytest.raises(errors.InputError) as info:
        trace(lambda: wg.vec3(wg.uniform("2fast", wg.float, 0.0)))
    check(info.value, "bad uniform name", "'2fast'")
    with pytest.raises(errors.InputError) as info:
        trace(lambda: wg.vec3(wg.uniform("texture", wg.float, 0.0)))
    check(info.value, "reserved word", "'texture'")


def test_18_uniform_declared_twice_differently():
    def body():
        a = wg.uniform("strength", wg.float, 0.5)
        b = wg.uniform("strength", wg.float, 0.7)
        return wg.vec3(a + b)

    with pytest.raises(errors.InputError) as info:
        trace(body)
    check(info.value, "input 'strength' is declared twice with different settings")


def test_19_graph_returning_a_matrix():
    with pytest.raises(errors.GraphTypeError) as info:
        trace(lambda: wg.projection())
    check(info.value, "returns a mat4", "float, vec2, vec3 or vec4")


def test_20_value_from_a_loop_body_used_outside():
    leaked = {}

    def body():
        def step(i, s):
            leaked["inner"] = (s * 2.0).named("doubled")
            return s + 1.0

        wg.loop(3, 0.0, step)
        return wg.vec3(leaked["inner"])

    with pytest.raises(errors.LoopError) as info:
        trace(body)
    check(info.value, "computed inside a loop body is used outside the loop", "'doubled'")


def test_21_bad_json():
    with pytest.raises(errors.SerializationError) as info:
        loads("{ not json", "broken.json")
    check(info.value, "graph file broken.json is not valid JSON", "broken.json:1:3")


def _ramp_json() -> dict:
    return json.loads(dumps(trace(lambda: wg.vec3(wg.screen_uv().x * 2.0))))


def test_22_json_unknown_op_and_dangling_reference():
    data = _ramp_json()
    data["nodes"][1]["op"] = "teleport"
    with pytest.raises(errors.GraphStructureError) as info:
        loads(json.dumps(data), "g.json")
    check(info.value, "unknown op (node #1, field 'op', in g.json)", "'teleport'")
    data = _ramp_json()
    data["nodes"][-1]["args"][0] = 999
    with pytest.raises(errors.GraphStructureError) as info:
        loads(json.dumps(data), "g.json")
    check(info.value, "dangling reference (", "field 'args[0]'", "999")


def test_23_json_cycle_prints_the_cycle():
    data = _ramp_json()
    mul = next(n for n in data["nodes"] if n["op"] == "mul")
    swizzle = next(n for n in data["nodes"] if n["op"] == "swizzle")
    swizzle["args"] = [mul["id"]]
    swizzle["label"] = "loopy"
    with pytest.raises(errors.GraphStructureError) as info:
        loads(json.dumps(data), "g.json")
    check(info.value, "cycle in graph file g.json", f"#{swizzle['id']} swizzle 'loopy' -> #{mul['id']} mul", "->")


def test_24_json_loop_without_bound_and_wrong_type():
    graph = trace(lambda: wg.vec3(wg.loop(4, 0.0, lambda i, s: s + 1.0)))
    data = json.loads(dumps(graph))
    next(n for n in data["nodes"] if n["op"] == "loop")["attrs"]["count"] = None
    with pytest.raises(errors.LoopError) as info:
        loads(json.dumps(data), "g.json")
    check(info.value, "loop without a constant bound", "attrs.count")
    data = _ramp_json()
    next(n for n in data["nodes"] if n["op"] == "mul")["type"] = "vec2"
    with pytest.raises(errors.GraphTypeError) as info:
        loads(json.dumps(data))
    check(info.value, "mul node has the wrong recorded type", "expected: float", "found:    vec2")


def test_24b_json_a_function_results_edited_type_is_reported_at_its_record():
    """The mul is the function's result, so the call's result type is derived from it: checked in
    the main body's order the call came first and was blamed, naming neither the mul nor its field."""

    @wg.function
    def doubled(c: wg.vec3) -> wg.vec3:
        return c * 2.0

    data = json.loads(dumps(trace(lambda: doubled(wg.vec3(wg.screen_uv(), 0.5)))))
    mul = next(n for n in data["nodes"] if n["op"] == "mul")
    mul["type"], mul["label"] = "vec2", "twice"
    with pytest.raises(errors.GraphTypeError) as info:
        loads(json.dumps(data), "edited.json")
    check(info.value, f"mul node has the wrong recorded type (node #{mul['id']} mul 'twice', field 'type', "
          "in edited.json)", "expected: vec3", "found:    vec2")


def test_25_json_too_deep_is_refused_quickly():
    with pytest.raises(errors.SerializationError) as info:
        loads("[" * 100_000 + "]" * 100_000)
    check(info.value, "nested too deeply")


def test_26_non_finite_constant_cannot_be_emitted():
    from watergraph.backends.glsl import emit_glsl

    graph = trace(lambda: wg.vec3(wg.screen_uv().x * float("inf")))  # MARK-26
    with pytest.raises(errors.TargetError) as info:
        emit_glsl(wg.compile_graph(graph))
    check(info.value, "non-finite constant", "glsl", f"{THIS_FILE}:{line_of('MARK-26')}")


def test_27_evaluate_with_unknown_or_missing_inputs():
    graph = trace(lambda: wg.texture("scene_color").sample(wg.screen_uv()).rgb)
    with pytest.raises(errors.InputError) as info:
        wg.evaluate(graph, {}, (4, 4))
    check(info.value, "texture 'scene_color' was not given")
    with pytest.raises(errors.InputError) as info:
        wg.evaluate(graph, {"scene_colour": 1.0}, (4, 4))
    check(info.value, "unknown input(s)", "scene_colour")



def test_28_a_hand_built_swizzle_whose_attributes_cannot_be_read():
    """Nodes built with ``Node(...)`` are checked by nothing before the passes: a swizzle whose
    attributes the op table's rule cannot even read gets a watergraph error naming the node."""
    from watergraph import types as t
    from watergraph.ir import Graph, Node

    uv = Node("builtin", (), ("screen_uv",), t.VEC2, "uv")
    garbled = Node("swizzle", (uv,), (object(),), t.VEC4, "garbled")
    with pytest.raises(errors.GraphStructureError, match=r"malformed attributes for swizzle.*'garbled'"):
        wg.compile_graph(Graph("garbled", garbled))


def test_29_a_hand_built_leaf_without_a_type():
    """The first CSE runs before typecheck (``passes.optimize``): a leaf built by hand with no type is
    left for typecheck to name, not an AttributeError in CSE."""
    from watergraph import types as t
    from watergraph.ir import Graph, Node

    untyped = Node("builtin", (), ("screen_uv",), None, "uv")  # type: ignore[arg-type]
    with pytest.raises(errors.GraphTypeError, match=r"unknown builtin.*'uv'"):
        wg.compile_graph(Graph("untyped", Node("construct", (untyped, untyped), ("vec4",), t.VEC4)))
