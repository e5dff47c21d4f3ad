"""Foam: on the crests where the Gerstner surface folds, and in a band along the shore.

Public signatures::

    foam_pattern(world_xz: vec2, tile_size: float) -> float   # reads the required texture 'foam_texture'
    crest_foam_coverage(jacobian: float, threshold: float, softness: float) -> float
    water_depth_below(view_point: vec3) -> float    # vertical depth (m), from scene_depth
    shore_foam_coverage(water_depth: float, band_width: float) -> float
    crest_foam(rest_xz: vec2, world_xz: vec2, time: float, amplitude_scale: float,
               threshold: float, softness: float, tile_size: float) -> float
    shore_foam(view_point: vec3, world_xz: vec2, band_width: float, tile_size: float) -> float
    with_foam(color: vec3, foam: float, foam_color: vec3) -> vec3
    surface_foam(rest_xz, view_point, world_xz, amplitude_scale) -> float   # declares the uniforms

Usage (a material: ``rest`` is the vertex's rest position, ``world`` the displaced one)::

    foam = surface_foam(rest.xz, wg.view_position(), world.xz, wave_amplitude)
    color = with_foam(water_color, foam, wg.vec3(0.9, 0.95, 1.0))

**Crest foam.** The Gerstner waves squeeze the surface together at their crests; the Jacobian J of
the horizontal displacement (:func:`watergraph.nodes.waves.gerstner_jacobian`) says by how much: 1
on still water, below 1 on a squeezed crest, below 0 where the surface folds over itself (a
breaking crest). Foam covers the surface where J is below ``threshold``, ramping smoothly
(smoothstep) from none at J = threshold to full at J = threshold - softness. The default waves
have sum Q k A = 0.23, so J stays within (1 -+ 0.23)^2 (sampled: 0.79..1.24); the default
threshold 0.9 lightly foams the steepest 12% of the surface at ``amplitude_scale`` 1, and the
crests foam fully from ``amplitude_scale`` 2 (J down to 0.61; 0.31 at 4, where 25% is below 0.75).
The surface folds (J < 0) only where sum Q k A exceeds 1.

**Shoreline foam** comes from the water depth under the surface. It is measured **vertically**:
the height of the water surface point above the scene point seen behind it (``scene_depth``,
unprojected as :func:`watergraph.nodes.extinction.backdrop_position` does, both taken to world
space). Along the view ray the same water would be 1 / cos(angle) deeper, so the band would
narrow and widen as the camera moves and vanish at grazing angles; the vertical depth of a flat
bottom is the same from every viewpoint, and on a shore sloping by s it is off by at most s times
the horizontal distance between the two points, which is small in the shallows where the band is.
Foam ramps from full at the waterline (depth 0) to none at ``band_width``. Sky behind the water
(depth 1) is infinitely deep: no shore foam.

Both are multiplied by the user's tiling foam texture (``foam_texture``, sampled with wrap repeat
at world xz / tile_size, red channel). The texture is **required** (``wg.texture(...,
required=True)``): the TSL factory throws when it is missing or not a loaded texture node, and
every Python renderer raises an InputError naming it and the graph; the harness's test scene
feeds it the repository's procedural foam (``watergraph.harness.foam_texture``).
"""

from __future__ import annotations

import watergraph as wg

from ._glossary import ARGS, BUILTINS, TEXTURES, documented, pick
from .extinction import backdrop_position
from .projection import project_to_uv, view_to_world_point
from .waves import gerstner_jacobian

FOAM_TEXTURE = "foam_texture"
CREST_THRESHOLD = 0.9
CREST_SOFTNESS = 0.15
SHORE_BAND_WIDTH = 0.6
FOAM_TILE_SIZE = 4.0
SKY_DEPTH = 1.0e4
"""The water depth (m) reported where the sky is behind the water: deeper than any foam band."""


# What water_depth_below reads (shore_foam and surface_foam through it), those textures with the foam
# texture, and the parameters several foam nodes take: for their docstrings.
_DEPTH_INPUTS = {"textures": pick(TEXTURES, "scene_depth"),
                 "builtins": pick(BUILTINS, "inverse_projection", "inverse_view", "projection")}
