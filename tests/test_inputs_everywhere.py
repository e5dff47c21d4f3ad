"""User inputs for eval and conformance (issue 26): --texture, --inputs, CONFORMANCE_INPUTS, merged
over the test scene, which stands in for no texture it does not define.

The graph reads the user's ``flow_map`` (red, green, scaled by the uniform ``gain``) and the scene's
``scene_color`` (blue) at ``screen_uv``; rendered at the texture's own size, each pixel centre is a
texel centre, so the output pixel is the texel itself. Expected values are worked out here from the
bytes / floats written to the image files and from the scene's quantised image (an input, not an
output): PNG out is ``rint(v * 255)`` (files.png_bytes), exact, no tolerance needed.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from .conftest import ROOT

SIZE = (8, 4)
GRAPH = '''
import watergraph as wg


@wg.graph
def flowy():
    gain = wg.uniform("gain", wg.float, 1.0)
    flow = wg.texture("flow_map", "color", doc="the user's flow map").sample(wg.screen_uv())
    scene = wg.texture("scene_color", "color").sample(wg.screen_uv())
    return wg.vec3(flow.r * gain, flow.g * gain, scene.b)
'''


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "watergraph", *args], capture_output=True, text=True, cwd=ROOT)


def graph_file(tmp_path: Path, extra: str = "") -> Path:
    path = tmp_path / "flowy.py"
    path.write_text(GRAPH + extra)
    return path


def texels() -> np.ndarray:
    """Distinct 8-bit texels, each a multiple of 4 so that gain 0.5 keeps them whole levels."""
    return (np.random.default_rng(26).integers(0, 64, (SIZE[1], SIZE[0], 3)) * 4).astype(np.uint8)


def scene_blue() -> np.ndarray:
    from watergraph.harness.fixtures import render_scene

    return np.rint(render_scene(*SIZE).scene_color[..., 2] * 255.0).astype(np.uint8)


def read_png(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGBA"))


def expect(image: np.ndarray, levels: np.ndarray) -> None:
    """red / green the flow map's levels (top row first), blue the scene's, alpha 255."""
    np.testing.assert_array_equal(image[..., :2], levels[..., :2])
    np.testing.assert_array_equal(image[..., 2], scene_blue())
    assert (image[..., 3] == 255).all()


def test_without_the_texture_eval_and_conformance_say_how_to_give_it(tmp_path):
    path = graph_file(tmp_path)
    for command in (["eval", str(path), "--out", str(tmp_path / "x.png")],
                    ["conformance", str(path), "--backends", "numpy", "--out", str(tmp_path / "conf")]):
        result = run(*command, "--size", "8x4")
        assert result.returncode == 2, (command, result.stdout, result.stderr)
        assert "texture 'flow_map' was not given to graph 'flowy'" in result.stderr
        assert "--texture flow_map=IMAGE" in result.stderr
        assert "Traceback" not in result.stderr
    assert not (tmp_path / "x.png").exists() and not (tmp_path / "conf" / "report.json").exists()


def test_eval_png_texture_is_read_as_stored_and_merged_with_the_scene(tmp_path):
    image = tmp_path / "flow.png"
    Image.fromarray(texels(), "RGB").save(image)
    out = tmp_path / "out.png"
    result = run("eval", str(graph_file(tmp_path)), "--size", "8x4", "--texture", f"flow_map={image}",
                 "--out", str(out))
    assert result.returncode == 0, result.stderr
    expect(read_png(out), texels())


def npy_values() -> np.ndarray:
    return np.random.default_rng(7).random((SIZE[1], SIZE[0], 4)).astype(np.float32)


def npy_texture(tmp_path: Path) -> tuple[Path, np.ndarray]:
    path = tmp_path / "flow.npy"
    np.save(path, npy_values())
    return path, np.rint(npy_values() * 255.0).astype(np.uint8)


def test_conformance_with_an_npy_texture_passes_and_reports_the_scene_inputs(tmp_path):
    path, levels = npy_texture(tmp_path)
    out = tmp_path / "conf"
    result = run("conformance", str(graph_file(tmp_path)), "--size", "8x4", "--backends", "numpy,moderngl",
                 "--texture", f"flow_map={path}", "--out", str(out))
    assert result.returncode == 0, result.stdout + result.stderr
    report = json.loads((out / "report.json").read_text())
    (graph,) = report["graphs"]
    assert graph["ok"] and [b["status"] for b in graph["backends"]] == ["pass"]
    assert graph["inputs_from_scene"] == ["scene_color"]
    for backend in ("numpy", "moderngl"):
        expect(read_png(out / "flowy" / f"{backend}.png"), levels)
    eval_out = tmp_path / "eval.png"
    result = run("eval", str(graph_file(tmp_path)), "--size", "8x4", "--texture", f"flow_map={path}",
                 "--out", str(eval_out))
    assert result.returncode == 0, result.stderr
    expect(read_png(eval_out), levels)


def test_inputs_npz_gives_a_uniform_and_a_texture(tmp_path):
    archive = tmp_path / "given.npz"
    np.savez(archive, flow_map=texels(), gain=np.float64(0.5))  # uint8: normalised by 1/255
    halved = texels() // 2
    out = tmp_path / "out.png"
    result = run("eval", str(graph_file(tmp_path)), "--size", "8x4", "--inputs", str(archive), "--out", str(out))
    assert result.returncode == 0, result.stderr
    expect(read_png(out), halved)
    conf = tmp_path / "conf"
    result = run("conformance", str(graph_file(tmp_path)), "--size", "8x4", "--backends", "numpy,moderngl",
                 "--inputs", str(archive), "--out", str(conf))
    assert result.returncode == 0, result.stdout + result.stderr
    expect(read_png(conf / "flowy" / "moderngl.png"), halved)


def test_conformance_inputs_in_the_module(tmp_path):
    Image.fromarray(texels(), "RGB").save(tmp_path / "flow.png")
    path = graph_file(tmp_path, '\nCONFORMANCE_INPUTS = {"flow_map": "flow.png", "gain": 0.5}\n')
    out = tmp_path / "conf"
    result = run("conformance", str(path), "--size", "8x4", "--backends", "numpy,moderngl", "--out", str(out))
    assert result.returncode == 0, result.stdout + result.stderr
    expect(read_png(out / "flowy" / "moderngl.png"), texels() // 2)
    report = json.loads((out / "report.json").read_text())
    assert report["graphs"][0]["inputs_from_scene"] == ["scene_color"]
    # --texture wins over the module's: gain stays the module's 0.5
    npy, _ = npy_texture(tmp_path)
    eval_out = tmp_path / "eval.png"
    result = run("eval", str(path), "--size", "8x4", "--texture", f"flow_map={npy}", "--out", str(eval_out))
    assert result.returncode == 0, result.stderr
    expect(read_png(eval_out), np.rint(npy_values() * np.float32(0.5) * np.float32(255.0)).astype(np.uint8))


def test_run_conformance_lays_a_dict_over_the_scene(tmp_path):
    """The issue's case: inputs={...} replaced the scene (``texture 'reflection' was not given``)."""
    import watergraph as wg
    from watergraph.conformance.run import run_conformance
    from watergraph.harness.fixtures import render_scene

    @wg.graph
    def mirrored():
        flow = wg.texture("flow_map", "color").sample(wg.screen_uv())
        return wg.vec3(flow.r, wg.texture("reflection", "color").sample(wg.screen_uv()).g, 0.0)

    flow = texels()
    report = run_conformance([mirrored], ["numpy"], SIZE, str(tmp_path), show_progress=False,
                             inputs={"flow_map": flow})
    assert report["graphs"][0]["inputs_from_scene"] == ["reflection"]
    image = read_png(tmp_path / "mirrored" / "numpy.png")
    np.testing.assert_array_equal(image[..., 0], flow[..., 0])
    np.testing.assert_array_equal(image[..., 1], np.rint(render_scene(*SIZE).reflection[..., 1] * 255.0))


