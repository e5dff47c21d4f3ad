"""A displaced material on a tessellated plane (128 x 128 quads): the vertex probe against the NumPy
reference, the heights at the largest phase against the js target and watergraph.sample, and the images
across GPU backends.

Tolerances, and why:
* vertex probe (six backends; three.js reports its positionNode): every output component within 1e-5
  of the reference, relative to max(1, |row|): the stage is float32 arithmetic (6e-8 relative per
  operation) over sums of a few waves, with sin/cos from nodes.waves.sin_cos_turns (the GPUs' own
  are off by up to 2e-4 on SwiftShader); measured 1.5e-7 to 3.6e-7.
* heights at |x|, |z| up to 2 km and t = 1 h: within 1e-4 m of the js module (float64) and of
  watergraph.sample: the Gerstner phases are exact in float32 (see nodes/waves.py), so what is left
  is float32 rounding of a ~1 m sum.
* images: at most 0.5% of the pixels differ by more than 2/255 in any channel (rasterisers may decide
  the coverage of a silhouette pixel, where the displaced surface hides itself or meets the
  background, differently); every other pixel within 2/255.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.numpy_stages import evaluate_vertex_stage
from watergraph.harness.mesh import (
    mesh_inputs,
    plane_mesh,
    probe_vertex_moderngl,
    probe_vertex_wgpu,
    render_material_moderngl,
    render_material_wgpu,
)
from watergraph.nodes.waves import gerstner_offset

from .conftest import need
from .stage_graphs import gerstner_sea_material


def _browser_probe(backend):
    from watergraph.harness.mesh_browser import probe_vertex_browser

    return lambda program, inputs, mesh: probe_vertex_browser(backend, program, inputs, mesh)


def _browser_render(backend):
    from watergraph.harness.mesh_browser import render_material_browser

    return lambda program, inputs, size, mesh: render_material_browser(backend, program, inputs, size, mesh)


PROBES = {"moderngl": (probe_vertex_moderngl, "gl"), "wgpu": (probe_vertex_wgpu, "zero_one"),
          **{b: (_browser_probe(b), "gl" if b.endswith("webgl2") else "zero_one")
             for b in ("chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu")}}
RENDERERS = {"moderngl": (render_material_moderngl, "gl"), "wgpu": (render_material_wgpu, "zero_one"),
             **{b: (_browser_render(b), "gl" if b.endswith("webgl2") else "zero_one")
                for b in ("chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu")}}
IMAGE_SIZE = (160, 120)
LARGEST_PHASE_TIME = 3600.0


@pytest.fixture(scope="module")
def sea() -> wg.Program:
    return wg.compile_graph(gerstner_sea_material())


def relative_error(found: np.ndarray, expected: np.ndarray) -> float:
    scale = np.maximum(1.0, np.abs(expected).max(axis=1, keepdims=True))
    return float((np.abs(found - expected) / scale).max())


@pytest.mark.parametrize("backend", sorted(PROBES))
def test_the_vertex_probe_agrees_with_the_numpy_vertex_stage(backend, sea, gl_context, wgpu_device):
    probe, convention = PROBES[backend]
    mesh = plane_mesh(128, 16.0)
    inputs = mesh_inputs(IMAGE_SIZE, convention, time=1.25)
    found = need(lambda: probe(sea, inputs, mesh), backend)
    expected = evaluate_vertex_stage(sea, mesh.attributes, inputs)
    assert "position" in found  # three.js: positionNode only (it makes its own clip position and normal)
    for output in found:
        assert relative_error(found[output], expected[output]) < 1e-5, output
    # the probe is not trivially equal: the surface really moved
    assert np.abs(found["position"] - mesh.vertices[:, :3]).max() > 0.3


@pytest.mark.parametrize("backend", sorted(PROBES))
def test_heights_at_2_km_after_an_hour_agree_with_js_and_sample(backend, sea, gl_context, wgpu_device, tmp_path):
    from watergraph.backends.js import write_js_module

    from .test_js_target import call_in_node

    probe, convention = PROBES[backend]
    mesh = plane_mesh(16, 16.0, center=(1984.0, -1984.0))  # vertices up to |x|, |z| = 2000 m, exact in float32
    rest = mesh.vertices[:, [0, 2]]
    found = need(lambda: probe(sea, mesh_inputs(IMAGE_SIZE, convention, time=LARGEST_PHASE_TIME), mesh), backend)
    gpu_height = found["position"][:, 1]
    sampled = wg.sample(gerstner_offset, rest_xz=rest, time=LARGEST_PHASE_TIME, amplitude_scale=1.0)[:, 1]
    module = write_js_module([gerstner_offset], str(tmp_path / "heights.js"))[0]
    js = np.array(call_in_node(Path(module), [("gerstner_offset", [p.tolist(), LARGEST_PHASE_TIME, 1.0])
                                              for p in rest]))[:, 1]
    assert np.abs(gpu_height - sampled).max() < 1e-4
    assert np.abs(gpu_height - js).max() < 1e-4
    assert np.abs(js).max() > 0.2  # real waves at that phase


def image_disagreement(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """(fraction of pixels over 2/255 in some channel, largest difference)."""
    difference = np.abs(a - b).max(axis=2)
    return float((difference > 2.0 / 255.0).mean()), float(difference.max())


@pytest.mark.browser
def test_the_displaced_surface_renders_alike_on_every_gpu_backend(sea, gl_context, wgpu_device):
    mesh = plane_mesh(128, 16.0)
    images = {}
    for backend, (render, convention) in RENDERERS.items():
        images[backend] = need(lambda r=render, c=convention: r(sea, mesh_inputs(IMAGE_SIZE, c), IMAGE_SIZE, mesh),
                               backend)
    reference = images["moderngl"]
    covered = reference[..., 3] > 0.5
    assert 0.3 < covered.mean() < 0.95  # the plane and the background (its silhouette) are both in view
    for backend, image in images.items():
        fraction, _ = image_disagreement(image, reference)
        assert fraction <= 0.005, backend
