"""The ``world_position`` builtin: the interpolated world-space position of the shaded surface.

In a material it is the model transform of the material's own ``position`` (a varying); in a
full-screen graph a per-pixel G-buffer input, the same point as ``view_position`` taken back
through ``inverse_view``. The expected values here are written out from those definitions.
"""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.numpy_stages import evaluate_vertex_stage
from watergraph.backends.registry import TARGETS, emit_all
from watergraph.conformance.metrics import DEFAULT_TOLERANCE, compare, failures
from watergraph.errors import StageError
from watergraph.harness.fixtures import scene_inputs
from watergraph.harness.render import BACKENDS, render

from .conftest import need


def _model_matrix() -> np.ndarray:
    """A rotation about y by 30 degrees, a uniform scale of 2 and a translation: nothing is identity."""
    angle = np.radians(30.0)
    c, s = np.cos(angle), np.sin(angle)
    model = np.eye(4)
    model[:3, :3] = 2.0 * np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    model[:3, 3] = (3.0, -1.5, 7.0)
    return model


@wg.material
def world_tinted_plane():
    """An undisplaced plane coloured by its world position (per fragment: the position is the varying)."""
    return {"position": wg.vertex_position(), "color": wg.per_fragment(wg.fract(wg.world_position()))}


def test_on_the_mesh_plane_world_position_is_the_model_matrix_times_the_vertex():
    program = wg.compile_graph(world_tinted_plane)
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, -2.0], [-3.0, 0.0, 4.0], [10.0, 0.0, 10.0]], np.float32)
    model = _model_matrix()
    out = evaluate_vertex_stage(program, {"vertex_position": points}, {"model_matrix": model})
    expected = (model @ np.c_[points, np.ones(len(points))].T).T[:, :3]
    # float32 evaluation of a 4x4 product with entries up to 20: a few ulps of 20 (ulp 1.9e-6)
    assert np.allclose(out["v_world_position"], expected, atol=1e-5)
    assert set(emit_all(program)) == set(TARGETS)


def test_world_position_and_view_position_share_one_model_transform():
    @wg.material
    def both():
        return {"position": wg.vertex_position(),
                "color": wg.per_fragment(wg.world_position() + wg.view_position())}

    program = wg.compile_graph(both)
    points = np.array([[1.0, 0.0, 2.0], [-4.0, 0.0, 0.5]], np.float32)
    model, view = _model_matrix(), np.eye(4)
    view[:3, 3] = (0.5, -2.0, -9.0)
    out = evaluate_vertex_stage(program, {"vertex_position": points}, {"model_matrix": model, "view": view})
    world = (model @ np.c_[points, np.ones(2)].T).T
    assert np.allclose(out["v_world_position"], world[:, :3], atol=1e-5)
    assert np.allclose(out["v_view_position"], (view @ world.T).T[:, :3], atol=1e-5)
    vertex_ops = [s.value.op for s in program.vertex.body if hasattr(s, "value")]
    assert vertex_ops.count("matmul") <= 3  # model * p once (CSE), view * world, projection * view point


def test_in_a_full_screen_graph_world_position_is_the_view_position_through_the_inverse_view():
    @wg.graph
    def difference() -> wg.Value:
        reconstructed = (wg.inverse_view() @ wg.vec4(wg.view_position(), 1.0)).xyz
        return wg.abs(wg.world_position() - reconstructed) * 1000.0

    program = wg.compile_graph(difference)
    size = (24, 16)
    inputs = scene_inputs(program, size)
    image = wg.evaluate(program, inputs, size)
    # float32: the world points are within ~30 m, so the two paths differ by a few ulps of 30 (ulp 1.9e-6)
    assert image[..., :3].max() < 1000.0 * 2e-5


def test_the_fixture_world_position_lies_on_the_water_plane():
    @wg.graph
    def height() -> wg.Value:
        return wg.vec3(wg.world_position().y, wg.length(wg.view_position()), 0.0)

    program = wg.compile_graph(height)
    size = (24, 16)
    inputs = scene_inputs(program, size)
    water = np.any(inputs["view_position"] != 0.0, axis=-1)  # the fixture's view position is zero off the water
    assert water.mean() > 0.3
    image = wg.evaluate(program, inputs, size)
    assert np.abs(image[..., 0][water]).max() < 2e-5  # the fixture's water is the plane y = 0


def test_every_target_reads_world_position_as_the_surface_input():
    @wg.graph
    def shade() -> wg.Value:
        return wg.fract(wg.world_position())

    files = emit_all(wg.compile_graph(shade))
    assert "wg_world_position_map" in files["glsl"] and "wg_world_position_map" in files["wgsl"]
    assert "worldPosition = positionWorld" in files["tsl"]


def test_a_material_position_cannot_read_world_position():
    @wg.material
    def circular():
        return {"position": wg.vertex_position() + wg.world_position() * 0.0, "color": wg.vec3(1.0)}

    with pytest.raises(StageError, match="world_position"):
        wg.compile_graph(circular)


@wg.graph
def world_bands() -> wg.Value:
    """Smooth bands in world x and z and the height: every channel reads the G-buffer's world point."""
    return 0.5 + 0.5 * wg.sin(wg.world_position() * wg.vec3(0.7, 3.0, 0.9))


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
def test_every_backend_reads_the_world_position_g_buffer_like_the_reference(backend):
    size = (32, 24)
    expected = render(world_bands, "numpy", size=size)
    image = need(lambda: render(world_bands, backend, size=size), backend)
    assert failures(compare(expected, image), DEFAULT_TOLERANCE) == []
    assert expected[..., :3].std() > 0.05  # the bands vary over the picture, so a missing read would show
