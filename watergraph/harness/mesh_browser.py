"""Materials on the tessellated plane in headless Chromium: raw WebGL2 and WebGPU (draw and vertex
probe) and three.js on both of its backends (draw), through the same browser session as
:mod:`.browser`. The page side is ``web/mesh.js``.

Row order and depth conventions are as for the full-screen renders (see :mod:`.browser`); the vertex
probe is transform feedback in WebGL2 and a compute pass over ``wg_vertex_stage`` in WebGPU, as in
:mod:`.mesh`. In three.js (both backends) the probe evaluates the factory's ``positionNode`` in a
compute kernel fed storage-buffer vertices through the factory's own attribute parameters; three
makes its clip position and normal itself, so the position is what it reports.

Any well-typed material takes any inputs here: three.js is given every texture and every per-draw
value (matrices, camera position, near/far, time) as factory parameters with the values the other
backends receive, even where they do not match its camera, and draws both faces of the mesh placed
by the inputs' model matrix, as the raw backends and the NumPy reference do.
"""

from __future__ import annotations

import base64
from typing import Any

import numpy as np

from ..backends.glsl import emit_glsl_es
from ..backends.glsl_stages import emit_glsl_es_vertex
from ..backends.tsl import camel_case, factory_name, uniform_keys
from ..backends.tsl_stages import emit_tsl_material
from ..backends.validate import MESH_BUFFER_LAYOUT
from ..backends.wgsl import BINDING_LAYOUT, bindings
from ..backends.wgsl_stages import emit_wgsl_material
from ..program import Program
from .browser import (
    THREE_TEXTURE_ROWS,
    _b64,
    _call_with_restart,
    _gl_uniforms,
    _pixels,
    session,
    three_parameters,
    three_uniform_value,
)
from .gpu import pack_uniforms, texture_arrays, texture_wraps, uniform_values
from .inputs import require_textures
from .mesh import Mesh, probe_entry_point, probe_vertices

MESH_BACKENDS = ("chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu")


def _wait_for_mesh_page() -> None:
    session().page.wait_for_function("window.wgMeshReady === true", timeout=30_000)


def _mesh_job(mesh: Mesh) -> dict[str, Any]:
    return {"vertices": _b64(mesh.vertices), "indices": _b64(mesh.indices), "count": len(mesh.vertices)}


def _gl_textures(program: Program, inputs: dict[str, Any]) -> list[dict[str, Any]]:
    wraps = texture_wraps(program)
    return [{"name": name, "kind": kind, "width": data.shape[1], "height": data.shape[0], "wrap": wraps[name],
             "data": _b64(data[::-1])} for name, (kind, data) in texture_arrays(program, inputs).items()]


def render_material_browser(backend: str, program: Program, inputs: dict[str, Any], size: tuple[int, int],
                            mesh: Mesh, page_depths: dict[str, Mesh] | None = None) -> np.ndarray:
    """The material drawing ``mesh`` on one browser backend: (H, W, 4) float32, top row first.

    ``page_depths`` names depth textures that three.js renders itself in the page, from the draw's
    camera, with the hull-mask helper users call (``nodes/hull_mask.js``): texture name to the closed
    volume (world space) whose front-face depth it is. The raw backends read those textures from
    ``inputs`` like any other (see :func:`.hull_mask.rasterise_depth`)."""
    require_textures(program, inputs)
    _wait_for_mesh_page()
    width, height = size
    base = {"width": width, "height": height, **_mesh_job(mesh)}
    if backend == "chromium-webgl2":
        job = {**base, "vertex": emit_glsl_es_vertex(program), "fragment": emit_glsl_es(program),
               "uniforms": _gl_uniforms(program, inputs, size), "textures": _gl_textures(program, inputs)}
        return _pixels(_call_with_restart("wgRenderMeshWebGL2", lambda _: job, backend), size)
    if backend == "chromium-webgpu":
        textures = {name: {"kind": kind, "width": data.shape[1], "height": data.shape[0], "data": _b64(data)}
                    for name, (kind, data) in texture_arrays(program, inputs).items()}
        wraps = texture_wraps(program)
        job = {**base, "wgsl": emit_wgsl_material(program), "buffers": _js_buffers(),
               "uniforms": base64.b64encode(pack_uniforms(program, inputs, size)).decode("ascii"),
               "bindings": [{"binding": b.binding, "kind": b.kind, "name": b.name,
                             "wrap": wraps.get(b.input_name, "clamp")} for b in bindings(program)],
               "bindingLayout": BINDING_LAYOUT, "textures": textures}
        return _pixels(_call_with_restart("wgRenderMeshWebGPU", lambda _: job, backend), size)
    which = "webgl2" if backend == "three-webgl2" else "webgpu"
    uniforms = _three_uniforms(program, inputs, size)
    # the camera three.js draws with: the inputs' own (a material that reads no matrix gets the
    # reference's defaults, identity)
    view = np.asarray(inputs.get("view", np.eye(4)), dtype=np.float64)
    textures = _three_textures(program, inputs, backend)
    # the per-draw values as given, even where they do not match the camera (three.js would take
    # cameraPosition and the matrices from its camera)
    parameters = three_parameters(program, inputs, size)
    in_page = page_depths or {}
    hull_masks = {camel_case(name): _mesh_job(volume) for name, volume in in_page.items()}
    textures = {name: texture for name, texture in textures.items() if name not in in_page}
    parameters = {key: value for key, value in parameters.items() if key not in hull_masks}

    def page_job(current: Any) -> dict[str, Any]:
        return {**base, "backend": which, "module": current.publish(emit_tsl_material(program), ".tsl.js"),
                "factory": factory_name(program.name), "uniforms": uniforms, "textures": textures,
                "parameters": parameters, "hullMasks": hull_masks,
                "time": float(inputs.get("time", 0.0)), "usesTime": "time" in program.builtins,
                "view": [float(v) for v in view.T.reshape(-1)],
                "inverseView": [float(v) for v in np.linalg.inv(view).T.reshape(-1)],
                "projection": _column_major(inputs.get("projection", np.eye(4))),
                "model": _column_major(inputs.get("model_matrix", np.eye(4)))}

    return _pixels(_call_with_restart("wgRenderMeshThree", page_job, backend), size)


