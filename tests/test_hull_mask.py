"""The hull mask (nodes/hull.py): no water inside a hull whose deck a wave crest rises above, on every
GPU backend, and water everywhere else.

The scene: Gerstner water (nodes.waves, amplitudes up to 0.84 m) displaced on a plane mesh, shaded
with the planar reflection, refraction and Fresnel of nodes.water, and masked by the hull volume of
the boat example's hull points (keel at -1.0 m, gunwale lid at +1.0 m, at rest, yawed) at a time
when the crest inside the hull stands above its deck (y = 0, checked with watergraph.sample). The
mask is rasterised in NumPy (watergraph.harness.hull_mask) for moderngl, wgpu and the raw browser
pages; three.js renders it in the page with the users' helper (nodes/hull_mask.js).

A pixel is *water* where it differs from the backdrop (the scene without water, a flat deck colour)
by more than 2/255 in a channel. Measured, a masked pixel equals the backdrop exactly (it is the
backdrop's texel, read at its centre), and a water pixel differs by at least 0.25: the refraction
through metres of water fogs the deck colour's red away (Beer-Lambert), so 2/255 separates the two
with a wide margin on both sides. The hull opening is where the gunwale lid covers the image, less
a one-pixel border (GPU rasterisers may place a silhouette pixel differently from NumPy's centre
test; the three.js mask is rendered by the GPU itself).
"""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import watergraph as wg
from watergraph.harness.fixtures import Camera, primary_rays, window_depth
from watergraph.harness.hull_mask import placed, prism_mesh, rasterise_depth
from watergraph.harness.mesh import Mesh, mesh_inputs, plane_mesh, render_material_moderngl, render_material_wgpu
from watergraph.nodes.buoyancy import HULL_POINTS
from watergraph.nodes.hull import HULL_DEPTH_MARGIN, hull_masked, hull_water_visibility
from watergraph.nodes.water import water_surface
from watergraph.nodes.waves import gerstner_height, gerstner_normal, gerstner_offset

from .conftest import need

SIZE = (160, 120)
CAMERA = Camera(position=(0.0, 6.5, 7.5), target=(0.0, 0.0, 0.0), fov_y_degrees=45.0, near=0.5, far=200.0)
KEEL, DECK, GUNWALE = -1.0, 0.0, 1.0
YAW = 0.45
TIME = 3.25  # a crest over the hull: all the water inside stands 0.44 to 0.69 m above the deck (sampled)
DECK_COLOR = (0.62, 0.42, 0.25)
SKY = (0.60, 0.75, 0.90)
SEABED = -6.0
WATER_THRESHOLD = 2.0 / 255.0
BACKENDS = ("moderngl", "wgpu", "chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu")


@wg.material
def masked_sea():
    """Gerstner water with the planar reflection, refraction, Fresnel, and no water inside the hull."""
    p = wg.vertex_position()
    offset = gerstner_offset(p.xz, wg.time(), 1.0)
    normal = gerstner_normal(p.xz, wg.time(), 1.0)
    water = water_surface("planar", world_normal=wg.per_fragment(wg.normalize(normal)))
    backdrop = wg.texture("scene_color", "color", doc="the scene without water").sample(wg.screen_uv()).rgb
    return {"position": p + offset, "normal": normal, "color": hull_masked(water, backdrop, wg.view_position())}


def hull_model() -> np.ndarray:
    c, s = np.cos(YAW), np.sin(YAW)
    return np.array([[c, 0.0, -s, 0.0], [0.0, 1.0, 0.0, 0.0], [s, 0.0, c, 0.0], [0.0, 0.0, 0.0, 1.0]])


def hull_volume() -> Mesh:
    return placed(prism_mesh(HULL_POINTS, KEEL, GUNWALE), hull_model())


def lid_only(volume: Mesh) -> Mesh:
    triangles = volume.indices.reshape(-1, 3)
    top = np.all(np.isclose(volume.vertices[triangles, 1], GUNWALE), axis=1)
    return Mesh(volume.vertices, triangles[top].reshape(-1).astype(np.uint32))


def scene_inputs(convention: str, hull: bool = True) -> dict:
    width, height = SIZE
    inputs = mesh_inputs(SIZE, convention, time=TIME, camera=CAMERA)
    _, direction = primary_rays(CAMERA, width, height)
    forward = -CAMERA.view_matrix()[2, :3]
    distance = (SEABED - CAMERA.position[1]) / direction[:, 1]
    view_depth = (distance * (direction @ forward)).reshape(height, width)
    inputs["scene_depth"] = window_depth(view_depth, inputs["projection"], convention)
    inputs["scene_color"] = np.broadcast_to(np.array([*DECK_COLOR, 1.0], np.float32), (height, width, 4)).copy()
    inputs["reflection"] = np.broadcast_to(np.array([*SKY, 1.0], np.float32), (height, width, 4)).copy()
    inputs["hull_depth"] = (rasterise_depth(hull_volume(), inputs, SIZE, convention) if hull
                            else np.ones((height, width), np.float32))
    return inputs


