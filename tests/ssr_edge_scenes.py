"""Analytic scenes with silhouettes for judging the SSR node, and the ground truth it is judged by.

Camera at the origin looking down -z (60 degree fov, square); water (a mirror facet with a chosen
normal) fills the floor plane y = -1 in front of the objects; objects are axis-aligned boxes whose
colour is the screen uv of the pixel that shows them (so an SSR result's red and green say which
pixel it reflected) and whose blue is the box's index. The ground truth is computed here in float64
by intersecting each reflected ray with the boxes, independently of the shader:

* ``visible``: the ray's first hit is a point the camera sees (its depth at its own pixel matches the
  depth buffer there within 1%), so a correct SSR returns that pixel's colour;
* otherwise (no hit, a hit off screen, or a hit the camera cannot see) a correct SSR returns a miss.

Two scenes, one per direction of silhouette:

* ``board``: a thin board whose top edge is above the camera; water facets tilted away from the
  camera send rays that pass just above the board's top edge and behind its silhouette (the depth
  buffer says "board" there, the ray is behind it);
* ``low_wall``: a thick wall below the camera (the camera sees its top face); rays graze its top:
  just below the edge they hit the front face, just above they fly over to the back wall.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from watergraph.harness.fixtures import Camera, window_depth

FLOOR_Y = -1.0
BACK_WALL_Z = -12.0


@dataclass(frozen=True)
class EdgeScene:
    name: str
    boxes: tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...]
    water_normal: tuple[float, float, float]


SCENES = {
    "board": EdgeScene("board", (((-1.2, -1.0, -5.05), (1.2, 0.3, -5.0)),), (0.0, 1.0, -0.12)),
    "board_side": EdgeScene("board_side", (((-1.2, -1.0, -5.05), (1.2, 0.3, -5.0)),), (0.25, 1.0, -0.05)),
    "low_wall": EdgeScene("low_wall", (((-1.5, -1.0, -6.0), (1.5, -0.4, -5.0)),), (0.0, 1.0, 0.0)),
}

NEAR_EXIT = EdgeScene("near_exit", (((-1.5, 2.1, -4.4), (1.5, 2.12, -4.0)),), (0.0, 1.0, 0.5))
"""A thin target near where the reflected rays leave the screen: water facets tilted 27 degrees towards
the camera send the rays up steeply (their 40 m segments end far above the screen), and a plank 2 cm
thick, 2.1 m up and 4.0 to 4.4 m away, seen from below at a grazing angle, catches those from about 3 m
away in a band a few pixels high just under the top edge."""


def projection() -> np.ndarray:
    return Camera(fov_y_degrees=60.0, near=0.1, far=100.0).projection(1.0, "gl")


def _boxes(scene: EdgeScene) -> list[tuple[np.ndarray, np.ndarray]]:
    back = ((-50.0, -50.0, BACK_WALL_Z - 1.0), (50.0, 50.0, BACK_WALL_Z))
    return [(np.array(low), np.array(high)) for low, high in (*scene.boxes, back)]


def first_hit(origin: np.ndarray, direction: np.ndarray, scene: EdgeScene) -> tuple[np.ndarray, np.ndarray]:
    """Distance to the nearest box along each ray (inf: none) and that box's index (-1: none)."""
    best = np.full(direction.shape[:-1], np.inf)
    index = np.full(direction.shape[:-1], -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        for i, (low, high) in enumerate(_boxes(scene)):
            t1 = (low - origin) / direction
            t2 = (high - origin) / direction
            t_near = np.nanmax(np.minimum(t1, t2), axis=-1)
            t_far = np.nanmin(np.maximum(t1, t2), axis=-1)
            hit = (t_far >= t_near) & (t_near > 1e-6) & (t_near < best)
            best = np.where(hit, t_near, best)
            index = np.where(hit, i, index)
    return best, index


def render(scene: EdgeScene, size: int) -> tuple[dict, dict]:
    """The SSR node's inputs for ``scene``, and the truth (water, visible, uv, label per pixel)."""
    p = projection()
    centres = (np.arange(size) + 0.5) / size
    uu, vv = np.meshgrid(centres, 1 - centres)
    dirs = np.stack([(uu * 2 - 1) / p[0, 0], (vv * 2 - 1) / p[1, 1], -np.ones_like(uu)], axis=-1)
    t_box, box = first_hit(np.zeros(3), dirs, scene)
    with np.errstate(divide="ignore"):
        t_floor = np.where(dirs[..., 1] < 0, FLOOR_Y / dirs[..., 1], np.inf)
    water = t_floor < t_box
    view_depth = np.minimum(t_box, t_floor)  # dirs have z = -1: t is the view depth
    color = np.stack([uu, vv, (box + 1) / 8.0, np.ones_like(uu)], axis=-1)
    normal = np.array(scene.water_normal) / np.linalg.norm(scene.water_normal)
    position = np.where(water[..., None], dirs * t_floor[..., None], 0.0)
    inputs = {
        "scene_color": color.astype(np.float32),
        "scene_depth": window_depth(view_depth, p, "gl"),
        "projection": p,
        "inverse_projection": np.linalg.inv(p),
        "camera_near": 0.1,
        "view_position": position.astype(np.float32),
        "view_normal": np.where(water[..., None], normal, 0.0).astype(np.float32),
    }
    # the truth, from float64 geometry: the ray itself and four parallel rays half a pixel (at the
    # nominal hit's depth) beside it; where they disagree, the pixel is ambiguous at the SSR's own
    # resolution and any of their answers is accepted.
    view = position / np.maximum(np.linalg.norm(position, axis=-1, keepdims=True), 1e-12)
    ray = view - 2 * np.sum(view * normal, axis=-1, keepdims=True) * normal
    t_hit, _ = first_hit(position, ray, scene)
    depth_of_hit = np.where(np.isfinite(t_hit), -(position + ray * np.nan_to_num(t_hit, posinf=0.0)[..., None])[..., 2],
                            -position[..., 2])
    half_pixel = (depth_of_hit / (p[1, 1] * size))[..., None]  # half of 2 |z| / (P11 height)
    variants = []
    for offset in ((0, 0, 0), (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0)):
        origin = position + half_pixel * np.array(offset, dtype=float)
        variants.append(_truth(origin, ray, water, view_depth, scene, p, size))
    truth = {"water": water & (ray[..., 1] > 0), "label": variants[0][2]}
    truth["visible"] = np.stack([v[0] for v in variants])
    truth["uv"] = np.stack([v[1] for v in variants])
    truth["label"] = np.where(truth["water"], truth["label"], -1)
    ambiguous = np.any(truth["visible"] != truth["visible"][0], axis=0)
    truth["ambiguous"] = truth["water"] & ambiguous
    return inputs, truth


def _truth(origin: np.ndarray, ray: np.ndarray, water: np.ndarray, view_depth: np.ndarray, scene: EdgeScene,
           p: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(visible, uv, label) of the first hit along each ray: label 0 unseen, else box index + 1."""
    t_hit, hit_box = first_hit(origin, ray, scene)
    point = origin + ray * np.where(np.isfinite(t_hit), t_hit, 0.0)[..., None]
    clip = np.einsum("ij,hwj->hwi", p, np.concatenate([point, np.ones((*point.shape[:2], 1))], axis=-1))
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = clip[..., :2] / clip[..., 3:4] * 0.5 + 0.5
    on_screen = water & np.isfinite(t_hit) & (ray[..., 1] > 0) & np.all((uv > 0) & (uv < 1), axis=-1)
    pixel = np.clip(np.nan_to_num(uv * size).astype(int), 0, size - 1)
    seen_depth = view_depth[size - 1 - pixel[..., 1], pixel[..., 0]]
    visible = on_screen & (np.abs(seen_depth + point[..., 2]) < 0.01 * seen_depth)
    return visible, np.nan_to_num(uv), np.where(visible, hit_box + 1, 0)


def near_edges(truth: dict, radius: int = 3) -> np.ndarray:
    """Water pixels within ``radius`` pixels of a change in the truth (which box, or seen/unseen),
    the ambiguous ones included."""
    label = truth["label"]
    water = label >= 0
    changed = np.zeros_like(water)
    padded = np.pad(label, radius, mode="edge")
    h, w = label.shape
    for dy in range(-radius, radius + 1):
        for dx in range(-radius, radius + 1):
            shifted = padded[radius + dy:radius + dy + h, radius + dx:radius + dx + w]
            changed |= (shifted != label) & (shifted >= 0)
    return water & (changed | truth["ambiguous"])


@dataclass(frozen=True)
class Tally:
    hits: int  # the truth is visible and the SSR landed within 1.5 pixels of it
    misses: int  # the truth is visible and the SSR reported a miss
    false_hits: int  # a confident result anywhere else (wrong pixel, or where the truth is unseen)
    correct_misses: int  # the truth is unseen and the SSR reported a miss

    def __str__(self) -> str:
        return (f"hits {self.hits}, misses {self.misses}, false hits {self.false_hits}, "
                f"correct misses {self.correct_misses}")


def tally(truth: dict, out: np.ndarray, mask: np.ndarray) -> Tally:
    """Classify every pixel of ``mask`` against the truth (landing within 1.5 px of a visible variant:
    the bisection's sub-pixel bracket plus the nearest-texel depth read). A rays heading under the
    water (``truth["water"]`` is False there) is not counted."""
    size = out.shape[0]
    mask = mask & truth["water"]
    confident = out[..., 3] > 0
    visible = truth["visible"]
    landed = np.any(visible & np.all(np.abs(out[..., :2] - truth["uv"]) * size <= 1.5, axis=-1), axis=0)
    all_visible = np.all(visible, axis=0)
    good = confident & landed
    return Tally(
        hits=int(np.sum(good & mask)),
        misses=int(np.sum(~confident & all_visible & mask)),
        false_hits=int(np.sum(confident & ~good & mask)),
        correct_misses=int(np.sum(~confident & ~all_visible & mask)),
    )
