"""Op coverage: every op of the op table is implemented, or refused with a stated reason, on every target,
and an elementwise op's row is all the DSL, the export lists and the GLSL importer need.

Two checks per target. The table check compares the op table with what each emitter says it prints
(``implemented_ops``), what the CPU target refuses (``NOT_ON_CPU``, each refusal with its reason) and
what the NumPy reference evaluates (an op's NumPy column, or the evaluator's own handling). The
emission check builds each op that has a made DSL function (the elementwise ones, which a new row
most often adds) on vec3 operands and emits it on every target, so a formula table the emitter
reads per op (js's ``SCALAR``) is covered too, not only its list of op names.
"""

from __future__ import annotations

import ast
import inspect

import numpy as np
import pytest

import watergraph as wg
import watergraph.dsl
from watergraph import bits
from watergraph.backends.cpu_sample import NOT_ON_CPU
from watergraph.backends.js import JsEmitter, emit_js_module
from watergraph.backends.numpy_reference import _Frame
from watergraph.backends.registry import TARGETS
from watergraph.dsl.builtin_functions import OP_FUNCTIONS
from watergraph.glsl_import.builtins import BUILTIN_FUNCTIONS
from watergraph.ops import OPS
from watergraph.program import Expr, expr_nodes, walk_exprs
from watergraph.types import FLOAT, VEC3

# The ops the NumPy evaluator computes itself (inputs, structure, textures, the depth convention):
# each is a branch of _Frame.expr or a _Frame method, not a NumPy column of the op table.
EVALUATOR_OPS = {"const", "uniform", "texture", "builtin", "param", "loop_index", "loop_state", "loop", "loop_out",
                 "call", "sample", "sample_level", "load", "texture_size", "view_from_depth", "varying"}
ALL_TARGETS = [*sorted(TARGETS), "js", "numpy"]


def implemented_and_refused(target: str) -> tuple[set[str], dict[str, str]]:
    """The ops ``target`` implements, and those it refuses with the reason it gives."""
    if target == "numpy":
        return {name for name, spec in OPS.items() if spec.numpy is not None} | EVALUATOR_OPS, {}
    if target == "js":
        return JsEmitter.implemented_ops() - set(NOT_ON_CPU), dict(NOT_ON_CPU)
    return TARGETS[target].emitter.implemented_ops(), {}


@pytest.mark.parametrize("target", ALL_TARGETS)
def test_every_op_is_implemented_or_refused_on_every_target(target):
    implemented, refused = implemented_and_refused(target)
    missing = sorted(set(OPS) - implemented - set(refused))
    assert missing == [], f"{target} neither implements nor refuses {missing}"
    assert all(isinstance(reason, str) and reason.strip() for reason in refused.values()), refused
    assert set(refused) <= set(OPS), f"{target} refuses ops the table does not have: {sorted(set(refused) - set(OPS))}"


def test_the_evaluator_handles_what_the_numpy_column_leaves_out():
    assert all(hasattr(_Frame, name) for name in ("sample", "load", "loop", "call"))
    source = inspect.getsource(_Frame.expr)
    unhandled = sorted(op for op in EVALUATOR_OPS - {"param", "loop_index", "loop_state", "loop", "loop_out"}
                       if f'"{op}"' not in source)
    assert unhandled == [], f"_Frame.expr names no branch for {unhandled}"


MADE = sorted(name for name, spec in OPS.items() if spec.dsl is not None and spec.dsl.params)
TYPE_CONSTRUCTORS = {"vec3": wg.vec3, "float": wg.float}


def probe_graph(op: str) -> wg.Graph:
    """``wg.<op>`` of vec3 uniforms, shown as a vec4."""
    params = OPS[op].dsl.params

    def body() -> wg.Value:
        result = OP_FUNCTIONS[op](*(wg.uniform(f"u_{p}", wg.vec3, 0.25 + 0.125 * i) for i, p in enumerate(params)))
        return wg.vec4(result, 1.0) if result.type == VEC3 else wg.vec4(wg.vec3(result), 1.0)

    return wg.trace_graph(body, name=f"probe_{op}")


