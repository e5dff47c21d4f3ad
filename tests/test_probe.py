"""Any node as the output (watergraph.passes.probe): the probed image is the node's value.

Expected values are closed forms of ``screen_uv`` computed here in NumPy (pixel centres, y up, top
row first, as the reference's module doc states), not the program's own output.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import watergraph as wg
from watergraph.harness.render import BACKENDS, render
from watergraph.passes.probe import ProbeError, probe

from .conftest import need

SIZE = (24, 16)  # (width, height): not square, so a swapped axis fails


def _uv() -> tuple[np.ndarray, np.ndarray]:
    """screen_uv's x and y per pixel of SIZE, float32, top row first."""
    w, h = SIZE
    x = (np.arange(w, dtype=np.float32) + np.float32(0.5)) / np.float32(w)
    y = (np.float32(h) - np.arange(h, dtype=np.float32) - np.float32(0.5)) / np.float32(h)
    return np.broadcast_to(x[None, :], (h, w)), np.broadcast_to(y[:, None], (h, w))


@wg.function
def ripple(p: wg.vec2) -> wg.float:
    inner = (p.x * 3.0 + p.y).named("ripple_inner")
    return wg.sin(inner)


@wg.graph
def layered() -> wg.vec4:
    uv = wg.screen_uv()
    height = (uv.x * 2.0 - uv.y).named("height")
    shifted = (uv + wg.vec2(0.25, -0.5)).named("shifted")
    above = (height > 0.5).named("above")
    rippled = ripple(uv).named("rippled")
    count = wg.to_int(uv.x * 10.0).named("count")
    shade = wg.select(above, wg.vec3(height), wg.vec3(shifted.x, shifted.y, rippled))
    return wg.vec4(shade + wg.vec3(wg.to_float(count) * 0.01), 1.0)


def _expected(label: str) -> np.ndarray:
    """The probe of ``label`` by the encoding table (passes/probe.py), from the closed forms."""
    x, y = _uv()
    one, zero = np.ones_like(x), np.zeros_like(x)
    height = x * np.float32(2.0) - y
    if label == "height":
        return np.stack([height, height, height, one], axis=-1)
    if label == "shifted":
        return np.stack([x + np.float32(0.25), y - np.float32(0.5), zero, one], axis=-1)
    if label == "above":
        b = (height > 0.5).astype(np.float32)
        return np.stack([b, b, b, one], axis=-1)
    if label == "count":
        c = np.trunc(x * np.float32(10.0))
        return np.stack([c, c, c, one], axis=-1)
    if label in ("rippled", "ripple_inner"):
        inner = x * np.float32(3.0) + y
        v = np.sin(inner) if label == "rippled" else inner
        return np.stack([v, v, v, one], axis=-1)
    raise AssertionError(label)


# float32 arithmetic of two or three operations against the same in NumPy float32: a few ulps of
# values below 2 (sin's float32 reference agrees with np.sin to ~1e-7 on |x| < 4)
EXACT = 1e-6


@pytest.mark.parametrize("label", ["height", "shifted", "above", "count", "rippled", "ripple_inner"])
def test_probe_is_the_node_value_on_the_reference(label: str) -> None:
    image = wg.evaluate(layered, None, SIZE, node=label)
    np.testing.assert_allclose(image, _expected(label), rtol=0, atol=EXACT)


def test_probe_by_source_line_is_the_line_result() -> None:
    line = layered_line("height = ")
    image = wg.evaluate(layered, None, SIZE, node=f"test_probe.py:{line}")
    np.testing.assert_allclose(image, _expected("height"), rtol=0, atol=EXACT)


def layered_line(prefix: str) -> int:
    """The line of this file where ``layered`` assigns ``prefix`` (so the test follows edits)."""
    with open(__file__, encoding="utf-8") as source:
        lines = source.read().splitlines()
    start = lines.index("def layered() -> wg.vec4:")
    return next(i + 1 for i in range(start, len(lines)) if lines[i].strip().startswith(prefix))


