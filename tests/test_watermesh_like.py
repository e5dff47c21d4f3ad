"""The WaterMesh-equivalent fixture graph (tests/watermesh_like.py): its structure, and its shading
against WaterMesh's formulas evaluated independently with NumPy.

``bench/watermesh_compare.py`` compares it with three.js's WaterMesh itself in Chromium (the two
images agree there); this test needs no browser.
"""

from __future__ import annotations

import numpy as np

import watergraph as wg
from watergraph.backends.numpy_reference import evaluate_program
from watergraph.backends.registry import TARGETS, emit_all
from watergraph.harness.fixtures import render_scene, scene_inputs
from watergraph.program import expr_nodes, walk_exprs

from .watermesh_like import F0, WATER_GREY, watermesh_like


def _texture_reads(program: wg.Program) -> dict[str, int]:
    reads: dict[str, int] = {}
    for root in [*walk_exprs(program.fragment.body), program.fragment.result]:
        for node in expr_nodes(root):
            if node.op == "sample":
                name = node.args[0].attrs[0]
                reads[name] = reads.get(name, 0) + 1
    return reads


def test_four_normal_map_taps_one_reflection_read_and_no_functions():
    program = wg.compile_graph(watermesh_like)
    assert _texture_reads(program) == {"water_normals": 4, "reflection": 1}
    assert program.functions == []
    assert set(emit_all(program)) == set(TARGETS)


def test_with_a_flat_normal_map_the_shading_is_watermesh_s_formula():
    """A flat map (every texel 0.5, 0.5, 1) makes the normal exactly +y and the distortion irrelevant
    (the mirror image is one colour), so each pixel follows from WaterMesh's formulas alone.

    Tolerance 2e-5: float32 evaluation against float64 here; the largest term, pow(x, 100), scales
    x's relative rounding (~6e-8) by 100.
    """
    size = (16, 12)
    program = wg.compile_graph(watermesh_like)
    inputs = scene_inputs(program, size)
    inputs["water_normals"] = np.broadcast_to(np.float32([0.5, 0.5, 1.0, 1.0]), (4, 4, 4)).copy()
    mirror_colour = np.array([0.3, 0.5, 0.7])
    inputs["reflection"] = np.broadcast_to(np.float32([*mirror_colour, 1.0]), (4, 4, 4)).copy()
    sun = np.array([0.0, 0.25, -1.0]) / np.linalg.norm([0.0, 0.25, -1.0])  # low, ahead: a highlight in view
    inputs["sun_direction"] = sun.astype(np.float32)
    image = evaluate_program(program, inputs, size)

    scene = render_scene(*size)  # the world point from the fixture's view-space point and camera, in float64
    view = scene.view_position.astype(np.float64)
    inverse_view = np.linalg.inv(scene.camera.view_matrix())
    world = (np.concatenate([view, np.ones((*view.shape[:2], 1))], axis=-1) @ inverse_view.T)[..., :3]
    to_eye = np.array(scene.camera.position) - world
    eye = to_eye / np.linalg.norm(to_eye, axis=-1, keepdims=True)
    normal = np.array([0.0, 1.0, 0.0])
    sun_colour, water_colour = np.ones(3), np.full(3, WATER_GREY)
    mirrored_sun = -sun - 2 * np.dot(normal, -sun) * normal  # reflect(-sun, n)
    mirrored_sun /= np.linalg.norm(mirrored_sun)
    specular = np.maximum(eye @ mirrored_sun, 0.0)[..., None] ** 100 * sun_colour * 2.0
    diffuse = max(np.dot(sun, normal), 0.0) * sun_colour * 0.5
    theta = np.maximum(eye @ normal, 0.0)[..., None]
    reflectance = (1.0 - theta) ** 5 * (1.0 - F0) + F0
    lit = sun_colour * diffuse * 0.3 + theta * water_colour
    expected = lit + (mirror_colour + specular - lit) * reflectance

    water = np.any(view != 0.0, axis=-1)  # the fixture's view position is zero where there is no water
    assert water.mean() > 0.3
    assert np.abs(image[..., :3] - expected)[water].max() < 2e-5
    assert np.all(image[..., 3] == 1.0)
    assert specular[water].max() > 0.01  # the highlight is in the picture, so the test sees it