def render(backend: str, program: wg.Program, hull: bool = True) -> np.ndarray:
    convention = "gl" if backend in ("moderngl", "chromium-webgl2", "three-webgl2") else "zero_one"
    inputs = scene_inputs(convention, hull)
    mesh = plane_mesh(160, 16.0)
    if backend == "moderngl":
        return need(lambda: render_material_moderngl(program, inputs, SIZE, mesh), backend)
    if backend == "wgpu":
        return need(lambda: render_material_wgpu(program, inputs, SIZE, mesh), backend)
    from watergraph.harness.mesh_browser import render_material_browser

    in_page = {"hull_depth": hull_volume()} if hull and backend.startswith("three-") else None
    return need(lambda: render_material_browser(backend, program, inputs, SIZE, mesh, in_page), backend)


def water_pixels(image: np.ndarray) -> np.ndarray:
    deck = np.round(np.array(DECK_COLOR) * 255.0) / 255.0
    return np.abs(image[..., :3] - deck).max(axis=2) > WATER_THRESHOLD


def opening() -> np.ndarray:
    """Pixels well inside the gunwale lid's image (one-pixel border removed)."""
    lid = rasterise_depth(lid_only(hull_volume()), scene_inputs("gl"), SIZE, "gl") < 1.0
    inner = lid.copy()
    inner[1:, :] &= lid[:-1, :]
    inner[:-1, :] &= lid[1:, :]
    inner[:, 1:] &= lid[:, :-1]
    inner[:, :-1] &= lid[:, 1:]
    return inner


def test_the_crest_rises_above_the_deck_inside_the_hull():
    """The scene is the one the mask is for: the water inside the hull's outline stands above the deck."""
    body = np.stack(np.meshgrid(np.linspace(-1.8, 1.8, 13), np.linspace(-0.5, 0.5, 5)), axis=-1).reshape(-1, 2)
    model = hull_model()
    world = body @ np.array([[model[0, 0], model[2, 0]], [model[0, 2], model[2, 2]]])
    heights = wg.sample(gerstner_height, world_xz=world.astype(np.float32), time=TIME, amplitude_scale=1.0)
    assert heights.min() > DECK + 0.2
    assert heights.max() < GUNWALE - 0.1  # so the lid is in front of all of it


@pytest.fixture(scope="module")
def program() -> wg.Program:
    return wg.compile_graph(masked_sea)


@pytest.mark.parametrize("backend", BACKENDS)
def test_no_water_inside_the_hull_and_water_outside(backend, program, gl_context, wgpu_device):
    inside = opening()
    assert inside.sum() > 300  # the opening is a real region of the image
    unmasked = water_pixels(render(backend, program, hull=False))
    # without the mask the crest does bleed through: water over the whole opening
    assert unmasked[inside].mean() > 0.99
    image = render(backend, program)
    water = water_pixels(image)
    print(f"{backend}: water pixels inside the hull opening {int(water[inside].sum())} of {int(inside.sum())}, "
          f"outside {int(water[~inside].sum())} of {int((~inside).sum())}")
    assert int(water[inside].sum()) == 0
    # outside the hull's silhouette (a margin of two pixels) the water is all there
    silhouette = rasterise_depth(hull_volume(), scene_inputs("gl"), SIZE, "gl") < 1.0
    grown = silhouette.copy()
    for _ in range(2):
        grown[1:, :] |= grown[:-1, :].copy()
        grown[:-1, :] |= grown[1:, :].copy()
        grown[:, 1:] |= grown[:, :-1].copy()
        grown[:, :-1] |= grown[:, 1:].copy()
    covered = image[..., 3] > 0.5
    assert water[~grown & covered].mean() > 0.999
    assert (~grown & covered).mean() > 0.8


@wg.graph
def visibility_probe() -> wg.Value:
    """hull_water_visibility at a water point 10 m ahead, under hull depths given per pixel."""
    return wg.vec4(hull_water_visibility(wg.view_position(), wg.screen_uv()), 0.0, 0.0, 1.0)


