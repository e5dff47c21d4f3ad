"""The packing builtins, ``isnan`` / ``isinf`` and the matrix inverse: the NumPy reference against
independent Python computations (``struct``'s binary16, integer formulas, analytic inverses), the
``js`` target against the same, and what each target prints. Rendering them on all seven backends
against the GLSL as written is in tests/glsl_corpus_types.py (entries inverse_matrices,
packing_round_trips, nan_and_inf)."""

from __future__ import annotations

import json
import math
import struct
import subprocess

import numpy as np
import pytest

import watergraph as wg
from watergraph import bits
from watergraph.backends.js import emit_js_module
from watergraph.backends.registry import emit_all

from .conftest import need

PAIRS = [(0.0, 1.0), (0.25, 0.75), (0.123, 0.999), (-0.5, 1.5), (0.3333, 0.6667)]
QUADS = [(0.0, 0.25, 0.5, 1.0), (0.1, -0.7, 0.9, 0.33), (1.2, -1.5, 0.004, 0.5)]


def fixed(value: float, scale: int, low: float) -> int:
    """WGSL's rule, in float32 as the reference computes it: floor(0.5 + scale * clamp(value, low, 1))."""
    clamped = np.float32(min(max(value, low), 1.0))
    return math.floor(np.float32(clamped * np.float32(scale)) + np.float32(0.5))


def python_pack(values: tuple[float, ...], bits_each: int, signed: bool) -> int:
    scale = (1 << (bits_each - 1)) - 1 if signed else (1 << bits_each) - 1
    word = 0
    for k, value in enumerate(values):
        word |= (fixed(value, scale, -1.0 if signed else 0.0) & ((1 << bits_each) - 1)) << (bits_each * k)
    return word


def half_bits(value: float) -> int:
    return struct.unpack("<H", struct.pack("<e", np.float32(value)))[0]  # Python's own binary16, ties to even


@wg.function
def packed(pair: wg.vec2, quad: wg.vec4) -> wg.uvec4:
    """Every pack builtin at once (the js target exports it)."""
    return wg.uvec4(bits.pack_unorm2x16(pair), bits.pack_snorm2x16(pair),
                    bits.bit_xor(bits.pack_unorm4x8(quad), bits.shift_left(bits.pack_snorm4x8(quad), 1)),
                    bits.pack_half2x16(pair))


@wg.function
def unpacked(word: wg.uint) -> wg.vec4:
    """Every unpack builtin, summed per lane so each one shows."""
    two = bits.unpack_unorm2x16(word) + bits.unpack_snorm2x16(word) * 2.0 + bits.unpack_half2x16(
        bits.bit_and(word, 0x3BFF3BFF)) * 4.0
    four = bits.unpack_unorm4x8(word) + bits.unpack_snorm4x8(word) * 3.0
    return four + wg.vec4(two, two)


def python_unpacked(word: int) -> list[float]:
    def field(bits_each: int, k: int, signed: bool) -> int:
        value = (word >> (bits_each * k)) & ((1 << bits_each) - 1)
        return value - (1 << bits_each) if signed and value >= 1 << (bits_each - 1) else value

    halves = struct.unpack("<ee", struct.pack("<I", word & 0x3BFF3BFF))
    two = [field(16, k, False) / 65535 + max(field(16, k, True) / 32767, -1.0) * 2.0 + halves[k] * 4.0
           for k in range(2)]
    four = [field(8, k, False) / 255 + max(field(8, k, True) / 127, -1.0) * 3.0 for k in range(4)]
    return [four[k] + two[k % 2] for k in range(4)]


WORDS = [0, 0xFFFFFFFF, 0x80007FFF, 0x12345678, 0xDEADBEEF, 0x3C00BC00]


def expected_packed(pair: tuple[float, float], quad: tuple[float, ...]) -> list[int]:
    unorm8, snorm8 = python_pack(quad, 8, False), python_pack(quad, 8, True)
    return [python_pack(pair, 16, False), python_pack(pair, 16, True), (unorm8 ^ (snorm8 << 1)) & 0xFFFFFFFF,
            half_bits(pair[0]) | half_bits(pair[1]) << 16]


def test_pack_builtins_follow_the_stated_rules():
    pairs = np.array([PAIRS[k % len(PAIRS)] for k in range(6)], np.float32)
    quads = np.array([QUADS[k % len(QUADS)] for k in range(6)], np.float32)
    got = wg.sample(packed, pair=pairs, quad=quads)
    assert got.tolist() == [expected_packed(tuple(map(float, p)), tuple(map(float, q)))
                            for p, q in zip(pairs, quads, strict=True)]


