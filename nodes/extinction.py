"""Refraction with per-channel Beer-Lambert extinction: what is seen through the water.

The scene behind the surface is read from ``scene_color`` / ``scene_depth`` (the opaque scene
rendered without water) at the fragment's screen position, optionally offset by the wave normal.
The standard guard rejects an offset sample that lands on geometry in front of the water (it would
smear above-water objects into the water) and falls back to the unoffset position.

The backdrop's view-space position comes from the depth buffer through the inverse projection,
in the target's clip-space depth convention (``wg.view_from_depth``). Light crossing a path of
``d`` metres of water keeps ``exp(-sigma d)`` of each channel; the rest is replaced by the water's
own (in-scattered) fog colour. Depth at the far plane (1.0) is sky: it is left unfogged.

Default coefficients: absorption of pure water from Pope & Fry (1997), "Absorption spectrum
(380-700 nm) of pure water. II. Integrating cavity measurements", Applied Optics 36(33), 8710-8723:
a(650 nm) = 0.340 /m (red), a(550 nm) = 0.0565 /m (green), a(450 nm) = 0.00922 /m (blue). Red dies
within metres (3 m keep 36%) while blue persists (3 m keep 97%). Scattering in natural water adds
to these; scale sigma up for murky water.
"""

from __future__ import annotations

import watergraph as wg

from .projection import project_to_uv

PURE_WATER_ABSORPTION = (0.340, 0.0565, 0.00922)
"""Per-channel absorption coefficients (1/m) of pure water for red, green and blue."""


@wg.function
def backdrop_position(uv: wg.vec2) -> wg.vec3:
    """View-space position of the opaque scene seen at ``uv``.

    Args:
        uv: screen position, origin bottom-left (uv, [0, 1]).

    Returns:
        the scene point behind the water in view space (m).

    Textures:
        scene_depth: window depth of the scene without water (depth, [0, 1]).

    Builtins:
        inverse_projection: clip space to view space.
    """
    depth = wg.texture("scene_depth", "depth", doc="window depth of the scene without water, in [0, 1]")
    return wg.view_from_depth(uv, depth.sample(uv), wg.inverse_projection())


@wg.function
def transmittance(path_length: wg.float, sigma: wg.vec3) -> wg.vec3:
    """Beer-Lambert: the fraction of each channel left after ``path_length`` metres.

    Args:
        path_length: distance the light travels through water (m).
        sigma: extinction coefficient per channel, e.g. :data:`PURE_WATER_ABSORPTION` (1/m).

    Returns:
        exp(-sigma path_length) per channel (fraction, [0, 1]).
    """
    return wg.exp(-sigma * path_length)


@wg.function
def refraction(view_point: wg.vec3, world_normal: wg.vec3, offset_strength: wg.float, sigma: wg.vec3,
               fog_color: wg.vec3) -> wg.vec3:
    """The scene seen through the water surface at ``view_point``, extinguished and fogged.

    Args:
        view_point: the water surface point in view space (m).
        world_normal: the wave normal in world space (unit vector).
        offset_strength: screen uv offset per unit of the normal's xz (uv per unit normal).
        sigma: extinction coefficient per channel (1/m).
        fog_color: colour of the light the water scatters in (linear RGB).

    Returns:
        the refracted scene colour (linear RGB); sky (depth 1) is left unfogged.

    Textures:
        scene_color: the scene rendered without water (linear RGB).
        scene_depth: window depth of the scene without water (depth, [0, 1]).

    Builtins:
        inverse_projection: clip space to view space.
        projection: view space to clip space.
    """
    scene_color = wg.texture("scene_color", "color", doc="the scene rendered without water")
    scene_depth = wg.texture("scene_depth", "depth", doc="window depth of the scene without water, in [0, 1]")
    screen = project_to_uv(view_point)
    offset_uv = screen + world_normal.xz * offset_strength
    # The guard: keep the offset only where what it lands on lies behind the water surface.
    lands_behind = backdrop_position(offset_uv).z < view_point.z
    uv = wg.select(lands_behind, offset_uv, screen)
    depth = scene_depth.sample(uv)
    backdrop = wg.view_from_depth(uv, depth, wg.inverse_projection())
    path_length = wg.distance(backdrop, view_point)
    kept = transmittance(path_length, sigma)
    color = scene_color.sample(uv).rgb
    fogged = color * kept + fog_color * (1.0 - kept)
    is_sky = depth >= 1.0
    return wg.select(is_sky, color, fogged)
