"""The mesh a geometry clipmap draws (NumPy only): nested square rings of grid levels, encoded for
:func:`watergraph.nodes.clipmap.clipmap_world_xz`.

Signature and use::

    geometry = clipmap_geometry(levels=7, half_cells=32, spacing=0.5)   # ClipmapGeometry
    geometry.vertices  # (N, 8) float32: position xyz, normal xyz, uv (MESH_BUFFER_LAYOUT)
    geometry.indices   # (3 T,) uint32, counter-clockwise seen from +y

Level ``L`` (0 = finest) is a grid of spacing ``s_L = spacing * 2**L`` over the integer indices
``i, j`` in ``[-E, E]`` with ``E = half_cells + 2``; every level but the finest leaves out the
open square ``|i|, |j| < half_cells / 2``, which the next finer level covers. Each vertex carries:

* ``position = (i * s_L, 0, j * s_L)``: where the vertex sits for a clipmap centred at the origin (m);
* ``normal = (0, 1, 0)``;
* ``uv = (s_L, +half_cells * s_L)`` on every level but the outermost, whose ``uv.y`` is
  ``-half_cells * s_L``: the level's spacing (m) and the half-size (m) of the square its grid is
  clamped to (around the next coarser level's snapped centre; around the centre itself for the
  outermost level, the sign saying which).

So the shader needs no clipmap parameter of its own: the mesh says everything. The two extra cells
on every side are slack: the grid is snapped to ``2 s_L`` around the camera while the square it
must cover is snapped to ``4 s_L``; the vertices that fall outside the square are clamped onto its
edge, where their triangles have no area. The JS helper ``clipmap_geometry.js`` beside this module
builds the same arrays, in the same order, as a ``THREE.BufferGeometry``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import watergraph as wg

SLACK_CELLS = 2
"""Cells of each level's grid beyond the square it shows, on every side (see the module docstring)."""


@dataclass(frozen=True)
class ClipmapGeometry:
    """The clipmap mesh: interleaved vertices (position, normal, uv; 32 bytes) and a triangle list."""

    vertices: np.ndarray  # (N, 8) float32
    indices: np.ndarray  # (3 T,) uint32
    level_starts: tuple[int, ...]  # first vertex of each level, then the vertex count
    spacing: float
    half_cells: int

    @property
    def levels(self) -> int:
        return len(self.level_starts) - 1

    def level_of_vertices(self) -> np.ndarray:
        """The level (0 = finest) of every vertex."""
        return np.repeat(np.arange(self.levels), np.diff(self.level_starts))

    def grid_indices(self) -> np.ndarray:
        """(N, 2) the integer grid indices (i, j) of every vertex in its own level."""
        return np.rint(self.vertices[:, [0, 2]] / self.vertices[:, 6:7]).astype(np.int64)


def level_vertex_count(level: int, half_cells: int) -> int:
    """Vertices of one level: (2E + 1)^2 on the finest, minus the (half_cells - 1)^2 of the hole elsewhere."""
    side = 2 * (half_cells + SLACK_CELLS) + 1
    return side * side - (0 if level == 0 else (half_cells - 1) ** 2)


def _check(levels: int, half_cells: int, spacing: float) -> None:
    if not isinstance(levels, int) or not 1 <= levels <= 16:
        raise wg.WatergraphError("clipmap levels out of range", expected="an int in [1, 16]", found=repr(levels))
    if not isinstance(half_cells, int) or half_cells < 10 or half_cells % 2:
        raise wg.WatergraphError("clipmap half_cells must be an even int of at least 10 (the morph band is "
                                 "half_cells / 2 - 4 cells wide)", expected="10, 12, 14, ...", found=repr(half_cells))
    if not (isinstance(spacing, float | int) and spacing > 0 and math.frexp(spacing)[0] == 0.5):
        raise wg.WatergraphError("clipmap spacing must be a power of two (m), so that every vertex position is "
                                 "exact in float32", expected="..., 0.25, 0.5, 1.0, 2.0, ...", found=repr(spacing))


def clipmap_geometry(levels: int = 7, half_cells: int = 32, spacing: float = 0.5) -> ClipmapGeometry:
    """The clipmap mesh: ``levels`` levels, each showing ``2 half_cells`` cells per side, the finest
    ``spacing`` (m, a power of two) apart. The outermost level reaches ``half_cells * spacing *
    2**(levels - 1)`` m from the centre. Vertex order: level by level, finest first; in a level,
    rows of increasing j (z), each of increasing i (x), the hole's vertices left out."""
    _check(levels, half_cells, spacing)
    extent = half_cells + SLACK_CELLS
    hole = half_cells // 2
    steps = np.arange(-extent, extent + 1)
    grid_i, grid_j = np.meshgrid(steps, steps)  # rows of constant j
    i, j = grid_i.reshape(-1), grid_j.reshape(-1)
    in_hole = (np.abs(i) < hole) & (np.abs(j) < hole)
    # Quads by their lower corner; a quad is in the hole when all four corners are on or inside its edge.
    qi, qj = i[(i < extent) & (j < extent)], j[(i < extent) & (j < extent)]
    quad_in_hole = (qi >= -hole) & (qi + 1 <= hole) & (qj >= -hole) & (qj + 1 <= hole)
    blocks, triangles, starts = [], [], [0]
    for level in range(levels):
        keep = np.ones_like(in_hole) if level == 0 else ~in_hole
        number = np.full(i.shape, -1, np.int64)
        number[keep] = starts[-1] + np.arange(int(keep.sum()))
        quads = np.ones_like(quad_in_hole) if level == 0 else ~quad_in_hole
        a = number[(qj[quads] + extent) * (2 * extent + 1) + qi[quads] + extent]
        c = number[(qj[quads] + 1 + extent) * (2 * extent + 1) + qi[quads] + extent]
        b, d = a + 1, c + 1  # (i + 1, j) and (i + 1, j + 1): kept, so next in their rows
        triangles.append(np.stack([a, c, b, b, c, d], axis=1).reshape(-1))
        step = float(spacing) * 2.0 ** level
        block = np.zeros((int(keep.sum()), 8), np.float32)
        block[:, 0], block[:, 2] = i[keep] * step, j[keep] * step
        block[:, 4] = 1.0
        block[:, 6] = step
        block[:, 7] = half_cells * step * (1.0 if level < levels - 1 else -1.0)
        blocks.append(block)
        starts.append(starts[-1] + len(block))
    indices = np.concatenate(triangles)
    assert indices.min() >= 0  # every quad corner is a kept vertex (the hole's edge stays)
    return ClipmapGeometry(np.concatenate(blocks), indices.astype(np.uint32), tuple(starts), float(spacing),
                           half_cells)
