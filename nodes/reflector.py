"""Planar mirror reflection with wave distortion, the role of three.js's ``reflector()`` in WaterMesh.

The ``reflection`` texture is the image a mirrored camera rendered of the world above the water
plane. A mirror flips left and right, so the fragment's projected screen position is mirrored
horizontally (u -> 1 - u), as three.js's ReflectorNode does with ``screenUV.flipX()``. The wave
normal's horizontal components offset that uv, scaled by ``strength`` and by
``0.001 + 1 / distance`` (near ripples distort more), exactly the offset WaterMesh adds to the
reflector's UV node. A flat normal gives zero offset. The target is trusted: a dark reflected pixel
stays dark (there is no brightness-weighted sky fallback).
"""

from __future__ import annotations

import watergraph as wg

from ._glossary import ARGS, BUILTINS, TEXTURES, documented, pick
from .projection import project_to_uv

# The parameters the reflector's nodes share and what they read, for their docstrings.
_ARGS = {**pick(ARGS, "view_point", "world_normal"),
         "strength": "distortion, as in :func:`reflection_uv` (uv per unit normal)."}
_PROJECTION = pick(BUILTINS, "projection")
_REFLECTION = pick(TEXTURES, "reflection")


@wg.function
@documented(args=_ARGS, builtins=_PROJECTION)
def reflection_uv(view_point: wg.vec3, world_normal: wg.vec3, strength: wg.float) -> wg.vec2:
    """Where to read the mirror image for the surface point ``view_point`` (view space, m).

    Args:
        strength: distortion, scaled by 0.001 + 1 / distance (uv per unit normal).

    Returns:
        the mirrored, distorted screen position (uv, origin bottom-left).
    """
    screen = project_to_uv(view_point)
    mirrored = wg.vec2(1.0 - screen.x, screen.y)
    distortion = world_normal.xz * (strength * (0.001 + 1.0 / wg.length(view_point)))
    return mirrored + distortion


@wg.function
@documented(args=_ARGS, textures=_REFLECTION, builtins=_PROJECTION)
def planar_reflection(view_point: wg.vec3, world_normal: wg.vec3, strength: wg.float) -> wg.vec3:
    """The mirror image's colour at the distorted, mirrored screen position.

    Returns:
        the reflected colour (linear RGB).
    """
    reflection = wg.texture("reflection", "color", doc="mirrored-camera render of the world above the water")
    return reflection.sample(reflection_uv(view_point, world_normal, strength)).rgb


@wg.function
@documented(args=_ARGS, textures=_REFLECTION, builtins=_PROJECTION)
def planar_reflection_over_sky(view_point: wg.vec3, world_normal: wg.vec3, strength: wg.float,
                               sky: wg.vec3) -> wg.vec3:
    """The mirror image composited over ``sky`` by its alpha: the planar mirror with a sky behind it.

    The mirror image's alpha is its coverage: 1 where the mirrored camera drew something, 0 where it
    cleared to transparent (render the reflection with a transparent clear and no scene background),
    so the ``sky`` shows exactly where the mirror saw nothing. An opaque mirror image is unchanged.
    Cleared texels are (0, 0, 0, 0), so a filtered read across a silhouette is premultiplied by its
    coverage: the composite is ``rgb + sky (1 - a)``, not a mix, or the edge would darken.

    Args:
        sky: the sky along the reflected ray, e.g. :func:`watergraph.nodes.sky.reflected_sky` (linear RGB).

    Returns:
        the reflected colour (linear RGB).
    """
    reflection = wg.texture("reflection", "color", doc="mirrored-camera render of the world above the water")
    mirrored = reflection.sample(reflection_uv(view_point, world_normal, strength))
    return mirrored.rgb + sky * (1.0 - mirrored.a)
