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


def gerstner_sea_material():
    """The Gerstner sea on a mesh placed by translation: displaced per vertex, shaded from its normal."""
    from watergraph.nodes.waves import gerstner_normal, gerstner_offset

    def gerstner_sea():
        """Gerstner waves displacing a plane; colour from height and the analytic normal."""
        p = wg.vertex_position()
        world = (wg.model_matrix() @ wg.vec4(p, 1.0)).xyz.named("world")
        scale = wg.uniform("wave_amplitude", wg.float, 1.0, doc="scale of the Gerstner waves", range=(0.0, 2.0))
        offset = gerstner_offset(world.xz, wg.time(), scale).named("offset")
        normal = gerstner_normal(world.xz, wg.time(), scale).named("normal")
        sun = wg.normalize(wg.vec3(0.3, 0.8, 0.5))
        deep, crest = wg.vec3(0.02, 0.12, 0.2), wg.vec3(0.3, 0.6, 0.7)
        light = 0.3 + 0.7 * wg.saturate(wg.dot(wg.per_fragment(wg.normalize(normal)), sun))
        return {"position": p + offset, "normal": normal,
                "color": wg.mix(deep, crest, wg.saturate(0.5 + offset.y)) * light}

    return wg.material(gerstner_sea)
