"""Minimised graphs from the fuzzer, one test per bug it found (the failure class is in each docstring).

Each graph is the shrunk reproducer, rewritten by hand where that reads better; each test fails on
the code before its fix.
"""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg
from watergraph import bits
from watergraph.backends.registry import emit_all
from watergraph.backends.validate import validate_sources
from watergraph.conformance.metrics import DEFAULT_TOLERANCE, compare, failures, flip_mean
from watergraph.errors import InputError, ShaderCompileError
from watergraph.harness.render import render
from watergraph.passes import compile_graph

from .conftest import need

SIZE = (16, 12)


def agrees(graph: wg.Graph, backend: str, size: tuple[int, int] = SIZE) -> list[str]:
    reference = render(graph, "numpy", size=size)
    image = need(lambda: render(graph, backend, size=size), backend)
    return failures(compare(reference, image), DEFAULT_TOLERANCE)


def all_valid(graph: wg.Graph) -> None:
    results = need(lambda: validate_sources(emit_all(compile_graph(graph))), "the validators")
    assert [r for r in results if not r.ok] == []


@wg.graph
def swapped_loop_state() -> wg.Value:
    """mismatch on every GPU backend: a body returning (b, a) assigned a = b, then b = a (the new a)."""
    uv = wg.screen_uv()

    def body(i, a, b):
        return b, a

    a, b = wg.loop(3, (uv.x, uv.y), body)
    return wg.vec4(a, b, 0.0, 1.0)


@wg.graph
def until_reads_a_swapped_state() -> wg.Value:
    """The stop condition is a state itself, read after the updates had already overwritten it."""

    def body(i, count, flag, other):
        return count + 1.0, other, flag

    def until(i, count, flag, other):
        return flag

    uv = wg.screen_uv()
    count, _, _ = wg.loop(6, (0.0, uv.x < 0.5, wg.bool(False)), body, until=until)
    return wg.vec4(count * 0.1, 0.0, 0.0, 1.0)


@pytest.mark.parametrize("backend", ["moderngl", "wgpu", "chromium-webgl2", "chromium-webgpu", "three-webgl2",
                                     "three-webgpu"])
@pytest.mark.parametrize("graph", [swapped_loop_state, until_reads_a_swapped_state], ids=lambda g: g.name)
def test_loop_states_that_swap_keep_their_old_values(graph, backend):
    expected = render(graph, "numpy", size=SIZE)
    uv_x = (np.arange(SIZE[0]) + 0.5) / SIZE[0]
    if graph is swapped_loop_state:  # three swaps: (x, y) -> (y, x)
        assert np.allclose(expected[0, :, 1], uv_x)
    else:  # the flag and the other state trade places each time; the left half stops after 2 iterations
        assert np.allclose(expected[:, uv_x < 0.5, 0], 0.2) and np.allclose(expected[:, uv_x > 0.5, 0], 0.6)
    assert agrees(graph, backend) == []


@wg.graph
def select_between_matrices() -> wg.Value:
    """naga: `select` on matrices (WGSL's select takes scalars and vectors only)."""
    uv = wg.screen_uv()
    turn = wg.mat3(wg.vec3(0.0, 1.0, 0.0), wg.vec3(-1.0, 0.0, 0.0), wg.vec3(0.0, 0.0, 1.0))
    chosen = wg.select(uv.x < 0.5, turn, wg.transpose(turn))
    return wg.vec4(chosen @ wg.vec3(uv, 1.0), 1.0) * 0.5 + 0.5


@pytest.mark.gpu
@pytest.mark.browser
def test_select_between_matrices_compiles_and_agrees():
    all_valid(select_between_matrices)
    wgsl = emit_all(compile_graph(select_between_matrices))["wgsl"]
    assert "wg_select_mat3x3f(" in wgsl
    for backend in ("wgpu", "chromium-webgpu", "three-webgpu"):
        assert agrees(select_between_matrices, backend) == []


@wg.graph
def reads_no_uniform() -> wg.Value:
    """wgpu: a bind group entry for a binding the 'auto' layout had dropped (the shader read no uniform)."""
    return wg.vec4(0.25, 0.5, 0.75, 1.0)


@pytest.mark.parametrize("backend", ["wgpu", "chromium-webgpu"])
def test_a_graph_that_reads_no_uniform_renders_on_webgpu(backend):
    assert agrees(reads_no_uniform, backend) == []


@wg.graph
def integer_vector_uniform() -> wg.Value:
    """moderngl: TypeError writing an ivec2 uniform."""
    cells = wg.uniform("cells", wg.ivec2, [3, -2])
    return wg.vec4(wg.vec2(cells) * 0.1 + 0.5, 0.0, 1.0)


@pytest.mark.parametrize("backend", ["moderngl", "wgpu", "chromium-webgl2"])
def test_an_integer_vector_uniform_renders(backend):
    assert agrees(integer_vector_uniform, backend) == []


def test_a_uniform_and_a_texture_with_one_name_is_a_clear_error():
    """The DSL crashed (IndexError) comparing a texture's settings with a uniform's."""
    with pytest.raises(InputError, match="declared twice with different settings"):

        @wg.graph
        def clash() -> wg.Value:
            level = wg.uniform("albedo", wg.float, 0.5)
            return wg.texture("albedo").sample(wg.screen_uv()) * level


@pytest.mark.parametrize("name", ["projection", "time", "resolution", "screen_uv"])
def test_an_input_named_like_a_builtin_is_refused(name):
    """A uniform 'projection' shadowed the builtin of that name in the inputs given to renderers."""
    with pytest.raises(InputError, match="name of a builtin input"):

        @wg.graph
        def shadowing() -> wg.Value:
            return wg.vec4(wg.uniform(name, wg.float, 0.5))


@wg.graph
def loop_state_with_a_free_text_label() -> wg.Value:
    """glslang: 'vec3 v2nd pass_next': the '<label>_next' fallback name skipped the sanitiser."""

    def body(i, value):
        return wg.vec3(wg.screen_uv(), 1.0) * 0.5  # a next state with no label of its own

    return wg.vec4(wg.loop(2, wg.vec3(0.0), body, labels=["2nd pass"]), 1.0)


def test_names_made_from_labels_are_sanitised():
    all_valid(loop_state_with_a_free_text_label)
    for target, text in emit_all(compile_graph(loop_state_with_a_free_text_label)).items():
        code = "\n".join(line.split("//")[0] for line in text.splitlines())
        assert "2nd pass" not in code, target