def test_unpack_builtins_follow_the_stated_rules():
    got = wg.sample(unpacked, word=np.array(WORDS, np.uint32))
    assert np.abs(got - np.array([python_unpacked(w) for w in WORDS])).max() < 1e-6  # float32 vs float64 sums


def test_js_target_packs_and_unpacks_the_same_bits(tmp_path):
    js, _ = emit_js_module([packed, unpacked], "packing")
    path = tmp_path / "packing.mjs"
    path.write_text(js)
    pairs = [list(p) for p in PAIRS[:3]]
    script = (f"import {{ packed, unpacked }} from {json.dumps(str(path))};"
              f"console.log(JSON.stringify([{json.dumps(pairs)}.map((p, k) => packed(p, {json.dumps(QUADS)}[k])),"
              f"{json.dumps(WORDS)}.map((w) => unpacked(w))]));")
    run = need(lambda: subprocess.run(["node", "--input-type=module", "-e", script], capture_output=True,
                                      text=True, timeout=60, check=True), "node")
    words, values = json.loads(run.stdout)
    assert words == [expected_packed(tuple(p), q) for p, q in zip(PAIRS[:3], QUADS, strict=False)]
    assert np.abs(np.array(values) - np.array([python_unpacked(w) for w in WORDS])).max() < 1e-12


def test_isnan_and_isinf_read_the_bits():
    def body() -> wg.Value:
        zero = bits.uint(wg.screen_uv().x * 0.0)
        nan = bits.uint_bits_to_float(bits.uint(0x7FC00000) + zero)
        inf = bits.uint_bits_to_float(bits.uint(0x7F800000) + zero)
        flags = [bits.is_nan(nan), bits.is_inf(inf), bits.is_nan(inf), bits.is_inf(wg.screen_uv().y)]
        return wg.vec4(*[wg.to_float(f) for f in flags])

    assert wg.evaluate(wg.trace_graph(body, name="special"), {}, (2, 2))[0, 0].tolist() == [1.0, 1.0, 0.0, 0.0]


@wg.function
def inverse3(m: wg.mat3) -> wg.mat3:
    return wg.inverse(m)


@wg.function
def inverse4(m: wg.mat4) -> wg.mat4:
    return wg.inverse(m)


def test_inverse_is_the_matrix_inverse_in_the_reference_and_in_js(tmp_path):
    rng = np.random.default_rng(4)
    path = tmp_path / "inverse.mjs"
    path.write_text(emit_js_module([inverse2, inverse3, inverse4], "inverse")[0])
    for size, function in ((2, inverse2), (3, inverse3), (4, inverse4)):
        matrix = np.eye(size) * 2.0 + rng.uniform(-0.5, 0.5, (size, size))  # well conditioned
        got = wg.sample(function, m=matrix.astype(np.float32)).astype(np.float64)
        # float32 entries of a matrix of condition number < 3: the product is within a few ulps of I
        assert np.abs(got @ matrix.astype(np.float32) - np.eye(size)).max() < 1e-5
        columns = json.dumps(matrix.astype(np.float32).T.tolist())  # js matrices are arrays of columns
        script = f"import {{ {function.name} }} from {json.dumps(str(path))}; " \
                 f"console.log(JSON.stringify({function.name}({columns})));"
        run = need(lambda script=script: subprocess.run(["node", "--input-type=module", "-e", script],
                                                        capture_output=True, text=True, timeout=60, check=True),
                   "node")
        js = np.array(json.loads(run.stdout)).T  # back to rows
        assert np.abs(js @ matrix.astype(np.float32).astype(np.float64) - np.eye(size)).max() < 1e-12


@wg.function
def inverse2(m: wg.mat2) -> wg.mat2:
    return wg.inverse(m)


def test_singular_inverse_is_nan_in_the_reference():
    assert np.isnan(wg.sample(inverse2, m=np.zeros((2, 2), np.float32))).all()


PACKS = ("pack_unorm2x16", "pack_snorm2x16", "pack_half2x16", "pack_unorm4x8", "pack_snorm4x8")
UNPACKS = ("unpack_unorm2x16", "unpack_snorm2x16", "unpack_half2x16", "unpack_unorm4x8", "unpack_snorm4x8")


