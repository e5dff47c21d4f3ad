"""The integer vector types (``uvec2..4``, ``ivec3``, ``ivec4``) and ``uint`` / ``mat2`` as public DSL
types and uniforms: NumPy semantics against independent Python integer arithmetic, the js target
against the same, the WGSL uniform layout against WGSL's alignment rules, and uniforms of every new
type through the GLSL importer on every backend against the GLSL as written in moderngl.

The GLSL-import corpus entries that render uvec/ivec hash functions on all seven backends are in
tests/glsl_corpus_types.py (run by tests/test_glsl_import.py).
"""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import watergraph as wg
from watergraph import bits
from watergraph.backends.js import emit_js_module
from watergraph.backends.validate import FULLSCREEN_VERTEX_330
from watergraph.backends.wgsl import uniform_layout
from watergraph.conformance.metrics import compare, failures, tolerance_for
from watergraph.harness.render import BACKENDS, render

from .conftest import need

MASK = 0xFFFFFFFF


def pcg3d_python(v: list[int]) -> list[int]:
    """PCG3D (Jarzynski and Olano 2020) on Python integers, masked to 32 bits by hand."""
    x, y, z = ((c * 1664525 + 1013904223) & MASK for c in v)
    x = (x + y * z) & MASK
    y = (y + z * x) & MASK
    z = (z + x * y) & MASK
    x, y, z = x ^ (x >> 16), y ^ (y >> 16), z ^ (z >> 16)
    x = (x + y * z) & MASK
    y = (y + z * x) & MASK
    z = (z + x * y) & MASK
    return [x, y, z]


@wg.function
def pcg3d(v: wg.uvec3) -> wg.uvec3:
    """PCG3D in the DSL: uvec3 arithmetic wraps, swizzles are uints, a scalar shift amount splats."""
    v = v * 1664525 + 1013904223
    x = v.x + v.y * v.z
    y = v.y + v.z * x
    z = v.z + x * y
    v = wg.uvec3(x, y, z)
    v = bits.bit_xor(v, bits.shift_right(v, 16))
    x = v.x + v.y * v.z
    y = v.y + v.z * x
    return wg.uvec3(x, y, v.z + x * y)


@wg.function
def signed_mix(a: wg.ivec4, s: wg.int) -> wg.ivec4:
    """ivec4 arithmetic, bits, a uint round trip that keeps the bits, and a select."""
    shifted = bits.bit_xor(bits.shift_left(a, 3), s) - a * 7
    round_trip = wg.ivec4(wg.uvec4(shifted))
    return wg.select(s > 0, round_trip, bits.bit_not(round_trip))


def signed_mix_python(a: list[int], s: int) -> list[int]:
    def wrap(x: int) -> int:
        x &= MASK
        return x - 2**32 if x >= 2**31 else x

    shifted = [wrap(wrap(c << 3) ^ s) - wrap(c * 7) for c in a]
    shifted = [wrap(c) for c in shifted]
    return shifted if s > 0 else [~c for c in shifted]


CELLS = [[0, 0, 0], [1, 2, 3], [4294967295, 17, 65536], [123456789, 987654321, 2**31]]


def test_pcg3d_on_uvec3_wraps_like_32_bit_hardware():
    got = wg.sample(pcg3d, v=np.array(CELLS, np.uint32))
    assert got.dtype == np.uint32
    assert got.tolist() == [pcg3d_python(c) for c in CELLS]


def test_ivec4_arithmetic_bits_and_conversions_keep_twos_complement():
    values = [[-6, 7, 2**30, -(2**31)], [1, -1, 123456, -98765]]
    for s in (5, -3):
        got = wg.sample(signed_mix, a=np.array(values, np.int32), s=s)
        assert got.tolist() == [signed_mix_python(v, s) for v in values]