def _three_textures(program: Program, inputs: dict[str, Any], backend: str) -> dict[str, Any]:
    flip_rows = THREE_TEXTURE_ROWS[backend] == "bottom-first"
    wraps = texture_wraps(program)
    return {name: {"kind": kind, "width": data.shape[1], "height": data.shape[0], "wrap": wraps[name],
                   "data": _b64(data[::-1] if flip_rows else data)}
            for name, (kind, data) in texture_arrays(program, inputs).items()}


def _column_major(matrix: Any) -> list[float]:
    return [float(v) for v in np.asarray(matrix, dtype=np.float64).T.reshape(-1)]


def _three_uniforms(program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> dict[str, list[Any]]:
    """The TSL module's uniforms by its API keys (camelCase), as :func:`.browser.three_uniform_value`
    gives them (matrices column-major, a scalar given for a vector repeated, arrays per element)."""
    values = uniform_values(program, inputs, size)
    keys = uniform_keys([u.name for u in program.uniforms])
    return {keys[u.name]: three_uniform_value(u.type, values[u.name]) for u in program.uniforms}


def _js_buffers() -> list[dict[str, Any]]:
    return [{"arrayStride": layout["array_stride"], "stepMode": layout["step_mode"],
             "attributes": [{"format": a["format"], "offset": a["offset"], "shaderLocation": a["shader_location"]}
                            for a in layout["attributes"]]} for layout in MESH_BUFFER_LAYOUT]


def probe_vertex_browser(backend: str, program: Program, inputs: dict[str, Any], mesh: Mesh
                         ) -> dict[str, np.ndarray]:
    """The vertex stage's outputs at every vertex on a raw browser backend (chromium-webgl2 / -webgpu)."""
    _wait_for_mesh_page()
    count = len(mesh.vertices)
    if backend == "chromium-webgl2":
        job = {**_mesh_job(mesh), "vertex": emit_glsl_es_vertex(program, capture=True),
               "fragment": emit_glsl_es(program), "uniforms": _gl_uniforms(program, inputs, (1, 1))}
        result = _call_with_restart("wgProbeMeshWebGL2", lambda _: job, backend)
        data = np.frombuffer(base64.b64decode(result["values"]), dtype=np.float32).reshape(count, 10)
        return {"position": data[:, 0:3].copy(), "normal": data[:, 3:6].copy(), "clip": data[:, 6:10].copy()}
    if backend.startswith("three-"):

        def three_job(current: Any) -> dict[str, Any]:
            return {"backend": "webgl2" if backend == "three-webgl2" else "webgpu", "count": count,
                    "module": current.publish(emit_tsl_material(program), ".tsl.js"),
                    "factory": factory_name(program.name), "probeVertices": _b64(probe_vertices(mesh)),
                    # the per-draw values as uniforms: a compute kernel has no camera to take them from
                    "parameters": three_parameters(program, inputs, (1, 1)),
                    "textures": _three_textures(program, inputs, backend),
                    "time": float(inputs.get("time", 0.0)), "usesTime": "time" in program.builtins,
                    "uniforms": _three_uniforms(program, inputs, (1, 1))}

        result = _call_with_restart("wgProbeMeshThree", three_job, backend)
        data = np.frombuffer(base64.b64decode(result["values"]), dtype=np.float32).reshape(count, 4)
        return {"position": data[:, :3].copy()}
    job = {"count": count, "wgsl": emit_wgsl_material(program) + probe_entry_point(program),
           "uniforms": base64.b64encode(pack_uniforms(program, inputs, (1, 1))).decode("ascii"),
           "probeVertices": _b64(probe_vertices(mesh))}
    result = _call_with_restart("wgProbeMeshWebGPU", lambda _: job, backend)
    rows = np.frombuffer(base64.b64decode(result["values"]), dtype=np.float32).reshape(count, 3, 4)
    return {"position": rows[:, 0, :3].copy(), "normal": rows[:, 1, :3].copy(), "clip": rows[:, 2].copy()}
