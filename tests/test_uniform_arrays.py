"""Uniform arrays: ``wg.uniform(name, wg.array(T, N), ...)`` read by ``array[i]``, i clamped on every target."""

from __future__ import annotations

import json

import numpy as np
import pytest

import watergraph as wg
from watergraph.errors import FunctionError, GraphTypeError, InputError, LoopError, WatergraphError
from watergraph.harness.gpu import pack_uniforms
from watergraph.harness.render import BACKENDS, render
from watergraph.serialize import dumps, loads

from .conftest import ROOT, need
from .op_graphs import family_array

SIZE = (40, 24)
POINTS = np.array([[0.9, 0.1, 0.2, 0.3], [0.2, 0.8, 0.1, 0.4], [0.4, 0.3, 0.7, 0.2], [0.1, 0.6, 0.3, 0.9],
                   [0.7, 0.5, 0.9, 0.1]])
INPUTS = {"points": POINTS, "weights": np.array([0.2, 0.5, 0.3]), "shifts": np.array([[0.0, 0.1], [-0.05, 0.0]]),
          "tints": np.array([[0.05, 0.1, 0.0], [0.1, 0.0, 0.1]])}


def _expected_family_array(inputs: dict[str, np.ndarray], size: tuple[int, int]) -> np.ndarray:
    """family_array written out in NumPy (float64) from its definition, the clamp done by hand."""
    width, height = size
    x = (np.arange(width) + 0.5) / width
    y = (height - np.arange(height) - 0.5) / height  # top row first
    uv_x, uv_y = np.meshgrid(x, y)
    points, weights = inputs["points"], inputs["weights"]
    index = np.trunc(uv_x * 7.0).astype(int) - 1
    picked = points[np.clip(index, 0, 4)]
    total = sum(points[min(i, 4)] * weights[min(i, 2)] for i in range(7))
    tints, shifts = inputs["tints"], inputs["shifts"]
    tint = np.concatenate([tints[1] + tints[0] * uv_y[..., None], np.zeros((height, width, 1))], axis=-1)
    shift = np.concatenate([shifts[0] * uv_y[..., None] + shifts[1], np.zeros((height, width, 2))], axis=-1)
    return picked * 0.5 + total * 0.2 + tint + shift


def test_reference_matches_an_independent_evaluation_with_clamped_indices():
    image = wg.evaluate(family_array, INPUTS, SIZE)
    expected = _expected_family_array(INPUTS, SIZE)
    assert np.abs(image - expected).max() < 1e-6  # float32 rounding of a dozen operations on values <= 2
    # both ends of the per-pixel index (-1 and 5) really are clamped: first and last columns read 0 and 4
    assert np.allclose(image[0, 0] - expected[0, 0], 0, atol=1e-6)
    assert np.trunc((SIZE[0] - 0.5) / SIZE[0] * 7.0) - 1 == 5 and np.trunc(0.5 / SIZE[0] * 7.0) - 1 == -1


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
def test_arrays_given_as_inputs_render_on_every_backend(backend):
    reference = render(family_array, "numpy", INPUTS, SIZE)
    image = need(lambda: render(family_array, backend, INPUTS, SIZE), backend)
    # Every value is a sum of a few float32 products of inputs in [0, 1]: a GPU's float32 result lies
    # within a few ulps (2e-7 each) of the reference; 1e-5 leaves room for fused multiply-adds.
    assert np.abs(image - reference).max() < 1e-5


def test_json_round_trip_keeps_the_array_type_and_the_image():
    text = dumps(family_array)
    records = json.loads(text)["nodes"]
    assert {"vec4[5]", "float[3]", "vec2[2]", "vec3[2]"} <= {r["type"] for r in records}
    loaded = loads(text)
    assert dumps(loaded) == text
    assert np.array_equal(wg.evaluate(loaded, INPUTS, SIZE), wg.evaluate(family_array, INPUTS, SIZE))


def _edited(change) -> str:
    data = json.loads(dumps(family_array))
    change(data["nodes"])
    return json.dumps(data)


