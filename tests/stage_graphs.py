"""Small materials for the stage tests and snapshots: each exercises one part of the placement rule."""

from __future__ import annotations

import watergraph as wg


@wg.function
def ripple_height(x: wg.float, time: wg.float) -> wg.float:
    """A travelling sine ripple, 0.1 m high."""
    return 0.1 * wg.sin(2.0 * x + time)


@wg.material
def ripple():
    """A plane displaced by a ripple; colour from its height and its view-space normal."""
    p = wg.vertex_position()
    height = ripple_height(p.x, wg.time()).named("height")
    slope = 0.2 * wg.cos(2.0 * p.x + wg.time())
    normal = wg.normalize(wg.vec3(-slope, 1.0, 0.0)).named("normal")
    tint = wg.uniform("tint", wg.vec3, (0.1, 0.4, 0.6), doc="water tint")
    facing = wg.saturate(wg.per_fragment(wg.normalize(wg.view_normal())).z)
    color = tint * (0.4 + 0.6 * facing) + wg.vec3(height * 2.0)
    return {"position": wg.vec3(p.x, p.y + height, p.z), "normal": normal, "color": color}


@wg.material
def textured_plane():
    """An undisplaced plane showing a texture at its interpolated uv, darkened along screen x."""
    picture = wg.texture("picture", doc="any colour texture")
    shade = 1.0 - 0.5 * wg.screen_uv().x
    return {"position": wg.vertex_position(), "color": picture.sample(wg.vertex_uv()).rgb * shade}


STAGE_MATERIALS = [ripple, textured_plane]
