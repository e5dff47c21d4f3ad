"""The standard test inputs, made with NumPy by ray casting a small analytic scene.

The scene (world space, metres, y up): a water plane at y = 0 over a sloping sandy floor, a grassy
far bank, a red box standing in the water, a yellow box fully under water, and a tree whose
canopy overhangs the water (its underside is magenta, so a reflection of it is easy to find: only
the planar mirror can show it, the main camera never sees it). The sky is a gradient.

Everything a renderer needs comes out of :func:`scene_inputs` in one convention: "gl" (NDC z in
[-1, 1], OpenGL projection) or "zero_one" (WebGPU). The view-space positions are the same in
both; only the depth values and the projection matrices differ, which is the point.

Textures the scene knows by name: ``scene_color``, ``scene_depth``, ``reflection``,
``water_normals`` (a tileable normal map), ``gradient`` and ``tiles`` (convention probes) and
``foam_texture`` (the procedural foam of :mod:`.foam_texture`). Any other texture gets the scene's
image of its kind as a stand-in, unless it is declared ``required=True`` or the caller asks for no
stand-ins (``eval`` and ``conformance`` do, ``given_inputs.py``): then it must be given.

Images follow the watergraph convention: (H, W, C) arrays, top row first. Colour textures are
quantised to 8 bits here, because every renderer uploads them as RGBA8.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..program import Program
from .foam_texture import foam_texture

SKY_HORIZON = np.array([0.80, 0.87, 0.95])
SKY_ZENITH = np.array([0.30, 0.50, 0.85])
SUN = np.array([0.4, 0.8, 0.45]) / np.linalg.norm([0.4, 0.8, 0.45])
DEFAULT_TIME = 1.25


@dataclass(frozen=True)
class Camera:
    position: tuple[float, float, float] = (0.0, 2.2, 7.0)
    target: tuple[float, float, float] = (0.0, 0.2, -4.0)
    fov_y_degrees: float = 50.0
    near: float = 0.1
    far: float = 100.0

    def view_matrix(self) -> np.ndarray:
        """World to view (camera at the origin, looking down -z)."""
        eye = np.array(self.position, dtype=np.float64)
        forward = np.array(self.target, dtype=np.float64) - eye
        forward /= np.linalg.norm(forward)
        right = np.cross(forward, [0.0, 1.0, 0.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        view = np.eye(4)
        view[0, :3], view[1, :3], view[2, :3] = right, up, -forward
        view[:3, 3] = -view[:3, :3] @ eye
        return view

    def projection(self, aspect: float, convention: str) -> np.ndarray:
        """Perspective projection; "gl" maps view depth to NDC z in [-1, 1], "zero_one" to [0, 1]."""
        f = 1.0 / np.tan(np.radians(self.fov_y_degrees) / 2.0)
        n, far = self.near, self.far
        p = np.zeros((4, 4))
        p[0, 0] = f / aspect
        p[1, 1] = f
        p[3, 2] = -1.0
        if convention == "gl":
            p[2, 2] = (far + n) / (n - far)
            p[2, 3] = 2.0 * far * n / (n - far)
        elif convention == "zero_one":
            p[2, 2] = far / (n - far)
            p[2, 3] = far * n / (n - far)
        else:
            raise ValueError(convention)
        return p


@dataclass(frozen=True)
class Box:
    low: tuple[float, float, float]
    high: tuple[float, float, float]
    color: tuple[float, float, float]
    underside: tuple[float, float, float] | None = None


BOXES = (
    Box((-40.0, -4.0, -40.0), (40.0, 0.45, -11.0), (0.33, 0.55, 0.25)),  # far bank
    Box((1.0, -1.5, -4.5), (2.0, 0.8, -3.5), (0.80, 0.18, 0.15)),  # red box standing in the water
    Box((-2.6, -1.6, -2.2), (-1.6, -0.7, -1.2), (0.95, 0.80, 0.15)),  # yellow box under water
    Box((-3.7, -1.0, -6.4), (-3.3, 2.2, -6.0), (0.45, 0.30, 0.18)),  # tree trunk
    Box((-5.2, 1.7, -7.6), (-1.8, 2.6, -4.4), (0.20, 0.50, 0.20), (0.90, 0.15, 0.75)),  # canopy, magenta below
)
HULL_VOLUME = Box((-1.6, -0.7, 0.2), (0.4, 0.6, 1.3), (0.0, 0.0, 0.0))
"""A boat's closed hull volume floating in the water (not drawn in the scene): ``hull_depth`` is
its front-face depth, the input of the hull mask (``watergraph.nodes.hull``)."""
FLOOR_NORMAL = np.array([0.0, 1.0, -0.15]) / np.linalg.norm([0.0, 1.0, -0.15])
FLOOR_POINT = np.array([0.0, -0.35, 6.0])


def sky(direction: np.ndarray) -> np.ndarray:
    up = np.clip(direction[..., 1:2], 0.0, 1.0)
    return SKY_HORIZON * (1.0 - np.sqrt(up)) + SKY_ZENITH * np.sqrt(up)


def trace(origin: np.ndarray, direction: np.ndarray, above_water_only: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Nearest hit along each ray: (distance t, colour). Misses have t = inf and the sky colour."""
    n = direction.shape[0]
    best_t = np.full(n, np.inf)
    color = sky(direction)
    with np.errstate(divide="ignore", invalid="ignore"):
        # the floor plane
        denominator = direction @ FLOOR_NORMAL
        t_floor = ((FLOOR_POINT - origin) @ FLOOR_NORMAL) / denominator
        hit = (t_floor > 1e-4) & (denominator < 0)
        point = origin + direction * t_floor[:, None]
        if above_water_only:
            hit &= point[:, 1] >= 0.0
        checker = (np.floor(point[:, 0]) + np.floor(point[:, 2])) % 2 == 0
        floor_color = np.where(checker[:, None], [0.86, 0.79, 0.60], [0.70, 0.62, 0.46])
        shade = np.clip(FLOOR_NORMAL @ SUN, 0, 1) * 0.8 + 0.2
        closer = hit & (t_floor < best_t)
        best_t = np.where(closer, t_floor, best_t)
        color = np.where(closer[:, None], floor_color * shade, color)
        for box in BOXES:
            low = np.array(box.low)
            high = np.array(box.high)
            t1 = (low - origin) / direction
            t2 = (high - origin) / direction
            t_near = np.max(np.minimum(t1, t2), axis=1)
            t_far = np.min(np.maximum(t1, t2), axis=1)
            hit = (t_far >= t_near) & (t_near > 1e-4)
            point = origin + direction * t_near[:, None]
            if above_water_only:
                hit &= point[:, 1] >= 0.0
            axis = np.argmax(np.minimum(t1, t2), axis=1)
            normal = np.zeros_like(direction)
            normal[np.arange(n), axis] = -np.sign(direction[np.arange(n), axis])
            shade = np.clip(normal @ SUN, 0, 1) * 0.7 + 0.3
            face_color = np.broadcast_to(np.array(box.color), direction.shape).copy()
            if box.underside is not None:
                face_color[normal[:, 1] < -0.5] = box.underside
                shade = np.where(normal[:, 1] < -0.5, 1.0, shade)
            closer = hit & (t_near < best_t)
            best_t = np.where(closer, t_near, best_t)
            color = np.where(closer[:, None], face_color * shade[:, None], color)
    return best_t, color