def test_json_with_a_bad_array_is_refused_clearly():
    def zero_length(nodes):
        next(n for n in nodes if n["type"] == "vec4[5]")["type"] = "vec4[0]"

    with pytest.raises(WatergraphError, match="unknown type"):
        loads(_edited(zero_length))

    def short_default(nodes):
        node = next(n for n in nodes if n["type"] == "vec4[5]")
        node["attrs"][1] = node["attrs"][1][:-1]

    with pytest.raises(WatergraphError, match="wrong number of components"):
        loads(_edited(short_default))

    def array_constant(nodes):
        nodes.append({"id": len(nodes), "op": "const", "type": "float[2]", "args": [], "attrs": [[0.0, 1.0]]})

    with pytest.raises(WatergraphError, match="constant of a non-value type"):
        loads(_edited(array_constant))


def test_wrong_shaped_inputs_are_clear_errors():
    for bad, found in ((POINTS[:4], "(4, 4)"), (POINTS.reshape(-1), "(20,)"), (0.5, "float")):
        with pytest.raises(InputError) as caught:
            render(family_array, "numpy", {**INPUTS, "points": bad}, SIZE)
        text = str(caught.value)
        assert "uniform 'points' (vec4[5]) has the wrong shape" in text and "(5, 4)" in text and found in text
    with pytest.raises(InputError, match="non-finite"):
        render(family_array, "numpy", {**INPUTS, "weights": [0.1, np.nan, 0.2]}, SIZE)
    with pytest.raises(InputError, match="wrong shape"):  # wg.evaluate checks too
        wg.evaluate(family_array, {"weights": np.zeros((3, 1, 1))}, SIZE)


def test_tracing_errors_name_the_rule():
    with pytest.raises(GraphTypeError, match="index out of range"):
        wg.trace_graph(lambda: wg.vec4(wg.uniform("a", wg.array(wg.float, 4))[4]))
    with pytest.raises(GraphTypeError, match="indexed by an int"):
        wg.trace_graph(lambda: wg.vec4(wg.uniform("a", wg.array(wg.float, 4))[1.0]))
    with pytest.raises(GraphTypeError, match="unsupported uniform array type"):
        wg.array(wg.mat4, 4)
    with pytest.raises(GraphTypeError, match="unsupported uniform array type"):
        wg.array(wg.vec4, 129)
    with pytest.raises(GraphTypeError, match="type mismatch in add"):
        wg.trace_graph(lambda: wg.vec4(wg.uniform("a", wg.array(wg.float, 4)) + 1.0))
    with pytest.raises(GraphTypeError, match="no component"):
        wg.trace_graph(lambda: wg.vec4(wg.uniform("a", wg.array(wg.vec4, 4)).x))
    with pytest.raises(InputError, match="default of the wrong shape"):
        wg.uniform("a", wg.array(wg.vec2, 3), [1.0, 2.0])
    with pytest.raises(LoopError, match="cannot be loop state"):
        wg.trace_graph(lambda: wg.vec4(wg.loop(2, wg.uniform("a", wg.array(wg.float, 2)), lambda i, a: a)[0]))

    @wg.function
    def takes_array(path: wg.array(wg.vec4, 4)) -> wg.float:  # type: ignore[valid-type]
        return path[0].x

    with pytest.raises(FunctionError, match="reads a uniform array directly"):
        takes_array.traced()


def test_python_iteration_unrolls_and_len_is_the_length():
    def graph() -> wg.Value:
        weights = wg.uniform("weights", wg.array(wg.float, 3), [0.25, 0.5, 0.125])
        return wg.vec4(sum(weights, wg.constant(0.0)) + len(weights))

    image = wg.evaluate(wg.trace_graph(graph), {}, (2, 2))
    assert np.allclose(image, 3.875)


