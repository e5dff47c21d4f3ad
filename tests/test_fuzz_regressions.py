"""Minimised graphs from the fuzzer, one test per bug it found (the failure class is in each docstring).

Each graph is the shrunk reproducer, rewritten by hand where that reads better; each test fails on
the code before its fix.
"""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg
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
