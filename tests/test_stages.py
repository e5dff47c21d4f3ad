"""Materials and the stage-placement rule (watergraph/passes/stages.py), its errors, the two-stage emitters."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.numpy_stages import evaluate_vertex_stage
from watergraph.backends.registry import material_files
from watergraph.backends.validate import validate_files
from watergraph.emit import compile_to_files
from watergraph.errors import GraphTypeError, StageError
from watergraph.program import expr_nodes, walk_exprs

from .conftest import ROOT, need
from .stage_graphs import STAGE_MATERIALS, ripple

SNAPSHOTS = ROOT / "tests" / "snapshots" / "materials"


def _ops(stmts, results):
    return [n.op for root in [*walk_exprs(stmts), *results] for n in expr_nodes(root)]


def test_a_per_vertex_value_read_per_fragment_becomes_one_varying():
    program = wg.compile_graph(ripple)
    assert program.vertex is not None
    varyings = {v.name: v for v in program.vertex.varyings}
    # vec3(height * 2.0) is per vertex (all its inputs allow it), so it is interpolated whole
    assert sorted(varyings) == ["v_interpolated", "v_view_normal"]
    assert varyings["v_interpolated"].value.op == "splat"
    fragment = _ops(program.fragment.body, [program.fragment.result])
    # the uniform tint is read per fragment directly, never interpolated
    assert "uniform" in fragment and fragment.count("varying") == 2
    # the mesh attribute stays in the vertex stage
    vertex = _ops(program.vertex.body, program.vertex.roots())
    assert "cos" in vertex and "call" in vertex and "cos" not in fragment and "call" not in fragment


def test_per_fragment_computes_the_operation_per_fragment_and_interpolates_its_operand():
    @wg.material
    def pinned():
        n = wg.vertex_normal()
        return {"position": wg.vertex_position(), "color": wg.per_fragment(wg.normalize(n))}

    program = wg.compile_graph(pinned)
    assert [v.value.op for v in program.vertex.varyings] == ["builtin"]  # n itself
    assert "normalize" in _ops(program.fragment.body, [program.fragment.result])


def test_per_vertex_moves_even_a_uniform_value_into_the_vertex_stage():
    @wg.material
    def moved():
        gain = wg.uniform("gain", wg.float, 2.0)
        return {"position": wg.vertex_position(), "color": wg.vec3(wg.per_vertex(wg.sqrt(gain)))}

    def unpinned():
        gain = wg.uniform("gain", wg.float, 2.0)
        return {"position": wg.vertex_position(), "color": wg.vec3(wg.sqrt(gain))}

    # everything computed from a per-vertex value is per vertex too: here the whole colour (Gouraud)
    program = wg.compile_graph(moved)
    assert [v.value.op for v in program.vertex.varyings] == ["construct"]
    assert program.fragment.result.op == "varying" and "sqrt" in _ops(program.vertex.body, program.vertex.roots())
    assert wg.compile_graph(wg.material(unpinned)).vertex.varyings == []


def test_a_loop_body_value_follows_its_loops_stage():
    @wg.material
    def looped():
        p = wg.vertex_position()
        scene = wg.texture("scene")
        total = wg.loop(3, wg.constant(0.0), lambda i, s: s + scene.sample(wg.vec2(0.5)).r * p.x, name="acc")
        return {"position": p, "color": wg.vec3(total)}

    program = wg.compile_graph(looped)
    # p.x is per vertex (a varying); the product with the loop state happens per fragment, in the loop
    assert [v.value.op for v in program.vertex.varyings] == ["swizzle"]
    from watergraph.program import Let, LoopStmt

    assert all(isinstance(s, Let) for s in program.vertex.body)
    assert any(isinstance(s, LoopStmt) for s in program.fragment.body)


def test_view_position_in_a_material_is_the_displaced_position_in_view_space():
    program = wg.compile_graph(ripple)
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, -2.0], [-3.0, 0.0, 4.0]], np.float32)
    view = np.eye(4)
    view[2, 3] = -5.0
    out = evaluate_vertex_stage(program, {"vertex_position": points, "vertex_normal": np.tile([0, 1, 0], (3, 1))},
                                {"view": view, "time": 0.5})
    height = 0.1 * np.sin(2.0 * points[:, 0] + 0.5)  # the ripple's formula, written out
    assert np.allclose(out["position"][:, 1], height, atol=1e-6)
    assert np.allclose(out["v_interpolated"], np.repeat(2.0 * height[:, None], 3, axis=1), atol=1e-6)
    slope = 0.2 * np.cos(2.0 * points[:, 0] + 0.5)
    normal = np.c_[-slope, np.ones(3), np.zeros(3)] / np.sqrt(slope[:, None] ** 2 + 1.0)
    assert np.allclose(out["normal"], normal, atol=1e-6) and np.allclose(out["v_view_normal"], normal, atol=1e-6)
    expected_clip = np.eye(4) @ view @ np.c_[out["position"], np.ones(3)].T
    assert np.allclose(out["clip"], expected_clip.T, atol=1e-5)


# --- errors -----------------------------------------------------------------------------------------


def test_a_position_that_needs_a_fragment_only_input_is_an_error_naming_the_input():
    def body():
        p = wg.vertex_position()
        return {"position": p + wg.vec3(wg.screen_uv().x), "color": wg.vec3(1.0)}

    with pytest.raises(StageError) as error:
        wg.compile_graph(wg.material(body))
    text = str(error.value)
    assert "position needs a fragment-only input" in text and "screen_uv" in text
    assert "tests/test_stages.py:" in text


def test_a_vertex_value_that_samples_a_texture_is_an_error():
    def body():
        p = wg.vertex_position()
        height = wg.texture("heights").sample(p.xz).r
        return {"position": wg.vec3(p.x, height, p.z), "color": wg.vec3(1.0)}

    with pytest.raises(StageError, match=r"(?s)fragment-only input.*texture 'heights' .sample."):
        wg.compile_graph(wg.material(body))


def test_per_vertex_on_a_fragment_value_is_an_error_at_the_pin():
    def body():
        return {"position": wg.vertex_position(), "color": wg.vec3(wg.per_vertex(wg.screen_uv().x))}

    with pytest.raises(StageError, match=r"per_vertex on a value that needs a fragment-only input.*test_stages.py:\d+"):
        wg.compile_graph(wg.material(body))


def test_a_material_without_color_or_with_a_wrong_position_type_is_an_error():
    with pytest.raises(wg.WatergraphError, match="missing color"):
        wg.material(lambda: {"position": wg.vertex_position()})
    with pytest.raises(GraphTypeError, match=r"position has the wrong type.*\n.*expected: vec3.*\n.*found:    vec2"):
        wg.material(lambda: {"position": wg.vertex_uv(), "color": wg.vec3(1.0)})
    with pytest.raises(wg.WatergraphError, match="unknown 'colour'"):
        wg.material(lambda: {"position": wg.vertex_position(), "color": 1.0, "colour": 1.0})


def test_a_per_vertex_int_read_per_fragment_is_computed_again_from_its_interpolated_operands():
    def body():
        index = wg.to_int(wg.vertex_position().x)
        per_pixel = index * wg.to_int(wg.screen_uv().x * 4.0)
        return {"position": wg.vertex_position(), "color": wg.vec3(wg.to_float(per_pixel))}

    program = wg.compile_graph(wg.material(body))
    assert [v.type.name for v in program.vertex.varyings] == ["float"]  # the position's x, not the int
    assert "to_int" in _ops(program.fragment.body, [program.fragment.result])  # the conversion runs per fragment


def test_a_per_vertex_loop_result_of_another_type_read_per_fragment_is_an_error():
    def body():
        count, = wg.loop(3, (wg.to_int(wg.vertex_position().x),), lambda i, n: (n + i,))
        return {"position": wg.vertex_position(), "color": wg.vec3(wg.to_float(count * wg.to_int(wg.screen_uv().x)))}

    with pytest.raises(StageError, match=r"per-vertex int value is read per fragment(.|\n)*from a loop"):
        wg.compile_graph(wg.material(body))


def test_a_per_vertex_comparison_splits_the_surface_where_the_interpolated_position_crosses(gl_context,
                                                                                           wgpu_device):
    """``vertex_position().x < 0`` read by the colour is compared per fragment: the camera looks down
    the plane's x = 0 line, so the left half of the covered image is red and the right half is not,
    up to the pixel column the line falls in."""
    from watergraph.harness.mesh import mesh_inputs, plane_mesh, render_material_moderngl, render_material_wgpu

    def body():
        left = wg.vertex_position().x < 0.0
        return {"position": wg.vertex_position(),
                "color": wg.select(left, wg.vec4(1.0, 0.0, 0.0, 1.0), wg.vec4(0.0, 0.0, 1.0, 1.0))}

    program = wg.compile_graph(wg.material(body))
    size = (64, 48)
    mesh = plane_mesh(7, 16.0)  # x = 0 lies half-way inside the middle quads: no vertex on it
    for render, convention in ((render_material_moderngl, "gl"), (render_material_wgpu, "zero_one")):
        image = need(lambda r=render, c=convention: r(program, mesh_inputs(size, c), size, mesh), convention)
        covered = image[..., 3] > 0.5
        red = image[..., 0] > 0.5
        middle = size[0] // 2
        assert covered[:, : middle - 1].any() and covered[:, middle + 1:].any()
        assert red[:, : middle - 1][covered[:, : middle - 1]].all()
        assert not red[:, middle + 1:][covered[:, middle + 1:]].any()


def test_a_full_screen_graph_cannot_read_a_vertex_attribute():
    with pytest.raises(StageError, match="vertex-only input vertex_uv"):
        wg.compile_graph(wg.trace_graph(lambda: wg.vec3(wg.vertex_uv(), 0.0), name="flat"))


def test_per_fragment_in_a_full_screen_graph_changes_nothing():
    from watergraph.backends.registry import emit_all

    def build(pin):
        return wg.compile_graph(wg.trace_graph(lambda: wg.vec3(pin(wg.sqrt(wg.screen_uv().x))), name="g"))

    plain, pinned = build(lambda value: value), build(wg.per_fragment)

    assert emit_all(plain) == emit_all(pinned)


# --- emitters ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("material", STAGE_MATERIALS, ids=lambda m: m.name)
def test_material_files_match_the_snapshots(material, request):
    files = material_files(wg.compile_graph(material))
    update = request.config.getoption("--update-snapshots") or os.environ.get("WATERGRAPH_UPDATE_SNAPSHOTS") == "1"
    assert sorted(files) == [".es.frag", ".es.vert", ".frag", ".tsl.js", ".vert", ".wgsl"]
    for suffix, text in files.items():
        path = SNAPSHOTS / f"{material.name}{suffix}"
        if update:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        assert path.exists(), f"no snapshot {path}; run pytest --update-snapshots and review the diff"
        assert path.read_text() == text, f"{path} differs: run pytest --update-snapshots and review git diff"


def test_material_files_pass_the_real_compilers(tmp_path, gl_context, wgpu_device):
    paths = []
    for material in STAGE_MATERIALS:
        paths += compile_to_files(material, "all", str(tmp_path))
    results = need(lambda: validate_files(paths), "the shader validators")
    assert [f"{r.validator} {Path(r.path).name}: {r.message}" for r in results if not r.ok] == []
    # glslang on all four GLSL files, the .frag linked with its .vert in moderngl, naga, Node + three
    assert len(results) == 7 * len(STAGE_MATERIALS)


def test_the_wgsl_module_has_both_entry_points_and_one_interface_struct():
    text = material_files(wg.compile_graph(ripple), ["wgsl"])[".wgsl"]
    assert text.count("@vertex") == 1 and text.count("@fragment") == 1
    assert "fn wg_fragment(wg_in: wg_Interface)" in text and "-> wg_Interface" in text


def test_the_tsl_factory_returns_stage_nodes_with_three_defaults():
    text = material_files(wg.compile_graph(ripple), ["tsl"])[".tsl.js"]
    assert "return { positionNode, normalNode, colorNode, uniforms: wgStrictUniforms( uniforms, 'createRipple' ) };" \
        in text
    for default in ("vertexPosition = positionGeometry", "modelMatrix = modelWorldMatrix", "varying( "):
        assert default in text


def test_the_readme_material_example_runs_as_written(tmp_path):
    import re

    text = (ROOT / "README.md").read_text()
    (code,) = [block for block in re.findall(r"```python\n(.*?)```", text, re.S) if "def sea():" in block]
    namespace: dict = {}
    exec(compile(code, str(tmp_path / "readme_material.py"), "exec"), namespace)  # the project's own README
    program = namespace["program"]
    # the normal is interpolated (named after the function that made it) and normalised per fragment
    assert [v.name for v in program.vertex.varyings] == ["v_gerstner_normal"]
    assert namespace["heights"].shape == (4,) and namespace["heights"].dtype == np.float32


def test_a_per_vertex_int_from_a_call_is_recomputed_unless_the_function_reads_an_attribute():
    @wg.function
    def quantised(x: wg.float) -> wg.int:
        return wg.to_int(x * 4.0)

    @wg.function
    def quantised_height() -> wg.int:
        return wg.to_int(wg.vertex_position().y * 4.0)

    def body(function):
        level = function(wg.vertex_position().x) if function is quantised else function()
        return {"position": wg.vertex_position(),
                "color": wg.vec3(wg.to_float(level * wg.to_int(wg.screen_uv().x * 2.0)))}

    program = wg.compile_graph(wg.material(lambda: body(quantised)))
    assert [v.type.name for v in program.vertex.varyings] == ["float"]
    assert "call" in _ops(program.fragment.body, [program.fragment.result])
    with pytest.raises(StageError, match=r"per-vertex int value is read per fragment(.|\n)*from a call"):
        wg.compile_graph(wg.material(lambda: body(quantised_height)))


@wg.function(name="u")
def function_named_u(x: wg.float) -> wg.float:
    return x * 0.5


@wg.material
def material_texture_named_u():
    """A texture called ``u`` (the name of WGSL's uniform struct) gets the variable ``u_2``; a function
    labelled ``u`` was named ``u_2`` too, because the material namer did not reserve the texture
    variables the full-screen namer reserves."""
    p = wg.vertex_position()
    uv = wg.per_fragment(p.xz)
    return {"position": p, "color": wg.texture("u").sample(uv) * function_named_u(uv.x)}


def test_a_material_names_no_function_like_a_wgsl_texture_variable(tmp_path, wgpu_device):
    from watergraph.backends.wgsl import texture_identifiers

    program = wg.compile_graph(material_texture_named_u)
    assert {f.name for f in program.functions}.isdisjoint(texture_identifiers(program)["u"])
    paths = compile_to_files(material_texture_named_u, "wgsl", str(tmp_path))
    results = need(lambda: validate_files(paths), "naga")
    assert [f"{r.validator}: {r.message}" for r in results if not r.ok] == []
