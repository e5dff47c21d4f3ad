"""The procedural foam texture: a deterministic, seamlessly tiling pattern of foam cells and bubbles.

Foam on water is a web of thin films between bubbles of many sizes, thickest where it is fresh.
:func:`foam_intensity` models that as the edges of two octaves of Worley cells (the distance to
the second-nearest feature point minus the nearest, small along cell borders) plus small round
bubble rims, under a slowly varying density. Every term is a function on the torus [0, 1)^2 (feature
points wrapped around both edges, density from sines of whole frequencies), so the pattern tiles
without a seam: :func:`foam_intensity` at ``u + 1`` is its value at ``u``, exactly.

The generator is seeded (``numpy.random.default_rng``), so the same ``size`` and ``seed`` give the
same bytes on every machine. ``examples/web/make_foam_texture.py`` writes it as the demo's PNG;
the harness's test scene (``fixtures.scene_inputs``) feeds it to graphs that read ``foam_texture``.
"""

from __future__ import annotations

import numpy as np

FOAM_TEXTURE_SIZE = 256
FOAM_SEED = 16
# (feature points a side, width of the film along the cell borders in cell units, weight)
_CELL_OCTAVES = ((5, 0.10, 0.8), (13, 0.14, 0.5))
_BUBBLES = 11  # one bubble per cell of an 11 x 11 grid, with a random radius


def _jittered_points(rng: np.random.Generator, count: int) -> np.ndarray:
    """One random point in each cell of a ``count`` x ``count`` grid over the unit square."""
    cells = np.stack(np.meshgrid(np.arange(count), np.arange(count), indexing="ij"), axis=-1).reshape(-1, 2)
    return (cells + rng.uniform(0.1, 0.9, cells.shape)) / count


def _wrapped_distance(u: np.ndarray, v: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Distance on the unit torus from each (u, v) to ``point``."""
    du, dv = np.abs(u - point[0]), np.abs(v - point[1])
    du, dv = np.minimum(du, 1.0 - du), np.minimum(dv, 1.0 - dv)
    return np.sqrt(du * du + dv * dv)


def _smooth(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def foam_intensity(u: np.ndarray, v: np.ndarray, seed: int = FOAM_SEED) -> np.ndarray:
    """Foam cover in [0, 1] at texture coordinates (u, v) (any real values: the pattern has period 1)."""
    u, v = np.mod(np.asarray(u, np.float64), 1.0), np.mod(np.asarray(v, np.float64), 1.0)
    u, v = np.broadcast_arrays(u, v)
    rng = np.random.default_rng(seed)
    total = np.zeros(u.shape)
    for count, width, weight in _CELL_OCTAVES:
        first, second = np.full(u.shape, np.inf), np.full(u.shape, np.inf)
        for point in _jittered_points(rng, count):
            d = _wrapped_distance(u, v, point) * count
            second = np.where(d < first, first, np.minimum(second, d))
            first = np.minimum(first, d)
        total = np.maximum(total, weight * _smooth(1.0 - (second - first) / width))  # 0 on a cell border
    points = _jittered_points(rng, _BUBBLES)
    radii = rng.uniform(0.08, 0.3, len(points)) / _BUBBLES
    for point, radius in zip(points, radii, strict=True):  # the bright rim of a bubble
        rim = _smooth(1.0 - np.abs(_wrapped_distance(u, v, point) - radius) * _BUBBLES / 0.05)
        total = np.maximum(total, 0.55 * rim)
    # density: fresh, thick foam in patches; sines of whole frequencies keep the period 1
    phase = rng.uniform(0.0, 2.0 * np.pi, 3)
    density = (np.sin(2 * np.pi * u + phase[0]) * np.sin(2 * np.pi * 2 * v + phase[1])
               + 0.5 * np.sin(2 * np.pi * (3 * u - 2 * v) + phase[2])) / 1.5  # in [-1, 1]
    return np.clip(total * (0.8 + 0.2 * density) + 0.12 * _smooth(density * 2.0), 0.0, 1.0)


def foam_texture_rgba8(size: int = FOAM_TEXTURE_SIZE, seed: int = FOAM_SEED) -> np.ndarray:
    """The foam texture as (size, size, 4) uint8, top row first: grey foam cover, alpha 255.

    Texel (row, column) holds :func:`foam_intensity` at its centre, u = (column + 0.5) / size and
    v = 1 - (row + 0.5) / size (the watergraph convention: v grows upwards, row 0 is the top).
    """
    centres = (np.arange(size) + 0.5) / size
    u, v = np.meshgrid(centres, 1.0 - centres)
    grey = np.rint(foam_intensity(u, v, seed) * 255.0).astype(np.uint8)
    return np.dstack([grey, grey, grey, np.full_like(grey, 255)])


def foam_texture(size: int = FOAM_TEXTURE_SIZE, seed: int = FOAM_SEED) -> np.ndarray:
    """:func:`foam_texture_rgba8` as float32 in [0, 1]: what a renderer uploads (exactly those 8-bit texels)."""
    return foam_texture_rgba8(size, seed).astype(np.float32) / np.float32(255.0)
