"""Browser material renders take any well-typed material and any inputs (regressions found by the
fuzzer's material tier on identity matrices): int and ivec2 uniforms beside a texture read (raw
WebGL2 set them through float calls: GL error 1282), mat3 / mat4 uniforms and required textures in
three.js, per-draw values that do not match the camera (three.js took cameraPosition from its
camera), and the three.js vertex probe of a stage that reads the projection (a compute kernel has
no camera: "Cannot read properties of null (reading 'isArrayCamera')").

Each is drawn on the clip-space grid with identity matrices and compared with the reference
rasteriser at the default tolerance on its reliable pixels: no pixel centre lies on a grid line; the
columns and rows where the texel load steps are left out as sensitive to the vertex snapping (14%)."""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.numpy_raster import reference_raster
from watergraph.backends.numpy_stages import evaluate_vertex_stage
from watergraph.conformance.metrics import DEFAULT_TOLERANCE, compare_reliable, failures
from watergraph.harness.mesh import Mesh
from watergraph.harness.render import DEPTH_CONVENTION, SUBPIXEL_BITS

from .conftest import need

SIZE = (64, 48)  # FLIP needs more than a few pixels of structure; no centre on a grid line
GRID = 6


@wg.material
def awkward_inputs():
    """Int, ivec2, mat3 and mat4 uniforms, a texture, the camera position and the projection."""
    steps = wg.uniform("steps", wg.int, 3)
    offset = wg.uniform("texel_offset", wg.ivec2, (1, 2))
    turn = wg.uniform("turn", wg.mat3, 1.0)
    lift = wg.uniform("lift", wg.mat4, 1.0)
    picture = wg.texture("picture", doc="any colour texture")
    p = wg.vertex_position()
    tilt = (wg.projection() @ wg.vec4(p, 1.0)).w  # per vertex: the probe's compute kernel reads it
    uv = wg.vertex_uv()
    texel = picture.load(wg.ivec2(uv * 4.0) + offset).rgb
    tint = turn @ wg.vec3(uv, 0.25) + (lift @ wg.vec4(wg.camera_position() * 0.01, 1.0)).xyz
    color = wg.fract(texel * wg.to_float(steps) * 0.3 + tint * 0.5 + tilt * 0.1)
    return {"position": p, "color": wg.vec4(color, 1.0)}


def clip_space_grid() -> Mesh:
    """GRID x GRID quads over clip space's [-1, 1]^2 at z = 0, uv = (x, y) / 2 + 1/2."""
    steps = np.linspace(-1.0, 1.0, GRID + 1)
    x, y = np.meshgrid(steps, steps)
    vertices = np.zeros(((GRID + 1) ** 2, 8), np.float32)
    vertices[:, 0], vertices[:, 1], vertices[:, 5] = x.ravel(), y.ravel(), 1.0
    vertices[:, 6], vertices[:, 7] = (x.ravel() + 1.0) / 2.0, (y.ravel() + 1.0) / 2.0
    corner = (np.arange(GRID)[:, None] * (GRID + 1) + np.arange(GRID)[None, :]).ravel()
    a, b, c, d = corner, corner + 1, corner + GRID + 1, corner + GRID + 2
    return Mesh(vertices, np.stack([a, b, c, b, d, c], axis=1).ravel().astype(np.uint32))


def identity_inputs() -> dict:
    eye = np.eye(4)
    rng = np.random.default_rng(7)
    picture = np.rint(rng.uniform(0, 255, (8, 8, 4))) / 255.0
    return {"view": eye, "projection": eye, "inverse_projection": eye, "model_matrix": eye,
            "camera_position": (0.0, 9.0, 16.0),  # not the identity camera's own: taken as given
            "steps": 2, "texel_offset": (2, 1), "turn": np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
            "lift": np.diag([1.0, 2.0, 0.5, 1.0]), "picture": picture.astype(np.float32)}


BROWSERS = ("chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu")


@pytest.mark.parametrize("backend", BROWSERS)
def test_a_material_with_awkward_inputs_renders_in_the_browser(backend):
    from watergraph.harness.mesh_browser import render_material_browser

    program = wg.compile_graph(awkward_inputs)
    inputs = {k: v for k, v in identity_inputs().items()
              if k in program.builtins or k in {u.name for u in program.uniforms} | {"picture"}}
    grid = clip_space_grid()
    raster = reference_raster(program, grid.attributes, grid.indices, inputs, SIZE, DEPTH_CONVENTION[backend],
                              SUBPIXEL_BITS[backend])
    assert raster.covered.all() and raster.reliable.mean() > 0.8
    image = need(lambda: render_material_browser(backend, program, inputs, SIZE, grid), backend)
    assert failures(compare_reliable(raster.image, image, raster.reliable), DEFAULT_TOLERANCE) == []


@pytest.mark.parametrize("backend", ["three-webgl2", "three-webgpu"])
def test_the_three_vertex_probe_takes_the_projection_as_given(backend):
    from watergraph.harness.mesh_browser import probe_vertex_browser

    program = wg.compile_graph(awkward_inputs)
    inputs = {k: v for k, v in identity_inputs().items()
              if k in program.builtins or k in {u.name for u in program.uniforms} | {"picture"}}
    grid = clip_space_grid()
    expected = evaluate_vertex_stage(program, grid.attributes, inputs, None, DEPTH_CONVENTION[backend])
    found = need(lambda: probe_vertex_browser(backend, program, inputs, grid), backend)
    assert np.abs(found["position"] - expected["position"]).max() == 0.0