@wg.function
def left_half(offset: wg.vec2) -> wg.bool:
    """three.js on WebGPU: a layout Fn reading screenUV rendered all zeros."""
    return wg.screen_uv().x + offset.x < 0.5


@wg.graph
def builtin_read_inside_a_function() -> wg.Value:
    return wg.select(left_half(wg.vec2(0.0)), wg.vec4(0.25, 0.5, 0.75, 1.0), wg.vec4(1.0, 0.5, 0.0, 1.0))


@pytest.mark.parametrize("backend", ["three-webgpu", "three-webgl2"])
def test_a_function_reading_a_per_pixel_builtin_on_three(backend):
    # inlining off: the function has one call site, and the bug was in a layout Fn
    program = compile_graph(builtin_read_inside_a_function, disable=frozenset({"inline"}))
    assert agrees(program, backend) == []
    assert "screenUv ]" in emit_all(program)["tsl"]


@wg.graph
def chained_comparisons() -> wg.Value:
    """Tint: "mixing '!=' and '==' requires parenthesis"; WGSL also forbids mixing && and || bare."""
    uv = wg.screen_uv()
    same_side = (uv.x < 0.5) == (uv.y < 0.5)
    odd = same_side != (uv.x > uv.y)
    either = (odd & same_side) | (uv.x > 0.75)
    return wg.vec4(wg.select(either, 1.0, 0.0), wg.select(odd, 1.0, 0.0), 0.0, 1.0)


@pytest.mark.browser
def test_wgsl_parenthesises_what_its_grammar_requires():
    wgsl = emit_all(compile_graph(chained_comparisons))["wgsl"]
    assert "== (" in wgsl or ") ==" in wgsl
    assert agrees(chained_comparisons, "chromium-webgpu") == []
    assert agrees(chained_comparisons, "three-webgpu") == []


def test_a_shader_a_driver_refuses_is_a_compile_error_not_an_unavailable_backend(monkeypatch):
    """conformance reported a backend whose shader did not compile as 'unavailable' and passed."""
    from watergraph.conformance.run import conform_graph
    from watergraph.harness import gpu

    monkeypatch.setattr(gpu, "emit_glsl", lambda program: "#version 330 core\nvoid main() { oops }\n")
    program = compile_graph(reads_no_uniform)
    with pytest.raises(ShaderCompileError):
        need(lambda: gpu.render_moderngl(program, {}, SIZE), "moderngl")
    result, _ = conform_graph(reads_no_uniform, ["numpy", "moderngl"], SIZE, None)
    assert [b.status for b in result.backends] == ["error"]


def test_flip_is_not_applied_below_its_filter_size():
    """FLIP's filters span several pixels: on a 3x2 image its mean measured the border."""
    a = np.full((2, 3, 4), 0.5, np.float32)
    assert flip_mean(a, a + 0.001) is None
    b = np.full((16, 16, 4), 0.5, np.float32)
    assert flip_mean(b, b) == pytest.approx(0.0, abs=1e-6)


def test_the_reference_follows_the_backend_depth_convention():
    """The fuzzer compared wgpu (its projection in the zero-to-one convention) with NumPy fed the GL one."""
    from .fuzzing.generator import ReplayChooser, generate
    from .fuzzing.oracles import CPU_BACKENDS, check

    # the shrunk reproducer: screen_uv.xyxy @ projection(), mixed with a constant
    source = generate(ReplayChooser([]))
    source.text = (
        "import watergraph as wg\n\n@wg.graph(name='fuzz')\ndef fuzz():\n"
        "    v = wg.screen_uv().xyxy @ wg.projection()\n"
        "    return v * 0.5 / (wg.abs(v) + 1.0) + 0.5\n"
    )
    assert need(lambda: check(source, backends=CPU_BACKENDS, metamorphic=False), "wgpu").failures == []


