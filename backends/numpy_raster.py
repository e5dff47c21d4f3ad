"""The NumPy reference image of a material: its mesh rasterised as a GPU does, and which pixels of
that image every GPU must reproduce.

:func:`rasterise_material` runs the vertex stage at the mesh vertices
(:func:`~.numpy_stages.evaluate_vertex_stage`, in the backend's depth convention), clips the
triangles that cross the near or far plane in clip space (Sutherland-Hodgman, the varyings
interpolated linearly in clip space as the GPU's clipper does), maps clip -> NDC -> window
(x right, y down from the top row, window depth in [0, 1]: ``(z/w + 1) / 2`` for "gl",
``z/w`` for "zero_one"), and covers the pixels whose centre ``(col + 0.5, row + 0.5)`` lies
inside a triangle by its three edge functions, a centre exactly on an edge belonging to the
triangle whose edge is a top or left one (the D3D / Vulkan top-left rule, in y-down window
coordinates). Back faces are drawn (no culling, as the harness draws). Depth is interpolated
linearly in window space and tested with "less" against a cleared 1.0; an exact tie keeps the
triangle drawn first. The varyings are interpolated perspective-correctly (screen barycentrics
divided by each vertex's w, renormalised), and the fragment stage runs once over the image with
the covered pixels' varyings; uncovered pixels are the clear colour (0, 0, 0, 0).

**What cannot match exactly, and how comparisons leave it out.** A GPU snaps vertices to a
sub-pixel grid (llvmpipe 1/256 px; SwiftShader, under all four browser backends, 1/16 px) and
computes them in float32, so a pixel whose centre lies within :data:`EDGE_EPSILON` of an edge may be
covered there and not here, or the reverse; and two fragments whose depths lie within
:data:`DEPTH_EPSILON` may win in either order. Such a pixel is marked *unreliable* when the
difference can show:

* near an edge that is not shared with a neighbour continuing the surface on the other side (the
  mesh border, a silhouette or fold, a T-junction, an edge made by clipping): an interior edge is
  covered by one neighbour or the other, and the varyings are continuous across it;
* near the near or far clip plane (window depth within :data:`DEPTH_EPSILON` of 0 or 1), in a
  triangle that was clipped or has a vertex within that distance of the plane and not exactly on it
  (a triangle lying exactly in the plane, as on an identity projection, is drawn everywhere);
* where two covered fragments, or a covered and a maybe-covered one, lie within
  :data:`DEPTH_EPSILON` in depth;
* where the colour changes by more than :data:`SNAP_STABLE` when the point the varyings are
  interpolated at moves by the backend's snapping distance (:func:`snap_distance`; measured:
  SwiftShader's interpolated world position on the boat's far waves is 2 cm off the exact one): a
  texture edge seen through an interpolated coordinate, a step of an interpolated value, a fast
  ripple;
* around a triangle with a NaN clip position (a GPU may drop it or draw it degenerate): the box of its
  finite vertices, one pixel wider; everywhere, when a clip position is infinite.

:func:`reference_raster` computes the mask with all of these; :func:`rasterise_material` alone
leaves out the snapping test (four more rasterisations).

:attr:`Raster.reliable` is that mask (True = every GPU must give this pixel); conformance compares
only those pixels, at the unchanged tolerance, and reports how many it left out.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from watergraph.errors import InputError
from watergraph.program import Program

from .clike import VERTEX_ATTRIBUTES
from .numpy_reference import Perturb, _Frame
from .numpy_stages import evaluate_vertex_stage

EDGE_EPSILON = 1.0 / 16.0
"""Pixels: a vertex snapped to SwiftShader's 1/16-px grid moves by up to sqrt(2)/32 = 0.044 px, and an
edge between two snapped vertices by no more than its farther end; float32 vertex arithmetic adds
about 1e-3 px at these sizes. A pixel centre farther than this from every open edge is covered (or
not) on every GPU."""
DEPTH_EPSILON = 2.0**-14
"""Window depth: 24-bit depth buffers store 6e-8 steps; float32 clip z/w and the snapping above move
a fragment's depth by well under 6e-5 on the meshes drawn here (slopes below 1e-3 per pixel)."""
SUBPIXEL_BITS = 4
"""The coarsest vertex snapping of the backends (SwiftShader, under the four browser backends: 4 bits;
llvmpipe and lavapipe: 8). :func:`snap_distance` turns it into pixels."""
SNAP_STABLE = 1.0 / 255.0
"""A pixel is compared only if its reference colour stays within this (the tolerance's per-pixel
step) when its interpolation point moves by the snapping distance in any diagonal direction."""
CHUNK = 1 << 21
"""Candidate (pixel, triangle) pairs handled at once, to bound memory."""


