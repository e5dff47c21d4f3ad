"""Messages that say what to do: a graph value given to Python's math, an int mixed with a float, a
GLSL syntax error, a failed conformance comparison. Each asserts the watergraph function, the
characters or the pixel the message names, and the user's file and line."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import watergraph as wg
from watergraph import errors
from watergraph.conformance.metrics import DEFAULT_TOLERANCE, compare, failures, where_to_look

from .conftest import ROOT, need

THIS_FILE = "tests/test_plain_messages.py"


def line_of(marker: str) -> int:
    for number, text in enumerate(Path(__file__).read_text().splitlines(), 1):
        if marker in text and "line_of(" not in text:
            return number
    raise AssertionError(marker)


def height() -> wg.Value:
    return wg.uniform("height", wg.float, 0.5)


@pytest.mark.parametrize("call, spelling", [
    (lambda v: math.sin(v), "math.sin() cannot take a graph value: use wg.sin(v)"),  # MARK-sin
    (lambda v: math.sqrt(v), "math.sqrt() cannot take a graph value: use wg.sqrt(v)"),  # MARK-sqrt
    (lambda v: float(v), "float() cannot take a graph value: use wg.to_float(v)"),  # MARK-float
    (lambda v: int(v), "int() cannot take a graph value: use wg.to_int(v)"),  # MARK-int
    (lambda v: round(v), "round() cannot take a graph value: use wg.floor(v + 0.5)"),  # MARK-round
], ids=["math.sin", "math.sqrt", "float", "int", "round"])
def test_a_graph_value_given_to_python_math_names_the_wg_function(call, spelling):
    with pytest.raises(errors.GraphTypeError) as info:
        wg.trace_graph(lambda: wg.vec4(call(height())))
    text = str(info.value)
    marker = "MARK-" + spelling.split("(")[0].split(".")[-1]
    assert text.startswith(spelling), text
    assert f"'uniform' node labelled 'height' at {THIS_FILE}:{line_of(marker)})" in text, text
    assert "found:    " in text and "expected: " in text, text


def test_math_sin_in_a_graph_file_is_one_watergraph_error(tmp_path):
    source = tmp_path / "sine.py"
    source.write_text("import math\nimport watergraph as wg\n\n\n@wg.graph\ndef sine():\n"
                      "    v = wg.uniform('height', wg.float, 0.5)\n    return wg.vec4(math.sin(v))\n")
    result = subprocess.run([sys.executable, "-m", "watergraph", "list", str(source)], capture_output=True,
                            text=True, cwd=ROOT)
    assert result.returncode == 2, result.stderr
    assert result.stderr.startswith("watergraph: math.sin() cannot take a graph value: use wg.sin(v) "), result.stderr
    assert "sine.py:8)" in result.stderr and "TypeError" not in result.stderr, result.stderr


def test_int_times_float_says_which_conversion_to_write():
    def body():
        cells = wg.to_int(height() * 4.0).named("cells")
        return wg.vec4(cells * wg.uniform("scale", wg.float, 0.5))  # MARK-mul

    with pytest.raises(errors.GraphTypeError) as info:
        wg.trace_graph(body)
    text = str(info.value)
    assert text.startswith("type mismatch in mul: integer and float operands do not mix; "
                           "write wg.to_float(cells) * scale ('mul' node at "
                           f"{THIS_FILE}:{line_of('MARK-mul')})"), text
    assert "found:    int 'cells', float 'scale'" in text and "wg.to_float" in text.splitlines()[-1], text


def test_a_size_mismatch_gets_no_conversion_advice():
    with pytest.raises(errors.GraphTypeError) as info:
        wg.trace_graph(lambda: wg.vec4(wg.vec3(1.0) + wg.vec2(1.0), 1.0))
    assert str(info.value).startswith("type mismatch in add ("), str(info.value)
    assert "wg.to_float" not in str(info.value)


TERMINAL_NAME = re.compile(r"\b(?:[A-Z]+_[A-Z_]+|RPAR|LPAR|COMMA|SEMICOLON|LSQB|RSQB|__ANON_\d)\b")


@pytest.mark.parametrize("source, first_line, expected", [
    ("float f(float x) {\n    float y = x * 2.0\n    return y;\n}",
     "GLSL syntax error: a ';' is missing at the end of line 2, `float y = x * 2.0` (at bad.glsl:2:22)",
     "';' after the statement"),
    ("float f(float x) {\n    return (x;\n}", "GLSL syntax error near `return (x;` (at bad.glsl:2:14)",
     "a ')' or ','"),
    ("float f(float x {\n    return x;\n}", "GLSL syntax error near `float f(float x {` (at bad.glsl:1:17)",
     "a ')', ',' or '['"),
    ("float f(float x) {\n    float y = x * 2.0 return y;\n}", "GLSL syntax error near",
     "a ';', ')', ',', ']', ':', '[', '?' or '.', or an operator (= + - * / % < > ...)"),
])
def test_a_glsl_syntax_error_names_the_characters_to_type(source, first_line, expected):
    with pytest.raises(errors.GlslImportError) as info:
        wg.glsl(source, "bad.glsl")
    text = str(info.value)
    assert text.startswith(first_line), text
    assert f"\n  expected: {expected}\n" in text, text
    assert not TERMINAL_NAME.search(text), text


def test_a_failed_comparison_names_its_worst_pixel_and_both_values():
    reference = np.zeros((10, 12, 4), np.float32)
    reference[..., 3] = 1.0
    test = reference.copy()
    test[3, 7, 1] = 10 / 255  # row 3 from the top, column 7: the worst
    test[5, 2, 0] = 2 / 255
    comparison = compare(reference, test)
    assert len(failures(comparison, DEFAULT_TOLERANCE)) == 2  # 2 of 120 pixels over 1/255, and 10/255 > 8/255
    line = where_to_look(comparison, "moderngl", "out/g/moderngl.diff.png")
    assert line == ("worst pixel x=7, y=3 (from the top left): numpy (0.0000, 0.0000, 0.0000, 1.0000), moderngl "
                    f"(0.0000, {10 / 255:.4f}, 0.0000, 1.0000), off by 10.00/255 in g; the rest is bright in "
                    "out/g/moderngl.diff.png")
    test[3, 7, 1] = np.nan
    assert "NaN in one image" in where_to_look(compare(reference, test), "wgpu")


def test_a_failed_conformance_run_reports_where_to_look(tmp_path):
    from watergraph.conformance.run import run_conformance

    graph = wg.trace_graph(lambda: wg.vec4(wg.screen_uv(), 0.5, 1.0), "ramp")
    # a negative limit on the fraction of pixels over 1/255 is broken by any image: the run fails
    report = run_conformance([graph], ["numpy", "moderngl"], (32, 16), str(tmp_path),
                             tolerance={"max_fraction_over": -1.0}, show_progress=False)
    (moderngl,) = report["graphs"][0]["backends"]
    if moderngl["status"] == "unavailable":
        need(lambda: (_ for _ in ()).throw(errors.BackendUnavailable(moderngl["note"])), "moderngl")
    assert moderngl["status"] == "fail", moderngl
    x, y = moderngl["metrics"]["worst_pixel"]
    assert 0 <= x < 32 and 0 <= y < 16
    worst = moderngl["problems"][-1]
    assert worst.startswith(f"worst pixel x={x}, y={y} (from the top left): numpy ("), worst
    assert worst.endswith(f"{tmp_path}/ramp/moderngl.diff.png"), worst