def test_js_target_computes_the_same_integer_bits(tmp_path):
    js, dts = emit_js_module([pcg3d, signed_mix], "integers")
    assert "Math.imul" in js and ">>> 0" in js and "1664525u" not in js  # no GLSL 'u' suffix in JavaScript
    assert "export declare function pcg3d(v: Vec3): Vec3;" in dts
    path = tmp_path / "integers.mjs"
    path.write_text(js)
    calls = json.dumps([[c] for c in CELLS])
    script = (f"import {{ pcg3d, signed_mix }} from {json.dumps(str(path))};"
              f"console.log(JSON.stringify([{calls}.map((a) => pcg3d(...a)), signed_mix([-6, 7, 1073741824, "
              f"-2147483648], -3)]));")
    run = need(lambda: subprocess.run(["node", "--input-type=module", "-e", script], capture_output=True,
                                      text=True, timeout=60, check=True), "node")
    hashes, mixed = json.loads(run.stdout)
    assert hashes == [pcg3d_python(c) for c in CELLS]
    assert mixed == signed_mix_python([-6, 7, 2**30, -(2**31)], -3)


def test_the_new_types_are_public_constructors_with_docs():
    for name in ("uint", "mat2", "ivec3", "ivec4", "uvec2", "uvec3", "uvec4"):
        constructor = getattr(wg, name)
        assert isinstance(constructor, wg.TypeConstructor) and constructor.type.name == name
        assert constructor.__doc__ and constructor.__doc__.startswith(f"{name}:")
    u = wg.uvec3(wg.uint(7))
    assert u.type.name == "uvec3" and u.x.type.name == "uint" and u.zy.type.name == "uvec2"
    assert wg.vec3(u).type.name == "vec3" and wg.ivec3(u).type.name == "ivec3"
    assert wg.uvec4(wg.ivec2(1, 2), 3, 4).type.name == "uvec4"
    assert (u + wg.uint(1)).type.name == "uvec3"  # a uint beside a uvec3 splats, as GLSL allows


def test_integer_kinds_never_mix_implicitly():
    with pytest.raises(wg.WatergraphError, match="type mismatch in add"):
        wg.trace_graph(lambda: wg.vec4(wg.vec3(wg.uvec3(wg.uint(1)) + wg.ivec3(1, 2, 3)), 1.0), name="mixed")
    with pytest.raises(wg.WatergraphError, match="uint literal out of range"):
        wg.uvec2(-1, 0)


def test_wgsl_uniform_layout_follows_the_alignment_rules():
    def graph():
        values = [wg.uniform("a", wg.uint, 1), wg.uniform("b", wg.uvec3, 1), wg.uniform("c", wg.mat2, 1.0),
                  wg.uniform("d", wg.ivec4, 1), wg.uniform("e", wg.uvec2, 1), wg.uniform("f", wg.ivec3, 1)]
        total = wg.to_float(values[0] + values[1].x + values[4].y) + wg.to_float(values[3].w + values[5].z)
        return wg.vec4(values[2] * wg.screen_uv(), total, 1.0)

    fields, size = uniform_layout(wg.compile_graph(wg.trace_graph(graph, name="layout")))
    offsets = {f.name: f.offset for f in fields}
    # WGSL: u32 size 4 align 4; vec2<u32> 8/8; vec3 12/16; vec4 16/16; mat2x2f 16/8 (after wg_resolution, vec2f at 0)
    assert offsets == {"wg_resolution": 0, "a": 8, "b": 16, "c": 32, "d": 48, "e": 64, "f": 80}
    assert size == 96


UNIFORM_SOURCE = """
uniform uint seed;
uniform uvec3 cells;
uniform ivec4 offsets;
uniform ivec3 steps;
uniform uvec2 pair;
uniform uvec4 quad;
uniform mat2 turn;
uniform mat3x2 warp;
vec4 uniformShow(vec2 uv) {
    vec2 turned = turn * (uv - 0.5);
    float high = float(seed >> 24u) / 255.0 + float(cells.z >> 28u) / 16.0;
    int sum = offsets.x + offsets.y + offsets.z + offsets.w + steps.x + steps.y + steps.z;
    float low = float(sum) / 16.0 + float(pair.x + pair.y) / 64.0;
    return vec4(turned + 0.5, high * 0.5 + low * 0.1,
                float((quad.w >> 28u) + quad.x) / 32.0 + (warp * vec3(uv, 1.0)).y * 0.125);
}
"""
UNIFORMS = {"seed": 3000000000, "cells": (1, 2, 4000000000), "offsets": (-3, 5, -7, 9), "steps": (1, -2, 3),
            "pair": (7, 8), "quad": (9, 10, 11, 4294967295), "turn": ((0.5, 0.125), (-0.25, 0.75))}
