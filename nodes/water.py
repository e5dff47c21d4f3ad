"""The water surface: one function wiring waves, refraction, reflection and Fresnel.

Both examples call :func:`water_surface`; they differ only in ``reflection``:

* ``"planar"``: the mirrored-camera target (:mod:`.reflector`);
* ``"ssr"``: screen-space reflection (:mod:`.ssr`), falling back to ``sky_color`` where it misses;
* ``"ssr+planar"``: screen-space reflection, falling back to the planar reflection.

Refraction (:mod:`.extinction`) and Fresnel (:mod:`.fresnel`) are shared. The surface comes from
the ``view_position`` / ``view_normal`` builtins (a water mesh's varyings; a G-buffer in a
full-screen pass, where a zero normal marks "no water here" and the scene shows through).
"""

from __future__ import annotations

import watergraph as wg

from ._glossary import BUILTINS, TEXTURES, documented, pick
from .extinction import PURE_WATER_ABSORPTION, refraction
from .fresnel import WATER_IOR, f0_from_ior, fresnel_schlick
from .projection import project_to_uv, world_to_view_direction
from .reflector import planar_reflection, planar_reflection_over_sky
from .sky import reflected_sky
from .ssr import screen_reflection
from .waves import wave_normal

REFLECTION_MODES = ("planar", "ssr", "ssr+planar")
SKY_MODES = ("color", "analytic")

# What water_surface reads (water_or_scene too, besides the scene), for their docstrings.
_UNIFORMS = {
    "wave_amplitude": "scale of the analytic wave train (unitless, 0..4), default 1.",
    "distortion_strength": "reflection uv offset per unit normal.xz (uv, 0..2), default 0.35.",
    "refraction_offset": "refraction uv offset per normal.xz (uv, 0..0.2), default 0.03.",
    "extinction": "absorption per channel (1/m), default (0.34, 0.0565, 0.00922).",
    "fog_color": "in-scattered water colour (linear RGB), default (0.02, 0.09, 0.11).",
    "ior": "index of refraction of the water (unitless, 1..2), default 1.333.",
    "ssr_quality": "SSR stride control inside the 64-step cap (unitless, 0.1..1; ssr modes), default 1.",
    "ssr_max_distance": "longest reflected ray (m, 1..100; ssr modes), default 30.",
    "ssr_thickness": "hit tolerance (pixels, 0.5..16; ssr modes), default 1.5.",
    "sky_color": 'fallback where SSR misses (linear RGB; "ssr" only), default (0.52, 0.68, 0.86).',
}
_TEXTURES = {
    **pick(TEXTURES, "scene_color", "scene_depth"),
    "reflection": 'mirrored-camera render of the world above the water ("planar", "ssr+planar").',
}
_BUILTINS = {
    **pick(BUILTINS, "inverse_projection", "projection", "view"),
    "camera_near": "near plane distance (ssr modes).",
    "resolution": "the render target's size in pixels (ssr modes).",
    "time": "seconds, for the waves.",
    "view_normal": "the water mesh's normal; its length says whether there is water (ssr modes).",
    "view_position": "the water surface point in view space.",
    "world_position": "the same point in world space (where the waves are evaluated).",
}


