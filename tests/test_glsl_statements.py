"""GLSL statements added for real code: global variables written by functions (threaded through the
functions that use them), ``continue`` in capped loops and in ``switch``, and the ``discard`` error.
The same constructs render on all seven backends in tests/glsl_corpus_types.py (continue_everywhere,
global_variables); these tests pin the rules that text does not show."""

from __future__ import annotations

import pytest

import watergraph as wg
from watergraph.errors import GlslImportError

COUNTER = """
int calls = 10;
float scale;
int bump() { calls += 1; return calls; }
float counted(float x) {
    int first = bump();
    int second = bump();
    return float(first * 100 + second) + x + scale;
}
float guarded(float x) {
    if (x > 0.5) {
        bump();
    }
    return float(calls);
}
float looped(float x) {
    for (int i = 0; i < 4; i++) {
        if (float(i) > x * 4.0) break;
        bump();
    }
    return float(calls);
}
"""


def value(module, name: str, x: float) -> float:
    graph = wg.trace_graph(lambda: wg.vec3(module[name](wg.screen_uv().x * 0.0 + x)), name=name)
    return float(wg.evaluate(graph, {}, (1, 1))[0, 0, 0])


def test_a_global_is_threaded_through_calls_and_starts_fresh_in_each_python_call():
    module = wg.glsl(COUNTER, "counter.glsl")
    assert value(module, "counted", 0.5) == 1112.5  # 11, then 12: the second call sees the first's write
    assert value(module, "counted", 0.25) == 1112.25  # a new call from Python: calls is 10 again
    # scale has no initializer: it starts at zero (GLSL leaves it undefined)


def test_a_global_written_under_a_condition_or_in_a_loop_keeps_its_value_elsewhere():
    module = wg.glsl(COUNTER, "counter.glsl")
    assert value(module, "guarded", 0.75) == 11.0
    assert value(module, "guarded", 0.25) == 10.0  # the call under the if did not run: no write
    assert value(module, "looped", 0.3) == 12.0  # i = 0, 1 bump; i = 2 breaks
    assert value(module, "looped", 1.0) == 14.0


def test_continue_in_a_switch_outside_a_loop_is_an_error():
    source = "float f(float x) {\n    switch (int(x)) {\n        case 0: continue;\n    }\n    return x;\n}"
    with pytest.raises(GlslImportError, match=r"'continue' in a switch outside a loop.*f\.glsl:3"):
        wg.trace_graph(lambda: wg.vec3(wg.glsl(source, "f.glsl").f(wg.screen_uv().x)), name="f")


def test_discard_says_why_it_cannot_be_lowered():
    source = "float f(float x) {\n    if (x > 0.5) discard;\n    return x;\n}"
    with pytest.raises(GlslImportError) as error:
        wg.trace_graph(lambda: wg.vec3(wg.glsl(source, "d.glsl").f(wg.screen_uv().x)), name="d")
    text = str(error.value)
    assert "'discard' is not supported" in text and "cannot end the fragment" in text and "mask" in text


@pytest.mark.parametrize("source, reason", [
    ("uniform samplerCube sky;\nfloat f(float x) { return x; }", "2D colour and depth textures only"),
    ("float f(float x) {\n    dvec3 m = dvec3(x);\n    return float(m.x);\n}", "no double precision"),
    ("float f(float x) {\n    return dFdx(x);\n}", "no 2x2 quad of neighbours"),
    ("float f(float x) {\n    return fwidth(x);\n}", "cannot reproduce exactly"),
])
def test_what_stays_unsupported_says_why(source, reason):
    with pytest.raises(GlslImportError, match="is not supported") as error:
        wg.trace_graph(lambda: wg.vec3(wg.glsl(source, "u.glsl").f(wg.screen_uv().x)), name="u")
    assert reason in str(error.value)