def test_visibility_by_the_depth_comparison():
    """Hull 1 m in front of the water: masked; 1 m behind: drawn; no hull (depth 1): drawn; a hull
    nearer by less than the margin (the waterline at the hull's wall): drawn. Depths from the formula."""
    camera = Camera(position=(0.0, 0.0, 0.0), target=(0.0, 0.0, -1.0), near=0.5, far=200.0)
    projection = camera.projection(1.0, "gl")
    water_distance = 10.0
    hull_distances = np.array([water_distance - 1.0, water_distance + 1.0, np.inf,
                               water_distance - HULL_DEPTH_MARGIN / 2])
    depth = window_depth(hull_distances.reshape(1, 4), projection, "gl")
    view_position = np.zeros((1, 4, 3), np.float32)
    # the point on each pixel's ray at 10 m along -z
    u = (np.arange(4) + 0.5) / 4
    view_position[0, :, 0] = (2 * u - 1) / projection[0, 0] * water_distance
    view_position[0, :, 1] = (2 * 0.5 - 1) / projection[1, 1] * water_distance
    view_position[0, :, 2] = -water_distance
    image = wg.evaluate(visibility_probe, {"hull_depth": depth, "view_position": view_position,
                                           "inverse_projection": np.linalg.inv(projection)}, (4, 1))
    assert image[0, :, 0].tolist() == [0.0, 1.0, 1.0, 1.0]


def test_the_three_js_helper_builds_a_closed_outward_volume():
    """hull_mask.js's hullVolumeGeometry (the demo's mask volume), run in Node with the pinned three:
    every edge is shared by exactly two triangles in opposite directions (closed, consistently
    wound), and the signed volume is +length * beam * height (wound counter-clockwise from outside)."""
    from .conftest import ROOT
    from .test_js_target import _node

    script = ("import { hullVolumeGeometry } from './nodes/hull_mask.js';\n"
              "const g = hullVolumeGeometry([[2.1, 0.8], [2.1, -0.8], [-2.1, -0.8], [-2.1, 0.8]], -0.35, 0.45);\n"
              "console.log(JSON.stringify(Array.from(g.attributes.position.array)));\n")
    run = subprocess.run([_node(), "--input-type=module", "-e", script], capture_output=True, text=True, cwd=ROOT,
                         timeout=120)
    assert run.returncode == 0, run.stderr
    triangles = np.array(json.loads(run.stdout), np.float64).reshape(-1, 3, 3)
    edges: dict[tuple, int] = {}
    for triangle in np.round(triangles, 6):
        for a, b in ((0, 1), (1, 2), (2, 0)):
            key = (tuple(triangle[a]), tuple(triangle[b]))
            edges[key] = edges.get(key, 0) + 1
    assert all(count == 1 and edges.get((b, a)) == 1 for (a, b), count in edges.items())
    volume = np.einsum("ij,ij->i", triangles[:, 0], np.cross(triangles[:, 1], triangles[:, 2])).sum() / 6
    assert volume == pytest.approx(4.2 * 1.6 * 0.8, rel=1e-6)


HULL_TS_CONSUMER = """
import { texture } from 'three/tsl';
import { Group, PerspectiveCamera, Scene, WebGPURenderer, type Mesh } from 'three/webgpu';
import { addHullVolume, createHullMask, HULL_MASK_LAYER, hullVolumeGeometry, renderHullMask } from './hull_mask.js';

const mask = createHullMask( 640, 480 );
const boat = new Group();
const outline: [ number, number ][] = [ [ 2.1, 0.8 ], [ -2.1, 0.8 ], [ 0, -1 ] ];
const volume: Mesh = addHullVolume( boat, hullVolumeGeometry( outline, -0.35, 0.45 ) );
const hullDepth = texture( mask.depthTexture );
renderHullMask( new WebGPURenderer(), new Scene(), new PerspectiveCamera(), mask );
mask.setSize( 320, 240 );
const layer: 31 = HULL_MASK_LAYER;
// @ts-expect-error an outline is [x, z] pairs
hullVolumeGeometry( [ 2.1, 0.8 ], -0.35, 0.45 );
export { volume, hullDepth, layer };
"""


