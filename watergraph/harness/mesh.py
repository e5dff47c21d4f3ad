"""Materials on real geometry: a tessellated plane, drawn and probed on the native GPU backends.

* :func:`plane_mesh`: a grid of quads in the xz plane (y = 0, normal +y), one interleaved vertex
  buffer (position, normal, uv: 32 bytes, the layout of ``backends.validate.MESH_BUFFER_LAYOUT``)
  and a triangle index list.
* :func:`mesh_inputs`: the renderer inputs for one backend (camera matrices in its clip-space
  depth convention, identity model matrix, time, resolution).
* :func:`render_material_moderngl` / :func:`render_material_wgpu`: the material's image, depth-tested.
* :func:`probe_vertex_moderngl` / :func:`probe_vertex_wgpu`: the vertex stage's outputs at every
  vertex, read back as numbers: transform feedback in OpenGL, and in WebGPU (whose vertex stage
  cannot write storage) a compute entry point that calls the module's own ``wg_vertex_stage``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..backends.glsl import emit_glsl
from ..backends.glsl_stages import ATTRIBUTE_LOCATIONS, emit_glsl_vertex
from ..backends.validate import MESH_BUFFER_LAYOUT, gl_context, wgpu_device
from ..backends.wgsl import bindings
from ..backends.wgsl_stages import emit_wgsl_material
from ..errors import BackendUnavailable
from ..ir import Material, Node
from ..program import Program
from .fixtures import Camera
from .gpu import layout_entry, pack_uniforms, set_gl_uniforms, texture_arrays, texture_wraps
from .inputs import require_textures

MESH_CAMERA = Camera(position=(0.0, 9.0, 16.0), target=(0.0, 0.0, -2.0), fov_y_degrees=55.0, near=0.5, far=200.0)


@dataclass(frozen=True)
class Mesh:
    vertices: np.ndarray  # (N, 8) float32: position xyz, normal xyz, uv
    indices: np.ndarray  # (3 T,) uint32

    @property
    def attributes(self) -> dict[str, np.ndarray]:
        """The per-vertex arrays by builtin name, for the NumPy reference."""
        return {"vertex_position": self.vertices[:, 0:3], "vertex_normal": self.vertices[:, 3:6],
                "vertex_uv": self.vertices[:, 6:8]}


def plane_mesh(quads: int = 128, half_size: float = 16.0, center: tuple[float, float] = (0.0, 0.0)) -> Mesh:
    """``quads`` x ``quads`` quads over [-half_size, half_size]^2 around ``center`` (x, z), at y = 0."""
    steps = np.linspace(-half_size, half_size, quads + 1)
    x, z = np.meshgrid(center[0] + steps, center[1] + steps)
    u, v = np.meshgrid(np.linspace(0.0, 1.0, quads + 1), np.linspace(1.0, 0.0, quads + 1))
    count = (quads + 1) ** 2
    vertices = np.zeros((count, 8), np.float32)
    vertices[:, 0], vertices[:, 2] = x.reshape(-1), z.reshape(-1)
    vertices[:, 4] = 1.0
    vertices[:, 6], vertices[:, 7] = u.reshape(-1), v.reshape(-1)
    row = np.arange(quads)
    corner = (row[:, None] * (quads + 1) + row[None, :]).reshape(-1)
    a, b, c, d = corner, corner + 1, corner + quads + 1, corner + quads + 2
    indices = np.stack([a, c, b, b, c, d], axis=1).reshape(-1).astype(np.uint32)  # counter-clockwise from +y
    return Mesh(vertices, indices)


def mesh_inputs(size: tuple[int, int], convention: str, time: float = 1.25, camera: Camera = MESH_CAMERA,
                extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """Inputs of a material draw in one depth convention ("gl" or "zero_one")."""
    width, height = size
    view = camera.view_matrix()
    projection = camera.projection(width / height, convention)
    inputs: dict[str, Any] = {"view": view, "projection": projection, "inverse_view": np.linalg.inv(view),
                              "inverse_projection": np.linalg.inv(projection), "model_matrix": np.eye(4),
                              "time": time, "camera_near": camera.near, "camera_far": camera.far,
                              "camera_position": camera.position}
    inputs.update(extra or {})
    return inputs


def _used_attributes(program: Program) -> list[str]:
    assert program.vertex is not None
    return [name for name in ATTRIBUTE_LOCATIONS if name in program.vertex.builtins] or ["vertex_position"]


# --- moderngl ----------------------------------------------------------------------------------------


def _attribute_format(shader: Any, program: Program) -> tuple[str, ...]:
    """moderngl's buffer format and attribute names for the interleaved vertex buffer. An attribute
    the linker removed (it feeds only outputs this draw does not use, such as a varying in a
    transform-feedback probe) is skipped like an unused one."""
    layout = {"vertex_position": "3f", "vertex_normal": "3f", "vertex_uv": "2f"}
    used = {name for name in _used_attributes(program) if f"wg_{name}" in shader}
    fmt = " ".join(layout[name] if name in used else layout[name].replace("f", "x4") for name in ATTRIBUTE_LOCATIONS)
    return (fmt, *(f"wg_{name}" for name in ATTRIBUTE_LOCATIONS if name in used))


def _gl_vertex_array(ctx: Any, shader: Any, program: Program, mesh: Mesh, resources: list[Any]) -> Any:
    buffer = ctx.buffer(mesh.vertices.tobytes())
    index = ctx.buffer(mesh.indices.tobytes())
    resources += [buffer, index]
    vertex_array = ctx.vertex_array(shader, [(buffer, *_attribute_format(shader, program))], index_buffer=index,
                                    index_element_size=4)
    resources.append(vertex_array)
    return vertex_array


def render_material_moderngl(program: Program, inputs: dict[str, Any], size: tuple[int, int], mesh: Mesh
                             ) -> np.ndarray:
    """The material's .vert + .frag drawing ``mesh`` into RGBA32F with a depth test; top row first."""
    import moderngl

    require_textures(program, inputs)
    ctx = gl_context()
    width, height = size
    with ctx:
        try:
            shader = ctx.program(vertex_shader=emit_glsl_vertex(program), fragment_shader=emit_glsl(program))
        except moderngl.Error as error:
            raise BackendUnavailable("moderngl could not build the material", expected="valid shaders",
                                     found=str(error)) from None
        target = ctx.texture((width, height), 4, dtype="f4")
        depth = ctx.depth_renderbuffer((width, height))
        framebuffer = ctx.framebuffer(color_attachments=[target], depth_attachment=depth)
        resources: list[Any] = [shader, target, depth, framebuffer]
        try:
            set_gl_uniforms(shader, program, inputs, size)
            unit = 0
            wraps = texture_wraps(program)
            for name, (kind, data) in texture_arrays(program, inputs).items():
                h, w = data.shape[:2]
                rows = np.ascontiguousarray(data[::-1])
                texture = ctx.texture((w, h), 4 if kind != "depth" else 1, rows.tobytes(),
                                      dtype="f1" if kind == "color" else "f4")
                linear = moderngl.LINEAR if kind == "color" else moderngl.NEAREST
                texture.filter = (linear, linear)
                texture.repeat_x = texture.repeat_y = wraps[name] == "repeat"
                resources.append(texture)
                if name in shader:
                    texture.use(location=unit)
                    shader[name].value = unit
                    unit += 1
            vertex_array = _gl_vertex_array(ctx, shader, program, mesh, resources)
            framebuffer.use()
            framebuffer.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
            ctx.enable(moderngl.DEPTH_TEST)
            try:
                vertex_array.render(moderngl.TRIANGLES)
            finally:
                ctx.disable(moderngl.DEPTH_TEST)
            raw = np.frombuffer(framebuffer.read(components=4, dtype="f4"), dtype=np.float32)
            return np.ascontiguousarray(raw.reshape(height, width, 4)[::-1])
        finally:
            for resource in reversed(resources):
                resource.release()