def test_a_label_cse_merges_away_is_still_found() -> None:
    @wg.graph
    def twins() -> wg.vec4:
        uv = wg.screen_uv()
        first = uv.x * 4.0  # unlabelled: CSE keeps this one and lends it the twin's label
        second = (uv.x * 4.0).named("quad")
        return wg.vec4(first, second, 0.0, 1.0)

    x, _ = _uv()
    image = wg.evaluate(twins, None, SIZE, node="quad")
    np.testing.assert_allclose(image[..., 0], x * np.float32(4.0), rtol=0, atol=EXACT)


def test_unknown_label_lists_the_labels_and_their_lines() -> None:
    with pytest.raises(ProbeError) as error:
        probe(layered, "heigth")
    text = str(error.value)
    assert "no node has the label 'heigth'" in text
    for label in ("height", "shifted", "above", "rippled", "count", "ripple_inner"):
        assert f"{label} (tests/test_probe.py:" in text
    assert f"height (tests/test_probe.py:{layered_line('height = ')})" in text


def test_a_function_parameter_is_refused_naming_the_function() -> None:
    with pytest.raises(ProbeError) as error:
        probe(layered, "p")
    assert "'p' is a parameter of @wg.function 'ripple', not a node" in str(error.value)
    assert "test_probe.py:" in str(error.value)  # where ripple is defined


def test_a_label_on_two_nodes_is_refused_with_both() -> None:
    @wg.graph
    def doubled() -> wg.vec4:
        uv = wg.screen_uv()
        a = (uv.x + 1.0).named("v")
        b = (uv.y + 2.0).named("v")
        return wg.vec4(a, b, 0.0, 1.0)

    with pytest.raises(ProbeError, match="label 'v' names 2 nodes") as error:
        probe(doubled, "v")
    assert str(error.value).count("test_probe.py:") == 2


def test_a_function_called_twice_names_two_copies() -> None:
    @wg.graph
    def twice() -> wg.vec4:
        uv = wg.screen_uv()
        return wg.vec4(ripple(uv), ripple(uv.yx), 0.0, 1.0)

    with pytest.raises(ProbeError, match="label 'ripple_inner' names 2 nodes"):
        probe(twice, "ripple_inner")


def test_a_matrix_and_a_loop_body_are_refused() -> None:
    @wg.graph
    def with_matrix() -> wg.vec4:
        m = wg.mat2(wg.screen_uv(), wg.vec2(0.0, 1.0)).named("m")
        return wg.vec4(m * wg.vec2(1.0, 1.0), 0.0, 1.0)

    with pytest.raises(ProbeError, match="a mat2 has no colour to probe"):
        probe(with_matrix, "m")

    @wg.graph
    def with_loop() -> wg.vec4:
        def step(i: wg.Value, total: wg.Value) -> wg.Value:
            return (total + wg.to_float(i)).named("partial")

        total = wg.loop(4, wg.screen_uv().x, step)
        return wg.vec4(total, 0.0, 0.0, 1.0)

    with pytest.raises(ProbeError, match="inside a loop body"):
        probe(with_loop, "partial")


def test_the_whole_graphs_inputs_serve_any_probe() -> None:
    @wg.graph
    def gained() -> wg.vec4:
        uv = wg.screen_uv()
        base = (uv.x + 1.0).named("base")
        gain = wg.uniform("gain", wg.float, 1.0)
        scaled = (base * gain).named("scaled")
        return wg.vec4(scaled, 0.0, 0.0, 1.0)

    x, _ = _uv()
    base = wg.evaluate(gained, {"gain": 3.0}, SIZE, node="base")  # the probe reads no gain
    np.testing.assert_allclose(base[..., 0], x + np.float32(1.0), rtol=0, atol=EXACT)
    scaled = render(gained, "numpy", {"gain": 3.0}, SIZE, node="scaled")
    np.testing.assert_allclose(scaled[..., 0], (x + np.float32(1.0)) * np.float32(3.0), rtol=0, atol=EXACT)
    with pytest.raises(wg.WatergraphError, match="unknown input"):  # a name the graph lacks is still refused
        wg.evaluate(gained, {"gian": 3.0}, SIZE, node="base")