@wg.graph
def matrix3_uniform() -> wg.Value:
    """three.js harness: a mat3 uniform value was built as a vector ("is not a constructor")."""
    turn = wg.uniform("turn", wg.mat3, [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    return wg.vec4(turn @ wg.vec3(wg.screen_uv(), 0.5), 1.0) * 0.5 + 0.5


@pytest.mark.parametrize("backend", ["moderngl", "wgpu", "chromium-webgl2", "chromium-webgpu", "three-webgl2",
                                     "three-webgpu"])
def test_a_mat3_uniform_renders_everywhere(backend):
    assert agrees(matrix3_uniform, backend) == []


@wg.graph
def sum_of_two_splatted_constants() -> wg.Value:
    """glslang: 'vec2 tmp = -2.0 + -2.0': both splat operands were spelled as scalars (with fold off,
    as the fuzzer's passes-off check compiles it), so the sum changed type from vec2 to float."""
    uv = wg.screen_uv()
    return wg.vec4(wg.vec2(-2.0) + wg.vec2(-2.0) + uv, 0.0, 1.0)


def test_at_most_one_splat_operand_is_spelled_as_a_scalar():
    program = compile_graph(sum_of_two_splatted_constants, disable=frozenset({"fold", "cse"}))
    texts = emit_all(program)
    results = need(lambda: validate_sources(texts), "the validators")
    assert [r for r in results if not r.ok] == []
    code = "\n".join(line.split("//")[0] for line in texts["glsl"].splitlines())
    assert "-2.0 + -2.0" not in code and "-2.0 + vec2(-2.0)" in code


def test_a_constant_that_folds_to_nan_is_refused_with_its_line():
    """emit: "a non-finite constant (nan) cannot be written in glsl": folding normalize(vec3(0)) made a
    NaN literal and the error came from an emitter, naming a target. Leaving the op unfolded is no
    fix: WGSL evaluates constant expressions at shader creation and naga refuses this one."""
    from watergraph.errors import NonFiniteConstantError

    @wg.graph
    def normalize_of_a_zero_constant() -> wg.Value:
        zero = wg.smoothstep(-1.0, -0.9375, wg.vec3(-2.0))  # vec3(0), known at compile time
        return wg.vec4(wg.select(wg.screen_uv().x < 0.5, wg.normalize(zero), wg.vec3(0.25)), 1.0)

    with pytest.raises(NonFiniteConstantError, match="'normalize' of constant operands") as raised:
        compile_graph(normalize_of_a_zero_constant)
    assert raised.value.location is not None and raised.value.location.line > 0


@wg.graph
def less_than_before_greater_than() -> wg.Value:
    """naga: "expected `)`, found 'u'": in `select(a < b, c > d, e)` WGSL's template-list discovery reads
    `a<b, c>` as template arguments; `a < b` is now printed in parentheses."""
    uv = wg.screen_uv()
    a, b = uv.x.named("a"), uv.y.named("b")
    either = wg.select(a + b > 1.0, b > a, a < b)  # WGSL: select(a < b, b > a, a + b > 1.0)
    return wg.vec4(wg.select(either, 1.0, 0.0), 0.0, 0.0, 1.0)


@pytest.mark.parametrize("backend", ["wgpu", "chromium-webgpu", "three-webgpu"])
def test_a_less_than_is_not_read_as_a_template_list(backend):
    assert "(a < b)" in emit_all(compile_graph(less_than_before_greater_than))["wgsl"]
    assert agrees(less_than_before_greater_than, backend) == []


@wg.function(name="u")
def first_u(x: wg.float) -> wg.float:
    return x * 0.5


@wg.function(name="u")
def second_u(x: wg.float) -> wg.float:
    return x + 0.25


@wg.graph
def texture_named_like_the_uniform_struct() -> wg.Value:
    """naga: "expected an image, but found `u_4`": a texture called `u` became the WGSL variable `u_4`
    (u is the uniform struct; two functions called u took u_2 and u_3), and a value labelled `u` was
    named `u_4` too, shadowing it."""
    shade = wg.screen_uv().xyxy.named("u")
    texel = wg.texture("u").sample(shade.xy)  # read after the value named u is declared
    return texel * first_u(shade.x) + shade * second_u(shade.y)


def test_a_value_never_shadows_a_renamed_texture():
    from watergraph.passes import OPTIONAL_PASSES

    program = compile_graph(texture_named_like_the_uniform_struct, disable=OPTIONAL_PASSES)  # keep the functions
    results = need(lambda: validate_sources(emit_all(program)), "the validators")
    assert [r for r in results if not r.ok] == []
    reference = render(program, "numpy", size=SIZE)
    assert failures(compare(reference, need(lambda: render(program, "wgpu", size=SIZE), "wgpu")),
                    DEFAULT_TOLERANCE) == []


def test_the_reference_sums_in_one_order_whatever_the_shapes():
    """metamorphic: switching the passes off changed a value by one ulp (seed 22504): einsum summed a
    matrix product of a per-draw matrix in another order than the same product of a per-pixel one."""
    from watergraph.ops import evaluate_op
    from watergraph.types import MAT4, VEC4

    rng = np.random.default_rng(22504)
    m = rng.normal(size=(1, 4, 4)).astype(np.float32)
    v = rng.normal(size=(64, 4)).astype(np.float32)
    per_pixel = evaluate_op("matmul", [np.repeat(m, 64, axis=0), v], (), (MAT4, VEC4))
    per_draw = evaluate_op("matmul", [m, v], (), (MAT4, VEC4))
    assert np.array_equal(per_pixel, per_draw)
    exact_order = ((m[0, 0] * v[:, :1] + m[0, 1] * v[:, 1:2]) + m[0, 2] * v[:, 2:3]) + m[0, 3] * v[:, 3:4]
    assert np.array_equal(per_draw, exact_order)


def test_no_input_name_can_shadow_a_name_the_tsl_module_uses():
    """three.js rendered black: a uniform called `wgMod` (a legal input name) became the factory local
    `wgMod`, shadowing the `mod` helper added later. Every name the TSL emitter writes itself (imports,
    helpers, builtin parameters, defaults) must be refused to an input by the namer."""
    import re

    from watergraph.backends import tsl
    from watergraph.naming import Namer

    written = set(tsl.FREE_CALLS.values()) | set(tsl.TYPE_NAMES.values())
    for parameter, _, imports in tsl.BUILTIN_DEFAULTS.values():
        written.add(parameter)
        written.update(name.split(" as ")[-1] for name in imports)
    for _, imports in tsl.TEXTURE_ROLE_DEFAULTS.values():
        written.update(imports)
    for text in (getattr(tsl, name) for name in dir(tsl) if name.endswith("_HELPER")):
        written.update(re.findall(r"^const (\w+) =", text, flags=re.M))  # module level; helper bodies are scopes
    taken = sorted(name for name in written if Namer().claim(name) == name)
    assert taken == []


# --- materials (tests/fuzzing/materials.py) ---------------------------------------------------------


def _material_compiles_everywhere(material) -> wg.Program:
    import tempfile

    from watergraph.backends.validate import validate_files
    from watergraph.emit import compile_to_files

    with tempfile.TemporaryDirectory() as scratch:
        paths = compile_to_files(material, "all", scratch)
        results = need(lambda: validate_files(paths), "the validators")
        assert [f"{r.validator}: {r.message}" for r in results if not r.ok] == []
    return compile_graph(material)


def _probe_agrees(program, backend: str, tolerance: float = 1e-5) -> None:
    from watergraph.backends.numpy_stages import evaluate_vertex_stage
    from watergraph.harness.mesh import mesh_inputs, plane_mesh, probe_vertex_moderngl, probe_vertex_wgpu

    probe, convention = {"moderngl": (probe_vertex_moderngl, "gl"), "wgpu": (probe_vertex_wgpu, "zero_one")}[backend]
    mesh = plane_mesh(4, 3.0)
    inputs = mesh_inputs((8, 8), convention)
    found = need(lambda: probe(program, inputs, mesh), backend)
    expected = evaluate_vertex_stage(program, mesh.attributes, inputs, depth_range=convention)
    for output in ("position", "clip"):
        scale = np.maximum(1.0, np.abs(expected[output]))
        assert (np.abs(found[output] - expected[output]) / scale).max() < tolerance, output


@pytest.mark.parametrize("backend", ["moderngl", "wgpu"])
def test_a_function_that_reads_a_mesh_attribute_compiles_and_probes_alike(backend, gl_context, wgpu_device):
    """validate:naga: ``wg_attributes`` (the WGSL vertex entry's parameter) was out of scope in a
    @wg.function that reads ``vertex_position``: attributes are private globals set first."""

    @wg.function
    def lifted(amount: wg.float) -> wg.vec3:
        return wg.vertex_position() + wg.vec3(0.0, amount, 0.0)

    program = _material_compiles_everywhere(wg.material(lambda: {
        "position": lifted(0.25 * wg.vertex_uv().x), "color": wg.vec4(1.0)}, name="attribute_in_function"))
    _probe_agrees(program, backend)


@pytest.mark.parametrize("backend", ["moderngl", "wgpu"])
def test_view_from_depth_in_the_vertex_stage_has_its_helper_and_its_convention(backend, gl_context, wgpu_device):
    """validate:glslang: the vertex shader called ``wg_view_from_depth`` without defining it; and
    the NumPy vertex stage unprojected in GL's depth range for WebGPU's backends too."""

    def body():
        p = wg.vertex_position()
        unprojected = wg.view_from_depth(wg.fract(p.xz * 0.3), 0.25, wg.inverse_projection())
        return {"position": p + unprojected * 0.05, "color": wg.vec4(1.0)}

    program = _material_compiles_everywhere(wg.material(body, name="unprojecting_vertices"))
    _probe_agrees(program, backend, tolerance=1e-4)


def test_an_attribute_read_only_for_a_varying_leaves_the_probe_working(gl_context):
    """vertex:moderngl KeyError 'wg_vertex_uv': transform feedback drops the varyings, so the linker
    removes an attribute that only feeds one; the vertex array skips what the linker removed."""
    program = compile_graph(wg.material(lambda: {
        "position": wg.vertex_position(), "color": wg.vec4(wg.vertex_uv(), 0.0, 1.0)}, name="uv_colour"))
    _probe_agrees(program, "moderngl")


def test_an_int_vector_uniform_and_a_loaded_texture_in_a_material_render(gl_context, wgpu_device):
    """image:moderngl TypeError for an ivec2 uniform (an int was written to a 2i member), and
    image:wgpu 'bindings in bind group descriptor (3) does not match layout (2)': an automatic layout
    drops the sampler of a texture read only by ``load``; the layout is now every declared binding."""
    from watergraph.harness.mesh import mesh_inputs, plane_mesh, render_material_moderngl, render_material_wgpu

    def body():
        texel = wg.uniform("texel", wg.ivec2, [1, 0])
        color = wg.texture("albedo", "color").load(texel)
        return {"position": wg.vertex_position(), "color": wg.vec4(color.rgb, 1.0)}

    program = compile_graph(wg.material(body, name="loaded_texel"))
    texels = np.zeros((2, 2, 4), np.float32)
    texels[..., 3] = 1.0
    texels[1, 1, :3] = (1.0, 0.5, 0.25)  # row 1 of a top-row-first image is texel row 0, column 1
    size = (16, 12)
    for draw, convention in ((render_material_moderngl, "gl"), (render_material_wgpu, "zero_one")):
        inputs = {**mesh_inputs(size, convention), "albedo": texels}
        image = need(lambda d=draw, i=inputs: d(program, i, size, plane_mesh(2, 16.0)), convention)
        covered = image[..., 3] > 0.5
        assert covered.any()
        assert np.abs(image[covered][:, :3] - (1.0, 0.5, 0.25)).max() < 1.5 / 255


@pytest.mark.parametrize("backend", ["three-webgl2", "three-webgpu"])
def test_a_loop_in_the_vertex_stage_builds_in_three(backend, gl_context):
    """emit: 'a loop in a material's vertex stage cannot be expressed in tsl yet'. The vertex stage of
    a material with a loop is one ``Fn`` returning every vertex output in a ``struct``; it draws and
    probes on both three.js backends like moderngl and the NumPy vertex stage (the sin terms carry
    SwiftShader's 2e-4, three terms of amplitude 0.3: the probe bound is 5e-4)."""
    from watergraph.backends.numpy_stages import evaluate_vertex_stage
    from watergraph.harness.mesh import mesh_inputs, plane_mesh, render_material_moderngl
    from watergraph.harness.mesh_browser import probe_vertex_browser, render_material_browser

    def body():
        p = wg.vertex_position()
        height, _ = wg.loop(3, (0.0, wg.time()), lambda i, h, phase: (
            h + wg.sin(p.x * 0.7 * wg.to_float(i + 1) + phase) * 0.3, phase + 0.5))
        return {"position": p + wg.vec3(0.0, height, 0.0), "color": wg.vec4(wg.vec3(height * 0.5 + 0.5), 1.0)}

    program = compile_graph(wg.material(body, name="looped_vertices"))
    mesh, size = plane_mesh(32, 16.0), (64, 48)
    convention = "zero_one" if backend == "three-webgpu" else "gl"
    reference = need(lambda: render_material_moderngl(program, mesh_inputs(size, "gl"), size, mesh), "moderngl")
    image = need(lambda: render_material_browser(backend, program, mesh_inputs(size, convention), size, mesh), backend)
    assert (np.abs(image - reference).max(axis=2) > 2.0 / 255.0).mean() <= 0.005  # silhouette pixels only
    found = probe_vertex_browser(backend, program, mesh_inputs(size, convention), mesh)
    expected = evaluate_vertex_stage(program, mesh.attributes, mesh_inputs(size, convention))
    assert np.abs(found["position"] - expected["position"]).max() < 5e-4


@pytest.mark.parametrize("backend", ["moderngl", "wgpu"])
def test_a_function_that_reads_the_surface_is_inlined_in_a_material(backend, gl_context, wgpu_device):
    """build: "function 'crest' reads a vertex-only input but is needed per fragment" (the fuzzer's
    material tier, seed 1015): view_position read inside a @wg.function called by the colour. In a
    material view_position is made from the interpolated surface, so such a function is inlined
    (stage rule 7): the material compiles, keeps no function, and draws like the reference raster."""
    from watergraph.conformance.metrics import compare_reliable
    from watergraph.harness.render import reference_raster

    @wg.function
    def facing(tint: wg.float) -> wg.float:
        return wg.normalize(wg.view_position()).z * -tint + wg.world_position().x * 0.01

    material = wg.material(lambda: {"position": wg.vertex_position(),
                                    "color": wg.vec4(wg.vec3(facing(0.8)), 1.0)}, name="facing_surface")
    program = compile_graph(material)
    assert program.functions == []
    size = (48, 36)
    raster = reference_raster(program, backend, size=size)
    image = need(lambda: render(program, backend, size=size), backend)
    assert raster.reliable.mean() > 0.9
    assert failures(compare_reliable(raster.image, image, raster.reliable), DEFAULT_TOLERANCE) == []


@wg.function
def raised_by_uv(height: wg.float) -> wg.vec3:
    return wg.vertex_position() + wg.vec3(0.0, height * wg.vertex_uv().x, 0.0)


@wg.material(name="attribute_read_in_a_vertex_function")
def attribute_read_in_a_vertex_function():
    return {"position": raised_by_uv(2.0), "color": wg.vec4(wg.vertex_uv(), 0.5, 1.0)}


@pytest.mark.parametrize("backend", ["three-webgpu", "three-webgl2"])
def test_a_mesh_attribute_read_inside_a_function_on_three(backend):
    """image:three-webgpu, the whole image empty (255/255 off): a @wg.function that reads a mesh
    attribute (``positionGeometry``, ``uv()``) in the vertex stage. three.js makes a ``Fn`` with a
    layout a WGSL function, and WGSL has the attributes only as its vertex entry point's parameters,
    so the vertex shader did not compile and nothing was drawn (WebGL2's attributes are globals: it
    drew). The attributes a function reads are now its extra trailing parameters, as the per-pixel
    builtins of full-screen graphs are. Compared on the reference's reliable pixels, default tolerance."""
    from watergraph.conformance.metrics import compare_reliable
    from watergraph.harness.mesh import plane_mesh
    from watergraph.harness.render import reference_raster

    mesh, size = plane_mesh(8, 16.0), (32, 24)
    raster = reference_raster(attribute_read_in_a_vertex_function, backend, size=size, mesh=mesh)
    assert raster.covered.mean() > 0.3
    image = need(lambda: render(attribute_read_in_a_vertex_function, backend, size=size, mesh=mesh), backend)
    assert failures(compare_reliable(raster.image, image, raster.reliable), DEFAULT_TOLERANCE) == []


def test_a_read_at_an_undefined_coordinate_is_undefined_in_the_reference():
    """mismatch:moderngl, 21/255 on every pixel (seed 52208 of the long run): normalize of a vector
    that is zero at run time gave a NaN texture coordinate; the reference read texel 0 there, which
    no GPU promises, so the pixel was compared. The read is NaN now and the conditioning rule leaves
    such pixels out; a finite coordinate reads as before."""

    @wg.graph
    def read_at_an_undefined_point() -> wg.Value:
        direction = wg.uniform("direction", wg.vec2, (0.0, 0.0))  # zero at run time: normalize is undefined
        uv = wg.select(wg.screen_uv().x < 0.5, wg.normalize(direction), wg.screen_uv())
        return wg.vec4(wg.texture("albedo", "color").sample(uv).rgb, 1.0)

    image = render(read_at_an_undefined_point, "numpy", size=(4, 2))
    assert np.isnan(image[:, :2, :3]).all() and np.isfinite(image[:, 2:]).all()


def _wgsl_with_passes_off(graph: wg.Graph) -> wg.Program:
    from watergraph.passes import OPTIONAL_PASSES

    program = compile_graph(graph, disable=OPTIONAL_PASSES)  # nothing folded: the literals reach WGSL
    results = need(lambda: validate_sources({"wgsl": emit_all(program)["wgsl"]}), "naga")
    assert [r.message for r in results if not r.ok] == []
    return program


def test_a_negative_int_constant_converted_to_uint_is_valid_wgsl(wgpu_device):
    """validate:naga "the concrete type `u32` cannot represent the abstract value `-5`" (seeds 50030,
    50235 and 70105, also Tint in Chromium): `u32(-5)` of a literal is a constant expression, which
    must be exact. A conversion of a constant is printed as its converted literal (4294967291u), of
    another expression of literals through its concrete type first (`u32(i32(select(...)))`)."""

    @wg.graph
    def wrapped_uint() -> wg.Value:
        wide = wg.to_float(bits.uint(wg.int(-5)))  # 4294967291, 4294967296 in float32
        high_bits = bits.shift_right(bits.uint(wg.int(-5)), 28)  # 0xFFFFFFFB >> 28 = 15
        return wg.vec4(wg.vec3(wg.to_float(wg.int(high_bits)) / 15.0 * wg.screen_uv().x * (wide / 4294967291.0)),
                       1.0)

    program = _wgsl_with_passes_off(wrapped_uint)
    wgsl = emit_all(program)["wgsl"]
    assert "4294967291u" in wgsl and "u32(-5)" not in wgsl
    assert "15u" in wgsl  # the shift of literals is printed as its value (CONVENTIONS: constant_integers)
    assert agrees(wrapped_uint, "wgpu") == []
    assert np.allclose(render(program, "numpy", size=(4, 1))[0, :, 0], (np.arange(4) + 0.5) / 4)

    @wg.graph
    def wrapped_selection() -> wg.Value:  # seed 70105: the constant expression is a select of literals
        negative = wg.select(wg.bool(True), wg.int(-7), wg.int(-1))
        wide = wg.to_float(bits.uint(negative))  # 4294967289, 4294967296 in float32
        return wg.vec4(wg.vec3(wide / 4294967289.0 * wg.screen_uv().x), 1.0)

    assert "u32(i32(" in emit_all(_wgsl_with_passes_off(wrapped_selection))["wgsl"]
    assert agrees(wrapped_selection, "wgpu") == []


def test_a_builtin_of_float_literals_is_valid_wgsl(wgpu_device):
    """validate:naga "Abstract types may only appear in constant expressions" (seed 50069):
    naga leaves smoothstep(-0.3125, 0.6875, 1.5) unevaluated as an abstract value inside runtime
    code; a builtin call whose every operand is a float literal spells them f32."""

    @wg.graph
    def literal_call() -> wg.Value:
        edge = wg.select(wg.screen_uv().x < 0.5, wg.vec2(1.5, wg.smoothstep(-0.3125, 0.6875, wg.float(1.5))),
                         wg.screen_uv())
        return wg.vec4(edge * 0.5, 0.0, 1.0)

    program = _wgsl_with_passes_off(literal_call)
    assert "smoothstep(-0.3125f, 0.6875f, 1.5f)" in emit_all(program)["wgsl"]
    assert agrees(literal_call, "wgpu") == []


def test_packing_builtins_of_constants_agree_on_wgpu(wgpu_device):
    """mismatch:wgpu (passes off), seeds 71285, 100080 and 120014: with the optional passes off, a pack
    or unpack of a constant (direct, through a ``let``, or returned by a function the driver inlines)
    reached lavapipe's constant folder, which gets several wrong: unpack2x16float's high half read 0,
    pack4x8snorm's negative fields were not masked (unpack4x8snorm(pack4x8snorm(c)) gave -1/127 for
    0.1 and 0.9), pack4x8unorm rounded the tie 0.3 * 255 = 76.5 to even. WGSL now computes every
    packing builtin with helpers of integer and float operations (CONVENTIONS: packing). The
    expected values are WGSL's definitions worked by hand."""

    @wg.function
    def constant_pair(x: wg.float) -> wg.vec2:  # seed 120014: the constant comes back from a call
        return wg.vec2(-2.0, -2.0)

    @wg.function
    def constant_quad(x: wg.float) -> wg.vec4:
        return wg.vec4(0.556, -0.3, 0.1, 0.9)

    @wg.graph
    def packed_constants() -> wg.Value:
        half = bits.unpack_half2x16(bits.bit_and(bits.pack_half2x16(wg.clamp(constant_pair(1.0), -1.0, 1.0)),
                                                 0x3BFF3BFF))  # -1 is 0xBC00, masked to 0x3800: 0.5
        snorm = bits.unpack_snorm4x8(bits.pack_snorm4x8(constant_quad(1.0)))  # round(v * 127) / 127
        unorm = bits.pack_unorm4x8(wg.vec4(0.0, 0.3, 0.0, 0.0) + constant_quad(1.0).x * 0.0)  # 76.5 -> 77
        return wg.vec4(half.y, snorm.z * 0.5 + 0.5, snorm.w * 0.5 + 0.5,
                       wg.float(bits.shift_right(unorm, 8)) / 255.0)

    @wg.graph
    def packed_through_a_let() -> wg.Value:  # seed 71285: the literal is a temporary the driver sees through
        shared = -wg.vec2(-2.0, -2.0)  # read twice, so it is a `let`
        half = bits.unpack_half2x16(bits.bit_and(bits.pack_half2x16(wg.clamp(shared, -1.0, 1.0)), 0x3BFF3BFF))
        return wg.vec4(half, shared.x * wg.screen_uv().x * 0.25, 1.0)

    program = _wgsl_with_passes_off(packed_constants)
    wgsl = emit_all(program)["wgsl"]
    assert "pack4x8snorm(" not in wgsl and "unpack2x16float(" not in wgsl  # no builtin for the driver to fold
    expected = (0.5, 0.5 + 0.5 * 13 / 127, 0.5 + 0.5 * 114 / 127, 77 / 255)
    assert np.allclose(render(program, "numpy", size=(1, 1))[0, 0], expected, atol=1e-6)
    image = need(lambda: render(program, "wgpu", size=(1, 1)), "wgpu")
    assert np.allclose(image[0, 0], expected, atol=0.5 / 255 + 1e-6)  # the framebuffer's 8-bit rounding

    program = _wgsl_with_passes_off(packed_through_a_let)
    image = need(lambda: render(program, "wgpu", size=(4, 1)), "wgpu")
    assert failures(compare(render(program, "numpy", size=(4, 1)), image), DEFAULT_TOLERANCE) == []


def test_a_packing_builtin_of_a_call_of_literals_emits(wgpu_device):
    """emit: AssertionError 'call' (material seed 130000 + 70): a rule since replaced (packing builtins
    of literals printed as their value) took a call of literals for a constant and tried to evaluate it."""

    @wg.function
    def corner(scale: wg.float) -> wg.vec2:
        return wg.vec2(scale, -scale)

    @wg.graph
    def packed_call() -> wg.Value:
        return wg.vec4(bits.unpack_unorm2x16(bits.pack_unorm2x16(corner(0.25))), wg.screen_uv())

    program = _wgsl_with_passes_off(packed_call)
    assert "wg_pack_unorm2x16(corner(0.25))" in emit_all(program)["wgsl"]


@wg.graph
def negative_int_as_uint() -> wg.Value:
    """mismatch:three-webgl2 and three-webgpu (passes off), seed 200074: ``uint(int(-5))`` printed as
    ``uint( int( -5 ) )`` is ``0u`` in three (it builds the constant at the converted type and writes a
    negative uint as 0), so the XOR below did nothing. TSL now prints a conversion of a constant as
    the converted literal (CONVENTIONS: constant_conversion)."""
    word = bits.bit_xor(bits.pack_snorm2x16(wg.vec2(1.0, 0.25)), bits.uint(wg.int(-5)))
    return wg.vec4(bits.unpack_snorm2x16(word) * 0.5 + 0.5, wg.screen_uv())


@wg.graph
def negated_int_as_uint() -> wg.Value:
    """mismatch:three-webgpu (passes on and off), seed 200329: three's WGSL for ``uint( negate( int( 8 )
    ) )`` converts an abstract -8 to u32, which WGSL refuses, so three never built the pipeline (a
    black image; WebGL2 was right). A conversion of any expression of literals is printed as its value."""
    word = bits.bit_xor(bits.pack_unorm2x16(wg.screen_uv()), bits.uint(-wg.int(8)))
    return wg.vec4(bits.unpack_unorm2x16(word), 0.25, 1.0)


@pytest.mark.parametrize("backend", ["three-webgl2", "three-webgpu"])
def test_a_negative_int_constant_converts_to_uint_on_three(backend):
    from watergraph.passes import OPTIONAL_PASSES

    program = compile_graph(negative_int_as_uint, disable=OPTIONAL_PASSES)
    # (1, 0.25) packs to 0x20007FFF; XOR 0xFFFFFFFB gives 0xDFFF8004: fields -8193 and -32764
    expected = (0.5 - 0.5 * 32764 / 32767, 0.5 - 0.5 * 8193 / 32767)
    assert np.allclose(render(program, "numpy", size=(1, 1))[0, 0, :2], expected, atol=1e-6)
    assert agrees(program, backend) == []
    assert "uint( 4294967291 )" in emit_all(program)["tsl"]


@pytest.mark.parametrize("backend", ["three-webgl2", "three-webgpu"])
def test_a_negated_int_constant_converts_to_uint_on_three(backend):
    from watergraph.passes import OPTIONAL_PASSES

    program = compile_graph(negated_int_as_uint, disable=OPTIONAL_PASSES)
    assert agrees(program, backend) == []
    assert "uint( 4294967288 )" in emit_all(program)["tsl"]


@wg.graph
def shared_value() -> wg.Value:
    shared = (wg.screen_uv() * 0.5).named('halved')  # read twice: a named temporary in the TSL module
    return wg.vec4(shared, shared.x + shared.y, 1.0)


@pytest.mark.parametrize("backend", ["three-webgl2", "three-webgpu"])
def test_a_module_three_cannot_build_is_a_render_error(backend, monkeypatch):
    """seed 200329: three.js drew nothing (a black image) when it could not build the pipeline, and
    said so only on the console, so the harness returned the black image as the render. The harness
    now raises a RenderError with three's message. Broken on purpose: a temporary named by a GLSL ES
    reserved word (three does not rename it) and a u32 of an abstract negative (WGSL refuses it)."""
    from watergraph.harness import browser as harness_browser
    from watergraph.harness.browser import RenderError

    emit = harness_browser.emit_tsl
    assert "toConst( 'halved' )" in emit(compile_graph(shared_value))
    broken = {"three-webgl2": ("toConst( 'halved' )", "toConst( 'atomic_uint' )"),
              "three-webgpu": ("float( 0.5 )", "float( uint( negate( int( 8 ) ) ) )")}[backend]
    monkeypatch.setattr(harness_browser, "emit_tsl", lambda program: emit(program).replace(*broken))
    need(harness_browser.session, "headless Chromium")
    with pytest.raises(RenderError, match=r"three\.js(: WebGPU validation error| reported an error)"):
        render(compile_graph(shared_value), backend, size=(4, 2))


# --- frames ---


def test_a_pass_named_like_an_application_target_does_not_take_its_place():
    """description (frame seeds 188, 219 and 263 of the first 300, shrunk): a pass ``scene`` wrote the
    target ``scene_color``, and a later pass's read of the application's ``scene_color`` was wired to
    it (a pass ``scene`` reading it would have read its own output); the description listed no
    application target. A generated target name now yields."""

    @wg.graph(name="scene")
    def scene() -> wg.Value:
        return wg.vec4(wg.screen_uv(), 0.0, 1.0)

    @wg.graph(name="post")
    def post() -> wg.Value:
        uv = wg.screen_uv()
        return wg.texture("scene_color").sample(uv) * 0.5 + wg.texture("frame_color").sample(uv) * 0.5

    description = wg.frame("x", scene, post).description()
    targets = {t["name"]: t.get("provided_by", t.get("written_by")) for t in description["targets"]}
    assert targets == {"scene_color": "application", "scene_color_2": "scene", "output": "post"}
    assert description["passes"][1]["reads"] == {"frame_color": "scene_color_2", "scene_color": "scene_color"}


def test_a_frame_refuses_a_target_read_as_two_kinds_or_two_wraps():
    """(found while fixing the above) a target read as a colour by one pass and as depth by another
    got the format of the last reader in the description, silently; one read clamped by a pass and
    repeated by another was repeated for both in three.js (the frame module builds every pass, and a
    pass module sets RepeatWrapping on the texture it is given: the same THREE.Texture for both)."""

    @wg.graph(name="first")
    def first() -> wg.Value:
        return wg.texture("gbuffer").sample(wg.screen_uv())

    @wg.graph(name="second")
    def second() -> wg.Value:
        return wg.vec4(wg.texture("gbuffer", "depth").sample(wg.screen_uv()))

    @wg.graph(name="tiled")
    def tiled() -> wg.Value:
        return wg.texture("gbuffer", wrap="repeat").sample(wg.screen_uv() * 2.0)

    with pytest.raises(InputError, match="read the target 'gbuffer' as a color and as a depth texture"):
        wg.frame("x", first, second)
    with pytest.raises(InputError, match="read the target 'gbuffer' with wrap 'clamp' and 'repeat'"):
        wg.frame("x", first, tiled)


def test_a_chain_stores_a_pass_that_made_a_nan_as_its_rgba8_target_would(gl_context):
    """render:numpy (found writing the frame tier: a 1x1 frame, the one pixel centre where a pass
    normalises a zero vector): the harness passed the raw image on, and the next pass's input check
    refused its NaN (``frame_color`` holds a non-finite value), crashing ``conform_frame``. The image
    goes through an RGBA8 target: clamped, 8 bits, NaN stored as 0 -- for every backend alike."""
    from watergraph.conformance.chain import conform_frame
    from watergraph.harness.chain import render_frame

    @wg.graph(name="first")
    def first() -> wg.Value:
        return wg.vec4(wg.normalize(wg.vec3(wg.screen_uv().x - 0.5, 0.0, 0.0)), 1.0)  # NaN at x = 0.5

    @wg.graph(name="second")
    def second() -> wg.Value:
        return wg.texture("frame_color").sample(wg.screen_uv()) * 0.5 + 0.25

    frame = wg.frame("nan_chain", first, second)
    for backend in ("numpy", "moderngl"):
        images = render_frame(frame, backend, size=(1, 1))
        assert np.isnan(images[0][0, 0, 0]) or backend != "numpy"
        assert images[1][0, 0].tolist() == [0.25, 0.25, 0.25, 0.75]  # 0 stored for NaN and 0, 1 kept
    results, _ = conform_frame(frame, ["moderngl"], (1, 1))
    assert results[0].status in ("pass", "fail")  # compared, not an error


@wg.function
def ignores_its_first(unused: wg.vec3, x: wg.float) -> wg.float:
    return x * 0.5


@wg.graph
def dead_nan_constant() -> wg.Value:
    """validate:naga and render:wgpu (passes off), seed 202709: ``normalize(c - c)`` of constants is
    NaN; with the passes on DCE removes it (the callee ignores that argument) and the graph compiles,
    but with fold off the literal expression reached WGSL, whose shader creation refuses a constant
    expression that is NaN ("Float literal is NaN"). With fold off the compiler now refuses what fold
    would refuse (NonFiniteConstantError, with the node's line)."""
    c = wg.vec3(1.0625, -0.875, -0.6875)
    return wg.vec4(wg.vec3(ignores_its_first(wg.normalize(c - c), wg.screen_uv().x)), 1.0)


def test_a_constant_nan_is_refused_with_fold_off_as_with_it_on():
    from watergraph.errors import NonFiniteConstantError
    from watergraph.passes import OPTIONAL_PASSES

    all_valid(dead_nan_constant)  # passes on: the NaN is dead code, removed
    with pytest.raises(NonFiniteConstantError, match="'normalize' of constant operands"):
        compile_graph(dead_nan_constant, disable=OPTIONAL_PASSES)
    program = compile_graph(dead_nan_constant, disable=frozenset({"fold"}))  # inlined, then dead: removed
    assert "normalize(vec3f" not in emit_all(program)["wgsl"]


@wg.material
def reads_the_resolution() -> dict:
    """image:moderngl and image:wgpu, material seed 230201: a value of the draw's ``resolution`` only
    (no fragment input) is computed in the vertex stage and interpolated, and the NumPy vertex stage
    read the evaluator's row count (the vertex count, 1) as the resolution. It now reads the draw's
    size; the harness's vertex probes, which draw nothing, set (1, 1) on every backend and in NumPy."""
    size = wg.resolution() / 64.0  # with a vertex attribute (the plane's normal.y is 1): a vertex value
    return {"position": wg.vertex_position(), "color": wg.vec4(size, wg.length(size) * 0.5 * wg.vertex_normal().y,
                                                              1.0)}


@pytest.mark.parametrize("backend", ["numpy", "moderngl"])
def test_a_material_reads_the_draws_resolution_in_its_vertex_stage(backend, gl_context):
    from watergraph.harness.mesh import plane_mesh

    program = compile_graph(reads_the_resolution)
    assert program.vertex is not None and program.vertex.varyings  # the value travels as a varying
    image = need(lambda: render(program, backend, size=(48, 32), mesh=plane_mesh(8)), backend)
    covered = image[..., 3] > 0.5
    assert covered.mean() > 0.1
    expected = (48 / 64, 32 / 64, 0.5 * np.hypot(48, 32) / 64)
    assert np.allclose(image[covered][:, :3], expected, atol=0.5 / 255 + 1e-6)


def _table() -> wg.Value:
    return wg.uniform("table", wg.array(wg.vec2, 4), [[0.1, 0.2], [0.3, 0.4], [0.5, 0.6], [0.7, 0.8]])


@wg.function
def looked_up(u: wg.vec2) -> wg.float:
    return _table()[wg.uniform("pick", wg.int, 1)].x + u.x * 0.0


@wg.material
def array_in_both_stages() -> dict:
    """image:three-webgl2 and three-webgpu, material seed 250005 of the final confirmation run,
    shrunk: a uniform array read in a function that runs in the vertex stage, the same array and a
    texture read in the fragment stage. three.js r187 left the array undeclared in its vertex shader
    ("unresolved value 'wg_table'"; "'nodeUniform0' : undeclared identifier"). A function that reads
    a uniform array now gets no layout in the TSL module, so three inlines it (tsl_helpers)."""
    per_vertex = looked_up(wg.vertex_uv())
    texel = wg.texture("ripples", "color", wrap="repeat").sample_level(wg.vec2(0.25, 0.5), 0.0)
    return {"position": wg.vertex_position(),
            "color": wg.vec4(per_vertex, _table()[wg.uniform("pick2", wg.int, 2)].y, texel.x, 1.0)}


@pytest.mark.parametrize("backend", ["three-webgl2", "three-webgpu"])
def test_a_uniform_array_read_in_both_stages_builds_on_three(backend):
    from watergraph.harness.mesh import plane_mesh

    program = compile_graph(array_in_both_stages)
    reference = render(program, "numpy", size=(16, 16), mesh=plane_mesh(4))
    assert np.allclose(reference[8, 8, :2], (0.3, 0.6), atol=1e-6)  # table[1].x, table[2].y
    image = need(lambda: render(program, backend, size=(16, 16), mesh=plane_mesh(4)), backend)
    assert failures(compare(reference, image), DEFAULT_TOLERANCE) == []


@wg.function
def exported(u: wg.vec2) -> wg.float:
    looked = (_table()[wg.uniform("pick", wg.int, 1)].x + u.x).named("export")
    return looked * 0.5


@wg.graph
def clashing_declarations() -> wg.Value:
    """render:three-webgl2 (passes off), fuzz seed 400020, rewritten: a function that reads a uniform
    array (no layout, so three inlines it) with a local named ``export_`` (``export`` is reserved),
    called twice, beside a main-body ``export_``. Each inlined copy declared ``export_`` in one scope
    and three renamed the clash ``export__1``, which GLSL ES refuses (two consecutive underscores).
    The TSL module now leaves the locals of such a function for three to name."""
    uv = wg.screen_uv()
    mine = (uv.x * 2.0).named("export")
    return wg.vec3(exported(uv) + mine, exported(uv.yx), 0.0)


@pytest.mark.parametrize("backend", ["three-webgl2", "three-webgpu"])
def test_locals_of_a_function_three_inlines_never_clash(backend):
    from watergraph.backends.tsl import emit_tsl
    from watergraph.passes import OPTIONAL_PASSES

    program = compile_graph(clashing_declarations, disable=OPTIONAL_PASSES)
    assert [f.label for f in program.functions] == ["exported"]
    module = emit_tsl(program)
    assert ".toConst( 'export_' )" in module and module.count(".toConst()") >= 1  # main named, function not
    reference = render(program, "numpy", size=SIZE)
    image = need(lambda: render(program, backend, size=SIZE), backend)
    assert failures(compare(reference, image), DEFAULT_TOLERANCE) == []


@wg.graph
def shifted_out() -> wg.Value:
    """render:wgpu and validate:naga with the passes off, fuzz seed 601556, shrunk: a shift of
    literals that shifts set bits out, ``vec3u(vec3i(-5, -4, 7)) << vec3u(3u)``, is a constant
    expression WGSL evaluates when the shader is created, and refuses ("<< operation overflowed")
    where a run-time shift wraps. An integer add, sub, mul, negation or shift of literals only is
    printed as its wrapped value (CONVENTIONS: constant_integers), in WGSL and in TSL."""
    wide = wg.uvec3(wg.ivec3(-5, -4, 7))
    mixed = bits.bit_xor(wide, bits.shift_left(wide, 3))
    low = [wg.to_float(bits.bit_and(wg.int(mixed.x), 255)), wg.to_float(bits.bit_and(wg.int(mixed.z), 255))]
    return wg.vec4(low[0] / 255.0, low[1] / 255.0, wg.screen_uv().x, 1.0)


@pytest.mark.parametrize("backend", ["wgpu", "three-webgpu", "moderngl"])
def test_a_shift_of_literals_that_overflows_builds_on_every_target(backend, gl_context, wgpu_device):
    program = _wgsl_with_passes_off(shifted_out)
    reference = render(program, "numpy", size=SIZE)
    # 0xFFFFFFFB ^ (0xFFFFFFFB << 3 = 0xFFFFFFD8) = 0x23, and 7 ^ 56 = 63: wrapped, as at run time
    assert np.allclose(reference[0, 0, :2], (0x23 / 255, 63 / 255), atol=1e-7)
    image = need(lambda: render(program, backend, size=SIZE), backend)
    assert failures(compare(reference, image), DEFAULT_TOLERANCE) == []