def probe_vertex_moderngl(program: Program, inputs: dict[str, Any], mesh: Mesh) -> dict[str, np.ndarray]:
    """Transform feedback of the vertex shader: object-space position and normal, clip position."""
    ctx = gl_context()
    count = len(mesh.vertices)
    with ctx:
        shader = ctx.program(vertex_shader=emit_glsl_vertex(program, capture=True),
                             varyings=["wg_out_position", "wg_out_normal", "gl_Position"])
        resources: list[Any] = [shader]
        try:
            set_gl_uniforms(shader, program, inputs, (1, 1))
            buffer = ctx.buffer(mesh.vertices.tobytes())
            captured = ctx.buffer(reserve=count * 10 * 4)
            resources += [buffer, captured]
            vertex_array = ctx.vertex_array(shader, [(buffer, *_attribute_format(shader, program))])
            framebuffer = ctx.simple_framebuffer((1, 1))  # a bound, complete framebuffer: EGL has no default
            resources += [vertex_array, framebuffer]
            framebuffer.use()
            import moderngl

            vertex_array.transform(captured, mode=moderngl.POINTS, vertices=count)
            data = np.frombuffer(captured.read(), dtype=np.float32).reshape(count, 10)
            return {"position": data[:, 0:3].copy(), "normal": data[:, 3:6].copy(), "clip": data[:, 6:10].copy()}
        finally:
            for resource in reversed(resources):
                resource.release()


