"""Stages and CPU targets, measured: vertex-probe agreement per backend, heights js / NumPy / GPU at the
largest phase, image agreement, watergraph.sample at 1,000,000 points, the js height at 1,000 hull points.

Run: ``.venv/bin/python bench/stages.py`` (needs the GPU backends; browser ones are skipped if absent).
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import watergraph as wg  # noqa: E402
from tests.stage_graphs import gerstner_sea_material  # noqa: E402
from watergraph.backends.js import write_js_module  # noqa: E402
from watergraph.backends.numpy_stages import evaluate_vertex_stage  # noqa: E402
from watergraph.errors import BackendUnavailable  # noqa: E402
from watergraph.harness import mesh as native  # noqa: E402
from watergraph.nodes.waves import gerstner_height, gerstner_offset, rest_point_error_bound  # noqa: E402

LARGEST_PHASE_TIME = 3600.0
SIZE = (160, 120)


def probes() -> dict:
    from watergraph.harness.mesh_browser import probe_vertex_browser

    def browser(backend: str):
        return lambda program, inputs, mesh: probe_vertex_browser(backend, program, inputs, mesh)

    return {"moderngl": (native.probe_vertex_moderngl, "gl"), "wgpu": (native.probe_vertex_wgpu, "zero_one"),
            "chromium-webgl2": (browser("chromium-webgl2"), "gl"),
            "chromium-webgpu": (browser("chromium-webgpu"), "zero_one"),
            "three-webgl2": (browser("three-webgl2"), "gl"), "three-webgpu": (browser("three-webgpu"), "zero_one")}


def renderers() -> dict:
    from watergraph.harness.mesh_browser import render_material_browser

    def browser(backend: str):
        return lambda program, inputs, size, mesh: render_material_browser(backend, program, inputs, size, mesh)

    result = {"moderngl": (native.render_material_moderngl, "gl"), "wgpu": (native.render_material_wgpu, "zero_one")}
    for backend in ("chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu"):
        result[backend] = (browser(backend), "gl" if backend.endswith("webgl2") else "zero_one")
    return result


def relative(found: np.ndarray, expected: np.ndarray) -> float:
    scale = np.maximum(1.0, np.abs(expected).max(axis=1, keepdims=True))
    return float((np.abs(found - expected) / scale).max())


def node_call(module: Path, script: str) -> str:
    driver = module.parent / "bench_driver.mjs"
    driver.write_text(f"import * as m from './{module.name}';\n{script}\n")
    return subprocess.run(["node", str(driver)], capture_output=True, text=True, check=True, timeout=300).stdout


def main() -> None:
    from watergraph.harness.browser import shutdown_browser

    program = wg.compile_graph(gerstner_sea_material())
    plane = native.plane_mesh(128, 16.0)
    far = native.plane_mesh(16, 16.0, center=(1984.0, -1984.0))
    rest = far.vertices[:, [0, 2]]
    folder = Path(tempfile.mkdtemp(prefix="wg-bench-"))
    module = Path(write_js_module([gerstner_offset, gerstner_height], str(folder / "waves.js"))[0])
    calls = json.dumps([[p.tolist(), LARGEST_PHASE_TIME, 1.0] for p in rest])
    js = np.array(json.loads(node_call(module, f"console.log(JSON.stringify({calls}.map((a) => "
                                              "m.gerstner_offset(...a)[1])));")))
    sampled = wg.sample(gerstner_offset, rest_xz=rest, time=LARGEST_PHASE_TIME, amplitude_scale=1.0)[:, 1]
    print(f"heights at |x|,|z| <= 2000 m, t = {LARGEST_PHASE_TIME:.0f} s ({len(rest)} points):")
    print(f"  js (float64) vs watergraph.sample (float32): max {np.abs(js - sampled).max():.2e} m")
    try:
        for backend, (probe, convention) in probes().items():
            try:
                inputs = native.mesh_inputs(SIZE, convention, time=1.25)
                found = probe(program, inputs, plane)
                expected = evaluate_vertex_stage(program, plane.attributes, inputs)
                errors = ", ".join(f"{k} {relative(found[k], expected[k]):.1e}" for k in found)
                far_found = probe(program, native.mesh_inputs(SIZE, convention, time=LARGEST_PHASE_TIME), far)
                height = far_found["position"][:, 1]
                print(f"vertex probe {backend:<16} vs NumPy ({len(plane.vertices)} vertices), max relative: {errors}")
                print(f"  heights at the largest phase: GPU vs sample {np.abs(height - sampled).max():.2e} m, "
                      f"GPU vs js {np.abs(height - js).max():.2e} m")
            except BackendUnavailable as error:
                print(f"vertex probe {backend:<16} unavailable: {error.summary}")
        images = {}
        for backend, (render, convention) in renderers().items():
            try:
                images[backend] = render(program, native.mesh_inputs(SIZE, convention), SIZE, plane)
            except BackendUnavailable as error:
                print(f"image {backend:<16} unavailable: {error.summary}")
        reference = images.get("moderngl")
        if reference is not None:
            for backend, image in images.items():
                difference = np.abs(image - reference).max(axis=2)
                print(f"image {backend:<16} vs moderngl: {100 * (difference > 2 / 255).mean():.3f}% of pixels over "
                      f"2/255, largest {difference.max():.3f}")
    finally:
        shutdown_browser()

    points = np.random.default_rng(0).uniform(-2000.0, 2000.0, (1_000_000, 2)).astype(np.float32)
    for function, name in ((gerstner_offset, "gerstner_offset(rest_xz)"),
                           (gerstner_height, "gerstner_height(world_xz) (8 solve steps)")):
        started = time.perf_counter()
        wg.sample(function, **{function.traced().param_names[0]: points}, time=LARGEST_PHASE_TIME,
                  amplitude_scale=1.0)
        print(f"watergraph.sample {name} at 1,000,000 points: {time.perf_counter() - started:.2f} s")
    timing = node_call(module, """
const points = Array.from({ length: 1000 }, (_, i) => [Math.cos(i) * 1500, Math.sin(i * 1.3) * 1500]);
let sink = 0;
for (let warm = 0; warm < 20; warm++) for (const p of points) sink += m.gerstner_height(p, 3600, 1);
const rounds = 200;
const started = performance.now();
for (let r = 0; r < rounds; r++) for (const p of points) sink += m.gerstner_height(p, 3600 + r * 0.01, 1);
const perCall = (performance.now() - started) / rounds;
console.log(JSON.stringify({ perCall, sink }));
""")
    print(f"js gerstner_height at 1,000 hull points in Node: {json.loads(timing)['perCall']:.3f} ms per call "
          f"(1,000 heights)")
    print(f"stated bound of the undisplaced-point solve: {rest_point_error_bound():.1e} m")


if __name__ == "__main__":
    main()