@documented(uniforms=_UNIFORMS, textures=_TEXTURES, builtins=_BUILTINS)
def water_surface(reflection: str = "planar", world_normal: wg.Value | None = None, sky: str = "color") -> wg.Value:
    """The colour (rgb) of the water at this fragment, with its uniforms declared on first use.

    ``world_normal`` replaces the analytic sine waves' normal (a displaced mesh passes its own).
    ``sky="analytic"`` reflects :func:`watergraph.nodes.sky.reflected_sky` (its ``sky_*`` and
    ``sun_direction`` uniforms, and the ``inverse_view`` builtin) where SSR misses ("ssr", instead
    of ``sky_color``) and behind the planar mirror ("planar", "ssr+planar": the mirror image over
    the sky by its alpha).

    Args:
        reflection: "planar", "ssr" or "ssr+planar"; default 'planar' (mode, see the module docstring).
        world_normal: the surface normal in world space, default None: the analytic waves' (unit vector).
        sky: "color" (the sky_color uniform) or "analytic"; default 'color' (mode).

    Returns:
        the water's colour (linear RGB).
    """
    if reflection not in REFLECTION_MODES:
        raise wg.WatergraphError("unknown reflection mode", expected=", ".join(REFLECTION_MODES), found=reflection)
    if sky not in SKY_MODES:
        raise wg.WatergraphError("unknown sky mode", expected=", ".join(SKY_MODES), found=sky)
    wave_amplitude = wg.uniform("wave_amplitude", wg.float, 1.0, doc="scale of the analytic wave train",
                                range=(0.0, 4.0))
    distortion = wg.uniform("distortion_strength", wg.float, 0.35, doc="reflection uv offset per unit normal.xz",
                            range=(0.0, 2.0))
    refraction_offset = wg.uniform("refraction_offset", wg.float, 0.03, doc="refraction uv offset per normal.xz",
                                   range=(0.0, 0.2))
    sigma = wg.uniform("extinction", wg.vec3, PURE_WATER_ABSORPTION, doc="absorption per channel, 1/m")
    fog = wg.uniform("fog_color", wg.vec3, (0.02, 0.09, 0.11), doc="in-scattered water colour")
    ior = wg.uniform("ior", wg.float, WATER_IOR, doc="index of refraction of the water", range=(1.0, 2.0))

    surface = wg.view_position()
    world_point = wg.world_position()  # the renderer's own (a varying in three.js and in materials)
    if world_normal is None:
        world_normal = wave_normal(world_point.xz, wg.time(), wave_amplitude).named("world_normal")
    view_normal = world_to_view_direction(world_normal).named("normal")

    refracted = refraction(surface, world_normal, refraction_offset, sigma, fog).named("refracted")

    def mirror() -> wg.Value:
        if sky == "analytic":
            return planar_reflection_over_sky(surface, world_normal, distortion, reflected_sky(surface, world_normal))
        return planar_reflection(surface, world_normal, distortion)

    if reflection == "planar":
        reflected = mirror()
    else:
        quality = wg.uniform("ssr_quality", wg.float, 1.0, doc="SSR stride control inside the 64-step cap",
                             range=(0.1, 1.0))
        max_distance = wg.uniform("ssr_max_distance", wg.float, 30.0, doc="longest reflected ray, m",
                                  range=(1.0, 100.0))
        thickness = wg.uniform("ssr_thickness", wg.float, 1.5, doc="hit tolerance, pixels", range=(0.5, 16.0))
        plane_normal = wg.normalize(wg.view_normal())
        traced = screen_reflection(surface, view_normal, plane_normal, max_distance, quality, thickness,
                                   0.05).named("ssr")
        if reflection == "ssr" and sky == "analytic":
            fallback = reflected_sky(surface, world_normal)
        elif reflection == "ssr":
            fallback = wg.uniform("sky_color", wg.vec3, (0.52, 0.68, 0.86), doc="fallback where SSR misses")
        else:
            fallback = mirror()
        reflected = wg.mix(fallback, traced.rgb, traced.a)
    reflected = reflected.named("reflected")
    cos_theta = wg.dot(-wg.normalize(surface), view_normal)
    fresnel = fresnel_schlick(cos_theta, f0_from_ior(ior)).named("fresnel")
    return wg.mix(refracted, reflected, fresnel)


@documented(uniforms=_UNIFORMS, textures=_TEXTURES, builtins={
    **_BUILTINS, "screen_uv": "where to read the scene colour.",
    "view_normal": 'the water mesh\'s normal; a zero normal means "no water here".'})
def water_or_scene(reflection: str = "planar", sky: str = "color") -> wg.Value:
    """The water where the surface builtins say there is water, else the scene itself.

    Args:
        reflection: as in :func:`water_surface`: "planar", "ssr" or "ssr+planar"; default 'planar' (mode).
        sky: as in :func:`water_surface`: "color" or "analytic"; default 'color' (mode).

    Returns:
        the water where the surface builtins say there is water, else the scene (linear RGB, alpha 1).
    """
    water = water_surface(reflection, sky=sky)
    scene_color = wg.texture("scene_color", "color", doc="the scene rendered without water")
    covered = wg.length(wg.view_normal()) > 0.5
    backdrop = scene_color.sample(wg.screen_uv()).rgb
    return wg.vec4(wg.select(covered, water, backdrop), 1.0)


__all__ = ["REFLECTION_MODES", "SKY_MODES", "project_to_uv", "water_or_scene", "water_surface"]