# --- wgpu -------------------------------------------------------------------------------------------


def probe_entry_point(program: Program) -> str:
    """WGSL appended to a material's module by the vertex probe: a compute entry point that runs
    ``wg_vertex_stage`` on each vertex of a storage buffer and stores the outputs (group 1)."""
    fields = {"vertex_position": "v.position.xyz", "vertex_normal": "v.normal.xyz", "vertex_uv": "v.uv.xy"}
    arguments = ", ".join(fields[name] for name in _used_attributes(program))
    return f"""
// --- vertex probe (added by watergraph.harness.mesh; not part of the emitted module) ---
struct wg_ProbeVertex {{ position: vec4f, normal: vec4f, uv: vec4f }}
@group(1) @binding(0) var<storage, read> wg_probe_in: array<wg_ProbeVertex>;
@group(1) @binding(1) var<storage, read_write> wg_probe_out: array<vec4f>;

@compute @workgroup_size(64)
fn wg_probe(@builtin(global_invocation_id) id: vec3u) {{
    let i = id.x;
    if (i >= arrayLength(&wg_probe_in)) {{
        return;
    }}
    let v = wg_probe_in[i];
    let outputs = wg_vertex_stage(wg_Attributes({arguments}));
    wg_probe_out[3u * i] = vec4f(outputs.position, 1.0);
    wg_probe_out[3u * i + 1u] = vec4f(outputs.normal, 0.0);
    wg_probe_out[3u * i + 2u] = outputs.clip;
}}
"""


def probe_vertices(mesh: Mesh) -> np.ndarray:
    """The probe's input: each vertex as three vec4 (position, normal, uv), std430-aligned."""
    padded = np.zeros((len(mesh.vertices), 12), np.float32)
    vertices = mesh.vertices
    padded[:, 0:3], padded[:, 4:7], padded[:, 8:10] = vertices[:, 0:3], vertices[:, 3:6], vertices[:, 6:8]
    return padded


