"""Native GPU renderers: GLSL 330 through moderngl (EGL) and WGSL through wgpu-py (Vulkan).

Both render the graph's full-screen pass into a float (RGBA32F) target and return the image in
watergraph's convention: (H, W, 4) float32, top row first. Inputs arrive in that convention too;
the per-API orientation is applied here, once: OpenGL stores texture rows bottom-first and reads
the framebuffer bottom-first, WebGPU does both top-first.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..backends.clike import VERTEX_ATTRIBUTES
from ..backends.glsl import GBUFFER_BUILTINS, emit_glsl
from ..backends.validate import FULLSCREEN_VERTEX_330, gl_context, wgpu_device
from ..backends.wgsl import BINDING_LAYOUT, Binding, bindings, emit_wgsl, uniform_layout
from ..errors import ShaderCompileError
from ..program import Program
from ..types import Type

PER_PIXEL = ("screen_uv", "frag_coord", *GBUFFER_BUILTINS)


def uniform_values(program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> dict[str, np.ndarray]:
    """Every uniform-like value the shaders declare, by shader name, as float64/int arrays.

    Matrices stay row-major here (numpy style); writers convert to column-major.
    """
    from ..backends.numpy_reference import BUILTIN_DEFAULTS

    values: dict[str, np.ndarray] = {}
    for uniform in program.uniforms:
        if uniform.type.kind == "array":  # (length, element components), one row per element
            assert uniform.type.element is not None
            shape = (uniform.type.size, uniform.type.element.components)
            values[uniform.name] = np.asarray(inputs.get(uniform.name, uniform.default), dtype=np.float64).reshape(
                shape)
        elif uniform.name in inputs:
            values[uniform.name] = np.asarray(inputs[uniform.name], dtype=np.float64)
        elif uniform.type.kind == "matrix":
            n = uniform.type.size
            values[uniform.name] = np.asarray(uniform.default, dtype=np.float64).reshape(n, n).T
        else:
            values[uniform.name] = np.asarray(uniform.default, dtype=np.float64)
    for name in program.builtins:
        if name in PER_PIXEL or name == "resolution" or name in VERTEX_ATTRIBUTES:
            continue
        values[f"wg_{name}"] = np.asarray(inputs.get(name, BUILTIN_DEFAULTS[name]), dtype=np.float64)
    values["wg_resolution"] = np.array(size, dtype=np.float64)
    return values


def array_uniform_names(program: Program) -> set[str]:
    """The uniforms that are arrays (set as one block of element values)."""
    return {u.name for u in program.uniforms if u.type.kind == "array"}


def texture_wraps(program: Program) -> dict[str, str]:
    """The sampler wrap mode each texture binding needs ("clamp" or "repeat"), G-buffer maps included."""
    wraps = {t.name: t.wrap for t in program.textures}
    wraps.update({f"wg_{b}_map": "clamp" for b in GBUFFER_BUILTINS})
    return wraps


def texture_arrays(program: Program, inputs: dict[str, Any]) -> dict[str, tuple[str, np.ndarray]]:
    """Texture name -> (kind, top-row-first data): colour as uint8 RGBA, depth as float32 R,
    G-buffer maps as float32 RGBA."""
    result: dict[str, tuple[str, np.ndarray]] = {}
    for texture in program.textures:
        data = np.asarray(inputs[texture.name], dtype=np.float32)
        if texture.kind == "depth":
            result[texture.name] = ("depth", np.ascontiguousarray(data.reshape(data.shape[0], data.shape[1])))
        else:
            if data.ndim == 2:
                data = np.repeat(data[:, :, None], 3, axis=2)
            if data.shape[2] == 3:
                data = np.concatenate([data, np.ones((*data.shape[:2], 1), np.float32)], axis=2)
            rgba8 = np.clip(np.rint(data * 255.0), 0, 255).astype(np.uint8)
            result[texture.name] = ("color", np.ascontiguousarray(rgba8))
    for builtin in GBUFFER_BUILTINS:
        if builtin in program.builtins:
            data = np.asarray(inputs[builtin], dtype=np.float32)
            rgba = np.concatenate([data, np.ones((*data.shape[:2], 1), np.float32)], axis=2)
            result[f"wg_{builtin}_map"] = ("gbuffer", np.ascontiguousarray(rgba))
    return result


def set_gl_uniforms(shader: Any, program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> None:
    """Every uniform of ``program`` (builtins included) into a linked moderngl program; one the GL
    compiler removed as unused is skipped. Matrices go column-major, ints and uints by their format."""
    arrays = array_uniform_names(program)
    for name, value in uniform_values(program, inputs, size).items():
        if name not in shader:
            continue
        member = shader[name]
        if name in arrays:  # tightly packed; GL may report fewer elements, up to the last one read
            member.write(np.ascontiguousarray(value[:member.array_length], dtype="f4").tobytes())
        elif value.ndim == 2:
            member.write(np.ascontiguousarray(value.T, dtype="f4").tobytes())  # column-major
        elif member.fmt[-1] in "iI":
            ints = [int(v) for v in value.reshape(-1)]
            member.value = ints[0] if len(ints) == 1 else tuple(ints)  # int, uint, ivecN or uvecN
        else:
            flat = value.reshape(-1).astype(float)
            member.value = float(flat[0]) if flat.size == 1 else tuple(flat)


def render_moderngl(program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> np.ndarray:
    """The GLSL 330 output, drawn as a full-screen triangle into an RGBA32F framebuffer."""
    import moderngl

    ctx = gl_context()
    width, height = size
    with ctx:
        try:
            shader = ctx.program(vertex_shader=FULLSCREEN_VERTEX_330, fragment_shader=emit_glsl(program))
        except moderngl.Error as error:
            raise ShaderCompileError("moderngl could not compile the emitted GLSL", expected="a valid shader",
                                     found=str(error)) from None
        target = ctx.texture((width, height), 4, dtype="f4")
        framebuffer = ctx.framebuffer(color_attachments=[target])
        resources: list[Any] = [shader, target, framebuffer]
        try:
            set_gl_uniforms(shader, program, inputs, size)
            unit = 0
            wraps = texture_wraps(program)
            for name, (kind, data) in texture_arrays(program, inputs).items():
                rows_bottom_first = np.ascontiguousarray(data[::-1])
                h, w = data.shape[:2]
                if kind == "color":
                    texture = ctx.texture((w, h), 4, rows_bottom_first.tobytes(), dtype="f1")
                    texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
                elif kind == "depth":
                    texture = ctx.texture((w, h), 1, rows_bottom_first.tobytes(), dtype="f4")
                    texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
                else:
                    texture = ctx.texture((w, h), 4, rows_bottom_first.tobytes(), dtype="f4")
                    texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
                texture.repeat_x = texture.repeat_y = wraps[name] == "repeat"
                resources.append(texture)
                if name in shader:
                    texture.use(location=unit)
                    shader[name].value = unit
                    unit += 1
            vertex_array = ctx.vertex_array(shader, [])
            resources.append(vertex_array)
            framebuffer.use()
            framebuffer.clear(0.0, 0.0, 0.0, 0.0)
            vertex_array.render(moderngl.TRIANGLES, vertices=3)
            raw = np.frombuffer(framebuffer.read(components=4, dtype="f4"), dtype=np.float32)
            return np.ascontiguousarray(raw.reshape(height, width, 4)[::-1])
        finally:
            for resource in reversed(resources):
                resource.release()


def pack_uniforms(program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> bytes:
    """The WGSL uniform struct's bytes, laid out by :func:`~watergraph.backends.wgsl.uniform_layout`."""
    fields, total = uniform_layout(program)
    values = uniform_values(program, inputs, size)
    buffer = bytearray(total)
    for field in fields:
        value = values[field.name]
        buffer[field.offset:field.offset + _field_size(field.type)] = _field_bytes(field.type, value)
    return bytes(buffer)