def _quantise(image: np.ndarray) -> np.ndarray:
    return (np.round(np.clip(image, 0.0, 1.0) * 255.0) / 255.0).astype(np.float32)


def _rgba(rgb: np.ndarray) -> np.ndarray:
    return np.concatenate([rgb, np.ones((*rgb.shape[:2], 1))], axis=2)


def primary_rays(camera: Camera, width: int, height: int, mirror_x: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """World-space ray origins and directions through pixel centres, top row first."""
    cols, rows = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    u = cols / width
    v = 1.0 - rows / height
    if mirror_x:
        u = 1.0 - u
    aspect = width / height
    tan_half = np.tan(np.radians(camera.fov_y_degrees) / 2.0)
    view_dir = np.stack([(2 * u - 1) * tan_half * aspect, (2 * v - 1) * tan_half, -np.ones_like(u)], axis=-1)
    camera_to_world = np.linalg.inv(camera.view_matrix())
    world_dir = view_dir.reshape(-1, 3) @ camera_to_world[:3, :3].T
    world_dir /= np.linalg.norm(world_dir, axis=1, keepdims=True)
    origin = np.broadcast_to(np.array(camera.position, dtype=np.float64), world_dir.shape)
    return origin, world_dir


@dataclass
class Scene:
    """The rendered fixture images at one size (convention-independent parts)."""

    width: int
    height: int
    scene_color: np.ndarray
    view_depth: np.ndarray  # positive distance along -z in view space; inf for sky
    reflection: np.ndarray
    view_position: np.ndarray
    view_normal: np.ndarray
    world_position: np.ndarray  # view_position taken back through the inverse view (the camera where uncovered)
    camera: Camera


_scene_cache: dict[tuple[int, int], Scene] = {}


def render_scene(width: int, height: int, camera: Camera = Camera()) -> Scene:
    """Ray-cast the standard scene (cached per size: every backend gets the very same arrays)."""
    key = (width, height)
    if key in _scene_cache and _scene_cache[key].camera == camera:
        return _scene_cache[key]
    origin, direction = primary_rays(camera, width, height)
    t_scene, color = trace(origin, direction)
    view = camera.view_matrix()
    forward = -view[2, :3]
    view_depth = t_scene * (direction @ forward)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_water = np.where(direction[:, 1] < 0, -origin[:, 1] / direction[:, 1], np.inf)
    covered = np.isfinite(t_water) & (t_water < t_scene) & (t_water * (direction @ forward) < camera.far)
    water_point = origin + direction * np.where(covered, t_water, 0.0)[:, None]
    view_position = (water_point @ view[:3, :3].T + view[:3, 3]) * covered[:, None]
    view_normal = np.broadcast_to(view[:3, :3] @ [0.0, 1.0, 0.0], direction.shape) * covered[:, None]
    inverse_view = np.linalg.inv(view)
    world_position = view_position @ inverse_view[:3, :3].T + inverse_view[:3, 3]

    mirror_origin, mirror_dir = primary_rays(camera, width, height, mirror_x=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_plane = np.where(mirror_dir[:, 1] < 0, -mirror_origin[:, 1] / mirror_dir[:, 1], np.inf)
    on_plane = np.isfinite(t_plane)
    bounce_origin = mirror_origin + mirror_dir * np.where(on_plane, t_plane, 0.0)[:, None]
    bounce_dir = mirror_dir * np.array([1.0, -1.0, 1.0])
    _, bounced = trace(bounce_origin, bounce_dir, above_water_only=True)
    reflection = np.where(on_plane[:, None], bounced, sky(np.abs(mirror_dir)))

    def image(a: np.ndarray) -> np.ndarray:
        return a.reshape(height, width, -1)

    scene = Scene(
        width=width,
        height=height,
        scene_color=_quantise(_rgba(image(color))),
        view_depth=image(view_depth)[:, :, 0],
        reflection=_quantise(_rgba(image(reflection))),
        view_position=image(view_position).astype(np.float32),
        view_normal=image(view_normal).astype(np.float32),
        world_position=image(world_position).astype(np.float32),
        camera=camera,
    )
    _scene_cache[key] = scene
    return scene


def window_depth(view_depth: np.ndarray, projection: np.ndarray, convention: str) -> np.ndarray:
    """Depth-buffer values for positive view depths (sky -> 1.0), in the given convention."""
    z = -np.where(np.isfinite(view_depth), view_depth, 1.0)
    clip_z = projection[2, 2] * z + projection[2, 3]
    clip_w = -z
    ndc = clip_z / clip_w
    depth = ndc * 0.5 + 0.5 if convention == "gl" else ndc
    return np.where(np.isfinite(view_depth), depth, 1.0).astype(np.float32)


def box_entry_depth(box: Box, camera: Camera, width: int, height: int) -> np.ndarray:
    """View depth (positive along -z) where each pixel's ray enters ``box``; inf where it misses."""
    origin, direction = primary_rays(camera, width, height)
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (np.array(box.low) - origin) / direction
        t2 = (np.array(box.high) - origin) / direction
    t_near = np.max(np.minimum(t1, t2), axis=1)
    t_far = np.min(np.maximum(t1, t2), axis=1)
    hit = (t_far >= t_near) & (t_near > 0.0)
    forward = -camera.view_matrix()[2, :3]
    return np.where(hit, t_near * (direction @ forward), np.inf).reshape(height, width)


def normal_map(size: int = 64) -> np.ndarray:
    """A tileable tangent-space normal map (RGB = 0.5 + 0.5 n), from two periodic sine ripples."""
    s = (np.arange(size) + 0.5) / size * 2 * np.pi
    x, y = np.meshgrid(s, s)
    dx = 0.35 * np.cos(3 * x + 2 * y) + 0.2 * np.cos(5 * x - y)
    dy = 0.25 * np.cos(3 * x + 2 * y) * 2 / 3 - 0.2 * np.cos(5 * x - y) / 5
    n = np.stack([-dx, -dy, np.ones_like(x)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return _quantise(_rgba(0.5 + 0.5 * n))


def gradient_texture(width: int = 16, height: int = 8) -> np.ndarray:
    """The convention probe's texture: red grows to the right, green grows *downwards* in memory.

    Row 0 (the first row in memory, the top of the image) has green 0, so a backend that
    flips rows shows it at once.
    """
    cols, rows = np.meshgrid(np.arange(width), np.arange(height))
    red = (cols + 0.5) / width
    green = (rows + 0.5) / height
    return np.stack([red, green, np.full_like(red, 0.25), np.ones_like(red)], axis=-1).astype(np.float32)


def scene_inputs(program: Program, size: tuple[int, int], convention: str = "gl",
                 time: float = DEFAULT_TIME, stand_ins: bool = True) -> dict[str, Any]:
    """Every input ``program`` declares, for the standard scene at ``size`` in one depth convention.

    ``stand_ins=False`` leaves out every texture the scene does not define by name (what ``eval``
    and ``conformance`` ask for: a user's texture must be the user's); the harness's own tests
    keep the stand-ins, which give any texture something real to sample."""
    width, height = size
    scene = render_scene(width, height)
    projection = scene.camera.projection(width / height, convention)
    view = scene.camera.view_matrix()
    inputs: dict[str, Any] = {}
    textures = {
        "scene_color": lambda: scene.scene_color,
        "scene_depth": lambda: window_depth(scene.view_depth, projection, convention),
        "reflection": lambda: scene.reflection,
        "water_normals": normal_map,
        "gradient": gradient_texture,
        "tiles": lambda: gradient_texture(8, 4),
        "hull_depth": lambda: window_depth(box_entry_depth(HULL_VOLUME, scene.camera, width, height), projection,
                                           convention),
        "foam_texture": foam_texture,
    }
    for texture in program.textures:
        if (texture.required or not stand_ins) and texture.name not in textures:
            continue  # no stand-in: its author's image, and only that, will do (inputs.require_textures says so)
        # A texture the fixtures do not know gets the scene's image of its kind: something real to sample.
        fallback = textures["scene_depth"] if texture.kind == "depth" else (lambda: scene.scene_color)
        inputs[texture.name] = textures.get(texture.name, fallback)()
    builtins = {
        "projection": projection,
        "inverse_projection": np.linalg.inv(projection),
        "view": view,
        "inverse_view": np.linalg.inv(view),
        "camera_position": np.array(scene.camera.position),
        "camera_near": scene.camera.near,
        "camera_far": scene.camera.far,
        "time": time,
        "view_position": scene.view_position,
        "view_normal": scene.view_normal,
        "world_position": scene.world_position,
    }
    for name in program.builtins:
        if name in builtins:
            inputs[name] = builtins[name]
    return inputs
