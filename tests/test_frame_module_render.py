"""The lake frame's chain module (``lake.frame.tsl.js``) rendered by three.js on both of its backends,
against the NumPy reference's chain: the module an application imports wires the passes itself
(``convertToTexture`` into RGBA8 targets), and nothing else renders that wiring.

Tolerance, for the fog -> FXAA chain started on the reference's water image (the water pass reads
three's clock and G-buffer, which the module takes from three, so it is not started there):
- ``max_abs <= 2/255``: the module and the reference both store the fog in RGBA8 with round to
  nearest, and a GPU may round a value within float error of a half step the other way (one 1/255
  step); FXAA blends neighbours with weights summing to 1, so one such step moves its output at
  most 1/255, a second neighbour's another: 2/255;
- ``mean_abs <= 1e-4``: such flips are rare (measured: none; max 2.1e-6, mean 3.6e-8 on both).

A half-float intermediate (three's default for ``convertToTexture``) is caught: max 0.041, mean
5.3e-4 (FXAA takes other edge decisions); so is a flipped row order (the whole image moves).
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

import watergraph as wg
from watergraph.conformance.metrics import compare
from watergraph.harness import three_frame
from watergraph.harness.chain import render_pass
from watergraph.harness.render import DEPTH_CONVENTION
from watergraph.passes import compile_graph

from .conftest import ROOT, need

sys.path.insert(0, str(ROOT / "examples"))
import lake_frame

SIZE = (64, 48)
MAX_ABS = 2 / 255
MEAN_ABS = 1e-4


@pytest.fixture(scope="module")
def programs():
    return [compile_graph(p.graph) for p in lake_frame.lake_frame.passes]


def _reference_chain(programs, convention: str) -> tuple[np.ndarray, np.ndarray]:
    """The reference's water image (the module's input) and its fog -> FXAA chain's final image."""
    water = render_pass(programs[0], f"numpy@{convention}", None, None, SIZE)
    fog = render_pass(programs[1], f"numpy@{convention}", water, None, SIZE)
    return water, render_pass(programs[2], f"numpy@{convention}", fog, None, SIZE)


def _module_image(backend: str, water: np.ndarray) -> np.ndarray:
    return need(lambda: three_frame.render_frame_module(lake_frame.lake_frame, backend, None, SIZE, start="lake_fog",
                                                        previous=water), f"{backend} (headless Chromium, three.js)")


@pytest.mark.parametrize("backend", three_frame.THREE_FRAME_BACKENDS)
def test_the_chain_module_renders_the_reference_chain(programs, backend):
    water, final = _reference_chain(programs, DEPTH_CONVENTION[backend])
    image = _module_image(backend, water)
    result = compare(final, image)
    assert result.nan_mismatch == 0
    assert result.max_abs <= MAX_ABS and result.mean_abs <= MEAN_ABS, result.to_dict()
    # and the same as the pass-by-pass chain on the same backend (its shaders, wired by the harness)
    by_pass = render_pass(programs[2], backend, render_pass(programs[1], backend, water, None, SIZE), None, SIZE)
    assert compare(by_pass, image).max_abs <= MAX_ABS


@pytest.mark.browser
def test_a_half_float_intermediate_is_caught(programs, monkeypatch):
    """The check can fail: the module with three's default intermediate (half float, not RGBA8)."""
    emit = three_frame.emit_frame

    def half_float(frame):
        files = emit(frame)
        name = next(n for n in files if n.endswith(".frame.tsl.js"))
        text = files[name].replace("{ type: UnsignedByteType }", "{ type: HalfFloatType }")
        files[name] = text.replace("import { UnsignedByteType }", "import { HalfFloatType }")
        assert "HalfFloatType }" in files[name] and "UnsignedByteType" not in files[name]
        return files

    monkeypatch.setattr(three_frame, "emit_frame", half_float)
    water, final = _reference_chain(programs, DEPTH_CONVENTION["three-webgpu"])
    result = compare(final, _module_image("three-webgpu", water))
    assert result.max_abs > MAX_ABS and result.mean_abs > MEAN_ABS, result.to_dict()


