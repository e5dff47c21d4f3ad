"""The NumPy reference rasteriser for materials (backends/numpy_raster.py) against closed forms: one
triangle's coverage and interpolated values, perspective-correct interpolation along a receding
plane, the depth test between overlapping triangles, and the pixels it marks unreliable.

Tolerances: interpolated values within 2e-6 of the closed form (float32 varyings and fragment
arithmetic on values of size ~1: a few ulps); the receding plane within 1e-5 relative (the vertex
stage's float32 projection, then the 1/w division)."""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.numpy_raster import DEPTH_EPSILON, EDGE_EPSILON, rasterise_material


@wg.material
def uv_colour():
    """The interpolated uv as red and green."""
    uv = wg.vertex_uv()
    return {"position": wg.vertex_position(), "color": wg.vec4(uv.x, uv.y, 0.0, 1.0)}


@wg.material
def normal_colour():
    """The (per-triangle) normal attribute as colour: which triangle won a pixel."""
    return {"position": wg.vertex_position(), "color": wg.vec4(wg.vertex_normal(), 1.0)}


@wg.material
def depth_colour():
    """A plane seen through the camera, coloured by its interpolated view depth -z / 10."""
    p = wg.vertex_position()
    return {"position": p, "color": wg.vec4(-p.z / 10.0, 0.0, 0.0, 1.0)}


def draw(material, positions, size, others=None, inputs=None, depth_range="gl"):
    program = wg.compile_graph(material)
    count = len(positions)
    attributes = {"vertex_position": np.asarray(positions, np.float32),
                  "vertex_normal": np.zeros((count, 3), np.float32), "vertex_uv": np.zeros((count, 2), np.float32)}
    attributes.update(others or {})
    attributes = {k: v for k, v in attributes.items() if k in program.vertex.builtins or k == "vertex_position"}
    given = {k: v for k, v in (inputs or {}).items() if k in program.builtins}
    return rasterise_material(program, attributes, np.arange(count), given, size, depth_range)


def pixel_centres_ndc(size):
    width, height = size
    cols, rows = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    return cols / width * 2.0 - 1.0, 1.0 - rows / height * 2.0  # top row first


def test_one_triangle_covers_the_pixel_centres_inside_it_and_interpolates_affinely():
    size = (40, 30)
    corners = np.array([[-0.83, -0.71], [0.77, -0.52], [-0.21, 0.88]])
    uvs = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], np.float32)
    raster = draw(uv_colour, np.c_[corners, np.zeros(3)], size, {"vertex_uv": uvs})
    # independent closed form: barycentrics by solving [a b c; 1 1 1] l = [p; 1] at every centre
    x, y = pixel_centres_ndc(size)
    system = np.vstack([corners.T, np.ones(3)])
    weights = np.linalg.solve(system, np.stack([x.ravel(), y.ravel(), np.ones(x.size)])).T
    inside = (weights > 0).all(axis=1).reshape(x.shape)
    assert 0.2 < inside.mean() < 0.6
    assert (raster.covered == inside).all()
    expected = (weights @ uvs).reshape(*x.shape, 2)
    assert np.abs(raster.image[..., :2][inside] - expected[inside]).max() < 2e-6
    assert (raster.image[~inside] == 0.0).all()  # the clear colour
    # no centre lies on these edges: every pixel is reliable except within EDGE_EPSILON of an edge
    distance = np.abs(weights).min(axis=1).reshape(x.shape)
    assert raster.reliable[distance > 0.01].all()


def test_the_top_left_rule_decides_centres_exactly_on_an_edge():
    size = (8, 8)
    # window x = (ndc + 1) * 4: the vertical edge at ndc -0.375 runs through the centres of column 2,
    # the one at 0.375 through those of column 5; the top edge through those of row 0, the bottom
    # edge through those of row 7
    left, right, bottom, top = -0.375, 0.375, -0.875, 0.875
    quad = [[left, bottom, 0.0], [right, bottom, 0.0], [left, top, 0.0],
            [right, bottom, 0.0], [right, top, 0.0], [left, top, 0.0]]
    raster = draw(normal_colour, quad, size)
    columns = raster.covered[1:7].all(axis=0)
    assert columns.tolist() == [False, False, True, True, True, False, False, False]  # left owned, right not
    assert raster.covered[0, 2:5].all() and not raster.covered[7].any()  # top owned, bottom not
    assert raster.covered.sum() == 3 * 7  # and the shared diagonal covers no pixel twice or never
    # both vertical edges are the mesh's border: their centres are within rounding, so unreliable
    assert not raster.reliable[1:7, 2].any() and not raster.reliable[1:7, 5].any()
    assert raster.reliable[1:7, 3:5].all()  # the diagonal is shared: a GPU covers those centres once too