def _bytes_of_a_pack(op: str) -> wg.Graph:
    """The four bytes of ``op`` as the colour, of values across [-1.2, 1.2] (x) and of binary16 ties
    (y: a multiple of 2**-6 plus 1 or 3 times 2**-12, which in [0.5, 1), where binary16's spacing is
    2**-11, lies halfway between an even and an odd neighbour: the round-to-even case both ways)."""
    def body() -> wg.Value:
        uv = wg.screen_uv()
        tie = wg.floor(uv.y * 64.0) / 64.0 + (wg.floor(uv.x * 2.0) * 2.0 + 1.0) / 4096.0
        pair = wg.vec2(uv.x * 2.4 - 1.2, tie)
        word = getattr(bits, op)(wg.vec4(pair, pair.yx * 0.7) if op.endswith("4x8") else pair)
        return wg.vec4(*(wg.float(bits.bit_and(bits.shift_right(word, shift), 0xFF)) / 255.0
                         for shift in (0, 8, 16, 24)))
    return wg.trace_graph(body, name=op)


def _an_unpack(op: str) -> wg.Graph:
    """``op`` of a different hashed word per pixel, mapped into [0, 1] (half: both signs, magnitudes
    below 1)."""
    def body() -> wg.Value:
        cell = wg.uvec2(wg.screen_uv() * wg.resolution())
        word = bits.bit_xor(cell.x * 0x9E3779B9, cell.y * 0x85EBCA6B)
        if op == "unpack_half2x16":
            word = bits.bit_and(word, 0xBBFFBBFF)
        value = getattr(bits, op)(word)
        value = value if "unorm" in op else value * 0.5 + 0.5
        return wg.vec4(value, 0.0, 1.0) if op.endswith("2x16") else value
    return wg.trace_graph(body, name=op)


def test_wgsl_packing_helpers_compute_the_reference_on_wgpu(wgpu_device):
    """WGSL computes the packing builtins with helpers (CONVENTIONS: packing); on values that vary per
    pixel they give the reference's bits (checked against Python above): packed bytes exactly, unpacked
    values within the framebuffer's 8-bit rounding."""
    from watergraph.harness.render import render

    size = (48, 16)
    for op in PACKS:
        program = wg.compile_graph(_bytes_of_a_pack(op))
        expected = np.round(render(program, "numpy", size=size) * 255)
        assert np.array_equal(np.round(render(program, "wgpu", size=size) * 255), expected), op
    for op in UNPACKS:
        program = wg.compile_graph(_an_unpack(op))
        reference, image = render(program, "numpy", size=size), render(program, "wgpu", size=size)
        assert np.abs(image - reference).max() <= 0.5 / 255 + 1e-6, op


def test_each_target_spells_the_builtins_as_documented():
    graph = wg.trace_graph(lambda: wg.vec4(bits.unpack_unorm4x8(bits.pack_half2x16(wg.screen_uv())) + wg.vec4(
        wg.inverse(wg.mat2(wg.screen_uv(), wg.vec2(0.0, 1.0))) * wg.screen_uv(), 0.0, 0.0)), name="spelled")
    texts = emit_all(wg.compile_graph(graph))
    assert "wg_pack_half2x16(" in texts["glsl"] and "uint wg_half_bits(float value)" in texts["glsl"]
    assert "packHalf2x16(" in texts["glsl-es"] and "wg_pack_half2x16" not in texts["glsl-es"]
    assert "wg_unpack_unorm4x8(" in texts["glsl-es"] and "inverse(" in texts["glsl"]
    assert "wg_unpack_unorm4x8(wg_pack_half2x16(" in texts["wgsl"] and "fn wg_inverse_2(m: mat2x2f)" in texts["wgsl"]
    assert "fn wg_half_bits(value: f32) -> u32" in texts["wgsl"] and "pack2x16float(" not in texts["wgsl"]
    assert "unpackUnorm4x8( packHalf2x16(" in texts["tsl"] and "inverse( mat2(" in texts["tsl"]


def test_imported_determinant_of_a_mat4_is_the_determinant():
    module = wg.glsl("float d(vec4 a, vec4 b, vec4 c, vec4 e) { return determinant(mat4(a, b, c, e)); }", "d.glsl")
    rng = np.random.default_rng(7)
    for _ in range(3):
        columns = rng.uniform(-1.0, 1.0, (4, 4)).astype(np.float32)
        got = wg.evaluate(determinant_graph(module, columns), {}, (1, 1))[0, 0, 0]
        assert got == pytest.approx(np.linalg.det(columns.astype(np.float64)), abs=1e-5)  # float32 products of 1s


def determinant_graph(module, columns: np.ndarray) -> wg.Graph:
    vectors = [tuple(map(float, c)) for c in columns]
    return wg.trace_graph(lambda: wg.vec3(module.d(*[wg.vec4(*c) + wg.screen_uv().x * 0.0 for c in vectors])),
                          name="det")
