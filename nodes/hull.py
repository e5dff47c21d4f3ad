"""Hull mask: no water inside a boat, however high the crest inside its hull rises.

Signature and usage::

    hull_water_visibility(view_point: vec3, uv: vec2) -> float         # 0 inside a hull, 1 elsewhere
    hull_masked(water: vec3, backdrop: vec3, view_point: vec3) -> vec4  # rgb masked, a = visibility
    color = hull_masked(water, scene_color.sample(wg.screen_uv()).rgb, wg.view_position())  # reads "hull_depth"
    # three.js (hull_mask.js beside this module): mask = createHullMask(w, h); each frame
    #   renderHullMask(renderer, scene, camera, mask); factory option hullDepth: texture(mask.depthTexture)

The water plane runs straight through a floating hull: the depth test alone lets a crest that
rises above the deck inside the hull show through it. The mask is both a texture and a depth
comparison. The application renders each hull's **closed volume** (the outer shell from the keel
up to the gunwale, with a lid over the opening) from the main camera, depth only, into the depth
texture ``hull_depth``; a water fragment is dropped (the scene without water shows instead) where
that volume's nearest face lies in front of it by more than :data:`HULL_DEPTH_MARGIN`.

Why both, and why the front faces alone:

* a coverage mask alone would also erase a wave that passes *in front of* the boat (between it and
  the camera); the depth comparison keeps that wave, because it is nearer than the volume;
* a depth comparison against the scene depth alone cannot tell water inside the hull (in front of
  the deck, so the depth test keeps it) from water outside;
* behind the volume's front face there is only the hull's inside (where water must not be) or
  what the opaque hull itself hides (its walls and floor occlude it), so the back faces are not
  needed: one depth-only render of the hull volumes per frame, no extra colour target.

The comparison is made in view space (``wg.view_from_depth`` through the inverse projection), so
it holds in either clip-space depth convention. Where no hull was drawn the depth is 1.0 (the far
plane): nothing nearer than the far plane is masked.
"""

from __future__ import annotations

import watergraph as wg

HULL_DEPTH = "hull_depth"
"""Name of the mask texture: window depth of the hulls' closed volumes, front faces, main camera."""
HULL_DEPTH_MARGIN = 0.01
"""m: the hull volume must be this much nearer than the water to mask it. The depth buffers
reconstruct view depth to about 5e-5 m at 20 m (24-bit depth, near 0.5 m); the margin keeps the
waterline at the hull's outer wall, where water and volume meet, from flickering between the two."""


def _hull_depth_texture() -> wg.TextureValue:
    """The mask input, declared on first use.

    Returns:
        the texture :data:`HULL_DEPTH` (depth, [0, 1]).

    Textures:
        hull_depth: window depth of the hull volumes' front faces, 1 where no hull (depth, [0, 1]).
    """
    return wg.texture(HULL_DEPTH, "depth", doc="window depth of the hull volumes (keel to gunwale, lid on), "
                      "front faces, from this camera; 1 where no hull")


@wg.function
def hull_water_visibility(view_point: wg.vec3, uv: wg.vec2) -> wg.float:
    """Whether water at ``view_point`` is drawn: 0 where a hull volume lies in front of it, else 1.

    Args:
        view_point: the water surface point in view space (m).
        uv: its screen position, origin bottom-left (uv, [0, 1]).

    Returns:
        1 where the water shows, 0 inside a hull (unitless, 0 or 1).

    Textures:
        hull_depth: window depth of the hull volumes' front faces, 1 where no hull (depth, [0, 1]).

    Builtins:
        inverse_projection: clip space to view space.
    """
    depth = _hull_depth_texture().sample(uv)
    hull_point = wg.view_from_depth(uv, depth, wg.inverse_projection())
    # view space looks down -z: the hull is nearer where its z is larger
    inside = (depth < 1.0) & (hull_point.z > view_point.z + HULL_DEPTH_MARGIN)
    return wg.select(inside, 0.0, 1.0)


@wg.function
def hull_masked(water: wg.vec3, backdrop: wg.vec3, view_point: wg.vec3) -> wg.vec4:
    """``water`` where no hull is in front of the surface, ``backdrop`` (the scene without water) inside
    one; alpha says which, so a blended water mesh can leave the boat's pixels exactly as they were.

    Args:
        water: the water's colour at this fragment (linear RGB).
        backdrop: what shows where no water is drawn: the scene without water here (linear RGB).
        view_point: the water surface point in view space, ``wg.view_position()`` in a material (m).

    Returns:
        rgb: the masked colour (linear RGB); a: 1 where the water shows, 0 inside a hull (unitless).

    Textures:
        hull_depth: window depth of the hull volumes' front faces, 1 where no hull (depth, [0, 1]).

    Builtins:
        inverse_projection: clip space to view space.
        screen_uv: where to read the mask.
    """
    visible = hull_water_visibility(view_point, wg.screen_uv()).named("hull_visibility")
    return wg.vec4(wg.select(visible > 0.5, water, backdrop), visible)


__all__ = ["HULL_DEPTH", "HULL_DEPTH_MARGIN", "hull_masked", "hull_water_visibility"]