@pytest.mark.browser
def test_a_pass_reading_what_the_module_takes_from_three_is_refused():
    with pytest.raises(wg.WatergraphError, match=r"'lake_water' reads .*time.*which the frame module takes from three"):
        three_frame.render_frame_module(lake_frame.lake_frame, "three-webgpu", None, SIZE)
    with pytest.raises(wg.WatergraphError, match="needs the image its frame_color reads"):
        three_frame.render_frame_module(lake_frame.lake_frame, "three-webgpu", None, SIZE, start="lake_fog")


def _tinted(name: str) -> wg.Graph:
    """A pass reading the uniform ``tint`` (both passes of the frame below declare it, alike)."""
    def body() -> wg.Value:
        tint = wg.uniform("tint", wg.vec3, (0.2, 0.3, 0.4), doc="shared by both passes")
        if name == "first":
            return wg.vec4(tint * wg.screen_uv().x, 1.0)
        return wg.texture("frame_color").load(wg.ivec2(wg.frag_coord())) * 0.5 + wg.vec4(tint, 1.0) * 0.5

    return wg.trace_graph(body, name=name)


@pytest.mark.parametrize("backend", three_frame.THREE_FRAME_BACKENDS)
def test_a_uniform_both_passes_declare_is_set_once_for_the_frame(backend):
    """The harness sets ``tint`` once, through the module's ``frame.uniforms`` (the first pass's node):
    the second pass must follow it, or it draws its default (0.2, 0.3, 0.4) where the reference, which
    gives every pass the one value, draws (0.9, 0.1, 0.5)."""
    frame = wg.frame("tinted", _tinted("first"), _tinted("second"))
    inputs = {"tint": np.array([0.9, 0.1, 0.5], np.float32)}
    size = (8, 4)
    programs = [compile_graph(p.graph) for p in frame.passes]
    first = render_pass(programs[0], "numpy@gl", None, inputs, size)
    final = render_pass(programs[1], "numpy@gl", first, inputs, size)
    image = need(lambda: three_frame.render_frame_module(frame, backend, inputs, size), backend)
    assert compare(final, image).max_abs <= MAX_ABS, compare(final, image).to_dict()
    tint, u = np.array([0.9, 0.1, 0.5]), 0.5 / size[0]  # column 0's centre
    expected = np.rint(tint * u * 255) / 255 * 0.5 + tint * 0.5  # the first pass stored in RGBA8, then halved
    assert np.allclose(final[0, 0, :3], expected, atol=1e-6) and np.allclose(image[0, 0, :3], expected, atol=1e-5)


def _table_reading(name: str) -> wg.Graph:
    """A pass reading the uniform array ``table`` (both passes of the frame below declare it)."""
    def body() -> wg.Value:
        table = wg.uniform("table", wg.array(wg.vec3, 2), [[0.1, 0.2, 0.3], [0.4, 0.5, 0.6]])
        if name == "first":
            return wg.vec4(table[0] * 0.5, 1.0)
        return wg.texture("frame_color").load(wg.ivec2(wg.frag_coord())) * 0.5 + wg.vec4(table[1], 1.0) * 0.5

    return wg.trace_graph(body, name=name)


@pytest.mark.parametrize("backend", three_frame.THREE_FRAME_BACKENDS)
def test_a_uniform_array_both_passes_declare_is_set_once_for_the_frame(backend):
    """As the tint above, for a uniform array (``sharedArray``: the later pass takes the first node's
    array of elements at every render)."""
    frame = wg.frame("tabled", _table_reading("first"), _table_reading("second"))
    table = np.array([[0.9, 0.8, 0.7], [0.2, 0.6, 1.0]], np.float32)
    size = (4, 2)
    programs = [compile_graph(p.graph) for p in frame.passes]
    first = render_pass(programs[0], "numpy@gl", None, {"table": table}, size)
    final = render_pass(programs[1], "numpy@gl", first, {"table": table}, size)
    expected = np.rint(table[0] * 0.5 * 255) / 255 * 0.5 + table[1] * 0.5
    assert np.allclose(final[..., :3], expected, atol=1e-6)
    image = need(lambda: three_frame.render_frame_module(frame, backend, {"table": table}, size), backend)
    assert compare(final, image).max_abs <= MAX_ABS, compare(final, image).to_dict()