@dataclass
class Raster:
    """A rasterised material: the image (H, W, 4), top row first; ``covered`` (H, W): a triangle won
    the pixel; ``reliable`` (H, W): every GPU must reproduce the pixel (see the module docstring);
    ``depth`` (H, W): the winning window depth (1.0 where uncovered)."""

    image: np.ndarray
    covered: np.ndarray
    reliable: np.ndarray
    depth: np.ndarray

    @property
    def unreliable_fraction(self) -> float:
        return float(1.0 - self.reliable.mean())


def window_depth(ndc_z: np.ndarray, depth_range: str) -> np.ndarray:
    """Window depth in [0, 1] from NDC z: glDepthRange(0, 1) for "gl", the identity for "zero_one"."""
    return (ndc_z + 1.0) / 2.0 if depth_range == "gl" else ndc_z


def clip_triangles(clip: np.ndarray, extra: np.ndarray, triangles: np.ndarray, depth_range: str
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Triangles whose vertices lie on both sides of the near or far plane are cut there in clip
    space; a triangle wholly outside either plane is dropped. Returns (clip, extra, triangles) with
    the cut vertices appended (``extra``: the varyings, interpolated as the clip position is)."""
    near = clip[:, 2] + clip[:, 3] if depth_range == "gl" else clip[:, 2]  # >= 0 inside
    far = clip[:, 3] - clip[:, 2]  # >= 0 inside
    inside = (near[triangles] >= 0) & (far[triangles] >= 0)
    whole = inside.all(axis=1)
    outside = ((near[triangles] < 0).all(axis=1)) | ((far[triangles] < 0).all(axis=1))
    cut = ~whole & ~outside
    if not cut.any():
        return clip, extra, triangles[whole]
    points = list(np.concatenate([clip, extra], axis=1))
    kept = [triangles[whole]]
    for triangle in triangles[cut]:
        polygon = [points[i] for i in triangle]
        for distance in (lambda p: p[2] + p[3] if depth_range == "gl" else p[2], lambda p: p[3] - p[2]):
            polygon = _clip_polygon(polygon, distance)
        first = len(points)
        points.extend(polygon)
        kept += [np.array([[first, first + k, first + k + 1]]) for k in range(1, len(polygon) - 1)]
    data = np.array(points)
    return data[:, :4], data[:, 4:], np.concatenate(kept).astype(np.int64)


def _clip_polygon(polygon: list[np.ndarray], distance: Any) -> list[np.ndarray]:
    """One Sutherland-Hodgman step: the part of ``polygon`` where ``distance >= 0``."""
    out: list[np.ndarray] = []
    for k, current in enumerate(polygon):
        previous = polygon[k - 1]
        d_current, d_previous = distance(current), distance(previous)
        if (d_current >= 0) != (d_previous >= 0):
            t = d_previous / (d_previous - d_current)
            out.append(previous + t * (current - previous))
        if d_current >= 0:
            out.append(current)
    return out


def _broken_boxes(clip: np.ndarray, broken: np.ndarray, size: tuple[int, int]) -> list[tuple[int, int, int, int]]:
    """(col0, col1, row0, row1) pixel boxes where triangles with a non-finite vertex may draw."""
    width, height = size
    boxes = []
    for triangle in broken:
        corners = clip[triangle]
        if np.isinf(corners).any():
            return [(0, width, 0, height)]
        finite = corners[np.isfinite(corners).all(axis=1)]
        with np.errstate(all="ignore"):
            x = (finite[:, 0] / finite[:, 3] + 1.0) / 2.0 * width
            y = (1.0 - finite[:, 1] / finite[:, 3]) / 2.0 * height
        if len(finite) == 0 or not (np.isfinite(x).all() and np.isfinite(y).all()) or (finite[:, 3] <= 0).any():
            return [(0, width, 0, height)]
        boxes.append((int(np.clip(np.floor(x.min()) - 1, 0, width)), int(np.clip(np.ceil(x.max()) + 1, 0, width)),
                      int(np.clip(np.floor(y.min()) - 1, 0, height)), int(np.clip(np.ceil(y.max()) + 1, 0, height))))
    return boxes


def _open_edges(x: np.ndarray, y: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(T, 3) bool: edge k (opposite vertex k) is *not* continued by exactly one neighbour on its
    other side in window space: the border, a silhouette or fold, a T-junction, a clipped edge."""
    a, b = triangles[:, [1, 2, 0]], triangles[:, [2, 0, 1]]
    low, high = np.minimum(a, b), np.maximum(a, b)
    keys = low.astype(np.int64) * (int(triangles.max()) + 1) + high
    across = (x[high] - x[low]) * (y[triangles] - y[low]) - (y[high] - y[low]) * (x[triangles] - x[low])
    side = np.sign(across)
    unique, inverse, counts = np.unique(keys.reshape(-1), return_inverse=True, return_counts=True)
    total = np.zeros(len(unique))
    np.add.at(total, inverse, side.reshape(-1))
    magnitude = np.zeros(len(unique))
    np.add.at(magnitude, inverse, np.abs(side.reshape(-1)))
    continued = (counts == 2) & (total == 0) & (magnitude == 2)
    return ~continued[inverse].reshape(triangles.shape)


def _candidates(x: np.ndarray, y: np.ndarray, size: tuple[int, int]) -> list[tuple[np.ndarray, np.ndarray]]:
    """Chunks of (triangle, pixel) pairs: every pixel whose centre lies within EDGE_EPSILON of a
    triangle's bounding box."""
    width, height = size
    col0 = np.clip(np.ceil(x.min(axis=1) - 0.5 - EDGE_EPSILON), 0, width).astype(np.int64)
    col1 = np.clip(np.floor(x.max(axis=1) - 0.5 + EDGE_EPSILON), -1, width - 1).astype(np.int64)
    row0 = np.clip(np.ceil(y.min(axis=1) - 0.5 - EDGE_EPSILON), 0, height).astype(np.int64)
    row1 = np.clip(np.floor(y.max(axis=1) - 0.5 + EDGE_EPSILON), -1, height - 1).astype(np.int64)
    span = np.maximum(col1 - col0 + 1, 0)
    counts = span * np.maximum(row1 - row0 + 1, 0)
    chunks, start = [], 0
    cumulative = np.cumsum(counts)
    while start < len(counts):
        stop = int(np.searchsorted(cumulative, (cumulative[start - 1] if start else 0) + CHUNK, side="right"))
        stop = max(stop, start + 1)
        index = np.arange(start, stop)
        triangle = np.repeat(index, counts[index])
        offsets = np.repeat(np.cumsum(counts[index]) - counts[index], counts[index])
        local = np.arange(len(triangle)) - offsets
        pixel = (row0[triangle] + local // span[triangle]) * width + col0[triangle] + local % span[triangle]
        chunks.append((triangle, pixel))
        start = stop
    return chunks


def rasterise_material(program: Program, attributes: Mapping[str, np.ndarray], indices: np.ndarray,
                       inputs: Mapping[str, Any] | None, size: tuple[int, int], depth_range: str = "gl",
                       perturb: Perturb | None = None, offset: tuple[float, float] = (0.0, 0.0)) -> Raster:
    """The material's image of the mesh (``attributes`` per vertex, ``indices`` a triangle list) at
    ``size = (width, height)``; see the module docstring for the rules. ``offset`` (pixels, x right,
    y down) moves the point each pixel is covered and interpolated at, never its ``frag_coord``."""
    stage = program.vertex
    if stage is None:
        raise InputError(f"'{program.name}' is not a material", expected="a @wg.material", found="a @wg.graph")
    triangles = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    width, height = int(size[0]), int(size[1])
    outputs = evaluate_vertex_stage(program, attributes, inputs, perturb, depth_range, (width, height))
    clip = outputs["clip"].astype(np.float64)
    varyings = [outputs[v.name].astype(np.float64) for v in stage.varyings]
    widths = [v.shape[1] for v in varyings]
    extra = np.concatenate(varyings, axis=1) if varyings else np.zeros((len(clip), 0))
    broken = ~np.isfinite(clip[triangles]).all(axis=(1, 2)) if len(triangles) else np.zeros(0, bool)
    doubt_boxes = _broken_boxes(clip, triangles[broken], (width, height))
    triangles = triangles[~broken]
    original = len(clip)
    clip, extra, triangles = clip_triangles(clip, extra, triangles, depth_range)
    with np.errstate(all="ignore"):
        w = clip[:, 3]
        x = (clip[:, 0] / w + 1.0) / 2.0 * width
        y = (1.0 - clip[:, 1] / w) / 2.0 * height
        z = window_depth(clip[:, 2] / w, depth_range)
    # a vertex within rounding of the near or far plane (and not exactly on it), or made by clipping:
    # a GPU may clip its triangle a little differently
    with np.errstate(invalid="ignore"):
        doubtful = ((np.abs(z) < DEPTH_EPSILON) & (z != 0.0)) | ((np.abs(z - 1.0) < DEPTH_EPSILON) & (z != 1.0))
    doubtful[original:] = True
    fragments = _fragments(x, y, z, triangles, (width, height), offset, doubtful[triangles].any(axis=1))
    covered, reliable, depth, winner, weights = _resolve(fragments, width * height)
    for col0, col1, row0, row1 in doubt_boxes:
        reliable.reshape(height, width)[row0:row1, col0:col1] = False
    frame = _Frame(program, dict(inputs or {}), width, height, depth_range, perturb,
                   [b for b in program.builtins if b not in VERTEX_ATTRIBUTES])
    if len(triangles):
        corners = triangles[winner]
        perspective = weights / w[corners]
        perspective /= perspective.sum(axis=1, keepdims=True)
        interpolated = np.einsum("pk,pkc->pc", perspective, extra[corners])
    start = 0
    for count in widths:
        values = np.zeros((width * height, count), np.float32)
        if len(triangles):
            values[covered] = interpolated[covered, start:start + count]
        if perturb is not None:
            values = perturb("mix", values, [values])
        frame.varyings.append(values)
        start += count
    with np.errstate(all="ignore"):
        image = np.array(frame.output())
    image.reshape(-1, 4)[~covered] = 0.0
    shape = (height, width)
    return Raster(image, covered.reshape(shape), reliable.reshape(shape), depth.reshape(shape))


def snap_distance(subpixel_bits: int) -> float:
    """How far (pixels, along each axis) snapping to a 2^-bits grid moves the point a pixel's
    varyings are interpolated at: an affine map that moves each vertex by at most d moves every
    point by at most d, and a vertex moves by at most half a step per axis."""
    return 0.5 * 2.0**-subpixel_bits


def reference_raster(program: Program, attributes: Mapping[str, np.ndarray], indices: np.ndarray,
                     inputs: Mapping[str, Any] | None, size: tuple[int, int], depth_range: str = "gl",
                     subpixel_bits: int = SUBPIXEL_BITS) -> Raster:
    """:func:`rasterise_material` with the snapping test in its mask (module docstring), for a
    backend that snaps vertices to ``subpixel_bits`` bits."""
    raster = rasterise_material(program, attributes, indices, inputs, size, depth_range)
    step = snap_distance(subpixel_bits)
    for sign_x in (-1.0, 1.0):
        for sign_y in (-1.0, 1.0):
            moved = rasterise_material(program, attributes, indices, inputs, size, depth_range,
                                       offset=(sign_x * step, sign_y * step))
            change = np.abs(moved.image.astype(np.float64) - raster.image)
            change[np.isnan(moved.image) & np.isnan(raster.image)] = 0.0
            raster.reliable &= (np.nan_to_num(change, nan=np.inf).max(axis=-1) <= SNAP_STABLE)
            raster.reliable &= moved.covered == raster.covered
    return raster


@dataclass
class _Fragments:
    triangle: np.ndarray  # (F,) the triangle of each candidate fragment
    pixel: np.ndarray  # (F,) its pixel, row-major from the top row
    weights: np.ndarray  # (F, 3) screen-space barycentrics
    depth: np.ndarray  # (F,) window depth
    covered: np.ndarray  # (F,) by the exact rule
    maybe: np.ndarray  # (F,) a GPU may decide this fragment's coverage the other way


def _fragments(x: np.ndarray, y: np.ndarray, z: np.ndarray, triangles: np.ndarray, size: tuple[int, int],
               offset: tuple[float, float], clip_doubt: np.ndarray) -> _Fragments:
    """Every candidate fragment with its barycentrics, depth and coverage (exact and uncertain)."""
    parts: list[_Fragments] = []
    if len(triangles):
        tx, ty, tz = x[triangles], y[triangles], z[triangles]
        a, b = [1, 2, 0], [2, 0, 1]
        dx, dy = tx[:, b] - tx[:, a], ty[:, b] - ty[:, a]  # edge k runs from vertex k+1 to vertex k+2
        area = dx[:, 2] * (ty[:, 2] - ty[:, 0]) - dy[:, 2] * (tx[:, 2] - tx[:, 0])
        orientation = np.sign(area)
        dx, dy = dx * orientation[:, None], dy * orientation[:, None]
        owned = (dy < 0) | ((dy == 0) & (dx > 0))  # top-left, y down
        length = np.hypot(dx, dy)
        open_edges = _open_edges(x, y, triangles)
        live = np.abs(area) > 0
        for triangle, pixel in _candidates(tx, ty, size):
            keep = live[triangle]
            triangle, pixel = triangle[keep], pixel[keep]
            px = (pixel % size[0]).astype(np.float64)[:, None] + (0.5 + offset[0])
            py = (pixel // size[0]).astype(np.float64)[:, None] + (0.5 + offset[1])
            edge = dx[triangle] * (py - ty[triangle][:, a]) - dy[triangle] * (px - tx[triangle][:, a])
            inside = (edge > 0) | ((edge == 0) & owned[triangle])
            weights = edge / np.abs(area[triangle])[:, None]
            depth = (weights * tz[triangle]).sum(axis=1)
            distance = edge / length[triangle]
            in_range = (depth >= 0.0) & (depth <= 1.0)
            covered = inside.all(axis=1) & in_range
            expanded = (distance > -EDGE_EPSILON).all(axis=1)
            near_open = ((np.abs(distance) < EDGE_EPSILON) & open_edges[triangle]).any(axis=1)
            outside_only_open = (inside | open_edges[triangle]).all(axis=1)  # not across a continued edge
            near_clip = clip_doubt[triangle] & ((np.abs(depth) < DEPTH_EPSILON) | (np.abs(depth - 1.0) < DEPTH_EPSILON))
            maybe = expanded & ((covered & near_open) | (~covered & near_open & outside_only_open) | near_clip)
            parts.append(_Fragments(triangle, pixel, weights, depth, covered, maybe))
    if not parts:
        empty = np.zeros(0, np.int64)
        return _Fragments(empty, empty, np.zeros((0, 3)), np.zeros(0), empty.astype(bool), empty.astype(bool))
    return _Fragments(*(np.concatenate([getattr(p, f.name) for p in parts])
                        for f in dataclasses.fields(_Fragments)))


def _resolve(fragments: _Fragments, pixels: int
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The depth test per pixel: (covered, reliable, depth, winning triangle, its barycentrics)."""
    covered = np.zeros(pixels, bool)
    reliable = np.ones(pixels, bool)
    depth = np.ones(pixels)
    winner = np.zeros(pixels, np.int64)
    weights = np.full((pixels, 3), 1.0 / 3.0)
    drawn = fragments.covered
    # the winner: least depth, ties to the triangle drawn first
    order = np.lexsort((fragments.triangle[drawn], fragments.depth[drawn], fragments.pixel[drawn]))
    pixel = fragments.pixel[drawn][order]
    first = np.ones(len(pixel), bool)
    first[1:] = pixel[1:] != pixel[:-1]
    chosen = np.flatnonzero(drawn)[order[first]]
    won = fragments.pixel[chosen]
    covered[won] = True
    depth[won] = fragments.depth[chosen]
    winner[won] = fragments.triangle[chosen]
    weights[won] = fragments.weights[chosen]
    # a second covered fragment at (almost) the winner's depth: either may win on a GPU
    runner_up = np.full(pixels, np.inf)
    second = np.flatnonzero(drawn)[order[~first]]
    np.minimum.at(runner_up, fragments.pixel[second], fragments.depth[second])
    reliable &= ~(runner_up - depth < DEPTH_EPSILON)
    # a fragment whose coverage is uncertain, in front of (or near) what the pixel shows
    maybe = fragments.maybe
    threshold = np.where(covered, depth, np.inf)[fragments.pixel[maybe]] + DEPTH_EPSILON
    doubtful = fragments.pixel[maybe][fragments.depth[maybe] < threshold]
    reliable[doubtful] = False
    return covered, reliable, depth, winner, weights