def test_a_misspelt_texture_and_an_exr_are_clear_errors(tmp_path):
    path = graph_file(tmp_path)
    image = tmp_path / "flow.png"
    Image.fromarray(texels(), "RGB").save(image)
    result = run("eval", str(path), "--size", "8x4", "--texture", f"flowmap={image}", "--out", str(tmp_path / "x.png"))
    assert result.returncode == 2 and "flowmap are read by no graph" in result.stderr
    exr = tmp_path / "flow.exr"
    exr.write_bytes(b"v/1\x01")
    result = run("eval", str(path), "--size", "8x4", "--texture", f"flow_map={exr}", "--out", str(tmp_path / "x.png"))
    assert result.returncode == 2 and "OpenEXR" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize("text", ["flow_map", "=flow.png", "flow_map="])
def test_texture_option_needs_name_and_image(tmp_path, text):
    result = run("eval", str(graph_file(tmp_path)), "--texture", text, "--out", str(tmp_path / "x.png"))
    assert result.returncode == 2 and "expected NAME=IMAGE" in result.stderr


def test_grey_16_bit_and_palette_pngs_read_their_stored_values(tmp_path):
    from watergraph.harness.given_inputs import read_texture_file

    grey = np.arange(12, dtype=np.uint16).reshape(3, 4) * 5000
    Image.fromarray(grey).save(tmp_path / "grey16.png")
    np.testing.assert_array_equal(read_texture_file(str(tmp_path / "grey16.png"), "g"),
                                  grey.astype(np.float32) / np.float32(65535.0))
    indices = np.array([[0, 1], [1, 0]], np.uint8)
    palette = Image.fromarray(indices, "P")
    palette.putpalette([10, 20, 30, 200, 150, 100])
    palette.save(tmp_path / "palette.png")
    colours = np.array([[10, 20, 30], [200, 150, 100]], np.float32)[indices] / np.float32(255.0)
    np.testing.assert_array_equal(read_texture_file(str(tmp_path / "palette.png"), "p"), colours)


def test_a_texture_for_a_graph_of_another_shard_is_no_typo(tmp_path):
    """--texture is checked against every graph the file defines, not the shard's: the graphs are dealt
    in sorted order, so 'aaa_plain' (no texture) is shard 1 of 2 and 'flowy' (reads flow_map) shard 2."""
    path = graph_file(tmp_path, '''

@wg.graph
def aaa_plain():
    return wg.vec3(wg.screen_uv(), 0.0)
''')
    image = tmp_path / "flow.npy"
    np.save(image, texels().astype(np.float32) / 255.0)
    for shard, graph in (("1/2", "aaa_plain"), ("2/2", "flowy")):
        out = tmp_path / f"conf{shard[0]}"
        result = run("conformance", str(path), "--backends", "numpy", "--size", "8x4", "--shard", shard,
                     "--texture", f"flow_map={image}", "--out", str(out))
        assert result.returncode == 0, (shard, result.stdout, result.stderr)
        report = json.loads((out / "report.json").read_text())
        assert [g["graph"] for g in report["graphs"]] == [graph]
