"""No name reaches emitted code raw: every hostile label, on every path, on every target, compiles.

The hostile strings and the graphs that carry them are in ``tests/hostile.py``. Each graph is
emitted for every target; each file must pass its real compiler (glslang and a moderngl link for
GLSL, glslang for GLSL ES, naga through wgpu for WGSL, Node with the pinned three.js for TSL), and
the marker ``EVIL`` must not appear outside comments and string literals.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

import watergraph as wg
from watergraph.backends.registry import TARGETS, emit_all
from watergraph.backends.tsl import factory_name
from watergraph.backends.validate import validate_files
from watergraph.naming import js_string, sanitize

from . import hostile
from .conftest import need


def _hostile_graphs() -> list[tuple[str, wg.Graph]]:
    graphs = [(f"labels{k}", hostile.label_graph(label)) for k, label in enumerate(hostile.HOSTILE_LABELS)]
    graphs += [(f"json{k}", hostile.json_fields_graph(label))
               for k, label in enumerate(hostile.HOSTILE_LABELS + hostile.JSON_ONLY_LABELS)]
    graphs += [("collide", hostile.colliding_inputs_graph()), ("glsl_names", hostile.glsl_import_graph())]
    return graphs


@pytest.fixture(scope="module")
def emitted(tmp_path_factory: pytest.TempPathFactory) -> list[tuple[str, str, str, str]]:
    """(case, target, path, text) for every hostile graph on every target, written to one folder."""
    folder = tmp_path_factory.mktemp("hostile")
    rows = []
    for case, graph in _hostile_graphs():
        for target, text in emit_all(wg.compile_graph(graph)).items():
            path = folder / f"{case}{TARGETS[target].suffix}"
            path.write_text(text)
            rows.append((case, target, str(path), text, factory_name(graph.name)))
    return rows


def test_no_hostile_text_outside_comments_and_strings(emitted):
    leaks = []
    for case, target, _, text, factory in emitted:
        code = hostile.code_outside_comments_and_strings(text, factory)
        if hostile.MARKER.search(code) or "</script" in text.lower() or "\u2028" in text or "\x00" in text:
            leaks.append(f"{case} {target}: " + next((line for line in code.splitlines() if "EVIL" in line), "?"))
        assert all(32 <= ord(ch) < 127 or ch in "\n\t" for ch in text), f"{case} {target}: non-ASCII output"
    assert not leaks, "\n".join(leaks)


def test_every_hostile_output_passes_its_real_compiler(emitted):
    results = need(lambda: validate_files([path for _, _, path, _, _ in emitted]), "the shader validators")
    failures = [f"{r.validator} {Path(r.path).name}: {r.message.strip()[:300]}" for r in results if not r.ok]
    assert not failures, "\n".join(failures)
    checked = {Path(r.path).name for r in results}
    assert len(checked) == len(emitted)  # every file was checked by at least one validator


def test_sanitize_keeps_only_identifier_characters():
    for label in hostile.HOSTILE_LABELS + hostile.JSON_ONLY_LABELS:
        for fallback in ("value", label + "_xy", "*/"):
            name = sanitize(label, fallback)
            assert name.isascii() and name.replace("_", "a").isalnum() and not name[0].isdigit(), (label, name)
            assert "EVIL" not in name


def test_js_string_round_trips_through_json_semantics():
    # A JavaScript single-quoted literal with these escapes decodes like the same body in a JSON
    # string (after turning \' into '), which Python can check independently of the escaper.
    import json

    for text in [*hostile.HOSTILE_LABELS, "\U0001f600 astral"]:
        literal = js_string(text)
        assert literal[0] == literal[-1] == "'" and "\n" not in literal and "<" not in literal
        body = literal[1:-1].replace("\\'", "'")
        decoded = json.loads('"' + body + '"')
        assert decoded == text


def test_every_glsl_type_name_the_compiler_rejects_is_refused_as_an_input_name(tmp_path):
    """Input names reach GLSL as they are (``uniform float <name>;``), so each sampler and image type
    name of GLSL 330 / GLSL ES 3.00 that glslang rejects as an identifier must be a reserved word (the
    DSL then refuses it with an InputError, not a shader that does not compile). The names are made
    from the types' grammar, and glslang, not this list, says which are rejected."""
    from watergraph.naming import RESERVED_WORDS
    from watergraph.tools import find_command

    tool = need(lambda: find_command("glslangValidator"), "glslang")
    shapes = ["1D", "2D", "3D", "Cube", "2DRect", "Buffer", "2DMS", "1DArray", "2DArray", "2DMSArray", "CubeArray"]
    names = [f"{prefix}{kind}{shape}" for prefix in ("", "i", "u") for kind in ("sampler", "image") for shape in shapes]
    names += [f"sampler{shape}Shadow" for shape in ("1D", "2D", "Cube", "2DRect", "1DArray", "2DArray", "CubeArray")]
    rejected = []
    for name in names:
        for version in ("300 es", "330 core"):
            shader = tmp_path / f"{name}_{version[:3]}.frag"
            precision = "precision highp float;\n" if "es" in version else ""
            shader.write_text(f"#version {version}\n{precision}uniform float {name};\nout vec4 c;\n"
                              f"void main() {{ c = vec4({name}); }}\n")
            if subprocess.run([tool, str(shader)], capture_output=True, text=True, timeout=60).returncode != 0:
                rejected.append(name)
                break
    assert len(rejected) > 40  # the check ran: glslang rejects most of these 73 names
    assert not [name for name in rejected if name not in RESERVED_WORDS]