_FOAM_AND_DEPTH = pick(TEXTURES, FOAM_TEXTURE, "scene_depth")
_ARGS = {
    "rest_xz": "the water particle's rest position, world space (m).",
    "amplitude_scale": "factor on every wave's amplitude, as given to the waves (unitless).",
    "threshold": "the J below which foam starts (unitless).",
    "tile_size": "the world size of one repeat of the foam texture (m).",
    **pick(ARGS, "time", "view_point"),
}


@documented(textures=pick(TEXTURES, FOAM_TEXTURE))
def _foam_texture() -> wg.TextureValue:
    """The user's tiling foam texture: foam cover in the red channel, sampled with wrap repeat.

    Returns:
        the ``foam_texture`` texture input (texture, required: no stand-in).
    """
    return wg.texture(FOAM_TEXTURE, "color", doc="tiling foam pattern, foam cover in red", wrap="repeat",
                      required=True)


@wg.function
@documented(textures=pick(TEXTURES, FOAM_TEXTURE))
def foam_pattern(world_xz: wg.vec2, tile_size: wg.float) -> wg.float:
    """The foam texture's cover at world ``world_xz``, one tile every ``tile_size`` metres.

    Args:
        world_xz: a world position on the water (m).
        tile_size: the world size of one repeat of the texture (m).

    Returns:
        the texture's foam cover there (fraction, [0, 1]).
    """
    return _foam_texture().sample(world_xz / tile_size).r


@wg.function
@documented(args=_ARGS)
def crest_foam_coverage(jacobian: wg.float, threshold: wg.float, softness: wg.float) -> wg.float:
    """How much of the surface foams for a Jacobian ``jacobian``: 0 above ``threshold``, 1 below
    ``threshold - softness``, smoothstep between.

    Args:
        jacobian: the Jacobian determinant of the horizontal displacement (unitless, 1 = undistorted).
        softness: width of the ramp below the threshold, > 0 (unitless).

    Returns:
        the foam coverage (fraction, [0, 1]).
    """
    return 1.0 - wg.smoothstep(threshold - softness, threshold, jacobian)


@wg.function
@documented(args=ARGS, **_DEPTH_INPUTS)
def water_depth_below(view_point: wg.vec3) -> wg.float:
    """Vertical water depth (m) under the surface point ``view_point``: its world height above the
    opaque scene point seen behind it (why vertical: the module docstring). Sky behind: SKY_DEPTH.

    Args:

    Returns:
        the depth of water below the surface point, negative where the scene is above it (m).
    """
    depth = wg.texture("scene_depth", "depth", doc="window depth of the scene without water, in [0, 1]")
    uv = project_to_uv(view_point)
    bottom = view_to_world_point(backdrop_position(uv))
    surface = view_to_world_point(view_point)
    return wg.select(depth.sample(uv) >= 1.0, SKY_DEPTH, surface.y - bottom.y)


@wg.function
def shore_foam_coverage(water_depth: wg.float, band_width: wg.float) -> wg.float:
    """How much of the surface foams at ``water_depth``: 1 at the waterline, 0 from ``band_width``
    down, smoothstep between; 0 where the scene is above the water (negative depth).

    Args:
        water_depth: vertical depth of the water below the surface (m).
        band_width: depth at which the shore foam ends, > 0 (m).

    Returns:
        the foam coverage (fraction, [0, 1]).
    """
    band = 1.0 - wg.smoothstep(0.0, band_width, water_depth)
    return wg.select(water_depth < 0.0, 0.0, band)


@wg.function
@documented(args=_ARGS, textures=pick(TEXTURES, FOAM_TEXTURE))
def crest_foam(rest_xz: wg.vec2, world_xz: wg.vec2, time: wg.float, amplitude_scale: wg.float,
               threshold: wg.float, softness: wg.float, tile_size: wg.float) -> wg.float:
    """Foam on the squeezed and folding crests: :func:`crest_foam_coverage` of the Gerstner Jacobian
    at the rest point, times the foam texture at the displaced point.

    Args:
        world_xz: where it is displaced to, world space (m): the texture follows the water.
        softness: width of the ramp below the threshold (unitless).

    Returns:
        the crest foam (fraction, [0, 1]).
    """
    coverage = crest_foam_coverage(gerstner_jacobian(rest_xz, time, amplitude_scale), threshold, softness)
    return coverage * foam_pattern(world_xz, tile_size)