def test_a_compiled_program_is_refused() -> None:
    with pytest.raises(ProbeError, match="cannot be probed"):
        wg.evaluate(wg.compile_graph(layered), None, SIZE, node="height")


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
@pytest.mark.parametrize("label", ["height", "shifted", "above", "count", "rippled"])
def test_probe_on_gpu_backends_matches_the_reference(backend: str, label: str) -> None:
    reference = render(layered, "numpy", {}, SIZE, node=label)
    image = need(lambda: render(layered, backend, {}, SIZE, node=label), backend)
    # GPU float32 against the reference's float32: one rounding per op either way (1e-5 on values
    # below 2), except sin, which SwiftShader (chromium-webgpu) approximates: 1.9e-4 measured here
    # on 0 < x < 4 (llvmpipe and lavapipe stay within 1e-5), so 5e-4 for the probe through sin
    tolerance = 5e-4 if label == "rippled" else 1e-5
    np.testing.assert_allclose(image, reference, rtol=0, atol=tolerance)
    np.testing.assert_allclose(image, _expected(label), rtol=0, atol=tolerance)


@pytest.mark.parametrize("backend", ["moderngl", "wgpu"])
def test_probe_of_a_vertex_stage_value_in_a_material(backend: str) -> None:
    """A material's per-vertex height probed: it reaches the fragment colour as a varying."""
    from watergraph.harness.render import reference_raster

    from .stage_graphs import ripple

    probed = probe(ripple, "height")
    size = (48, 32)
    raster = reference_raster(probed, backend, None, size)
    image = need(lambda: render(ripple, backend, None, size, node="height"), backend)
    covered = raster.covered & raster.reliable
    assert covered.mean() > 0.5
    height = raster.image[..., 0][covered]
    # 0.1 sin(...) at the vertices, interpolated: inside [-0.1, 0.1] and not one constant
    assert np.abs(height).max() <= 0.1 + 1e-6 and height.std() > 0.01
    assert np.array_equal(raster.image[..., 0], raster.image[..., 2])
    # interpolation on the GPU against the reference rasteriser's: the height changes by up to
    # ~0.02 per pixel here, so float32 barycentrics off by 1e-3 pixel move it 2e-5 (llvmpipe and
    # lavapipe: 1.0e-5 at worst, one pixel of ~1,300); 3e-5 allows that
    np.testing.assert_allclose(image[covered], raster.image[covered], rtol=0, atol=3e-5)


GRAPH_FILE = '''
import watergraph as wg


@wg.graph
def tilted() -> wg.vec4:
    uv = wg.screen_uv()
    slope = (uv.x * 3.0 - uv.y).named("slope")
    gain = wg.uniform("gain", wg.float, 1.0)
    return wg.vec4(wg.saturate(slope) * gain, 0.0, 0.0, 1.0)
'''


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "watergraph", *args], capture_output=True, text=True)


def test_cli_eval_node_writes_the_value(tmp_path: Path) -> None:
    source = tmp_path / "tilted.py"
    source.write_text(GRAPH_FILE)
    x, y = _uv()
    slope = x * np.float32(3.0) - y  # unclamped: 3x - y spans -1..3 here, the colour clamps it
    for selector in ("slope", "tilted.py:8"):
        out = tmp_path / "slope.npy"
        # --set names a uniform of the graph that the probe does not read: accepted, not used
        result = _cli("eval", str(source), "--node", selector, "--out", str(out), "--size", "24x16", "--set", "gain=2")
        assert result.returncode == 0, result.stderr
        image = np.load(out)
        np.testing.assert_allclose(image[..., 0], slope, rtol=0, atol=EXACT)
        np.testing.assert_allclose(image[..., 3], 1.0, rtol=0, atol=0)
    result = _cli("eval", str(source), "--node", "slop", "--out", str(tmp_path / "x.png"))
    assert result.returncode != 0
    assert "no node has the label 'slop'" in result.stderr and "slope (" in result.stderr
    assert "Traceback" not in result.stderr
