"""The clipmap surface (nodes/clipmap.py, nodes/clipmap_geometry.py, nodes/clipmap_geometry.js).

Expected numbers come from float64 formulas written here (the snapped centres, the lattice, the
square each level shows, the Lipschitz bound of the waves), never from the node's own output.

Tolerances, and why:
* shared edges between levels: **bit-identical** world positions, on the NumPy reference and on each
  GPU backend. Every rest position on a shared edge is a short binary fraction computed by exact
  float32 operations (products of small integers and powers of two, sums of such, clamps), and the
  morph factor there is exactly 1 (fine side) or 0 (coarse side) thanks to half a cell of slack in
  its ramp, so both sides feed the same bits to the same Gerstner code.
* camera moves of delta (m) smaller than a grid step: every vertex of the rendered surface (a vertex
  of a triangle of non-zero area) lies within ``(1 + sum A k) * sqrt(2) * |delta|_inf + 4 ulp`` of
  a vertex of the surface before the move, and the other way round. Why: the morph moves a vertex
  by at most s * |delta morph| <= s * |delta|_inf / ((B/2 - 4 s)) <= |delta|_inf per axis (the ramp
  is B/2 - 4s wide, B >= 10 s), the outermost edge follows the centre (|delta|_inf per axis), the
  snapped lattice points themselves do not move, and where a level's region changes the fully
  morphed finer level coincides with the coarser one; the Gerstner displacement is Lipschitz with
  sum over waves of A k (|d/dw (Q d A cos, A sin, Q d A cos)| <= A k for Q <= 1); 4 ulp of the
  largest coordinate covers float32 rounding of the positions.
* vertex probe against the NumPy vertex stage: every component within 2 ulp (float32) of the row's
  largest coordinate (1.2e-4 m at 1000 m): the positions before the waves are exact, the Gerstner
  offset (nodes.waves.sin_cos_turns, exact phases) is good to about 1e-7 m, and adding it to a
  ~1000 m coordinate rounds once (measured: at most 1 ulp, 6.1e-5 m, on all six backends).
* images against the NumPy rasteriser (top-down, orthographic): every pixel within 1/255. The colour
  is continuous over the surface (no crack, and made of the height and the rest position only), with
  a gradient below 0.4 * sum A k + 0.02 = 0.14 per m; a GPU's sub-pixel snapping (1/256 pixel =
  1 mm here) and float32 interpolation move it by far less than 1/255 (measured: 0.006/255 on
  moderngl and wgpu, 0.2/255 on SwiftShader, which all four browser backends use).
"""

from __future__ import annotations

import base64
import json
import math
import subprocess

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.numpy_stages import evaluate_vertex_stage
from watergraph.harness.mesh import (
    Mesh,
    probe_vertex_moderngl,
    probe_vertex_wgpu,
    render_material_moderngl,
    render_material_wgpu,
    top_down_inputs,
)
from watergraph.nodes.clipmap import clipmap_lattice_xz, clipmap_world_xz
from watergraph.nodes.clipmap_geometry import ClipmapGeometry, clipmap_geometry
from watergraph.nodes.waves import gerstner_constants, gerstner_offset

from .conftest import ROOT, need

LEVELS, HALF_CELLS, SPACING = 4, 12, 0.25
GEOMETRY = clipmap_geometry(LEVELS, HALF_CELLS, SPACING)
CENTRE = (1021.37, -763.91)  # far from the origin: positions in the thousands, exact all the same
TIME = 1.25


def level_spacing(level: int) -> float:
    return SPACING * 2.0 ** level


def snapped(centre: np.ndarray, step: float) -> np.ndarray:
    """The nearest multiple of ``step`` (float64; the centres used here are never half-way)."""
    return np.floor(np.asarray(centre, np.float64) / step + 0.5) * step


def world(centre, geometry: ClipmapGeometry = GEOMETRY) -> np.ndarray:
    """(N, 3) the node's (x, z, morph) on the NumPy reference."""
    v = geometry.vertices
    return wg.sample(clipmap_world_xz, grid_position=v[:, :3], level=v[:, 6:8],
                     centre_xz=np.asarray(centre, np.float32))