def test_wgsl_layout_gives_every_element_a_16_byte_slot():
    program = wg.compile_graph(family_array)
    data = np.frombuffer(pack_uniforms(program, INPUTS, SIZE), dtype=np.float32)
    from backends.wgsl import uniform_layout

    offsets = {f.name: f.offset // 4 for f in uniform_layout(program)[0]}
    assert np.array_equal(data[offsets["points"]:offsets["points"] + 20].reshape(5, 4), POINTS.astype(np.float32))
    weights = data[offsets["weights"]:offsets["weights"] + 12].reshape(3, 4)
    assert np.array_equal(weights[:, 0], INPUTS["weights"].astype(np.float32)) and not weights[:, 1:].any()
    tints = data[offsets["tints"]:offsets["tints"] + 8].reshape(2, 4)
    assert np.array_equal(tints[:, :3], INPUTS["tints"].astype(np.float32))


def test_targets_declare_and_clamp_the_same_way():
    from backends.registry import emit_all

    texts = emit_all(wg.compile_graph(family_array))
    glsl, wgsl, tsl = texts["glsl"], texts["wgsl"], texts["tsl"]
    assert "uniform vec4[5] points;" in glsl and "points[clamp(" in glsl and ", 0, 4)]" in glsl
    assert "points: array<vec4f, 5>," in wgsl and "u.weights[clamp(i, 0, 2)].x" in wgsl
    assert "uniformArray( [ new Vector4(" in tsl
    assert "wgElementFloat( weights, wgClampInt( i, int( 0 ), int( 2 ) ) )" in tsl
    assert "array.element( index )" in tsl  # the one typed read per element type (tsc --checkJs)
    from backends.tsl_types import emit_tsl_types

    assert "points: UniformArrayNode<'vec4'>;" in emit_tsl_types(wg.compile_graph(family_array))


def test_cli_eval_takes_an_array_element_after_element(tmp_path, capsys):
    from PIL import Image

    from watergraph.cli import main

    source = tmp_path / "arrays.py"
    source.write_text("import watergraph as wg\n\n\n@wg.graph\ndef arrays():\n"
                      "    w = wg.uniform('w', wg.array(wg.vec2, 2), [[0.25, 0.5], [0.75, 1.0]])\n"
                      "    return wg.vec4(w[0], w[1])\n")
    out = tmp_path / "a.png"
    assert main(["eval", str(source), "--out", str(out), "--size", "2x2", "--set", "w=0.2,0.4,0.6,0.8"]) == 0
    pixel = np.asarray(Image.open(out))[0, 0]
    assert np.array_equal(pixel, np.round(np.array([0.2, 0.4, 0.6, 0.8]) * 255))  # PNG: 8-bit, rounded
    assert main(["eval", str(source), "--out", str(out), "--size", "2x2", "--set", "w=0.2,0.4,0.6"]) != 0
    assert "uniform 'w' (vec2[2]) has the wrong shape" in capsys.readouterr().err


ARRAY_CONSUMER = """
import { Vector4 } from 'three/webgpu';
import { createFamilyArray } from './family_array.tsl.js';
const made = createFamilyArray();
( made.uniforms.points.array[ 0 ] as Vector4 ).set( 1, 2, 3, 4 );
made.uniforms.weights.array[ 1 ] = 0.5;
const element = made.uniforms.points.element( 2 );
// @ts-expect-error an element is read at a node or a number index
made.uniforms.points.element( 'two' );
// @ts-expect-error an array node is not a plain uniform: it has no .value of a vector
const v: Vector4 = made.uniforms.points.value;
export { element, v };
"""


def test_a_typescript_consumer_sees_a_typed_uniform_array(tmp_path):
    # If the declaration decayed to `any` (a UniformArrayNode without its type argument does, in a
    # declaration file that skipLibCheck skips), both expected errors would vanish and tsc would fail.
    import subprocess

    from watergraph.emit import compile_to_files

    from .test_typescript import TSCONFIG, tsc_available

    tsc = need(tsc_available, "TypeScript (npm ci)")
    compile_to_files(family_array, "tsl", str(tmp_path))
    (tmp_path / "node_modules").symlink_to(ROOT / "node_modules")
    (tmp_path / "tsconfig.json").write_text(TSCONFIG)
    (tmp_path / "app.ts").write_text(ARRAY_CONSUMER)
    run = subprocess.run([str(tsc), "-p", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr


def test_the_demo_manifest_gives_the_raw_panel_array_lengths_and_slots():
    from watergraph.webdemo import manifest

    data = manifest(family_array)
    assert data["lengths"] == {"points": 5, "shifts": 2, "tints": 2, "weights": 3}
    fields = {f["name"]: f for f in data["wgsl"]["fields"]}
    assert fields["points"]["type"] == "vec4[5]" and fields["points"]["offset"] % 16 == 0
    assert data["wgsl"]["size"] >= fields["weights"]["offset"] + 16 * 3  # every element in a 16-byte slot
