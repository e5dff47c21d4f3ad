"""Every emitted ``.tsl.js`` (and ``js`` target module) passes ``tsc --strict --checkJs`` (@types/three 0.187.0).

The modules are typed by their own JSDoc: typed helpers, typed ``Fn`` parameters (from the graph's
types), the factory's ``Options`` / ``Result`` imported from the ``.tsl.d.ts`` beside each module, so
the check also proves each module implements its declarations. Checked: both examples, every
op-family graph, the materials (``examples/boat.py`` and the stage materials) and the lake frame
(its pass modules and the ``.frame.tsl.js`` that chains them); the ``js`` target's modules are
typed by their JSDoc tuples (``@typedef {[number, number]} Vec2``, each helper and array local).
No module may silence the checker (``@ts-nocheck``, ``@ts-ignore``, ``any``); the few casts the
@types/three gaps need are named in ``backends/tsl.py`` and counted here, so a new one is a
decision, not an accident.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import watergraph as wg
from watergraph.backends.frame_emit import emit_frame
from watergraph.emit import compile_to_files

from .conftest import ROOT, need
from .op_graphs import OP_FAMILY_GRAPHS, convention_probe
from .stage_graphs import STAGE_MATERIALS
from .test_foam import FOAM_PROBE
from .test_fuzz_regressions import attribute_read_in_a_vertex_function
from .test_typescript import tsc_available

sys.path.insert(0, str(ROOT / "examples"))
import boat
import lake_frame
import mirror_lake
import ssr_pond


def _looped_vertices():
    """A material whose vertex stage has a loop: emitted as a Fn returning a struct of the outputs."""
    p = wg.vertex_position()
    height, _ = wg.loop(3, (0.0, wg.time()), lambda i, h, phase: (
        h + wg.sin(p.x * 0.7 * wg.to_float(i + 1) + phase) * 0.3, phase + 0.5))
    return {"position": p + wg.vec3(0.0, height, 0.0), "color": wg.vec4(wg.vec3(height * 0.5 + 0.5), 1.0)}


LOOPED_VERTICES = wg.material(_looped_vertices, name="looped_vertices")
CLASSES = {
    "examples": [mirror_lake.mirror_lake, ssr_pond.ssr_pond],
    "ops": [*OP_FAMILY_GRAPHS, convention_probe, FOAM_PROBE],  # a required texture (wgHoldsTexture)
    # a function reading mesh attributes takes them as trailing Fn parameters
    "materials": [boat.boat_water, *STAGE_MATERIALS, LOOPED_VERTICES, attribute_read_in_a_vertex_function],
}
TSCONFIG = {"compilerOptions": {"strict": True, "noEmit": True, "allowJs": True, "checkJs": True,
                                "module": "ESNext", "moduleResolution": "bundler", "target": "ES2022",
                                "lib": ["ES2022", "DOM"], "skipLibCheck": True, "types": []}}
# The casts the modules may hold (backends/tsl.py says why each is needed): textureSize()'s node type,
# and integer min/max/clamp. Each is spelled `/** @type {unknown} */ ( ... )`, the loop helper's
# upcast aside (a plain `/** @type {...} */ ( range )`).
CAST = re.compile(r"/\*\* @type \{unknown\} \*/")


def emitted_modules(out: Path) -> list[Path]:
    """Emit every class of module into ``out/<class>/`` and return the ``.js`` files (the ``js`` target's
    CPU modules in ``out/cpu``: the boat's functions and every statement kind of tests/test_js_target)."""
    from watergraph.backends.js import write_js_module

    from .test_js_target import exercise

    (out / "cpu").mkdir(parents=True)
    write_js_module(boat.CPU_FUNCTIONS, str(out / "cpu" / "boat.js"))
    write_js_module([exercise], str(out / "cpu" / "exercise.js"))
    for name, graphs in CLASSES.items():
        (out / name).mkdir(parents=True)
        for graph in graphs:
            compile_to_files(graph, "tsl", str(out / name))
    (out / "frames").mkdir()
    for name, text in emit_frame(lake_frame.lake_frame).items():
        if name.endswith((".tsl.js", ".tsl.d.ts")):
            (out / "frames" / name).write_text(text)
    return sorted(out.rglob("*.js"))


def check(out: Path, files: list[Path]) -> subprocess.CompletedProcess[str]:
    # The files are listed one by one: a glob would leave out each .js that has a .d.ts beside it.
    config = dict(TSCONFIG, files=[str(f.relative_to(out)) for f in files])
    (out / "tsconfig.json").write_text(json.dumps(config))
    tsc = need(tsc_available, "TypeScript (npm ci)")
    return subprocess.run([str(tsc), "-p", "."], cwd=out, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def modules(tmp_path_factory):
    out = tmp_path_factory.mktemp("checkjs")
    (out / "node_modules").symlink_to(ROOT / "node_modules")
    return out, emitted_modules(out)


def test_every_emitted_module_passes_tsc_strict_check_js(modules):
    """One ``tsc`` run over every module and a control: a copy of ``mirror_lake`` whose result no longer
    fits its ``Result`` type. The control's error must be reported, and it must be the only one."""
    out, files = modules
    assert {f.parent.name for f in files} == {*CLASSES, "frames", "cpu"}
    assert len(files) == 4 + 2 + sum(map(len, CLASSES.values()))
    control = out / "control"
    control.mkdir(exist_ok=True)
    for path in (out / "examples").glob("mirror_lake.*"):
        (control / path.name).write_text(path.read_text())
    broken = control / "mirror_lake.tsl.js"
    text = broken.read_text()
    assert text.count("return { colorNode, uniforms: ") == 1
    broken.write_text(text.replace("return { colorNode, uniforms: ", "return { colorNode: 1, uniforms: "))
    run = check(out, [*files, broken])
    errors = [line for line in run.stdout.splitlines() if ": error TS" in line]
    assert errors and all(line.startswith("control/mirror_lake.tsl.js") for line in errors), run.stdout[-6000:]
    assert "Node<'vec4'>" in run.stdout.replace('"', "'")


def test_no_module_silences_the_checker_and_the_casts_are_the_named_ones(modules):
    _, files = modules
    for path in files:
        text = path.read_text()
        assert "@ts-" not in text and not re.search(r"\{\s*any\s*\}|\bany\b\s*[,>)\]]", text), path
        casts = len(CAST.findall(text))
        named = text.count("const wgTextureSize") + text.count("( /** @type {unknown} */ ( clamp ) )") \
            + text.count("( /** @type {unknown} */ ( min ) )") + text.count("( /** @type {unknown} */ ( max ) )") \
            + text.count("( /** @type {unknown} */ ( array.element( index ) ) )")  # the typed uniformArray read
        assert casts == named, path
