"""Clipmap ocean surface: nested grid levels that follow a centre (the camera), snapped so that no
vertex swims and geomorphed so that no crack or pop shows.

Signature and use::

    clipmap_world_xz(grid_position: vec3, level: vec2, centre_xz: vec2) -> vec3  # (x, z, morph)

    surface = clipmap_world_xz(wg.vertex_position(), wg.vertex_uv(), wg.camera_position().xz)
    rest = surface.xy                                       # world x, z (m) of the water particle
    position = wg.vec3(rest.x, 0.0, rest.y) + gerstner_offset(rest, wg.time(), 1.0)

The mesh is :func:`watergraph.nodes.clipmap_geometry.clipmap_geometry` (Python) or
``clipmapGeometry`` of ``clipmap_geometry.js`` (three.js), drawn with an identity model matrix: the
node places every vertex in world space itself. Its attributes encode the level (see
:mod:`.clipmap_geometry`): ``position = (i s, 0, j s)``, ``uv = (s, +-B)`` with ``s`` the level's
spacing and ``B = half_cells * s`` the half-size of the square the level shows.

What the node does, for a vertex at integer index (i, j) of a level of spacing s, centre c:

1. **Snap**: the level's grid is centred on ``c_L = round(c / 2s) * 2s``, so the vertex sits on the
   world lattice ``g = c_L + (i, j) s``, a multiple of s. Moving the centre by less than a step
   moves no vertex; a step of 2s moves the grid by a whole period of the next coarser lattice.
2. **Morph**: in the level's outer band, between Chebyshev distances ``r0 = B/2 + 1.5 s`` and
   ``r1 = B - 2.5 s`` from the centre, the vertices at odd indices slide by ``-s * morph`` towards
   their even neighbour, so that at ``morph = 1`` the grid *is* the coarser level's (spacing 2s).
   ``morph`` depends on the world position and the centre only, continuously: no pop.
3. **Clamp** to the square of half-size B around the next coarser level's snapped centre
   ``c_L+1 = round(c / 4s) * 4s``: that square is exactly the hole the coarser level leaves, its edge
   lies on the coarser lattice, and every vertex at or beyond it has ``morph = 1``; so the fine edge
   shows exactly the coarse edge's vertices (no T-junction), and the vertices outside fold onto it
   (their triangles have no area). The outermost level instead clamps to the square of half-size B
   around the centre itself and does not morph: its outer edge follows the centre continuously.

Why these radii: the centre is within s of c_L and within 2s of c_L+1. The hole's edge is at most
``B/2 + s`` from the centre (there ``morph = 0``, matching the finer level's fully morphed edge);
the square's edge at least ``B - 2s`` (there ``morph = 1``); each radius keeps half a cell of slack
so that ``morph`` is exactly 0 or 1 there on every target despite rounding. Every position before
the morph and every clamped one is a short binary fraction, exact in float32 for |x|, |z| below
``2**24 * spacing``, so shared edges give bit-identical positions on every backend.
"""

from __future__ import annotations

import watergraph as wg

from ._glossary import documented


def _snapped(centre_xz: wg.Value, step: wg.Value) -> wg.Value:
    """The multiple of ``step`` nearest to ``centre_xz`` (per axis)."""
    return wg.floor(centre_xz / step + 0.5) * step


def _grid_index_and_lattice(grid_position: wg.Value, spacing: wg.Value, centre_xz: wg.Value
                            ) -> tuple[wg.Value, wg.Value]:
    """The vertex's integer grid index (i, j), rounded so that a loose division cannot move it, and
    its lattice point: the level's centre snapped to 2 s, plus (i, j) s (exact: small integers times
    a power of two, added to a multiple of 2 s)."""
    index = wg.floor(grid_position.xz / spacing + 0.5).named("grid_index")
    return index, _snapped(centre_xz, spacing * 2.0) + index * spacing


# The parameters of both nodes (the clipmap mesh's attributes and the followed point), for their docstrings.
_ARGS = {
    "grid_position": "the mesh's vertex position, (i s, 0, j s) for the vertex's grid index (i, j) (m).",
    "level": "the mesh's vertex uv, (level spacing s, signed half-size of the level's square) (m).",
    "centre_xz": "the world (x, z) the clipmap follows, usually the camera's (m).",
}


@wg.function
@documented(args=_ARGS)
def clipmap_lattice_xz(grid_position: wg.vec3, level: wg.vec2, centre_xz: wg.vec2) -> wg.vec2:
    """World (x, z) of a clipmap vertex on its level's snapped lattice, before the morph and clamp.

    Returns:
        the lattice point (i, j) s + the level's snapped centre, a multiple of s (m).
    """
    return _grid_index_and_lattice(grid_position, level.x, centre_xz)[1]


@wg.function
@documented(args=_ARGS)
def clipmap_world_xz(grid_position: wg.vec3, level: wg.vec2, centre_xz: wg.vec2) -> wg.vec3:
    """World (x, z) of a clipmap vertex after snapping, geomorphing and clamping, and its morph factor.

    Returns:
        (x, z, morph): the vertex's world position on the rest plane (m) and how far it has morphed
        towards the next coarser level's grid, 0 to 1 (unitless). The morph is the vertex's own
        (it is 1 at an odd vertex folded onto an even one whose own may be less): use it per
        vertex, e.g. to fade per-vertex detail; the position is what is continuous.
    """
    spacing = level.x
    inner = (level.y > 0.0).named("has_coarser_level")
    half_size = wg.abs(level.y).named("square_half_size")
    index, lattice = _grid_index_and_lattice(grid_position, spacing, centre_xz)
    lattice = lattice.named("clipmap_lattice")
    odd = wg.mod(index, 2.0)  # 1 where the index is odd: the vertices the coarser grid lacks
    away = wg.abs(lattice - centre_xz)
    distance = wg.max(away.x, away.y).named("centre_distance")  # Chebyshev: the squares are axis-aligned
    ramp_start = half_size * 0.5 + spacing * 1.5
    ramp = wg.saturate((distance - ramp_start) / (half_size * 0.5 - spacing * 4.0))
    morph = wg.select(inner, ramp, 0.0).named("clipmap_morph")
    morphed = lattice - odd * (spacing * morph)
    square_centre = wg.select(inner, _snapped(centre_xz, spacing * 4.0), centre_xz).named("square_centre")
    world = wg.clamp(morphed, square_centre - half_size, square_centre + half_size)
    return wg.vec3(world, morph)
