"""Emitters: snapshots, real compilers, sanitised identifiers, target errors."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import watergraph as wg
from watergraph.backends.registry import emit_all, output_path
from watergraph.backends.validate import validate_files

from .conftest import ROOT, need
from .op_graphs import OP_FAMILY_GRAPHS, convention_probe, family_array

sys.path.insert(0, str(ROOT / "examples"))
import mirror_lake
import ssr_pond

SNAPSHOTS = ROOT / "tests" / "snapshots"
EXAMPLES = [mirror_lake.mirror_lake, ssr_pond.ssr_pond]
SNAPSHOT_GRAPHS = [*EXAMPLES, convention_probe, family_array]


@pytest.mark.parametrize("graph", SNAPSHOT_GRAPHS, ids=lambda g: g.name)
def test_emitted_code_matches_the_snapshots(graph, request):
    texts = emit_all(wg.compile_graph(graph))
    update = request.config.getoption("--update-snapshots") or os.environ.get("WATERGRAPH_UPDATE_SNAPSHOTS") == "1"
    for target, text in texts.items():
        path = Path(output_path(str(SNAPSHOTS), graph.name, target))
        if update:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        assert path.exists(), f"no snapshot {path}; run pytest --update-snapshots and review the diff"
        assert path.read_text() == text, f"{path} differs: run pytest --update-snapshots and review git diff"


def test_snapshots_are_accepted_by_the_real_compilers(gl_context, wgpu_device):
    paths = sorted(str(p) for p in SNAPSHOTS.iterdir() if p.name.endswith((".frag", ".wgsl", ".tsl.js")))
    assert len(paths) == 4 * len(SNAPSHOT_GRAPHS)
    results = need(lambda: validate_files(paths), "the shader validators")
    failures = [f"{r.validator} {r.path}: {r.message}" for r in results if not r.ok]
    assert failures == []
    assert {r.validator for r in results} == {"glslang", "moderngl", "naga", "node-three"}


def test_every_op_family_compiles_on_every_target(tmp_path, gl_context, wgpu_device):
    paths = []
    for graph in OP_FAMILY_GRAPHS:
        for target, text in emit_all(wg.compile_graph(graph)).items():
            path = Path(output_path(str(tmp_path), graph.name, target))
            path.write_text(text)
            paths.append(str(path))
    results = need(lambda: validate_files(paths), "the shader validators")
    failures = [f"{r.validator} {r.path}: {r.message}" for r in results if not r.ok]
    assert failures == []
    assert len(results) == 5 * len(OP_FAMILY_GRAPHS)  # glslang x2, moderngl, naga, node


NASTY_LABELS = [
    'quote"d', "it's", "line\nbreak", "*/ int evil; /*", "</script><script>alert(1)</script>",
    "`${alert(1)}`", "caf\u00e9 \u2615 \u6c34", "return", "texture", "gl_Position", "__proto__", "fn", "let",
    "1st", "", "\\", "'); alert(1); ('",
]


def nasty_graph():
    @wg.function(name="we\"ird */ fn\nname")
    def helper(x: wg.float) -> wg.float:
        return x * 2.0

    def body():
        uv = wg.screen_uv()
        total = wg.constant(0.0)
        for index, label in enumerate(NASTY_LABELS or ["x"]):
            value = (uv.x * float(index + 1)).named(label or "empty")
            total = total + value * value
        looped = wg.loop(3, total, lambda i, s: s * 0.5, name="loop */ `x`")
        sampled = wg.texture("tiles", doc="DOCPAYLOAD */ float leaked; /*\nfloat leaked2; </script>",
                             wrap="repeat").sample(uv)
        return wg.vec3(helper(looped) + sampled.r)

    return wg.trace_graph(body, name="evil</script>`graph`")


def test_labels_are_sanitised_for_every_target(tmp_path, gl_context, wgpu_device):
    graph = nasty_graph()
    texts = emit_all(wg.compile_graph(graph))
    paths = []
    for target, text in texts.items():
        for payload in ("alert(1)", "</script>", "int evil", "\u00e9", "\u2615", "${"):
            assert payload not in text, f"{payload!r} leaked into {target}"
        # A doc string may be quoted in a comment, but never escape it onto a line of code.
        for line in text.splitlines():
            if "DOCPAYLOAD" in line or "leaked" in line:
                code = line.split("//", 1)[0]
                assert "leaked" not in code and "DOCPAYLOAD" not in code, (target, line)
        path = Path(output_path(str(tmp_path), graph.name, target))
        assert path.name.startswith("evil_script_graph")
        path.write_text(text)
        paths.append(str(path))
    results = need(lambda: validate_files(paths), "the shader validators")
    assert [f"{r.validator}: {r.message}" for r in results if not r.ok] == []
    tsl = texts["tsl"]
    check = subprocess.run(["node", "--check", "--input-type=module"], input=tsl, capture_output=True, text=True)
    assert check.returncode == 0, check.stderr
    # No statement was smuggled in: the module's top level is imports, helper consts and exports only.
    top_level = [line for line in tsl.splitlines() if line and not line[0].isspace()
                 and not line.startswith(("//", "/**", " *", "}"))]
    assert top_level and all(line.startswith(("import {", "export const", "export function", "const wg"))
                             for line in top_level), top_level


def test_compile_writes_every_target_atomically(tmp_path):
    from watergraph.emit import compile_to_files

    paths = compile_to_files(mirror_lake.mirror_lake, "all", str(tmp_path))
    assert sorted(Path(p).name for p in paths) == sorted(
        ["mirror_lake.frag", "mirror_lake.es.frag", "mirror_lake.wgsl", "mirror_lake.tsl.js", "mirror_lake.tsl.d.ts"])
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".wg-")]


def test_every_emitted_file_names_its_origin():
    for graph in EXAMPLES:
        for target, text in emit_all(wg.compile_graph(graph)).items():
            assert f"graph '{graph.name}' from watergraph/examples/{graph.name}.py:" in text, target
            assert "watergraph 0.1.0" in text
            assert "(defined at watergraph/nodes/fresnel.py:" in text, target
        assert "three 0.187.0" in emit_all(wg.compile_graph(graph), ["tsl"])["tsl"]


def test_wgsl_samples_with_explicit_level_inside_loops_and_functions():
    # ssr_pond's march is inlined into the entry point (one call site): implicit derivatives only
    # before its loop, whose early exit leaves what follows in non-uniform control flow.
    text = emit_all(wg.compile_graph(ssr_pond.ssr_pond), ["wgsl"])["wgsl"]
    entry = text[text.index("fn wg_fragment"):]
    first_loop = entry.index("for (")
    assert "textureSample(" in entry[:first_loop]
    assert "textureSample(" not in entry[first_loop:] and "textureSampleLevel(" in entry[first_loop:]

    tiles = wg.texture("tiles", "color")

    @wg.function
    def blurred(uv: wg.vec2) -> wg.vec4:  # a loop and two call sites: it stays a function
        return wg.loop(3, [wg.vec4(0.0)], lambda i, s: [s + tiles.sample(uv + wg.to_float(i) * 0.01)])[0]

    @wg.graph
    def twice() -> wg.Value:
        return blurred(wg.screen_uv()) + blurred(wg.screen_uv() * 0.5)

    text = emit_all(wg.compile_graph(twice), ["wgsl"])["wgsl"]
    body = text[text.index("fn blurred"):text.index("@vertex")]
    assert "textureSample(" not in body and "textureSampleLevel(" in body


def test_mixed_and_or_are_parenthesised(tmp_path, gl_context, wgpu_device):
    """WGSL (Tint) rejects `a || b && c`: it gets `a || (b && c)` (the GLSL import's switch makes such)."""
    def body() -> wg.Value:
        uv = wg.screen_uv()
        a, b, c = uv.x > 0.5, uv.y > 0.5, uv.x > uv.y
        return wg.vec3(wg.select(a | (b & c), 1.0, 0.0), wg.select((a | b) & c, 1.0, 0.0), 0.0)

    text = emit_all(wg.compile_graph(wg.trace_graph(body, name="mixed_logic")), ["wgsl"])["wgsl"]
    assert "|| (" in text and ") &&" in text
