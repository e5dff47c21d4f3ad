"""GLSL import: a corpus of real-world-style functions through every target and every backend,
compared with the same GLSL run as written in moderngl; and errors that point into the GLSL."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.registry import emit_all, output_path
from watergraph.backends.validate import FULLSCREEN_VERTEX_330, validate_files
from watergraph.conformance.metrics import compare, failures, tolerance_for
from watergraph.errors import GlslImportError
from watergraph.harness.render import BACKENDS, render

from .conftest import ROOT, need
from .glsl_corpus import ENTRIES as BASE_ENTRIES
from .glsl_corpus import Entry
from .glsl_corpus_types import TYPE_ENTRIES

ENTRIES = [*BASE_ENTRIES, *TYPE_ENTRIES]

SIZE = (48, 32)


def graph_of(entry: Entry) -> wg.Graph:
    module = wg.glsl(entry.source, f"{entry.name}.glsl")
    return wg.trace_graph(lambda: entry.python(module, wg.screen_uv()), name=entry.name)


def as_written(entry: Entry, ctx) -> np.ndarray:
    """The corpus GLSL itself, in a 330 fragment shader, through moderngl: the ground truth."""
    import moderngl

    main = f"void main() {{\n    vec2 uv = gl_FragCoord.xy / wg_resolution;\n    wg_frag_color = {entry.glsl};\n}}\n"
    # an entry's #extension lines (GL_ARB_shading_language_packing: GLSL 330 has no packing builtins)
    # go right after #version, where GLSL requires them; watergraph ignores them
    lines = entry.source.splitlines()
    extensions = "".join(f"{line}\n" for line in lines if line.startswith("#extension"))
    body = "\n".join(line for line in lines if not line.startswith("#extension"))
    fragment = ("#version 330 core\n" + extensions + "uniform vec2 wg_resolution;\nout vec4 wg_frag_color;\n" + body +
                "\n" + main)
    width, height = SIZE
    with ctx:
        program = ctx.program(vertex_shader=FULLSCREEN_VERTEX_330, fragment_shader=fragment)
        if "wg_resolution" in program:
            program["wg_resolution"].value = (float(width), float(height))
        target = ctx.texture(SIZE, 4, dtype="f4")
        framebuffer = ctx.framebuffer(color_attachments=[target])
        framebuffer.use()
        ctx.vertex_array(program, []).render(moderngl.TRIANGLES, vertices=3)
        raw = np.frombuffer(framebuffer.read(components=4, dtype="f4"), np.float32).reshape(height, width, 4)
        return raw[::-1].copy()


def test_corpus_is_large_enough():
    assert len(ENTRIES) >= 25 and len({e.name for e in ENTRIES}) == len(ENTRIES)


@pytest.fixture(scope="module")
def graphs():
    return {entry.name: graph_of(entry) for entry in ENTRIES}


@pytest.mark.parametrize("entry", ENTRIES, ids=lambda e: e.name)
def test_reference_matches_the_glsl_as_written(entry, graphs, gl_context):
    truth = as_written(entry, gl_context)
    comparison = compare(truth, render(graphs[entry.name], "numpy", size=SIZE))
    assert failures(comparison, tolerance_for(entry.tolerance)) == [], comparison


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
def test_corpus_on_every_backend_matches_the_glsl_as_written(backend, graphs, gl_context):
    problems = {}
    for entry in ENTRIES:
        truth = as_written(entry, gl_context)
        image = need(lambda entry=entry: render(graphs[entry.name], backend, size=SIZE), backend)
        broken = failures(compare(truth, image), tolerance_for(entry.tolerance))
        if broken:
            problems[entry.name] = broken
    assert problems == {}


def test_corpus_compiles_and_validates_on_every_target(graphs, tmp_path, gl_context, wgpu_device):
    paths = []
    for name, graph in graphs.items():
        for target, text in emit_all(wg.compile_graph(graph)).items():
            path = Path(output_path(str(tmp_path), name, target))
            path.write_text(text)
            paths.append(str(path))
    results = need(lambda: validate_files(paths), "the shader validators")
    assert [f"{r.validator} {r.path}: {r.message}" for r in results if not r.ok] == []
    assert len(results) == 5 * len(graphs)


def test_simple_functions_are_emitted_once_and_others_inlined(graphs):
    text = emit_all(wg.compile_graph(graphs["inout_parameters"]), ["glsl"])["glsl"]
    # in-only: a real function in the graph (the compiler then inlines it: it has one call site)
    assert [f.name for f in graphs["inout_parameters"].functions()] == ["swirl"]
    assert "rotateInPlace" not in text and "rotate_in_place" not in text  # inout: inlined
    assert "// inlined swirl (defined at inout_parameters.glsl:" in text  # points back at the GLSL line
    text = emit_all(wg.compile_graph(graphs["fbm_with_break"]), ["wgsl"])["wgsl"]
    assert text.count("fn hash12(") == 1 and "for (var i: i32 = 0; i < 6; i++)" in text and "break;" in text


def test_imported_functions_type_check_like_dsl_functions():
    module = wg.glsl("float twice(float x) { return x * 2.0; }")
    with pytest.raises(wg.WatergraphError, match="argument 'x' of function 'twice' has the wrong type"):
        wg.trace_graph(lambda: wg.vec3(module.twice(wg.screen_uv())))
    assert module.names() == ["twice"]


ERRORS = [
    ("float f(float x) {\n    while (x > 0.0) { x -= 1.0; }\n    return x;\n}", 2,
     "a 'while' loop without a constant trip count needs an iteration cap"),
    ("float f(float x) {\n    float s = 0.0;\n    for (int i = 0; i < int(x); i++) { s += 1.0; }\n    return s;\n}", 3,
     "a 'for' loop without a constant trip count needs an iteration cap"),
    ("float f(float x) {\n    float a = 3.0;\n    return a & x;\n}", 3, "'&' needs ints or uints"),
    ("float f(float x) {\n    return noise(x);\n}", 2, "unknown function 'noise'"),
    ("float f(float x) {\n    float y = x * 2.0\n    return y;\n}", 2, "a ';' is missing at the end of line 2"),
    ("#include \"common.glsl\"\nfloat f(float x) { return x; }", 1, "#include file 'common.glsl' not found"),
    ("varying float fade;\nfloat f(float x) { return x * fade; }", 1, "'varying' global 'fade' has no value"),
    ("float f(float x) {\n    return f(x - 1.0);\n}", 2, "recursion in function 'f'"),
    ("float f(float x) {\n    vec3 v = vec2(x, x);\n    return v.x;\n}", 2, "cannot use a vec2 as a vec3"),
    ("float f(vec2 uv) {\n    return texture(sceneColor, uv).r;\n}", 2, "unknown name 'sceneColor'"),
    ("float f(float x) {\n    dvec2 n = dvec2(3.0);\n    return x;\n}", 2, "type 'dvec2' is not supported"),
    ("float f(float x) {\n    float y;\n    y.z = x;\n    return y;\n}", 3, "on something that is not a vector"),
    ("float f(float x) {\n    if (x > 0.5) discard;\n    return x;\n}", 2, "'discard' is not supported"),
    ("#ifndef SQUARE\n#error SQUARE is needed\n#endif\nfloat f(float x) { return x; }", 2, "#error SQUARE is needed"),
    ("float f(float x) {\n    dmat2 m = dmat2(x);\n    return float(m[0].x);\n}", 2, "type 'dmat2' is not supported"),
]


@pytest.mark.parametrize("source, line, message", ERRORS, ids=[m for _, _, m in ERRORS])
def test_errors_point_at_the_glsl(source, line, message):
    with pytest.raises(GlslImportError) as info:
        module = wg.glsl(source, "bad.glsl")
        wg.trace_graph(lambda: wg.vec3(module.f(wg.screen_uv().x if "vec2 uv" not in source else wg.screen_uv())))
    text = str(info.value)
    assert message in text, text
    assert f"bad.glsl:{line}:" in text, text
    assert "expected:" in text and "found:" in text, text


def test_transpile_cli(tmp_path):
    source = tmp_path / "waves.glsl"
    source.write_text(next(e for e in ENTRIES if e.name == "gerstner_struct_array").source)
    for target, marker in (("wgsl", "fn gerstner("), ("tsl", "const gerstner = Fn("), ("glsl-es", "#version 300 es")):
        out = tmp_path / f"waves.{target}"
        run = subprocess.run([sys.executable, "-m", "watergraph", "transpile", str(source), "--target", target, "--out",
                              str(out)], capture_output=True, text=True, cwd=ROOT)
        assert run.returncode == 0, run.stderr
        assert marker in out.read_text()
    bad = tmp_path / "bad.glsl"
    bad.write_text("float f(float x) { while (true) {} return x; }")
    run = subprocess.run([sys.executable, "-m", "watergraph", "transpile", str(bad), "--target", "wgsl"],
                         capture_output=True, text=True, cwd=ROOT)
    assert run.returncode == 2 and "bad.glsl:1:20" in run.stderr and "Traceback" not in run.stderr


def test_transpile_reports_every_unsupported_function_and_can_skip_them(tmp_path):
    source = tmp_path / "mixed.glsl"
    source.write_text("float good(float x) { return x * 2.0; }\n"
                      "float masked(float x) {\n    if (x > 0.5) discard;\n    return x;\n}\n"
                      "float shifted(float x) { int a = 3; return float(a << x); }\n")
    command = [sys.executable, "-m", "watergraph", "transpile", str(source), "--target", "glsl-es"]
    run = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 2 and run.stdout == "", run.stderr
    assert "2 functions of mixed.glsl cannot be imported" in run.stderr
    assert "'discard' is not supported" in run.stderr and "mixed.glsl:3:18" in run.stderr
    assert "'<<' needs ints or uints" in run.stderr and "mixed.glsl:6:" in run.stderr
    run = subprocess.run([*command, "--skip-unsupported"], capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "graph 'mixed' from mixed.glsl:1" in run.stdout  # the GLSL file is the source, not the CLI
    assert "float good(float x)" in run.stdout and "masked" not in run.stdout and "shifted" not in run.stdout
    assert run.stderr.count("watergraph: skipped:") == 2