def probe_function(op: str) -> watergraph.dsl.ShaderFunction:
    """``@wg.function probe_<op>(params: vec3) -> <the op's result>`` for the CPU target."""
    params = OPS[op].dsl.params
    result = OPS[op].infer((VEC3,) * len(params), ())

    def probe(*args: wg.Value) -> wg.Value:
        return OP_FUNCTIONS[op](*args)

    probe.__name__ = probe.__qualname__ = f"probe_{op}"
    probe.__signature__ = inspect.Signature(  # type: ignore[attr-defined]
        [inspect.Parameter(p, inspect.Parameter.POSITIONAL_OR_KEYWORD) for p in params])
    probe.__annotations__ = {**{p: wg.vec3 for p in params}, "return": TYPE_CONSTRUCTORS[result.name]}
    return wg.function(probe)


def test_the_probes_are_the_ops_of_made_functions():
    assert len(MADE) >= 25  # abs ... reflect: the elementwise rows (see ops.DslFunction)
    assert {OPS[op].infer((VEC3,) * len(OPS[op].dsl.params), ()) for op in MADE} == {VEC3, FLOAT}


@pytest.mark.parametrize("op", MADE)
def test_every_made_function_emits_on_every_target(op):
    program = wg.compile_graph(probe_graph(op))
    ops_in_program = {e.op for e in _program_exprs(program)}
    assert op in ops_in_program, f"{op} was folded or rewritten away: the probe tests nothing"
    for name, target in TARGETS.items():
        assert target.emit(program), name
    image = wg.evaluate(program, {}, (2, 2))
    assert image.shape == (2, 2, 4) and np.isfinite(image).all()
    module, _ = emit_js_module([probe_function(op)], f"probe_{op}")
    assert f"export function probe_{op}(" in module


def _program_exprs(program: wg.Program) -> list[Expr]:
    stage = program.fragment
    return [node for expr in [*walk_exprs(stage.body), stage.result] for node in expr_nodes(expr)]


# --- an op is one row: the DSL function, the export lists and the GLSL import read the table ------


def test_every_dsl_function_row_is_exported_from_both_faces():
    for name, spec in OPS.items():
        if spec.dsl is None:
            assert name not in OP_FUNCTIONS
            continue
        function = OP_FUNCTIONS[name]
        assert getattr(wg, name) is function and getattr(watergraph.dsl, name) is function, name
        assert name in wg.__all__ and name in watergraph.dsl.__all__, name
        assert function.__doc__, f"wg.{name} has no docstring"
        if spec.dsl.params:
            assert list(inspect.signature(function).parameters) == list(spec.dsl.params), name


def test_made_functions_bind_like_written_ones():
    uv = wg.screen_uv()
    assert wg.clamp(uv, hi=1.0, lo=0.0).node.args[1].attrs == ((0.0, 0.0),)  # lo, splatted to a vec2
    with pytest.raises(TypeError):
        wg.sin(uv.x, uv.y)
    with pytest.raises(TypeError):
        wg.smoothstep(0.0, 1.0)


def test_the_glsl_import_calls_every_glsl_builtin_row():
    for name, spec in OPS.items():
        if spec.dsl is not None:
            assert (BUILTIN_FUNCTIONS.get(name) is OP_FUNCTIONS[name]) == spec.dsl.glsl, name


def test_every_packing_row_is_a_bits_function_and_a_glsl_builtin():
    rows = sorted(name for name, spec in OPS.items() if spec.family == "packing")
    assert len(rows) == 10  # {pack, unpack} x {unorm2x16, snorm2x16, unorm4x8, snorm4x8, half2x16}
    for name in rows:
        function = getattr(bits, name)
        assert name in bits.__all__ and function.__doc__, name
        camel = name.split("_")[0] + "".join(part.capitalize() for part in name.split("_")[1:])
        assert BUILTIN_FUNCTIONS[camel] is function, camel


def test_a_type_checker_sees_every_made_function_by_name():
    """mypy cannot run builtin_functions' ``globals().update``: the module names the made functions
    under TYPE_CHECKING, and that list is the op table's, so a new row cannot be invisible to it."""
    tree = ast.parse(inspect.getsource(watergraph.dsl.builtin_functions))
    [block] = [node for node in tree.body
               if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING"]
    spelt = [name.id for statement in block.body if isinstance(statement, ast.Assign)
             for name in ast.walk(statement.targets[0]) if isinstance(name, ast.Name)]
    made = [name for name, spec in OPS.items() if spec.dsl is not None and spec.dsl.params]
    assert sorted(spelt) == sorted(made)