WARP = ((0.5, -0.25), (0.125, 0.75), (0.1, 0.2))  # mat3x2 columns: the importer makes uniforms warp_0..2
SIZE = (16, 8)


def uniform_truth(ctx) -> np.ndarray:
    """The GLSL as written, uniforms set through moderngl (a mat2 by rows: ``turn[row][col]``)."""
    import moderngl

    fragment = ("#version 330 core\nuniform vec2 wg_resolution;\nout vec4 wg_frag_color;\n" + UNIFORM_SOURCE +
                "void main() { wg_frag_color = uniformShow(gl_FragCoord.xy / wg_resolution); }\n")
    with ctx:
        program = ctx.program(vertex_shader=FULLSCREEN_VERTEX_330, fragment_shader=fragment)
        program["wg_resolution"].value = (float(SIZE[0]), float(SIZE[1]))
        for name, value in UNIFORMS.items():
            if name == "turn":
                program[name].write(np.asarray(value, "f4").T.tobytes())  # column-major
            else:
                program[name].value = value
        program["warp"].write(np.asarray(WARP, "f4").tobytes())  # already columns
        target = ctx.texture(SIZE, 4, dtype="f4")
        framebuffer = ctx.framebuffer(color_attachments=[target])
        framebuffer.use()
        ctx.vertex_array(program, []).render(moderngl.TRIANGLES, vertices=3)
        raw = np.frombuffer(framebuffer.read(components=4, dtype="f4"), np.float32).reshape(SIZE[1], SIZE[0], 4)
        for resource in (framebuffer, target, program):
            resource.release()
    return raw[::-1].copy()


@pytest.fixture(scope="module")
def uniform_graph() -> wg.Graph:
    module = wg.glsl(UNIFORM_SOURCE, "uniforms.glsl", uniforms={**UNIFORMS, "warp": WARP})
    return wg.trace_graph(lambda: module.uniformShow(wg.screen_uv()), name="uniform_types")


@pytest.mark.gpu
@pytest.mark.browser
def test_every_new_type_is_a_uniform_on_every_backend(uniform_graph, gl_context):
    truth = uniform_truth(gl_context)
    assert truth[0, 0, 2] == pytest.approx((178 / 255 + 14 / 16) * 0.5 + (6 / 16 + 15 / 64) * 0.1, abs=1e-6)
    problems = {}
    for backend in BACKENDS:
        image = need(lambda backend=backend: render(uniform_graph, backend, size=SIZE), backend)
        broken = failures(compare(truth, image), tolerance_for(None))
        if broken:
            problems[backend] = broken
    assert problems == {}


def test_a_mat2_uniform_is_a_vec4_of_columns_in_three_js(uniform_graph):
    from watergraph.backends.tsl import emit_tsl
    from watergraph.backends.tsl_types import emit_tsl_types

    program = wg.compile_graph(uniform_graph)
    module, types = emit_tsl(program), emit_tsl_types(program)
    assert "turn: uniform( vec4( 0.5, -0.25, 0.125, 0.75 ) )" in module
    assert "mat2( uniforms.turn.xy, uniforms.turn.zw )" in module
    assert "turn: UniformNode<'vec4', Vector4>;" in types and "seed: UniformNode<'uint', number>;" in types


def test_graphs_with_the_new_types_and_ops_survive_json(uniform_graph):
    from watergraph.serialize import dumps

    def body() -> wg.Value:
        lanes = pcg3d(wg.uvec3(wg.ivec3(wg.floor(wg.vec3(wg.screen_uv() * 9.0, 2.0)))))
        word = bits.pack_snorm4x8(wg.vec4(wg.vec3(bits.shift_right(lanes, 8)) / 16777215.0, 0.5))
        turned = wg.inverse(wg.mat2(wg.vec2(2.0, 0.0), wg.vec2(0.5, 1.0) + wg.screen_uv())) * wg.screen_uv()
        return wg.vec4(bits.unpack_snorm4x8(word).xyz * 0.5 + 0.5, turned.x)

    for graph in (wg.trace_graph(body, name="json_types"), uniform_graph):
        again = wg.loads(dumps(graph))
        assert dumps(again) == dumps(graph)
        np.testing.assert_array_equal(wg.evaluate(again, {}, (8, 4)), wg.evaluate(graph, {}, (8, 4)))
