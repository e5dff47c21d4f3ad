"""GLSL import, the parse and declaration rooms (parse.py, module.py): the LALR grammar's type
names, overloads, uniforms and samplers, inputs, loop caps."""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.registry import emit_all
from watergraph.errors import GlslImportError
from watergraph.harness.fixtures import gradient_texture


def evaluate(body, inputs=None, size=(4, 2)) -> np.ndarray:
    return wg.evaluate(wg.trace_graph(body, name="probe"), inputs or {}, size)


def test_type_names_struct_names_and_declarations_parse():
    module = wg.glsl("""
struct Light { vec3 colour; float power; };
float weigh(Light l, float x) { return l.power * x; }
float f(float x) {
    Light l = Light(vec3(1.0), 2.0);
    float a = 1.0, b[2] = float[2](3.0, 4.0);
    float[2] c = float[2](5.0, 6.0);
    if (x > 0.0) if (x > 10.0) a = 100.0; else a = 7.0;   // the else belongs to the inner if
    return weigh(l, a) + b[1] + c[0];
}
""")
    image = evaluate(lambda: wg.vec3(module.f(1.0)))
    assert image[0, 0, 0] == pytest.approx(2.0 * 7.0 + 4.0 + 5.0)


def test_overloads_resolve_by_type_and_are_emitted_under_distinct_names():
    module = wg.glsl("""
vec3 mod289(vec3 x) { return x - floor(x * (1.0 / 289.0)) * 289.0; }
vec2 mod289(vec2 x) { return x - floor(x * (1.0 / 289.0)) * 289.0; }
float both(vec2 p) { return mod289(vec3(p, 300.0)).z + mod289(p * 1000.0).x; }
""")
    graph = wg.trace_graph(lambda: wg.vec3(module.both(wg.screen_uv()), module.mod289(wg.screen_uv()).x, 0.0),
                           name="overloads")
    text = emit_all(wg.compile_graph(graph, disable=frozenset({"inline"})), ["glsl"])["glsl"]  # keep the functions
    assert "vec3 mod289_vec3(vec3 x)" in text and "vec2 mod289_vec2(vec2 x)" in text
    uv = (np.array([0.5, 1.5]) / 2.0).astype(np.float32)  # the pixel centres of a 2 x 1 image
    image = wg.evaluate(graph, {}, (2, 1))
    expected = 11.0 + np.mod(uv * np.float32(1000.0), np.float32(289.0))
    assert image[0, :, 0] == pytest.approx(expected, abs=1e-3)
    with pytest.raises(GlslImportError, match=r"no overload of 'mod289' takes \(vec4\)"):
        wg.trace_graph(lambda: wg.vec3(module.mod289(wg.vec4(1.0, 2.0, 3.0, 4.0)).x), name="bad")


def test_qualifier_orders():
    module = wg.glsl("float f(const in float a, in highp float b, const float c) { return a + b + c; }")
    assert evaluate(lambda: wg.vec3(module.f(1.0, 2.0, 3.0)))[0, 0, 0] == 6.0


def test_uniforms_become_graph_uniforms_with_their_defaults():
    module = wg.glsl("""
struct Wave { vec2 direction; float amplitude; };
uniform float strength;
uniform vec3 tint;
uniform mat3 basis;
uniform Wave wave;
uniform float weights[2];
vec3 shade(vec2 uv) {
    return tint * strength + basis * vec3(uv, 1.0) + vec3(wave.direction * wave.amplitude, weights[0] + weights[1]);
}
""", uniforms={"strength": 2.0, "tint": (0.1, 0.2, 0.3), "wave": {"amplitude": 0.5}, "weights": [0.25, 0.5]})
    program = wg.compile_graph(wg.trace_graph(lambda: module.shade(wg.screen_uv()), name="uniforms"))
    defaults = {u.name: tuple(u.default) for u in program.uniforms}
    assert defaults == {"strength": (2.0,), "tint": pytest.approx((0.1, 0.2, 0.3)), "basis": (0.0,) * 9,
                        "wave_direction": (0.0, 0.0), "wave_amplitude": (0.5,), "weights_0": (0.25,),
                        "weights_1": (0.5,)}
    image = wg.evaluate(program, {"basis": np.eye(3)}, (1, 1))
    assert image[0, 0, :3] == pytest.approx([0.2 + 0.5, 0.4 + 0.5, 0.6 + 1.0 + 0.75])