def test_the_three_js_helper_declarations_satisfy_a_strict_typescript_consumer(tmp_path):
    """hull_mask.d.ts types hull_mask.js for a strict TypeScript app (one tsc run): were the
    declarations ``any``, the ``@ts-expect-error`` line would be unused, an error."""
    import shutil

    from .conftest import ROOT
    from .test_typescript import TSCONFIG, tsc_available

    tsc = need(tsc_available, "TypeScript (npm ci)")
    for name in ("hull_mask.js", "hull_mask.d.ts"):
        shutil.copy(ROOT / "nodes" / name, tmp_path)
    (tmp_path / "node_modules").symlink_to(ROOT / "node_modules")
    (tmp_path / "tsconfig.json").write_text(TSCONFIG)
    (tmp_path / "app.ts").write_text(HULL_TS_CONSUMER)
    run = subprocess.run([str(tsc), "-p", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr


@wg.graph
def hull_family() -> wg.Value:
    """The hull mask over the test scene's water and its hull volume: the masked water (blue) where
    no hull is in front of it, the scene (its own colour, alpha 0) inside the hull."""
    covered = wg.length(wg.view_normal()) > 0.5
    scene = wg.texture("scene_color", "color", doc="the scene without water").sample(wg.screen_uv()).rgb
    masked = hull_masked(wg.vec3(0.05, 0.25, 0.6), scene, wg.view_position())
    return wg.select(covered, wg.vec4(masked.rgb, 0.25 + 0.75 * masked.a), wg.vec4(scene, 1.0))


HULL_FAMILY_SIZE = (64, 48)


@pytest.fixture(scope="module")
def hull_family_reference() -> np.ndarray:
    from watergraph.harness.render import render

    image = render(hull_family, "numpy", size=HULL_FAMILY_SIZE)
    alpha = image[..., 3]
    assert (alpha < 0.3).mean() > 0.01 and (alpha > 0.99).mean() > 0.2  # both the hull and open water in view
    return image


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_hull_mask_agrees_on_every_backend(backend, hull_family_reference):
    """hull_family on the six GPU backends against the NumPy reference, at the default tolerance."""
    from watergraph.conformance.metrics import DEFAULT_TOLERANCE, compare, failures
    from watergraph.harness.render import render

    image = need(lambda: render(hull_family, backend, size=HULL_FAMILY_SIZE), backend)
    assert failures(compare(hull_family_reference, image), DEFAULT_TOLERANCE) == []


# Hull offsets in front of the water (m; negative: behind it), one per column, and whether each is masked.
# The first three straddle the margin closely: a comparison biased by 0.3 m either way (beyond
# HULL_DEPTH_MARGIN) masks the margin/2 and the behind-by-2-margins hulls, or draws the twice-the-margin one.
MARGIN_OFFSETS = (2.0 * HULL_DEPTH_MARGIN, 0.5 * HULL_DEPTH_MARGIN, -2.0 * HULL_DEPTH_MARGIN, 0.25, -0.25, np.inf)
MARGIN_MASKED = (True, False, False, True, False, False)
WATER_DISTANCES = (3.0, 10.0, 30.0)  # one row each: the scene above sees its water 7 to 14 m away


def margin_inputs(program: wg.Program, size: tuple[int, int], convention: str) -> dict:
    """Water at WATER_DISTANCES (rows, top first) on each pixel's ray; the hull MARGIN_OFFSETS nearer (columns).
    The window depths come from the projection formula (fixtures.window_depth), not from the node."""
    width, height = size
    camera = Camera(position=(0.0, 0.0, 0.0), target=(0.0, 0.0, -1.0), near=0.5, far=200.0)
    projection = camera.projection(width / height, convention)
    water = np.repeat(np.array(WATER_DISTANCES)[:, None], width, axis=1)
    hull = water - np.array(MARGIN_OFFSETS)[None, :]
    u = (np.arange(width) + 0.5) / width
    v = 1.0 - (np.arange(height) + 0.5) / height  # row 0 is the top
    view_position = np.stack([np.broadcast_to((2 * u - 1)[None, :] / projection[0, 0], water.shape) * water,
                              np.broadcast_to((2 * v - 1)[:, None] / projection[1, 1], water.shape) * water,
                              -water], axis=-1)
    return {"hull_depth": window_depth(hull, projection, convention), "view_position": view_position.astype(np.float32),
            "inverse_projection": np.linalg.inv(projection)}


@pytest.mark.parametrize("backend", ("numpy", *BACKENDS))
def test_the_margin_decides_within_a_centimetre(backend):
    """A hull in front of the water by twice HULL_DEPTH_MARGIN (2 cm) masks it, one in front by half the margin
    (the waterline at the hull's wall) or behind it by twice the margin does not, at 3, 10 and 30 m.

    The test scene above cannot tell: its water lies about 0.47 m behind the lid, so a comparison biased
    by 0.3 m still masks all of it. A float32 window depth holds the view depth to 1.6e-5 m at 30 m (its
    rounding taken back through the inverse projection in float64), far inside the 5 mm between each
    verdict and the margin."""
    from watergraph.harness.render import render as render_graph

    size = (len(MARGIN_OFFSETS), len(WATER_DISTANCES))
    image = need(lambda: render_graph(visibility_probe, backend, margin_inputs, size), backend)
    expected = np.where(np.array(MARGIN_MASKED), 0.0, 1.0)
    for row, distance in enumerate(WATER_DISTANCES):
        assert image[row, :, 0].tolist() == expected.tolist(), (distance, image[row, :, 0])
