"""The real-code corpus (tests/glsl_real/): every function imports verbatim, compiles to every
target, validates, and renders on all seven backends like the same GLSL run as written in moderngl.

Batched: one graph per corpus file, whose screen is cut into one horizontal band per function
(``wg_show`` below, itself GLSL, imported with the file), rendered small.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.registry import emit_all, output_path
from watergraph.backends.validate import FULLSCREEN_VERTEX_330, validate_files
from watergraph.conformance.metrics import compare, failures, tolerance_for
from watergraph.harness.fixtures import DEFAULT_TIME, normal_map, scene_inputs
from watergraph.harness.render import BACKENDS, render

from .conftest import need
from .glsl_real_corpus import FILES, THREE_PREFIX, Probe, RealFile, all_probes, probed_source, resolved_source

WIDTH, BAND = 32, 6
# The functions that do not import verbatim, and the construct that stops each.
KNOWN_UNSUPPORTED: dict[str, str] = {}
# sin-based hashes (fract(sin(x) * 43758.5453)) are unspecified across GPUs: Vulkan and WebGPU allow
# sin an absolute error of 2^-11, which the factor 43758 turns into any value in [0, 1]. llvmpipe
# happens to match NumPy; lavapipe and SwiftShader do not (measured: the whole band differs). So the
# band that shows one such function may differ everywhere on a GPU backend (files: bands of them).
CHAOTIC_FILES = {"random": 1, "three_common": 1}
# Bilinear sampling: GPUs filter with 8-bit sub-texel weights, NumPy exactly; on the bokeh file's
# depth band (a packed depth, four texels' weighted sum) that is at most 0.5/255 everywhere (measured),
# which FLIP on a 32 x 12 image of steep gradients scores 0.0056, over the default 0.005.
FILTERED_FILES = {"three_bokeh": {"flip_mean": 0.01}}
PROBES = all_probes()
BUILTIN_VALUES = {"time": DEFAULT_TIME}  # what the harness gives the builtins (scene_inputs)


def live_probes(file: RealFile) -> list[Probe]:
    return [p for p in PROBES if p.file == file and p.label not in KNOWN_UNSUPPORTED]


def rendered_files() -> list[RealFile]:
    return [f for f in FILES if live_probes(f)]


def banded_source(file: RealFile) -> str:
    probes = live_probes(file)
    lines = ["vec4 wg_show(vec2 uv) {", f"    float band = floor(uv.y * {len(probes)}.0);",
             f"    vec2 local = vec2(uv.x, fract(uv.y * {len(probes)}.0));"]
    for k, probe in enumerate(probes[:-1]):
        lines.append(f"    if (band < {k + 1}.0) return {probe.name}(local);")
    lines += [f"    return {probes[-1].name}(local);", "}", ""]
    return probed_source(file, [p for p in PROBES if p.file == file]) + "\n".join(lines)


def size_of(file: RealFile) -> tuple[int, int]:
    return WIDTH, BAND * len(live_probes(file))


def tolerance(file: RealFile) -> dict[str, float]:
    if file.name in FILTERED_FILES:
        return tolerance_for(FILTERED_FILES[file.name])
    if file.name not in CHAOTIC_FILES:
        return tolerance_for(None)
    share = CHAOTIC_FILES[file.name] / len(live_probes(file))
    return tolerance_for({"max_fraction_over": share, "max_abs": 1.0, "flip_mean": share})


def inputs(file: RealFile):
    def given(program, size, convention):
        values = scene_inputs(program, size, convention)
        values.update({t.name: normal_map() for t in program.textures if t.name in file.textures})
        return values

    return given


@pytest.fixture(scope="module")
def graphs() -> dict[str, wg.Graph]:
    built = {}
    for file in rendered_files():
        module = wg.glsl(banded_source(file), f"{file.name}.glsl", **file.import_options())
        built[file.name] = trace(module, file.name)
    return built


def trace(module, name: str) -> wg.Graph:
    return wg.trace_graph(lambda: module.wg_show(wg.screen_uv()), name=name)


def as_written(file: RealFile, ctx) -> np.ndarray:
    """The corpus GLSL itself (three.js's WebGL2 defines first), in a 330 shader, in moderngl."""
    import moderngl

    main = "void main() {\n    wg_frag_color = wg_show(gl_FragCoord.xy / wg_resolution);\n}\n"
    fragment = ("#version 330 core\n" + THREE_PREFIX + "uniform vec2 wg_resolution;\nout vec4 wg_frag_color;\n"
                + resolved_source(file, banded_source(file)) + "\n" + main)
    width, height = size_of(file)
    with ctx:
        program = ctx.program(vertex_shader=FULLSCREEN_VERTEX_330, fragment_shader=fragment)
        program["wg_resolution"].value = (float(width), float(height))
        for name, value in {**file.uniforms, **{b: BUILTIN_VALUES[b] for b in file.builtins}}.items():
            if name in program:
                program[name].value = value
        resources = []
        for unit, name in enumerate(file.textures):
            data = normal_map()
            texels = np.clip(np.rint(data * 255.0), 0, 255).astype(np.uint8)[::-1]
            texture = ctx.texture((data.shape[1], data.shape[0]), 4, np.ascontiguousarray(texels).tobytes())
            texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
            texture.repeat_x = texture.repeat_y = False
            texture.use(location=unit)
            resources.append(texture)
            if name in program:
                program[name].value = unit
        target = ctx.texture((width, height), 4, dtype="f4")
        framebuffer = ctx.framebuffer(color_attachments=[target])
        framebuffer.use()
        ctx.vertex_array(program, []).render(moderngl.TRIANGLES, vertices=3)
        raw = np.frombuffer(framebuffer.read(components=4, dtype="f4"), np.float32).reshape(height, width, 4)
        for resource in (*resources, framebuffer, target, program):
            resource.release()
        return raw[::-1].copy()


def test_the_corpus_is_real_and_large():
    assert len(PROBES) >= 40 and len(FILES) >= 20
    for path in Path(__file__).with_name("glsl_real").glob("*.glsl"):
        header = path.read_text().splitlines()[:4]
        assert any("Verbatim from" in line for line in header), path
        assert any("Licence: MIT" in line or "Licence: BSD" in line for line in header), path


def test_every_function_imports_verbatim_but_the_known_ones():
    failed = {}
    for file in FILES:
        module = wg.glsl(probed_source(file, [p for p in PROBES if p.file == file]), f"{file.name}.glsl",
                         **file.import_options())
        for probe in (p for p in PROBES if p.file == file):
            try:
                trace_probe(module, probe)
            except wg.WatergraphError as error:
                failed[probe.label] = error.summary
    assert failed == KNOWN_UNSUPPORTED
    assert 1 - len(failed) / len(PROBES) >= 0.9


def trace_probe(module, probe: Probe) -> wg.Graph:
    return wg.trace_graph(lambda: module[probe.name](wg.screen_uv()), name=probe.name)


@pytest.mark.parametrize("backend", BACKENDS)
def test_real_corpus_on_every_backend_matches_the_glsl_as_written(backend, graphs, gl_context):
    problems = {}
    for file in rendered_files():
        truth = as_written(file, gl_context)
        image = need(lambda file=file: render(graphs[file.name], backend, inputs(file), size=size_of(file)),
                     backend)
        broken = failures(compare(truth, image), tolerance(file))
        if broken:
            problems[file.name] = broken
    assert problems == {}


def test_real_corpus_compiles_and_validates_on_every_target(graphs, tmp_path, gl_context, wgpu_device):
    paths = []
    for name, graph in graphs.items():
        for target, text in emit_all(wg.compile_graph(graph)).items():
            path = Path(output_path(str(tmp_path), name, target))
            path.write_text(text)
            paths.append(str(path))
    results = need(lambda: validate_files(paths), "the shader validators")
    assert [f"{r.validator} {r.path}: {r.message}" for r in results if not r.ok] == []
    assert len(results) == 5 * len(graphs)