def test_a_uniform_default_the_dsl_refuses_is_one_import_error_naming_the_uniform():
    module = wg.glsl("uniform float k;\nfloat scaled(float x) { return x * k; }\n", uniforms={"k": [1.0, 2.0]})
    with pytest.raises(GlslImportError) as caught:
        wg.trace_graph(lambda: wg.vec4(module.scaled(wg.float(1.0))), name="bad_default")
    assert caught.value.summary.startswith("uniform 'k': ") and caught.value.found == "2"


def test_sampler_functions_are_the_texture_reads():
    module = wg.glsl("""
uniform sampler2D tiles;
vec4 reads(vec2 uv) {
    ivec2 size = textureSize(tiles, 0);
    return texture(tiles, uv) * 0.5 + textureLod(tiles, uv, 0.0) * 0.25
        + texelFetch(tiles, size - ivec2(1, 1), 0) * float(size.x) / 64.0;
}
""")

    def direct() -> wg.Value:
        tiles = wg.texture("tiles")
        uv = wg.screen_uv()
        size = tiles.size()
        return (tiles.sample(uv) * 0.5 + tiles.sample_level(uv, 0.0) * 0.25
                + tiles.load(wg.to_int(size) - wg.ivec2(1, 1)) * size.x / 64.0)

    inputs = {"tiles": gradient_texture(8, 4)}
    imported = evaluate(lambda: module.reads(wg.screen_uv()), inputs, (8, 4))
    assert np.array_equal(imported, evaluate(direct, inputs, (8, 4)))


def test_inputs_map_varyings_and_an_unmapped_one_is_named():
    source = "varying vec2 vUv;\nfloat f(float x) { return vUv.x * x; }"
    module = wg.glsl(source, inputs={"vUv": wg.screen_uv})
    image = evaluate(lambda: wg.vec3(module.f(2.0)), size=(2, 1))
    assert image[0, :, 0] == pytest.approx([0.5, 1.5])
    with pytest.raises(GlslImportError, match="'varying' global 'vUv' has no value"):
        evaluate(lambda: wg.vec3(wg.glsl(source).f(2.0)))


def test_loop_caps_come_from_the_pragma_or_the_option_never_silently():
    source = "float f(float x) {\n    float n = 0.0;\n    while (x > 1.0) { x *= 0.5; n += 1.0; }\n    return n;\n}"
    with pytest.raises(GlslImportError, match="a 'while' loop without a constant trip count needs an iteration cap"):
        evaluate(lambda: wg.vec3(wg.glsl(source).f(8.0)))
    assert evaluate(lambda: wg.vec3(wg.glsl(source, loop_limit=10).f(8.0)))[0, 0, 0] == 3.0
    capped = wg.glsl("#pragma watergraph loop_limit 2\n" + source)
    assert evaluate(lambda: wg.vec3(capped.f(8.0)))[0, 0, 0] == 2.0  # the cap ends the loop, as documented


def test_unsupported_declarations_do_not_hide_the_other_functions():
    module = wg.glsl("dmat3 spin(float a) { return dmat3(a); }\nfloat ok(float x) { return x + 1.0; }")
    assert evaluate(lambda: wg.vec3(module.ok(1.0)))[0, 0, 0] == 2.0
    with pytest.raises(GlslImportError, match="type 'dmat3' is not supported"):
        module["spin"]