def displaced(rest_xz: np.ndarray) -> np.ndarray:
    """(N, 3) the displaced surface: rest position on the plane plus the Gerstner offset."""
    offset = wg.sample(gerstner_offset, rest_xz=rest_xz.astype(np.float32), time=TIME, amplitude_scale=1.0)
    return np.stack([rest_xz[:, 0], np.zeros(len(rest_xz), np.float32), rest_xz[:, 1]], axis=1) + offset


def triangle_areas(xz: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Signed areas in the xz plane, float64; negative = counter-clockwise seen from +y (x cross z = -y)."""
    a, b, c = (xz[indices.reshape(-1, 3)[:, k]].astype(np.float64) for k in range(3))
    return 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))


def rendered(xz: np.ndarray, indices: np.ndarray = GEOMETRY.indices) -> np.ndarray:
    """Mask of the vertices of triangles with an area: the ones the rasteriser can show."""
    triangles = indices.reshape(-1, 3)[triangle_areas(xz, indices) != 0.0]
    mask = np.zeros(len(xz), bool)
    mask[triangles.reshape(-1)] = True
    return mask


# --- the geometry -------------------------------------------------------------------------------------


def test_vertex_count_per_level():
    side = 2 * (HALF_CELLS + 2) + 1  # indices -E..E, E = half_cells + 2
    hole = HALF_CELLS - 1  # the open square |i|, |j| < half_cells / 2
    expected = [side**2] + [side**2 - hole**2] * (LEVELS - 1)
    assert list(np.diff(GEOMETRY.level_starts)) == expected == [841, 720, 720, 720]
    assert len(GEOMETRY.indices) == 3 * (2 * (side - 1) ** 2 + (LEVELS - 1) * 2 * ((side - 1) ** 2 - HALF_CELLS**2))


def test_bad_geometry_parameters_are_one_clear_error():
    for bad in ({"half_cells": 9}, {"half_cells": 8}, {"spacing": 0.3}, {"levels": 0}):
        with pytest.raises(wg.WatergraphError) as error:
            clipmap_geometry(**bad)
        assert "clipmap" in str(error.value) and "expected" in str(error.value)


# --- snapping, morphing, clamping: closed forms on the NumPy reference ---------------------------------


def test_each_vertex_is_snapped_to_a_multiple_of_its_level_spacing():
    v = GEOMETRY.vertices
    levels = GEOMETRY.level_of_vertices()
    spacing = SPACING * 2.0 ** levels
    for centre in (CENTRE, (0.1, -0.3), (-517.88, 2.6)):
        lattice = wg.sample(clipmap_lattice_xz, grid_position=v[:, :3], level=v[:, 6:8],
                            centre_xz=np.asarray(centre, np.float32)).astype(np.float64)
        index = np.rint(v[:, [0, 2]] / v[:, 6:7])
        level_centre = np.stack([snapped(centre, 2 * s) for s in spacing])
        assert np.array_equal(lattice, level_centre + index * spacing[:, None])
        assert np.array_equal(np.mod(lattice, spacing[:, None]), np.zeros_like(lattice))
        assert np.all(np.abs(level_centre - np.asarray(centre)) <= spacing[:, None])
        # where the morph is 0 and the vertex inside its square, the node leaves it on the lattice
        out = world(centre).astype(np.float64)
        outer = HALF_CELLS * level_spacing(LEVELS - 1)
        inside = (levels < LEVELS - 1) | (np.abs(lattice - np.asarray(centre)).max(axis=1) < outer)
        still = (out[:, 2] == 0.0) & inside
        assert still.sum() > len(v) // 4  # not vacuous: about a third of the vertices
        assert np.array_equal(out[still, :2], lattice[still])


@pytest.mark.parametrize("centre", [CENTRE, (0.126, 0.874), (-3.5001, 77.2)])
def test_the_levels_tile_the_square_without_gap_or_overlap(centre):
    out = world(centre)
    areas = triangle_areas(out[:, :2], GEOMETRY.indices)
    assert areas.max() <= 0.0  # every triangle counter-clockwise seen from +y, or collapsed: no fold
    outer = HALF_CELLS * level_spacing(LEVELS - 1)
    assert -areas.sum() == pytest.approx((2 * outer) ** 2, rel=1e-9)  # all of the square, exactly once
    xz = out[:, :2].astype(np.float64)
    assert np.allclose(xz.min(axis=0), np.asarray(centre) - outer, atol=1e-4)
    assert np.allclose(xz.max(axis=0), np.asarray(centre) + outer, atol=1e-4)
    morph = out[:, 2]
    assert morph.min() == 0.0 and morph.max() == 1.0 and ((morph > 0) & (morph < 1)).any()


def shared_edges(centre) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per pair of levels (L, L + 1): the fine vertices on the edge of the square level L shows and,
    for each, the coarse vertex of the coarser level's hole edge at the same rest position."""
    out = world(centre).astype(np.float64)
    levels = GEOMETRY.level_of_vertices()
    index = GEOMETRY.grid_indices()
    pairs = []
    for level in range(LEVELS - 1):
        s = level_spacing(level)
        square_centre = snapped(centre, 4 * s)  # the coarser level's snapped centre
        half = HALF_CELLS * s
        fine = np.flatnonzero((levels == level) & (np.abs(out[:, :2] - square_centre).max(axis=1) == half)
                              & rendered(out[:, :2]))
        coarse = np.flatnonzero((levels == level + 1) & (np.abs(index).max(axis=1) == HALF_CELLS // 2))
        assert len(coarse) == 4 * HALF_CELLS  # the hole's edge: 2 half_cells / 2 coarse cells per side
        by_position = {tuple(out[k, :2]): k for k in coarse}
        assert set(by_position) == {tuple(out[k, :2]) for k in fine}, level  # same vertices on both sides
        assert np.all(out[fine, 2] == 1.0) and np.all(out[coarse, 2] == 0.0)
        pairs.append((fine, np.array([by_position[tuple(out[k, :2])] for k in fine])))
    return pairs


def test_shared_edges_between_levels_have_the_same_vertices_on_both_sides():
    for centre in (CENTRE, (0.126, 0.874), (-3.5001, 77.2), (1023.99, -767.99)):
        for fine, coarse in shared_edges(centre):
            surface = displaced(world(centre)[:, :2])
            assert np.array_equal(surface[fine], surface[coarse])


def hausdorff(a: np.ndarray, b: np.ndarray) -> float:
    """The symmetric Hausdorff distance between two point sets (float64): points found in the other
    set bit for bit are at distance 0; the others are compared with every point of it."""
    def one_way(p: np.ndarray, q: np.ndarray) -> float:
        rows = np.dtype((np.void, q.dtype.itemsize * q.shape[1]))
        moved = p[~np.isin(np.ascontiguousarray(p).view(rows), np.ascontiguousarray(q).view(rows)).reshape(-1)]
        worst = 0.0
        for chunk in np.array_split(moved, max(1, len(moved) // 256)) if len(moved) else []:
            worst = max(worst, float(np.sqrt(((chunk[:, None, :] - q[None, :, :]) ** 2).sum(-1)).min(axis=1).max()))
        return worst
    return max(one_way(a, b), one_way(b, a))


def surface_vertices(centre) -> np.ndarray:
    out = world(centre)
    mask = rendered(out[:, :2])
    return displaced(out[mask, :2]).astype(np.float64)


def camera_moves(delta: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """Moves of the centre by ``delta`` across each snap of each level (x, z and both), and one between."""
    moves = []
    base = np.asarray(CENTRE)
    for level in range(LEVELS):
        step = 2 * level_spacing(level)
        event = (np.floor(base / step) + 0.5) * step  # where the level's snapped centre jumps
        for axes in ((1.0, 0.0), (0.0, 1.0), (1.0, 1.0)):
            direction = np.asarray(axes)
            start = np.where(direction > 0, event, base) - direction * delta / 2
            moves.append((start, start + direction * delta))
    moves.append((base, base + np.array([delta, -0.6 * delta])))
    return moves


def pop_bound(delta_inf: float, largest: float) -> float:
    lipschitz = sum(a * k for a, _, _, _, _, _, k, _, _ in gerstner_constants())
    return (1.0 + lipschitz) * math.sqrt(2.0) * delta_inf + 4 * np.spacing(np.float32(largest))


def test_moving_the_camera_by_less_than_a_step_moves_the_surface_by_a_bounded_amount():
    delta = 0.004  # m, under the finest step (0.25 m)
    worst = 0.0
    for before, after in camera_moves(delta):
        old, new = surface_vertices(before), surface_vertices(after)
        distance = hausdorff(old, new)
        bound = pop_bound(np.abs(after - before).max(), np.abs(new).max())
        assert distance <= bound, (before, after, distance, bound)
        worst = max(worst, distance / np.abs(after - before).max())
    assert worst > 0.05  # the surface does follow the camera (the outermost edge, the morph band)


def test_without_the_morph_the_same_moves_pop():
    """The measure above sees a pop: a clipmap that only snaps and clamps jumps by a fine cell."""
    v = GEOMETRY.vertices
    delta = 0.004

    def unmorphed(centre):
        lattice = wg.sample(clipmap_lattice_xz, grid_position=v[:, :3], level=v[:, 6:8],
                            centre_xz=np.asarray(centre, np.float32)).astype(np.float64)
        levels = GEOMETRY.level_of_vertices()
        spacing = SPACING * 2.0 ** levels
        square = np.stack([snapped(centre, 4 * s) for s in spacing])
        square[levels == LEVELS - 1] = centre
        half = HALF_CELLS * spacing[:, None]
        xz = np.clip(lattice, square - half, square + half).astype(np.float32)
        return displaced(xz[rendered(xz)]).astype(np.float64)

    jumps = [hausdorff(unmorphed(before), unmorphed(after)) for before, after in camera_moves(delta)]
    assert max(jumps) > 20 * pop_bound(delta, 1100.0)


# --- the clipmap material on every GPU backend ----------------------------------------------------------


def clipmap_sea():
    """The clipmap around a uniform centre, displaced by the Gerstner waves; colour from the height and the
    rest position, continuous over the surface (the morph factor is not: a fully collapsed vertex has
    morph 1 where its even neighbour has less)."""
    centre = wg.uniform("clipmap_centre", wg.vec2, CENTRE, doc="the world (x, z) the clipmap follows (m)")
    surface = clipmap_world_xz(wg.vertex_position(), wg.vertex_uv(), centre).named("surface")
    rest = surface.xy
    offset = gerstner_offset(rest, wg.time(), 1.0).named("offset")
    shade = wg.vec3(wg.saturate(0.5 + 0.4 * offset.y), wg.saturate(0.5 + 0.02 * (rest.y - centre.y)),
                    wg.saturate(0.5 + 0.02 * (rest.x - centre.x)))
    return {"position": wg.vec3(rest.x, 0.0, rest.y) + offset, "color": shade.named("shade")}


def _browser_probe(backend):
    from watergraph.harness.mesh_browser import probe_vertex_browser

    return lambda program, inputs, mesh: probe_vertex_browser(backend, program, inputs, mesh)


def _browser_render(backend):
    from watergraph.harness.mesh_browser import render_material_browser

    return lambda program, inputs, size, mesh: render_material_browser(backend, program, inputs, size, mesh)


BROWSER_BACKENDS = ("chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu")
PROBES = {"moderngl": (probe_vertex_moderngl, "gl"), "wgpu": (probe_vertex_wgpu, "zero_one"),
          **{b: (_browser_probe(b), "gl" if b.endswith("webgl2") else "zero_one") for b in BROWSER_BACKENDS}}
RENDERERS = {"moderngl": (render_material_moderngl, "gl"), "wgpu": (render_material_wgpu, "zero_one"),
             **{b: (_browser_render(b), "gl" if b.endswith("webgl2") else "zero_one") for b in BROWSER_BACKENDS}}
MESH = Mesh(GEOMETRY.vertices, GEOMETRY.indices)
VIEW_HALF = 20.0  # m: the top-down view, inside the 24 m the outermost level reaches
IMAGE = 160


@pytest.fixture(scope="module")
def sea() -> wg.Program:
    return wg.compile_graph(wg.material(clipmap_sea))


def probe_inputs(convention: str) -> dict:
    return {**top_down_inputs(CENTRE, VIEW_HALF, convention, TIME), "clipmap_centre": CENTRE}


@pytest.mark.parametrize("backend", sorted(PROBES))
def test_shared_edges_are_bit_identical_on_every_gpu_backend(backend, sea, gl_context, wgpu_device):
    probe, convention = PROBES[backend]
    found = need(lambda: probe(sea, probe_inputs(convention), MESH), backend)["position"]
    expected = evaluate_vertex_stage(sea, MESH.attributes, probe_inputs(convention))["position"]
    ulp = np.spacing(np.abs(expected).max(axis=1).astype(np.float32))[:, None]
    assert (np.abs(found - expected) <= 2 * ulp).all()  # so the NumPy pop bound holds here, 4 ulp looser
    pairs = shared_edges(CENTRE)
    assert sum(len(fine) for fine, _ in pairs) > 100
    for fine, coarse in pairs:
        assert np.array_equal(found[fine], found[coarse]), backend  # bit for bit: no T-junction crack


def rasterise(positions: np.ndarray, colours: np.ndarray, indices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The NumPy rasteriser of the top-down view (orthographic, so linear interpolation is the
    perspective-correct one): each pixel centre takes the colour interpolated in the triangle that
    covers it, and the highest such triangle where several do. Returns (image, covered)."""
    step = 2 * VIEW_HALF / IMAGE
    image = np.zeros((IMAGE, IMAGE, 3))
    height = np.full((IMAGE, IMAGE), -np.inf)
    xz = positions[:, [0, 2]].astype(np.float64) - (np.asarray(CENTRE) - VIEW_HALF)
    for triangle in indices.reshape(-1, 3):
        a, b, c = xz[triangle]
        area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        if area == 0.0:
            continue
        low, high = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
        columns = np.arange(max(0, int(np.floor(low[0] / step - 0.5))), min(IMAGE, int(np.ceil(high[0] / step))))
        rows = np.arange(max(0, int(np.floor(low[1] / step - 0.5))), min(IMAGE, int(np.ceil(high[1] / step))))
        if not len(columns) or not len(rows):
            continue
        px, pz = np.meshgrid((columns + 0.5) * step, (rows + 0.5) * step)
        wb = ((px - a[0]) * (c[1] - a[1]) - (pz - a[1]) * (c[0] - a[0])) / area
        wc = ((b[0] - a[0]) * (pz - a[1]) - (b[1] - a[1]) * (px - a[0])) / area
        wa = 1.0 - wb - wc
        inside = (wa >= -1e-9) & (wb >= -1e-9) & (wc >= -1e-9)
        weights = np.stack([wa, wb, wc], axis=-1)[inside]
        value = weights @ colours[triangle].astype(np.float64)
        y = weights @ positions[triangle, 1].astype(np.float64)
        r, k = np.meshgrid(rows, columns, indexing="ij")
        r, k = r[inside], k[inside]
        higher = y > height[r, k]
        image[r[higher], k[higher]] = value[higher]
        height[r[higher], k[higher]] = y[higher]
    return image, np.isfinite(height)


@pytest.mark.browser
def test_the_clipmap_sea_renders_like_the_numpy_rasteriser_on_every_gpu_backend(sea, gl_context, wgpu_device):
    reference = evaluate_vertex_stage(sea, MESH.attributes, probe_inputs("gl"))
    (colour,) = [varying.name for varying in sea.vertex.varyings]  # the colour is made per vertex
    expected, covered = rasterise(reference["position"], reference[colour][:, :3], GEOMETRY.indices)
    assert covered.all()  # no crack lets the background through
    morph = world(CENTRE)[:, 2]
    in_view = (np.abs(reference["position"][:, [0, 2]] - np.asarray(CENTRE)) < VIEW_HALF).all(axis=1)
    assert ((morph > 0) & (morph < 1) & in_view).sum() > 300  # the view shows every level's morph band
    size = (IMAGE, IMAGE)
    for backend, (render, convention) in RENDERERS.items():
        image = need(lambda r=render, c=convention: r(sea, probe_inputs(c), size, MESH), backend)
        difference = np.abs(image[..., :3] - expected).max(axis=2)
        assert (image[..., 3] == 1.0).all(), backend  # every pixel drawn
        assert float(difference.max()) <= 1.0 / 255.0, (backend, float(difference.max()) * 255.0)


# --- conformance: the node as a full-screen family on all seven backends ----------------------------------

FAMILY_EXTENT = HALF_CELLS + 2  # grid indices -E..E on every level
FAMILY_SIDE = 2 * FAMILY_EXTENT + 1


@wg.graph
def clipmap_family() -> wg.Value:
    """The clipmap node at every grid index of every level (hole included), one pixel each: the levels
    side by side along x, index j along y; colour = the world (x, z) around the centre and the morph."""
    pixel = wg.floor(wg.frag_coord().xy)
    level = wg.floor(pixel.x / FAMILY_SIDE)
    index = wg.vec2(pixel.x - level * FAMILY_SIDE, pixel.y) - float(FAMILY_EXTENT)
    spacing = SPACING * wg.exp2(level)
    half_size = wg.select(level < LEVELS - 1.0, HALF_CELLS * spacing, -HALF_CELLS * spacing)
    centre = wg.uniform("clipmap_centre", wg.vec2, CENTRE, doc="the world (x, z) the clipmap follows (m)")
    grid = wg.vec3(index.x * spacing, 0.0, index.y * spacing)
    surface = clipmap_world_xz(grid, wg.vec2(spacing, half_size), centre)
    reach = 2.0 * (HALF_CELLS + 2) * level_spacing(LEVELS - 1)
    return wg.vec4(0.5 + (surface.xy - centre) / reach, surface.z, 1.0)


FAMILY_SIZE = (LEVELS * FAMILY_SIDE, FAMILY_SIDE)


@pytest.fixture(scope="module")
def family_reference() -> np.ndarray:
    from watergraph.harness.render import render

    image = render(clipmap_family, "numpy", size=FAMILY_SIZE)
    # independently: the pixels of the mesh's own vertices hold the node's output there (wg.sample)
    out = world(CENTRE)
    index = GEOMETRY.grid_indices() + FAMILY_EXTENT
    column = GEOMETRY.level_of_vertices() * FAMILY_SIDE + index[:, 0]
    row = FAMILY_SIDE - 1 - index[:, 1]  # top row first
    reach = 2.0 * (HALF_CELLS + 2) * level_spacing(LEVELS - 1)
    expected = np.concatenate([0.5 + (out[:, :2] - np.asarray(CENTRE, np.float32)) / reach, out[:, 2:]], axis=1)
    assert np.allclose(image[row, column, :3], expected, atol=1e-6)
    assert 0.0 < image[..., 2].mean() < 1.0
    return image


@pytest.mark.parametrize("backend", ["moderngl", "wgpu", *BROWSER_BACKENDS])
def test_the_clipmap_family_agrees_on_every_backend(backend, family_reference):
    from watergraph.conformance.metrics import compare, failures, tolerance_for
    from watergraph.harness.render import render

    image = need(lambda: render(clipmap_family, backend, size=FAMILY_SIZE), backend)
    assert failures(compare(family_reference, image), tolerance_for(clipmap_family.tolerance)) == []


def test_no_expression_is_printed_twice_in_the_clipmap_shaders(sea):
    from watergraph.backends.registry import TARGETS, emit_all, material_files

    from .duplication import duplicated, function_bodies

    family = wg.compile_graph(clipmap_family)
    sources = {**emit_all(family, sorted(TARGETS)), **material_files(sea)}
    for name, source in sources.items():
        assert function_bodies(source), name
        assert duplicated(source, 8) == [], name  # tests/test_emitted_duplication.py's MIN_LENGTH


# --- the three.js helper ----------------------------------------------------------------------------------

JS_HELPER = ROOT / "nodes" / "clipmap_geometry.js"
DRIVER = """
import { clipmapGeometry } from %s;
import { readFileSync } from 'node:fs';
const bytes = ( array ) => Buffer.from( array.buffer, array.byteOffset, array.byteLength ).toString( 'base64' );
const results = JSON.parse( readFileSync( process.argv[ 2 ], 'utf8' ) ).map( ( options ) => {
	const geometry = clipmapGeometry( options );
	const a = geometry.attributes;
	return { position: bytes( a.position.array ), normal: bytes( a.normal.array ), uv: bytes( a.uv.array ),
		index: bytes( geometry.index.array ), itemSizes: [ a.position.itemSize, a.normal.itemSize, a.uv.itemSize ],
		isBufferGeometry: geometry.isBufferGeometry === true, radius: String( geometry.boundingSphere.radius ) };
} );
let refused = '';
try { clipmapGeometry( { halfCells: 9 } ); }
catch ( error ) { refused = error.constructor.name + ': ' + error.message; }
console.log( JSON.stringify( { results, refused } ) );
"""


def test_the_three_helper_builds_the_python_arrays_as_a_buffer_geometry(tmp_path):
    from .test_js_target import _node

    options = [{"levels": LEVELS, "halfCells": HALF_CELLS, "spacing": SPACING}, {"levels": 3, "halfCells": 10,
                                                                                 "spacing": 2.0}, {}]
    driver = tmp_path / "driver.mjs"
    driver.write_text(DRIVER % json.dumps(JS_HELPER.as_uri()))
    (tmp_path / "options.json").write_text(json.dumps(options))
    run = subprocess.run([_node(), str(driver), str(tmp_path / "options.json")], capture_output=True, text=True,
                         timeout=120, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    found = json.loads(run.stdout)
    assert found["refused"].startswith("RangeError: clipmap halfCells")
    for option, result in zip(options, found["results"], strict=True):
        python = clipmap_geometry(option.get("levels", 7), option.get("halfCells", 32), option.get("spacing", 0.5))
        arrays = {name: np.frombuffer(base64.b64decode(result[name]), np.float32) for name in ("position", "normal",
                                                                                              "uv")}
        assert np.array_equal(arrays["position"].reshape(-1, 3), python.vertices[:, 0:3])
        assert np.array_equal(arrays["normal"].reshape(-1, 3), python.vertices[:, 3:6])
        assert np.array_equal(arrays["uv"].reshape(-1, 2), python.vertices[:, 6:8])
        assert np.array_equal(np.frombuffer(base64.b64decode(result["index"]), np.uint32), python.indices)
        assert result["itemSizes"] == [3, 3, 2] and result["isBufferGeometry"] and result["radius"] == "Infinity"


def test_the_three_helper_ships_in_the_wheel_beside_the_node(watergraph_wheel):
    import zipfile

    names = zipfile.ZipFile(watergraph_wheel).namelist()
    assert {"watergraph/nodes/clipmap.py", "watergraph/nodes/clipmap_geometry.py",
            "watergraph/nodes/clipmap_geometry.js", "watergraph/nodes/clipmap_geometry.d.ts"} <= set(names)


TS_CONSUMER = """
import { Mesh, MeshBasicNodeMaterial, type BufferGeometry } from 'three/webgpu';
import { clipmapArrays, clipmapGeometry } from './clipmap_geometry.js';

const geometry: BufferGeometry = clipmapGeometry( { levels: 5, halfCells: 16, spacing: 0.25 } );
const water = new Mesh( geometry, new MeshBasicNodeMaterial() );
const starts: number[] = clipmapArrays().levelStarts;
const first: Float32Array = clipmapArrays( {} ).positions;
// @ts-expect-error not an option
clipmapGeometry( { rings: 3 } );
export { water, starts, first };
"""


def test_the_three_helper_declarations_satisfy_a_strict_typescript_consumer(tmp_path):
    """One tsc run: were the declarations ``any``, the ``@ts-expect-error`` line would be unused, an error."""
    import shutil

    from .test_typescript import TSCONFIG, tsc_available

    tsc = need(tsc_available, "TypeScript (npm ci)")
    shutil.copy(JS_HELPER, tmp_path)
    shutil.copy(ROOT / "nodes" / "clipmap_geometry.d.ts", tmp_path)
    (tmp_path / "node_modules").symlink_to(ROOT / "node_modules")
    (tmp_path / "tsconfig.json").write_text(TSCONFIG)
    (tmp_path / "app.ts").write_text(TS_CONSUMER)
    run = subprocess.run([str(tsc), "-p", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr


def test_the_browser_demo_site_gets_the_helper_beside_its_generated_modules(tmp_path):
    from watergraph.webdemo import write_node_helpers

    written = write_node_helpers(tmp_path)
    assert tmp_path / "clipmap_geometry.js" in written and tmp_path / "clipmap_geometry.d.ts" in written
    assert (tmp_path / "clipmap_geometry.js").read_bytes() == JS_HELPER.read_bytes()