def probe_vertex_wgpu(program: Program, inputs: dict[str, Any], mesh: Mesh) -> dict[str, np.ndarray]:
    """The module's own vertex stage in a compute pass (wgpu): position, normal, clip per vertex."""
    import wgpu

    device = wgpu_device()
    count = len(mesh.vertices)
    module = device.create_shader_module(code=emit_wgsl_material(program) + probe_entry_point(program))
    pipeline = device.create_compute_pipeline(layout="auto", compute={"module": module, "entry_point": "wg_probe"})
    uniform_bytes = pack_uniforms(program, inputs, (1, 1))
    uniforms = device.create_buffer_with_data(data=uniform_bytes, usage=wgpu.BufferUsage.UNIFORM)
    source = device.create_buffer_with_data(data=probe_vertices(mesh).tobytes(), usage=wgpu.BufferUsage.STORAGE)
    out = device.create_buffer(size=count * 48, usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_SRC)
    group0 = device.create_bind_group(layout=pipeline.get_bind_group_layout(0), entries=[
        {"binding": 0, "resource": {"buffer": uniforms, "offset": 0, "size": len(uniform_bytes)}}])
    group1 = device.create_bind_group(layout=pipeline.get_bind_group_layout(1), entries=[
        {"binding": 0, "resource": {"buffer": source, "offset": 0, "size": source.size}},
        {"binding": 1, "resource": {"buffer": out, "offset": 0, "size": out.size}}])
    encoder = device.create_command_encoder()
    compute = encoder.begin_compute_pass()
    compute.set_pipeline(pipeline)
    compute.set_bind_group(0, group0)
    compute.set_bind_group(1, group1)
    compute.dispatch_workgroups((count + 63) // 64)
    compute.end()
    device.queue.submit([encoder.finish()])
    data = np.frombuffer(device.queue.read_buffer(out), dtype=np.float32).reshape(count, 3, 4)
    return {"position": data[:, 0, :3].copy(), "normal": data[:, 1, :3].copy(), "clip": data[:, 2].copy()}


def render_material_wgpu(program: Program, inputs: dict[str, Any], size: tuple[int, int], mesh: Mesh) -> np.ndarray:
    """The material's two-stage WGSL drawing ``mesh`` into rgba32float with a depth test; top row first."""
    require_textures(program, inputs)
    import wgpu

    device = wgpu_device()
    width, height = size
    module = device.create_shader_module(code=emit_wgsl_material(program))
    # the layout of every declared binding, not "auto": a binding the shader compiler finds unused
    # (a sampler beside a texture read only by load) would be left out of an automatic layout
    bind_group_layout = device.create_bind_group_layout(entries=[layout_entry(b) for b in bindings(program)])
    pipeline = device.create_render_pipeline(
        layout=device.create_pipeline_layout(bind_group_layouts=[bind_group_layout]),
        vertex={"module": module, "entry_point": "wg_vertex", "buffers": MESH_BUFFER_LAYOUT},
        fragment={"module": module, "entry_point": "wg_fragment", "targets": [{"format": "rgba32float"}]},
        primitive={"topology": "triangle-list"},
        depth_stencil={"format": "depth32float", "depth_write_enabled": True, "depth_compare": "less"},
    )
    uniform_bytes = pack_uniforms(program, inputs, size)
    uniforms = device.create_buffer_with_data(data=uniform_bytes, usage=wgpu.BufferUsage.UNIFORM)
    arrays = texture_arrays(program, inputs)
    wraps = texture_wraps(program)
    entries: list[dict[str, Any]] = []
    for binding in bindings(program):
        if binding.kind == "uniforms":
            entries.append({"binding": 0, "resource": {"buffer": uniforms, "offset": 0, "size": len(uniform_bytes)}})
        elif binding.kind == "sampler":
            address = "repeat" if wraps[binding.input_name] == "repeat" else "clamp-to-edge"
            entries.append({"binding": binding.binding, "resource": device.create_sampler(
                mag_filter="linear", min_filter="linear", address_mode_u=address, address_mode_v=address)})
        else:
            kind, data = arrays[binding.name]
            h, w = data.shape[:2]
            texture_format, texel = {"color": ("rgba8unorm", 4), "depth": ("r32float", 4)}[kind]
            texture = device.create_texture(size=(w, h, 1), format=texture_format,
                                            usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
            device.queue.write_texture({"texture": texture}, data.tobytes(), {"bytes_per_row": w * texel,
                                                                               "rows_per_image": h}, (w, h, 1))
            entries.append({"binding": binding.binding, "resource": texture.create_view()})
    bind_group = device.create_bind_group(layout=bind_group_layout, entries=entries)
    vertex_buffer = device.create_buffer_with_data(data=mesh.vertices.tobytes(), usage=wgpu.BufferUsage.VERTEX)
    index_buffer = device.create_buffer_with_data(data=mesh.indices.tobytes(), usage=wgpu.BufferUsage.INDEX)
    target = device.create_texture(size=(width, height, 1), format="rgba32float",
                                   usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC)
    depth = device.create_texture(size=(width, height, 1), format="depth32float",
                                  usage=wgpu.TextureUsage.RENDER_ATTACHMENT)
    encoder = device.create_command_encoder()
    render_pass = encoder.begin_render_pass(
        color_attachments=[{"view": target.create_view(), "load_op": "clear", "store_op": "store",
                            "clear_value": (0, 0, 0, 0)}],
        depth_stencil_attachment={"view": depth.create_view(), "depth_load_op": "clear", "depth_store_op": "store",
                                  "depth_clear_value": 1.0})
    render_pass.set_pipeline(pipeline)
    render_pass.set_bind_group(0, bind_group)
    render_pass.set_vertex_buffer(0, vertex_buffer)
    render_pass.set_index_buffer(index_buffer, wgpu.IndexFormat.uint32)
    render_pass.draw_indexed(len(mesh.indices))
    render_pass.end()
    device.queue.submit([encoder.finish()])
    raw = device.queue.read_texture({"texture": target}, {"bytes_per_row": width * 16, "rows_per_image": height},
                                    (width, height, 1))
    return np.frombuffer(raw, dtype=np.float32).reshape(height, width, 4).copy()



def surface_height_material(material: Material) -> Material:
    """The material's own displaced surface, coloured by its world height: colour = (h, h, h, 1) with
    h = (model * vec4(position, 1)).y, interpolated across each triangle as the rasteriser draws it."""
    from .. import types as t

    position = material.position
    one = Node("const", (), ((1.0,),), t.FLOAT, None, position.loc)
    model = Node("builtin", (), ("model_matrix",), t.MAT4, "model_matrix", position.loc)
    world = Node("matmul", (model, Node("construct", (position, one), ("vec4",), t.VEC4, None, position.loc)), (),
                 t.VEC4, None, position.loc)
    height = Node("swizzle", (world,), ((1,),), t.FLOAT, "surface_height", position.loc)
    color = Node("construct", (height, height, height, one), ("vec4",), t.VEC4, None, position.loc)
    return Material(f"{material.name}_height", position, material.normal, color, material.doc, material.loc)


def top_down_inputs(center: tuple[float, float], half_size: float, convention: str, time: float) -> dict[str, Any]:
    """An orthographic camera looking straight down at world (x, z) = ``center``: the image's column
    i and row r (top first) see x = cx - half + (i + 0.5) * 2 half / W, z = cz - half + (r + 0.5) * 2 half / H."""
    eye = np.array([center[0], 100.0, center[1]])
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = (1.0, 0.0, 0.0), (0.0, 0.0, -1.0), (0.0, 1.0, 0.0)
    view[:3, 3] = -view[:3, :3] @ eye
    near, far = 1.0, 200.0
    projection = np.diag([1.0 / half_size, 1.0 / half_size, 0.0, 1.0])
    if convention == "gl":
        projection[2, 2], projection[2, 3] = -2.0 / (far - near), -(far + near) / (far - near)
    else:
        projection[2, 2], projection[2, 3] = -1.0 / (far - near), -near / (far - near)
    return {"view": view, "projection": projection, "model_matrix": np.eye(4), "time": time,
            "inverse_view": np.linalg.inv(view), "inverse_projection": np.linalg.inv(projection)}