@wg.function
@documented(args=_ARGS, textures=_FOAM_AND_DEPTH, builtins=_DEPTH_INPUTS["builtins"])
def shore_foam(view_point: wg.vec3, world_xz: wg.vec2, band_width: wg.float, tile_size: wg.float) -> wg.float:
    """Foam in a band along the shore: :func:`shore_foam_coverage` of :func:`water_depth_below`,
    times the foam texture.

    Args:
        view_point: the water surface point in view space (m).
        world_xz: the same point in world space, xz (m).
        band_width: depth at which the shore foam ends (m).

    Returns:
        the shore foam (fraction, [0, 1]).
    """
    return shore_foam_coverage(water_depth_below(view_point), band_width) * foam_pattern(world_xz, tile_size)


@wg.function
def with_foam(color: wg.vec3, foam: wg.float, foam_color: wg.vec3) -> wg.vec3:
    """``color`` covered by ``foam`` of ``foam_color`` (foam is opaque where it is 1).

    Args:
        color: the water's colour (linear RGB).
        foam: the foam cover, e.g. the larger of crest and shore foam (fraction, [0, 1]).
        foam_color: the colour of the foam (linear RGB).

    Returns:
        the foamed colour (linear RGB).
    """
    return wg.mix(color, foam_color, wg.saturate(foam))


@wg.function
@documented(args=_ARGS, textures=_FOAM_AND_DEPTH,
            builtins={**_DEPTH_INPUTS["builtins"], "time": "seconds, for the waves."})
def surface_foam(rest_xz: wg.vec2, view_point: wg.vec3, world_xz: wg.vec2, amplitude_scale: wg.float) -> wg.float:
    """Crest and shore foam together (the larger of the two), set by four uniforms.

    In a material, ``rest_xz`` is a varying and the Jacobian is evaluated per fragment at the
    interpolated rest point, which is exact (the rest point is linear across a triangle), rather
    than interpolated between vertices: a clipmap's outer rings space their vertices metres apart,
    too coarse for a crest's foam. The cost is four ``sin_cos_turns`` per fragment (bench/foam_cost.py);
    to pay it per vertex instead, call :func:`gerstner_jacobian` and :func:`crest_foam_coverage`
    at the top level of the material, with vertex inputs.

    Args:
        view_point: the displaced surface point in view space (m).
        world_xz: the displaced surface point in world space, xz (m).

    Returns:
        the foam cover (fraction, [0, 1]).

    Uniforms:
        crest_foam_threshold: Jacobian below which crests foam (unitless, 0..1.5), default 0.9.
        crest_foam_softness: width of the crest foam ramp (unitless, 0.01..1), default 0.15.
        shore_foam_width: water depth where the shore foam ends (m, 0.01..10), default 0.6.
        foam_tile_size: world size of one repeat of the foam texture (m, 0.1..100), default 4.
    """
    threshold = wg.uniform("crest_foam_threshold", wg.float, CREST_THRESHOLD,
                           doc="Jacobian below which crests foam", range=(0.0, 1.5))
    softness = wg.uniform("crest_foam_softness", wg.float, CREST_SOFTNESS, doc="width of the crest foam ramp",
                          range=(0.01, 1.0))
    band = wg.uniform("shore_foam_width", wg.float, SHORE_BAND_WIDTH, doc="water depth where the shore foam ends, m",
                      range=(0.01, 10.0))
    tile = wg.uniform("foam_tile_size", wg.float, FOAM_TILE_SIZE, doc="world size of one foam texture repeat, m",
                      range=(0.1, 100.0))
    crest = crest_foam(rest_xz, world_xz, wg.time(), amplitude_scale, threshold, softness, tile).named("crest_foam")
    shore = shore_foam(view_point, world_xz, band, tile).named("shore_foam")
    return wg.max(crest, shore)
