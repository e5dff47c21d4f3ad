"""Depth-aware atmospheric fog: a full-frame pass over the previous pass's colour and the scene depth.

The fog is exponential height fog: density ``rho(y) = density * exp(-falloff * (y - base_height))``
in world space (metres, y up). Along the camera ray from the eye (height ``y_c``) to the point seen
(height ``y_p``, ``d`` metres away) the optical depth has a closed form,

    tau = density * d * exp(-falloff * (y_c - base_height)) * (1 - exp(-k)) / k,   k = falloff * (y_p - y_c),

and the pixel keeps ``exp(-tau)`` of its colour, the rest becoming ``fog_color``. With ``falloff``
0 (or a level ray) ``(1 - exp(-k)) / k`` is 1 and the fog is plain distance fog,
``1 - exp(-density d)``; near ``k = 0`` the quotient is evaluated by its series ``1 - k/2 + k^2/6``
so that no fragment divides by zero.

Sky mask: a depth of 1.0 (the far plane, where nothing was drawn) is the sky and is not fogged: the
sky colour is already what the atmosphere looks like there.

Texture reads per fragment: 1 colour, 1 depth.
"""

from __future__ import annotations

import watergraph as wg

FRAME_COLOR = "frame_color"
"""The previous pass's colour, by the name every post-process graph here reads it under."""
SCENE_DEPTH = "scene_depth"


@wg.function
def fog_optical_depth(distance: wg.float, eye_height: wg.float, point_height: wg.float, density: wg.float,
                      falloff: wg.float, base_height: wg.float) -> wg.float:
    """Optical depth of exponential height fog along a straight segment (closed form, see the module).

    Args:
        distance: length of the segment from the eye to the point (m).
        eye_height: world height of the eye (m).
        point_height: world height of the point (m).
        density: extinction at the base height (1/m).
        falloff: the density falls by e every 1 / falloff metres of height (1/m).
        base_height: the height at which the density is ``density`` (m).

    Returns:
        the optical depth along the segment (unitless; transmittance is exp(-depth)).
    """
    k = falloff * (point_height - eye_height)
    series = 1.0 - k * 0.5 + k * k / 6.0
    quotient = wg.select(wg.abs(k) < 1e-3, series, (1.0 - wg.exp(-k)) / wg.select(k == 0.0, 1.0, k))
    return density * distance * wg.exp(-falloff * (eye_height - base_height)) * quotient


@wg.function
def fogged(color: wg.vec3, depth: wg.float, uv: wg.vec2, density: wg.float, falloff: wg.float,
           base_height: wg.float, fog_color: wg.vec3) -> wg.vec3:
    """``color`` seen through the fog at window depth ``depth`` and screen ``uv``; the sky is kept.

    Args:
        color: the unfogged colour (linear RGB).
        depth: window depth there, 1 = sky (depth, [0, 1]).
        uv: screen position, origin bottom-left (uv, [0, 1]).
        density: extinction at the base height (1/m).
        falloff: the density falls by e every 1 / falloff metres of height (1/m).
        base_height: the height at which the density is ``density`` (m).
        fog_color: the light the fog scatters in (linear RGB).

    Returns:
        the fogged colour (linear RGB).

    Builtins:
        camera_position: the eye in world space.
        inverse_projection: clip space to view space.
        inverse_view: view space to world space.
    """
    view_point = wg.view_from_depth(uv, depth, wg.inverse_projection())
    world_point = (wg.inverse_view() * wg.vec4(view_point, 1.0)).xyz
    eye = wg.camera_position()
    tau = fog_optical_depth(wg.length(view_point), eye.y, world_point.y, density, falloff, base_height)
    transmitted = wg.exp(-tau).named("fog_transmittance")
    is_sky = depth >= 1.0
    return wg.select(is_sky, color, wg.mix(fog_color, color, transmitted))


def fog_uniforms() -> tuple[wg.Value, wg.Value, wg.Value, wg.Value]:
    """The fog's uniforms (density, height falloff, base height, colour), declared on first use.

    Returns:
        density (1/m), falloff (1/m), base height (m) and colour (linear RGB), as graph values.

    Uniforms:
        fog_density: extinction at the base height (1/m, 0..1), default 0.02.
        fog_height_falloff: density falls by e every 1/falloff m (1/m, 0..4), default 0.25.
        fog_base_height: height of the given density (m, -10..10), default 0.
        fog_color: in-scattered light (linear RGB), default (0.78, 0.84, 0.9).
    """
    density = wg.uniform("fog_density", wg.float, 0.02, doc="extinction at the base height, 1/m",
                         range=(0.0, 1.0))
    falloff = wg.uniform("fog_height_falloff", wg.float, 0.25, doc="density falls by e every 1/falloff m",
                         range=(0.0, 4.0))
    base_height = wg.uniform("fog_base_height", wg.float, 0.0, doc="height of the given density, m",
                             range=(-10.0, 10.0))
    color = wg.uniform("fog_color", wg.vec3, (0.78, 0.84, 0.90), doc="in-scattered light, linear RGB")
    return density, falloff, base_height, color


def depth_fog() -> wg.Value:
    """The fog pass: the previous pass's colour, fogged by the scene depth (alpha kept).

    Returns:
        the fogged frame (linear RGBA).

    Uniforms:
        fog_density: extinction at the base height (1/m, 0..1), default 0.02.
        fog_height_falloff: density falls by e every 1/falloff m (1/m, 0..4), default 0.25.
        fog_base_height: height of the given density (m, -10..10), default 0.
        fog_color: in-scattered light (linear RGB), default (0.78, 0.84, 0.9).

    Textures:
        frame_color: the previous pass's colour (linear RGBA).
        scene_depth: window depth of the frame (depth, [0, 1]).

    Builtins:
        camera_position: the eye in world space.
        inverse_projection: clip space to view space.
        inverse_view: view space to world space.
        screen_uv: this fragment's screen position.
    """
    frame = wg.texture(FRAME_COLOR, "color", doc="the previous pass's colour")
    depth = wg.texture(SCENE_DEPTH, "depth", doc="window depth of the frame, in [0, 1]")
    uv = wg.screen_uv()
    source = frame.sample(uv)
    density, falloff, base_height, color = fog_uniforms()
    return wg.vec4(fogged(source.rgb, depth.sample(uv), uv, density, falloff, base_height, color), source.a)


__all__ = ["FRAME_COLOR", "SCENE_DEPTH", "depth_fog", "fog_optical_depth", "fog_uniforms", "fogged"]
