"""Hull-mask inputs for the harness: a hull's closed volume as a mesh, and its depth from a camera.

A material that masks water inside hulls (``watergraph.nodes.hull``) reads a depth texture of the
hull volumes' front faces, rendered from its own camera. The harness makes that texture here:

* :func:`prism_mesh`: a closed prism (an outline in xz extruded from ``bottom`` to ``top``, both
  ends capped), faces wound counter-clockwise seen from outside, in the mesh layout of
  :mod:`.mesh`; :func:`placed` moves it by a model matrix.
* :func:`rasterise_depth`: its window depth in one clip-space convention, rasterised in NumPy at
  pixel centres (the nearest face wins; 1.0 where it covers nothing): the texture moderngl, wgpu and
  the raw WebGL2 / WebGPU pages are given. The three.js backends instead render the same mesh in
  the page with the helper users call (``nodes/hull_mask.js``), so that helper is what they test.

The harness knows no water node: the outline is the caller's (the boat example's hull points).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import InputError
from .mesh import Mesh


def prism_mesh(outline_xz: Sequence[tuple[float, float]], bottom: float, top: float) -> Mesh:
    """The closed volume of ``outline_xz`` (the corners of a convex polygon, in any order: they are
    sorted around their centroid) between heights ``bottom`` and ``top`` (m)."""
    points = np.asarray(outline_xz, dtype=np.float64)
    centre = points.mean(axis=0)
    order = np.argsort(np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0]))
    ring = points[order]
    n = len(ring)
    vertices: list[list[float]] = []
    indices: list[int] = []

    def add(position: tuple[float, float, float], normal: tuple[float, float, float]) -> int:
        vertices.append([*position, *normal, 0.0, 0.0])
        return len(vertices) - 1

    for height, up in ((top, 1.0), (bottom, -1.0)):  # the lid and the keel, fans around the centre
        middle = add((centre[0], height, centre[1]), (0.0, up, 0.0))
        rim = [add((x, height, z), (0.0, up, 0.0)) for x, z in ring]
        for i in range(n):
            a, b = rim[i], rim[(i + 1) % n]
            indices += [middle, a, b]  # wound outward by _facing_outward
    for i in range(n):
        (x0, z0), (x1, z1) = ring[i], ring[(i + 1) % n]
        edge = np.array([x1 - x0, z1 - z0])
        outward = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
        if outward @ (np.array([x0, z0]) - centre) < 0:
            outward = -outward
        normal = (float(outward[0]), 0.0, float(outward[1]))
        quad = [add((x0, bottom, z0), normal), add((x1, bottom, z1), normal), add((x1, top, z1), normal),
                add((x0, top, z0), normal)]
        indices += [quad[0], quad[1], quad[2], quad[0], quad[2], quad[3]]
    mesh = Mesh(np.asarray(vertices, np.float32), np.asarray(indices, np.uint32))
    return _facing_outward(mesh)


def _facing_outward(mesh: Mesh) -> Mesh:
    """Flip any triangle whose winding disagrees with its stored outward normal (counter-clockwise
    seen from outside is front-facing, as three.js and the GPU backends cull by default)."""
    triangles = mesh.indices.reshape(-1, 3).copy()
    p = mesh.vertices[:, 0:3].astype(np.float64)
    a, b, c = p[triangles[:, 0]], p[triangles[:, 1]], p[triangles[:, 2]]
    wound = np.cross(b - a, c - a)
    stored = mesh.vertices[triangles[:, 0], 3:6]
    backwards = np.einsum("ij,ij->i", wound, stored) < 0
    triangles[backwards] = triangles[backwards][:, ::-1]
    return Mesh(mesh.vertices, triangles.reshape(-1).astype(np.uint32))


def placed(mesh: Mesh, model: np.ndarray) -> Mesh:
    """``mesh`` with its positions and normals moved by the 4x4 ``model`` matrix (rigid motions)."""
    vertices = mesh.vertices.copy()
    positions = np.c_[vertices[:, 0:3].astype(np.float64), np.ones(len(vertices))] @ np.asarray(model).T
    vertices[:, 0:3] = positions[:, :3]
    vertices[:, 3:6] = vertices[:, 3:6].astype(np.float64) @ np.asarray(model)[:3, :3].T
    return Mesh(vertices, mesh.indices)


def rasterise_depth(mesh: Mesh, inputs: dict[str, Any], size: tuple[int, int], convention: str) -> np.ndarray:
    """Window depth (H, W) float32, top row first, of ``mesh`` (world space) seen through ``inputs``'
    ``view`` and ``projection``: per pixel centre the nearest covering triangle's depth, 1.0 elsewhere.

    Depth is affine in screen space, so it is interpolated with screen-space barycentrics; pixels on
    a shared edge belong to both triangles (the nearer depth wins; inside a closed volume both faces
    of an edge lie at the same depth there).
    """
    width, height = size
    clip_from_world = np.asarray(inputs["projection"], np.float64) @ np.asarray(inputs["view"], np.float64)
    positions = np.c_[mesh.vertices[:, 0:3].astype(np.float64), np.ones(len(mesh.vertices))]
    clip = positions @ clip_from_world.T
    if (clip[:, 3] <= 1e-6).any():
        raise InputError("a hull vertex lies behind the camera", expected="a hull in front of the camera",
                         found=f"clip w down to {clip[:, 3].min():.3g}")
    ndc = clip[:, :3] / clip[:, 3:4]
    screen_x = (ndc[:, 0] * 0.5 + 0.5) * width
    screen_y = (0.5 - ndc[:, 1] * 0.5) * height  # rows from the top
    depth = ndc[:, 2] * 0.5 + 0.5 if convention == "gl" else ndc[:, 2]
    result = np.ones((height, width), np.float64)
    for a, b, c in mesh.indices.reshape(-1, 3):
        xs, ys = screen_x[[a, b, c]], screen_y[[a, b, c]]
        area = (xs[1] - xs[0]) * (ys[2] - ys[0]) - (xs[2] - xs[0]) * (ys[1] - ys[0])
        if abs(area) < 1e-12:
            continue
        left, right = max(int(np.floor(xs.min())), 0), min(int(np.ceil(xs.max())), width)
        top, bottom = max(int(np.floor(ys.min())), 0), min(int(np.ceil(ys.max())), height)
        if left >= right or top >= bottom:
            continue
        px, py = np.meshgrid(np.arange(left, right) + 0.5, np.arange(top, bottom) + 0.5)
        w0 = ((xs[1] - px) * (ys[2] - py) - (xs[2] - px) * (ys[1] - py)) / area
        w1 = ((xs[2] - px) * (ys[0] - py) - (xs[0] - px) * (ys[2] - py)) / area
        w2 = 1.0 - w0 - w1
        inside = (w0 >= 0) & (w1 >= 0) & (w2 >= 0)
        z = w0 * depth[a] + w1 * depth[b] + w2 * depth[c]
        window = result[top:bottom, left:right]
        np.copyto(window, np.minimum(window, z), where=inside & (z >= 0.0) & (z <= 1.0))
    return result.astype(np.float32)


__all__ = ["placed", "prism_mesh", "rasterise_depth"]
