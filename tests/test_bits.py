"""uint and the integer bit operations (watergraph/dsl/bits.py, the op table's "bits" family): NumPy
semantics against independent Python computations, and every target through the GLSL corpus
(tests/glsl_corpus.py, entry uint_pcg_hash_and_bits)."""

from __future__ import annotations

import struct

import numpy as np
import pytest

import watergraph as wg
from watergraph import bits
from watergraph.backends.registry import emit_all


def pcg(v: int) -> int:
    """PCG hash in Python integers, masked to 32 bits by hand."""
    state = (v * 747796405 + 2891336453) & 0xFFFFFFFF
    word = (((state >> ((state >> 28) + 4)) ^ state) * 277803737) & 0xFFFFFFFF
    return (word >> 22) ^ word


def graph_pcg(v: wg.Value) -> wg.Value:
    state = v * bits.uint(747796405) + bits.uint(2891336453)
    word = bits.bit_xor(bits.shift_right(state, bits.shift_right(state, 28) + bits.uint(4)), state) * 277803737
    return bits.bit_xor(bits.shift_right(word, 22), word)


def test_uint_arithmetic_wraps_like_32_bit_hardware():
    graph = wg.trace_graph(lambda: wg.vec3(wg.to_float(bits.shift_right(graph_pcg(bits.uint(
        wg.to_int(wg.floor(wg.screen_uv().x * 8.0)))), 8)), 0.0, 0.0), name="pcg")
    image = wg.evaluate(graph, {}, (8, 1))
    assert [int(v) for v in image[0, :, 0]] == [pcg(k) >> 8 for k in range(8)]


def test_bit_casts_are_the_ieee_bits():
    def body() -> wg.Value:
        one_bits = bits.float_bits_to_uint(wg.constant(1.5) + wg.screen_uv().x * 0.0)
        back = bits.uint_bits_to_float(bits.bit_or(bits.uint(0x40000000), bits.shift_left(bits.uint(1), 20)))
        return wg.vec3(wg.to_float(bits.shift_right(one_bits, 16)), back, 0.0)

    image = wg.evaluate(wg.trace_graph(body, name="casts"), {}, (1, 1))
    assert int(image[0, 0, 0]) == struct.unpack("<I", struct.pack("<f", 1.5))[0] >> 16
    assert image[0, 0, 1] == struct.unpack("<f", struct.pack("<I", 0x40000000 | (1 << 20)))[0]


def test_int_bit_operations_follow_twos_complement():
    def body() -> wg.Value:
        a = wg.to_int(wg.screen_uv().x * 0.0) - 6  # -6 as a graph value
        return wg.vec3(wg.to_float(bits.bit_and(a, 5)), wg.to_float(bits.shift_right(a, 1)),
                       wg.to_float(bits.bit_not(a)))

    image = wg.evaluate(wg.trace_graph(body, name="ints"), {}, (1, 1))
    assert image[0, 0, :3].tolist() == [float(-6 & 5), float(-6 >> 1), float(~-6)]


def test_bit_operations_are_printed_with_parentheses_and_wgsl_shifts_by_u32():
    graph = wg.trace_graph(lambda: wg.vec3(wg.to_float(bits.bit_and(bits.shift_left(
        wg.to_int(wg.screen_uv().x * 4.0), 1) + 1, 6)), 0.0, 0.0), name="shifts")
    texts = emit_all(wg.compile_graph(graph), ["glsl", "wgsl", "tsl"])
    assert "((int(wg_screen_uv.x * 4.0) << 1) + 1) & 6" in texts["glsl"]
    assert "<< u32(1)" in texts["wgsl"] and "shiftLeft(" in texts["tsl"] and "uint( int( 1 ) )" in texts["tsl"]


def test_a_uint_is_checked():
    with pytest.raises(wg.WatergraphError, match="not a uint"):
        bits.uint(-1)
    with pytest.raises(wg.WatergraphError, match="bit operations need ints or uints"):
        wg.trace_graph(lambda: wg.vec3(wg.to_float(bits.bit_and(wg.screen_uv().x, 1))), name="bad")
    assert np.uint32(0xFFFFFFFF) == bits.uint(0xFFFFFFFF).node.attrs[0][0]
