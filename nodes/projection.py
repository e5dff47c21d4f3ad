"""Screen-space helpers shared by the reflection and refraction nodes (view space: camera at the
origin looking down -z; screen uv origin bottom-left, as ``wg.screen_uv``)."""

from __future__ import annotations

import watergraph as wg


@wg.function
def project_to_uv(view_point: wg.vec3) -> wg.vec2:
    """Screen uv in [0, 1] at which the camera sees ``view_point`` (x and y only: no depth convention).

    Args:
        view_point: a point in view space (m).

    Returns:
        its screen position, origin bottom-left (uv, [0, 1] on screen).

    Builtins:
        projection: view space to clip space.
    """
    clip = wg.projection() * wg.vec4(view_point, 1.0)
    return clip.xy / clip.w * 0.5 + 0.5


@wg.function
def world_to_view_direction(direction: wg.vec3) -> wg.vec3:
    """A world-space direction in view space (the view matrix without translation).

    Args:
        direction: a direction in world space (any length).

    Returns:
        the direction in view space (unit vector).

    Builtins:
        view: world space to view space.
    """
    return wg.normalize((wg.view_matrix() * wg.vec4(direction, 0.0)).xyz)


@wg.function
def view_to_world_point(view_point: wg.vec3) -> wg.vec3:
    """A view-space point in world space.

    Args:
        view_point: a point in view space (m).

    Returns:
        the point in world space (m).

    Builtins:
        inverse_view: view space to world space.
    """
    return (wg.inverse_view() * wg.vec4(view_point, 1.0)).xyz
