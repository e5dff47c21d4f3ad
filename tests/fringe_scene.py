"""The fringe scene: a dark card close to the camera in front of a black far hillside that a bright
distance fog turns pale, rendered (a) with 4x MSAA resolved before the fog and (b) single-sampled.

The card (grey 0.25, 3 m away) is a square turned by 30 degrees, so that its silhouette crosses
pixels at every coverage; the hillside (black, 90 m) fills the rest. Fog: distance fog (no height
falloff), density 0.02 /m, colour 0.9: the card keeps 94% of its colour (0.29 fogged), the hillside
16% (0.76 fogged).

(a) MSAA: each pixel's colour is the mean of 4 samples (the rotated-grid pattern of D3D's standard
4x), and its depth the nearest sample's (a depth resolve by min; with a sample-0 resolve the fringe
falls on the pixels whose sample 0 is covered). An edge pixel then mixes the card with the *unfogged*
black hillside and is fogged as if it were all card: darker than both.
(b) single sample at the pixel centre: every pixel is card or hillside and is fogged by its own
depth; FXAA after the fog blends fogged colours only.

A fringe pixel is a silhouette pixel (one whose 4 samples or 3x3 neighbourhood disagree) darker than
both the fogged card and the fogged hillside by more than :data:`MARGIN` (0.05, 13/255: above any
backend's filtering error). The count (a) must show is predicted in closed form: a pixel of coverage
c has colour 0.25 c, depth the card's, and after the fog ``0.25 c T + 0.9 (1 - T)`` with T = exp(-0.06):
below ``0.29 - 0.05`` exactly when ``c < 0.79``.
"""

from __future__ import annotations

import math

import numpy as np

from watergraph.harness.fixtures import Camera, window_depth

CARD_GREY, HILL_GREY, FOG_GREY = 0.25, 0.0, 0.9
CARD_DEPTH, HILL_DEPTH = 3.0, 90.0
DENSITY = 0.02
MARGIN = 0.05
MSAA_4X = ((-2 / 16, -6 / 16), (6 / 16, -2 / 16), (-6 / 16, 2 / 16), (2 / 16, 6 / 16))
FOG_UNIFORMS = {"fog_density": DENSITY, "fog_height_falloff": 0.0, "fog_base_height": 0.0,
                "fog_color": (FOG_GREY,) * 3}


def on_card(x: np.ndarray, y: np.ndarray, width: int, height: int) -> np.ndarray:
    """Whether the screen point (pixels, y up) sees the card: a square of half-size 0.3 height, turned."""
    cx, cy, half, angle = width * 0.5, height * 0.5, 0.3 * height, math.radians(30.0)
    dx, dy = x - cx, y - cy
    u = dx * math.cos(angle) + dy * math.sin(angle)
    v = -dx * math.sin(angle) + dy * math.cos(angle)
    return (np.abs(u) < half) & (np.abs(v) < half)


def scene(size: tuple[int, int], multisampled: bool, convention: str) -> tuple[dict, np.ndarray]:
    """The fog pass's inputs (``scene_color``, ``scene_depth``, camera) and each pixel's coverage."""
    width, height = size
    camera = Camera(position=(0.0, 0.0, 0.0), target=(0.0, 0.0, -1.0))
    projection = camera.projection(width / height, convention)
    cols, rows = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    y_up = height - rows
    offsets = MSAA_4X if multisampled else ((0.0, 0.0),)
    samples = np.stack([on_card(cols + dx, y_up + dy, width, height) for dx, dy in offsets])
    coverage = samples.mean(axis=0)
    grey = CARD_GREY * coverage + HILL_GREY * (1 - coverage)
    depth = np.where(samples.any(axis=0), CARD_DEPTH, HILL_DEPTH)  # the nearest sample's depth
    colour = np.concatenate([np.repeat(grey[..., None], 3, axis=2), np.ones((height, width, 1))], axis=2)
    view = camera.view_matrix()
    inputs = {
        "scene_color": colour.astype(np.float32), "scene_depth": window_depth(depth, projection, convention),
        "projection": projection, "inverse_projection": np.linalg.inv(projection), "view": view,
        "inverse_view": np.linalg.inv(view), "camera_position": np.array(camera.position), **FOG_UNIFORMS,
    }
    return inputs, coverage


def silhouette(size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Pixels along the card's edge (samples disagree, or the 3x3 neighbourhood does), and the 4x coverage."""
    _, coverage = scene(size, True, "gl")
    partial = (coverage > 0) & (coverage < 1)
    inside = coverage == 1
    padded = np.pad(inside, 1, mode="edge")
    h, w = inside.shape
    neighbours = [padded[1 + dy:1 + dy + h, 1 + dx:1 + dx + w] for dy in (-1, 0, 1) for dx in (-1, 0, 1)]
    mixed = np.any([n != inside for n in neighbours], axis=0)
    return partial | mixed, coverage


def fogged(grey: float, distance: float) -> float:
    """The fog's closed form for a pixel straight ahead (the card and hill are seen nearly so)."""
    keep = math.exp(-DENSITY * distance)
    return grey * keep + FOG_GREY * (1 - keep)


def fringe_count(image: np.ndarray, size: tuple[int, int]) -> int:
    """Silhouette pixels darker than both the fogged card and the fogged hillside by more than MARGIN."""
    edge, _ = silhouette(size)
    darkest = min(fogged(CARD_GREY, CARD_DEPTH), fogged(HILL_GREY, HILL_DEPTH)) - MARGIN
    luma = image[..., :3] @ np.array([0.299, 0.587, 0.114])
    return int(np.sum(edge & (luma < darkest)))


def predicted_msaa_fringe(size: tuple[int, int]) -> int:
    """Closed form for (a): partially covered pixels whose coverage c gives 0.25 c T + 0.9 (1 - T) < 0.29 - 0.05."""
    _, coverage = silhouette(size)
    keep = math.exp(-DENSITY * CARD_DEPTH)
    value = CARD_GREY * coverage * keep + FOG_GREY * (1 - keep)
    limit = min(fogged(CARD_GREY, CARD_DEPTH), fogged(HILL_GREY, HILL_DEPTH)) - MARGIN
    return int(np.sum((coverage > 0) & (coverage < 1) & (value < limit)))
