"""GLSL import, the preprocessor room (glsl_import/preprocess.py): directives, includes, and
positions that point at the user's own file and line through includes and macros."""

from __future__ import annotations

import pytest

import watergraph as wg
from watergraph.errors import GlslImportError
from watergraph.glsl_import.preprocess import preprocess


def value_of(module, name: str, *args: float) -> float:
    """The function's value at constant arguments, through the NumPy reference."""
    image = wg.evaluate(wg.trace_graph(lambda: wg.vec3(module[name](*args)), name="probe"), {}, (1, 1))
    return float(image[0, 0, 0])


def test_conditionals_defined_and_defines_option():
    source = """
#ifndef SCALE
#define SCALE 2.0
#endif
#if defined(FAST) && FAST > 1
float f(float x) { return x * SCALE * 10.0; }
#elif defined(FAST)
float f(float x) { return x * SCALE * 5.0; }
#else
float f(float x) { return x * SCALE; }
#endif
"""
    assert value_of(wg.glsl(source), "f", 1.0) == 2.0
    assert value_of(wg.glsl(source, defines={"FAST": 1}), "f", 1.0) == 10.0
    assert value_of(wg.glsl(source, defines={"FAST": 2, "SCALE": 3.0}), "f", 1.0) == 30.0


def test_function_like_macros_and_undef():
    source = "#define SQ(a) ((a) * (a))\n#define TWICE(a) (SQ(a) + SQ(a))\n" \
             "float f(float x) { return TWICE(x + 1.0); }\n" \
             "#undef SQ\n#ifdef SQ\nfloat g(float x) { return 0.0; }\n#endif\n"
    module = wg.glsl(source)
    assert value_of(module, "f", 2.0) == 18.0 and module.names() == ["f"]


def test_line_macro_and_ignored_directives():
    source = "#version 300 es\n#extension GL_OES_standard_derivatives : enable\n#pragma glslify: export(f)\n" \
             "precision highp float;\nfloat f(float x) { return float(__LINE__) + x; }\n" \
             "#if GL_ES && __VERSION__ == 300\nfloat es(float x) { return x; }\n#endif\n"
    module = wg.glsl(source)
    assert value_of(module, "f", 0.0) == 5.0 and "es" in module.names()


def test_include_through_a_mapping_with_guards_and_nesting():
    includes = {"common.glsl": "#ifndef COMMON\n#define COMMON\n#include \"consts.glsl\"\n"
                               "float twice(float x) { return x * TWO; }\n#endif\n",
                "consts.glsl": "const float TWO = 2.0;\n"}
    source = '#include "common.glsl"\n#include "common.glsl"\nfloat f(float x) { return twice(x) + 1.0; }\n'
    assert value_of(wg.glsl(source, "main.glsl", includes=includes), "f", 3.0) == 7.0


def test_include_through_a_search_path(tmp_path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "noise.glsl").write_text("float half_of(float x) { return x * 0.5; }\n")
    module = wg.glsl('#include <noise.glsl>\nfloat f(float x) { return half_of(x); }', "main.glsl",
                     include_paths=[str(tmp_path / "lib")])
    assert value_of(module, "f", 3.0) == 1.5


def test_a_missing_include_names_the_file_and_where_it_looked(tmp_path):
    with pytest.raises(GlslImportError) as info:
        wg.glsl('float a;\n  #include "missing.glsl"\n', "main.glsl", include_paths=[str(tmp_path)],
                includes={"other.glsl": ""})
    text = str(info.value)
    assert "#include file 'missing.glsl' not found" in text and "main.glsl:2:3" in text
    assert "other.glsl" in text and str(tmp_path) in text


def test_errors_point_into_the_included_file_and_through_macros():
    includes = {"lib.glsl": "// a helper\nfloat helper(float x) {\n    return x << 1;\n}\n"}
    module = wg.glsl('#include "lib.glsl"\nfloat f(float x) { return helper(x); }\n', "main.glsl", includes=includes)
    with pytest.raises(GlslImportError, match=r"\(at lib\.glsl:3:12\)"):
        value_of(module, "f", 1.0)
    source = "#define SHIFTED(v) ((v) >> 2)\n\n\nfloat f(float x) {\n    return SHIFTED(x);\n}\n"
    with pytest.raises(GlslImportError, match=r"main\.glsl:5:"):
        value_of(wg.glsl(source, "main.glsl"), "f", 1.0)
    with pytest.raises(GlslImportError, match=r"main\.glsl:3:"):  # a syntax error after an include
        wg.glsl('#include "lib.glsl"\n\nfloat g(float x) { return x +; }\n', "main.glsl", includes=includes)


@pytest.mark.parametrize("source, line, message", [
    ("float f;\n#error this path is not supported\n", 2, "#error this path is not supported"),
    ("\n\n#import foo\n", 3, "unsupported preprocessor directive #import"),
    ("#pragma watergraph loop_limit lots\n", 1, "bad #pragma watergraph loop_limit"),
])
def test_directive_errors_name_the_directive(source, line, message):
    with pytest.raises(GlslImportError) as info:
        wg.glsl(source, "bad.glsl")
    assert message in str(info.value) and f"bad.glsl:{line}:1" in str(info.value)


def test_the_line_map_without_and_with_directives():
    plain = preprocess("float a;\n\nfloat b;\n", "x.glsl")
    assert plain.text == "float a;\n\nfloat b;\n" and plain.location(3).line == 3
    mapped = preprocess('#include "h"\nfloat b;\n', "x.glsl", includes={"h": "float a;\nfloat c;\n"})
    lines = mapped.text.splitlines()
    where = {line.strip(): mapped.location(k + 1) for k, line in enumerate(lines) if line.strip()}
    assert (where["float a;"].file, where["float a;"].line) == ("h", 1)
    assert (where["float c;"].file, where["float c;"].line) == ("h", 2)
    assert (where["float b;"].file, where["float b;"].line) == ("x.glsl", 2)