def _field_size(type_: Type) -> int:
    if type_.kind == "array":
        return 16 * type_.size
    if type_.kind == "matrix":
        return {"mat2": 16, "mat3": 48, "mat4": 64}[type_.name]
    return 4 * type_.size  # scalars and vectors of 4-byte components (float, int, uint)


def _field_bytes(type_: Type, value: np.ndarray) -> bytes:
    if type_.kind == "array":  # each element in a 16-byte slot (array<vec4f, N>)
        elements = np.asarray(value, dtype=np.float32).reshape(type_.size, -1)
        padded = np.zeros((type_.size, 4), np.float32)
        padded[:, :elements.shape[1]] = elements
        return padded.tobytes()
    if type_.kind == "matrix":
        n = type_.size
        columns = np.asarray(value, dtype=np.float32).reshape(n, n).T  # column c = value[:, c]
        padded = np.zeros((n, 4), np.float32)
        padded[:, :n] = columns
        return (padded if n == 3 else columns).tobytes()
    dtype = {"int": np.int32, "uint": np.uint32}.get(type_.scalar, np.float32)
    flat = np.asarray(value, dtype=np.float64).reshape(-1)
    if flat.size == 1 and type_.size > 1:
        flat = np.repeat(flat, type_.size)
    return (flat.astype(np.int64) if dtype != np.float32 else flat).astype(dtype).tobytes()