def test_varyings_are_perspective_correct_along_a_receding_plane():
    size = (32, 48)
    fov, aspect, near, far = np.radians(60.0), size[0] / size[1], 0.5, 50.0
    f = 1.0 / np.tan(fov / 2.0)
    projection = np.array([[f / aspect, 0, 0, 0], [0, f, 0, 0],
                           [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)], [0, 0, -1, 0]])
    floor = [[-30.0, -1.0, -1.0], [30.0, -1.0, -1.0], [-30.0, -1.0, -10.0],
             [30.0, -1.0, -1.0], [30.0, -1.0, -10.0], [-30.0, -1.0, -10.0]]
    raster = draw(depth_colour, floor, size, inputs={"projection": projection, "view": np.eye(4),
                                                     "model_matrix": np.eye(4)})
    # the ray through a pixel centre (ndc y) meets y = -1 at view depth z = 1 / (ndc_y tan(fov/2))
    _, ndc_y = pixel_centres_ndc(size)
    with np.errstate(divide="ignore"):
        z = f / ndc_y
    hit = (z <= -1.0) & (z >= -10.0)
    covered = raster.covered & hit
    assert covered.sum() > 200
    expected = -z / 10.0
    found = raster.image[..., 0]
    assert np.abs(found[covered] - expected[covered]).max() < 1e-5
    # screen-affine interpolation would be far off: the test can tell the two apart
    affine = np.interp(ndc_y, [ndc_y[covered].min(), ndc_y[covered].max()], [expected[covered].min(),
                                                                                expected[covered].max()])
    assert np.abs(affine[covered] - expected[covered]).max() > 0.05


@pytest.mark.parametrize("depth_range", ["gl", "zero_one"])
def test_the_nearer_of_two_overlapping_triangles_wins_in_either_order(depth_range):
    size = (24, 16)
    middle = 0.0 if depth_range == "gl" else 0.5  # ndc z of the flat triangle, inside either range
    corners = [[-2.0, -2.0], [4.0, -2.0], [-2.0, 4.0]]
    flat = [[x, y, middle] for x, y in corners]
    tilted = [[x, y, middle + 0.25 * x] for x, y in corners]  # in front of the flat one where x < 0
    red, green = [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]
    x, _ = pixel_centres_ndc(size)
    for order in ((flat, red, tilted, green), (tilted, green, flat, red)):
        positions = np.array(order[0] + order[2])
        normals = np.array([order[1]] * 3 + [order[3]] * 3, np.float32)
        raster = draw(normal_colour, positions, size, {"vertex_normal": normals}, depth_range=depth_range)
        assert raster.covered.all()
        winner_green = raster.image[..., 1] == 1.0
        assert (winner_green == (x < 0)).all()


def test_coplanar_overlapping_triangles_are_left_out_as_a_depth_tie():
    size = (16, 16)
    big = [[-3.0, -3.0, 0.3], [3.0, -3.0, 0.3], [-3.0, 3.0, 0.3], [3.0, 3.0, 0.3]]
    positions = np.array([big[0], big[1], big[2], big[1], big[3], big[2]])
    positions = np.concatenate([positions, positions])
    raster = draw(normal_colour, positions, size)
    assert raster.covered.all() and not raster.reliable.any()
    # and a gap larger than the stated epsilon is a clean win
    shifted = positions.copy()
    shifted[6:, 2] += 4.0 * DEPTH_EPSILON  # window depth moves by 2 DEPTH_EPSILON (gl halves it)
    x, y = pixel_centres_ndc(size)
    # but for the centres on the diagonal, an edge the two copies share four times (not a continued one)
    off_diagonal = np.abs(x + y) > 0.01
    assert draw(normal_colour, shifted, size).reliable[off_diagonal].all()


def test_a_triangle_crossing_the_near_plane_is_clipped_there():
    size = (16, 16)
    # vertex z from -3 to 1 in ndc at w = 1: the part with z < -1 is cut off by the near plane
    positions = [[-3.0, -3.0, -3.0], [3.0, -3.0, 1.0], [-3.0, 3.0, -3.0],
                 [3.0, -3.0, 1.0], [3.0, 3.0, 1.0], [-3.0, 3.0, -3.0]]
    raster = draw(normal_colour, positions, size)
    x, _ = pixel_centres_ndc(size)
    ndc_z = -3.0 + (x + 3.0) / 6.0 * 4.0
    assert (raster.covered == (ndc_z >= -1.0)).all()
    assert EDGE_EPSILON < 0.1  # the clip edge is an open edge: within rounding, left out
