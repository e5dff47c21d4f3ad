"""Each pass on its own: what it changes and what it reports; determinism of the whole pipeline."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import watergraph as wg
from watergraph.ir import topological_order
from watergraph.passes import cse, dce, fold, schedule, typecheck
from watergraph.program import Let, LoopStmt

ROOT = Path(__file__).resolve().parent.parent


def trace(fn):
    return wg.trace_graph(fn)


def ops(graph):
    return [n.op for n in topological_order([graph.output])]


def test_fold_computes_constants_with_the_evaluator_semantics():
    graph = trace(lambda: wg.vec3(wg.mod(-1.0, 3.0) + wg.sqrt(4.0) * 0.5))
    result = fold(graph)
    assert result.changes >= 3
    # GLSL mod(-1, 3) = 2 (C's fmod would give -1), plus sqrt(4) * 0.5 = 1: the whole colour folds.
    assert result.graph.output.op == "const"
    assert result.graph.output.attrs[0] == (3.0, 3.0, 3.0, 1.0)


def test_fold_simplifies_only_exact_identities():
    def body():
        x = wg.screen_uv().x
        return wg.vec3(x * 1.0 + 0.0, x * 0.0, wg.select(True, x, 2.0 * x))

    result = fold(trace(body))
    remaining = ops(result.graph)
    assert remaining.count("mul") == 1  # x * 0.0 stays (NaN and inf must survive)
    assert "select" not in remaining
    assert result.changes == 3


def test_nested_and_identity_swizzles_fold():
    result = fold(trace(lambda: wg.vec4(wg.view_position().xyz.zyx.zyx, 1.0)))
    swizzles = [n for n in topological_order([result.graph.output]) if n.op == "swizzle"]
    assert swizzles == []


def test_cse_merges_structural_duplicates_and_counts_them():
    def body():
        uv = wg.screen_uv()
        return wg.vec3(wg.sin(uv.x * 3.0), wg.sin(uv.x * 3.0), 0.0)

    graph = trace(body)
    result = cse(graph)
    assert ops(result.graph).count("sin") == 1
    # the second copy of: .x, the 3.0 constant, the product and the sine (uv is one node already)
    assert result.changes == 4


def test_cse_keeps_zero_and_negative_zero_apart():
    result = cse(trace(lambda: wg.vec3(wg.screen_uv().x + 0.0, wg.screen_uv().x + -0.0, 0.0)))
    zeros = {repr(n.attrs[0]) for n in topological_order([result.graph.output]) if n.op == "const"}
    assert "(0.0,)" in zeros and "(-0.0,)" in zeros


def test_cse_tells_apart_nodes_of_the_same_operands_by_op_attributes_and_type():
    """CSE finds candidates by their operand tuple, then compares op, attributes and type: every
    pair here shares its operands, and only the repeated expressions merge."""

    def body():
        uv = wg.screen_uv()
        a, b = uv.x, uv.y
        v = wg.vec4(a, b, a * 2.0, 1.0)
        distinct = [a + b, a * b, a - b, wg.min(a, b), wg.max(a, b), wg.mod(a, b), v.x, v.y, v.z, v.w]
        swizzles = [v.xy, v.yx, v.xx]  # one operand, attributes differ
        repeats = [a + b, v.y, v.yx, wg.max(a, b)]  # each merges with its earlier twin
        total = distinct[0]
        for value in distinct[1:] + repeats[:2] + [repeats[3]]:
            total = total + value
        two = swizzles[0] + swizzles[1] + swizzles[2] + repeats[2]
        return wg.vec4(total, two.x, two.y, 0.5)  # a vec4 is not padded: no further constant

    result = cse(trace(body))
    remaining = ops(result.graph)
    assert result.changes == 4
    assert remaining.count("min") == remaining.count("max") == remaining.count("mod") == 1
    swizzles = [(id(n.args[0]), n.attrs[0]) for n in topological_order([result.graph.output]) if n.op == "swizzle"]
    assert len(swizzles) == len(set(swizzles))  # no two swizzles of one operand alike survive
    of_v = {attrs for operand, attrs in swizzles if operand == id(v_node(result.graph))}
    assert of_v == {(0,), (1,), (2,), (3,), (0, 1), (1, 0), (0, 0)}


def v_node(graph):
    """The one vec4 construct the test above swizzles (the output is another construct, last)."""
    return next(n for n in topological_order([graph.output]) if n.op == "construct" and n is not graph.output)


def test_cse_with_many_users_of_one_operand_stays_linear_and_exact():
    """A value read by hundreds of different nodes (the candidate list of one operand grows): each
    distinct user survives once, each repeat merges."""

    def body():
        x = wg.screen_uv().x
        total = wg.sin(x)
        for k in range(300):
            total = total + x * float(k + 2) + x * float(k + 2)  # the repeat merges (no 1.0: padding has it)
        return wg.vec3(total)

    result = cse(trace(body))
    products = [n for n in topological_order([result.graph.output]) if n.op == "mul"]
    assert len(products) == 300
    assert result.changes == 300 * 2  # each repeat's constant and its product


def test_cse_lends_a_twins_label_without_writing_into_the_traced_graph():
    """An unlabelled value and its labelled twin: the survivor is named by the twin's label, and the
    graph passed in is as it was (serialised before and after alike), also when the survivor's own
    operand is lent a label in the same pass (two user nodes relabelled, one rebuilt)."""
    from watergraph.serialize import dumps

    def body():
        x = wg.screen_uv().x
        first = wg.sin(x * 2.0)  # unlabelled, met first
        scaled = (x * 2.0).named("scaled")
        wave = wg.sin(scaled).named("wave")
        return wg.vec3(first + wave, first * wave, scaled)

    graph = trace(body)
    before = dumps(graph)
    labels_before = [n.label for n in topological_order([graph.output])]
    result = cse(graph)
    assert [n.label for n in topological_order([graph.output])] == labels_before
    assert dumps(graph) == before
    merged = {n.op: n.label for n in topological_order([result.graph.output]) if n.op in ("sin", "mul")
              and n.type.name == "float" and n.args[0].op != "sin"}
    assert merged == {"sin": "wave", "mul": "scaled"}
    assert ops(result.graph).count("sin") == 1
    from watergraph.backends.glsl import emit_glsl

    source = emit_glsl(wg.compile_graph(graph))
    assert "float scaled = " in source and "float wave = " in source
    assert dumps(graph) == before  # compiling (both CSE runs, the other passes) wrote nothing either


def test_dce_removes_unused_loop_state_and_counts_unreachable_nodes():
    def body():
        uv = wg.screen_uv()
        wg.sin(uv.x)  # traced, never used
        total, _unused = wg.loop(8, (0.0, 0.0), lambda i, total, unused: (total + uv.x, unused + 1.0))
        return wg.vec3(total)

    graph = trace(body)
    result = dce(graph)
    (loop,) = [n for n in topological_order([result.graph.output]) if n.op == "loop"]
    assert len(loop.loop_body.states) == 1 and loop.loop_body.state_labels == ("total",)
    assert result.changes >= 1 + 2  # the dead state, the sin and its operand chain
    image = wg.evaluate(result.graph, {}, (4, 1))
    assert abs(float(image[0, 0, 0]) - 8 * 0.125) < 1e-6


def test_dce_keeps_state_that_feeds_live_state():
    def body():
        a, _b = wg.loop(4, (0.0, 1.0), lambda i, a, b: (a + b, b * 2.0))
        return wg.vec3(a)

    result = dce(trace(body))
    (loop,) = [n for n in topological_order([result.graph.output]) if n.op == "loop"]
    assert len(loop.loop_body.states) == 2
    assert result.changes == 1  # only the unused loop_out of b, which was traced and never read


def test_typecheck_reports_no_changes_on_a_good_graph():
    assert typecheck(trace(lambda: wg.vec3(wg.screen_uv().x))).changes == 0


def test_schedule_bakes_shared_values_and_texture_reads_and_inlines_the_rest():
    def body():
        uv = wg.screen_uv()
        shared = wg.sin(uv.x * 7.0)
        once = wg.cos(uv.y)
        color = wg.texture("scene_color").sample(uv)
        return wg.vec3(shared, shared * once, color.r)

    program = schedule(cse(trace(body)).graph)
    lets = [s for s in program.fragment.body if isinstance(s, Let)]
    baked_ops = sorted(s.value.op for s in lets)
    assert "sin" in baked_ops and "sample" in baked_ops
    assert "cos" not in baked_ops  # used once: inlined


def test_schedule_hoists_loop_invariant_values_out_of_the_loop():
    def body():
        uv = wg.screen_uv()
        invariant = wg.sin(uv.x) * 3.0
        return wg.vec3(wg.loop(5, 0.0, lambda i, s: s + invariant))

    program = schedule(trace(body))
    loop = next(s for s in program.fragment.body if isinstance(s, LoopStmt))
    before = program.fragment.body[: program.fragment.body.index(loop)]
    assert any(isinstance(s, Let) and s.value.op == "mul" for s in before)
    assert all(not (isinstance(s, Let) and s.value.op == "mul") for s in loop.body)


def test_naming_uses_labels_and_avoids_reserved_words():
    def body():
        a = (wg.screen_uv().x * 2.0).named("texture")
        b = (a + 1.0).named("my value!")
        c = (b * a).named("my value!")
        return wg.vec3(a, b, c)

    program = wg.compile_graph(trace(body))
    names = [s.temp.name for s in program.fragment.body if isinstance(s, Let)]
    assert names == ["texture_", "my_value", "my_value_2"]


DETERMINISM_SCRIPT = """
import sys
sys.path.insert(0, {examples!r})
import mirror_lake, ssr_pond
from watergraph.backends.registry import emit_all
import watergraph as wg
for graph in (mirror_lake.mirror_lake, ssr_pond.ssr_pond):
    for target, text in emit_all(wg.compile_graph(graph)).items():
        sys.stdout.write(target + "\\n" + text)
"""


def test_output_is_byte_identical_across_runs_and_hash_seeds():
    script = DETERMINISM_SCRIPT.format(examples=str(ROOT / "examples"))
    outputs = []
    for seed in ("0", "1", "12345"):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, env=env,
                             check=True)
        outputs.append(run.stdout)
    assert len(outputs[0]) > 10_000
    assert outputs[0] == outputs[1] == outputs[2]