def layout_entry(binding: Binding) -> dict[str, Any]:
    """One bind group layout entry from :data:`~watergraph.backends.wgsl.BINDING_LAYOUT`."""
    import wgpu

    resource, kind = BINDING_LAYOUT[binding.kind]
    visibility = wgpu.ShaderStage.FRAGMENT | (wgpu.ShaderStage.VERTEX if resource == "buffer" else 0)
    if resource == "buffer":
        detail: dict[str, Any] = {"type": kind}
    elif resource == "sampler":
        detail = {"type": kind}
    else:
        detail = {"sample_type": kind, "view_dimension": "2d"}
    return {"binding": binding.binding, "visibility": visibility, resource: detail}


def render_wgpu(program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> np.ndarray:
    """The WGSL output through wgpu-py into an rgba32float texture, read back top row first."""
    import wgpu

    device = wgpu_device()
    width, height = size
    bind_group_layout = device.create_bind_group_layout(entries=[layout_entry(b) for b in bindings(program)])
    try:
        module = device.create_shader_module(code=emit_wgsl(program))
        pipeline = device.create_render_pipeline(
            layout=device.create_pipeline_layout(bind_group_layouts=[bind_group_layout]),
            vertex={"module": module, "entry_point": "wg_vertex"},
            fragment={"module": module, "entry_point": "wg_fragment", "targets": [{"format": "rgba32float"}]},
            primitive={"topology": "triangle-list"},
        )
    except Exception as error:
        raise ShaderCompileError("wgpu could not build the emitted WGSL", expected="a valid module",
                                 found=str(error)) from None
    uniform_bytes = pack_uniforms(program, inputs, size)
    uniform_buffer = device.create_buffer_with_data(data=uniform_bytes, usage=wgpu.BufferUsage.UNIFORM)
    arrays = texture_arrays(program, inputs)
    entries: list[dict[str, Any]] = []
    wraps = texture_wraps(program)
    samplers = {
        mode: device.create_sampler(mag_filter="linear", min_filter="linear", address_mode_u=address,
                                    address_mode_v=address)
        for mode, address in (("clamp", "clamp-to-edge"), ("repeat", "repeat"))
    }
    for binding in bindings(program):
        if binding.kind == "uniforms":
            entries.append({"binding": 0, "resource": {"buffer": uniform_buffer, "offset": 0,
                                                       "size": len(uniform_bytes)}})
            continue
        if binding.kind == "sampler":
            entries.append({"binding": binding.binding, "resource": samplers[wraps[binding.input_name]]})
            continue
        kind, data = arrays[binding.name]
        h, w = data.shape[:2]
        texture_format, bytes_per_texel = {"color": ("rgba8unorm", 4), "depth": ("r32float", 4),
                                           "gbuffer": ("rgba32float", 16)}[kind]
        texture = device.create_texture(size=(w, h, 1), format=texture_format,
                                        usage=wgpu.TextureUsage.TEXTURE_BINDING | wgpu.TextureUsage.COPY_DST)
        device.queue.write_texture({"texture": texture}, data.tobytes(),
                                   {"bytes_per_row": w * bytes_per_texel, "rows_per_image": h}, (w, h, 1))
        entries.append({"binding": binding.binding, "resource": texture.create_view()})
    bind_group = device.create_bind_group(layout=bind_group_layout, entries=entries)
    target = device.create_texture(size=(width, height, 1), format="rgba32float",
                                   usage=wgpu.TextureUsage.RENDER_ATTACHMENT | wgpu.TextureUsage.COPY_SRC)
    encoder = device.create_command_encoder()
    render_pass = encoder.begin_render_pass(color_attachments=[{
        "view": target.create_view(), "load_op": "clear", "store_op": "store", "clear_value": (0, 0, 0, 0)}])
    render_pass.set_pipeline(pipeline)
    render_pass.set_bind_group(0, bind_group)
    render_pass.draw(3)
    render_pass.end()
    device.queue.submit([encoder.finish()])
    bytes_per_row = width * 16
    raw = device.queue.read_texture({"texture": target}, {"bytes_per_row": bytes_per_row, "rows_per_image": height},
                                    (width, height, 1))
    return np.frombuffer(raw, dtype=np.float32).reshape(height, width, 4).copy()


__all__ = ["array_uniform_names", "pack_uniforms",
           "render_moderngl", "render_wgpu", "texture_arrays", "texture_wraps", "uniform_values"]
