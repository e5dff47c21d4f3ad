"""Harbour: the open-sea water of the browser demo's ``?water=harbour``, with a boat that keeps it out.

Two graphs share one shading function (:func:`harbour_color`):

* ``harbour_water``, the material the demo draws: a geometry clipmap that follows the camera
  (``nodes.clipmap``, drawn on ``clipmap_geometry.js``'s mesh with an identity model matrix: the
  node places every vertex in world space), displaced per vertex by Gerstner waves
  (``nodes.waves``); the surface is shaded by ``nodes.water.water_surface``, fed the analytic
  Gerstner normal plus the boat's Kelvin wake (``nodes.wake``, from the path the application writes
  into the ``boat_path`` uniform array; all zeros, no wake): the planar reflection over the analytic
  sky (``nodes.sky``, SkyMesh's model, where the mirror saw nothing), refraction (Beer-Lambert, the
  sky left unfogged where the scene depth is the far plane) and Schlick Fresnel; crest foam from the
  Gerstner Jacobian and shore foam from the vertical water depth (``nodes.foam``, textured by the
  required ``foam_texture``), the wake's foam trail; and the hull mask (``nodes.hull``) drops the
  water inside the boat, however high the crest inside it rises.
* ``harbour``, the same shading as a full-screen pass over the standard conformance scene (the
  water surface from the G-buffer builtins, the Gerstner rest point and normal solved at the
  surface point through ``gerstner_rest_point``).

``watergraph conformance examples/harbour.py`` renders both on every backend at the default
tolerance: ``harbour_water`` on the clipmap of :data:`CONFORMANCE_MESH` (the NumPy reference
rasterises it; the pixels its raster marks unreliable for a backend's vertex snapping are left out).

Inputs beyond the water nodes' (``watergraph list examples/harbour.py``): ``hull_depth``, the depth of
the hulls' closed volumes seen from the camera, which the three.js helper
``hull_mask.js`` beside ``nodes/hull.py`` renders (``createHullMask`` / ``renderHullMask``), and
``foam_texture`` (``examples/web/foam.js`` loads the repository's procedural one). The mirror image
must be rendered with a transparent clear and no scene background, so the analytic sky shows where
it saw nothing (the demo keeps its sky dome off the reflector's layer). The clipmap reaches
``half_cells * spacing * 2**(levels - 1)`` around the camera: the ground must hide its outer edge.
"""

import watergraph as wg
from watergraph.nodes.buoyancy import damped_pose_velocity, hull_point_world, hull_water_plane
from watergraph.nodes.clipmap import clipmap_world_xz
from watergraph.nodes.clipmap_geometry import clipmap_geometry
from watergraph.nodes.foam import surface_foam, with_foam
from watergraph.nodes.hull import hull_masked
from watergraph.nodes.projection import view_to_world_point
from watergraph.nodes.wake import boat_path, kelvin_wake
from watergraph.nodes.water import water_surface
from watergraph.nodes.waves import gerstner_height, gerstner_normal, gerstner_offset, gerstner_rest_point

CONFORMANCE_MESH = {"harbour_water": clipmap_geometry(levels=5, half_cells=32, spacing=0.25)}
"""What ``watergraph conformance`` draws harbour_water on: the demo's clipmap (128 m around the camera)."""
CPU_FUNCTIONS = [gerstner_offset, gerstner_rest_point, gerstner_height, hull_water_plane, hull_point_world,
                 damped_pose_velocity]


def wave_amplitude() -> wg.Value:
    """The sea state: a factor on every Gerstner wave's amplitude."""
    return wg.uniform("wave_amplitude", wg.float, 1.0, doc="scale of the Gerstner waves", range=(0.0, 4.0))


def harbour_color(world_normal: wg.Value, rest_xz: wg.Value, world_xz: wg.Value) -> wg.Value:
    """The harbour water at this fragment (rgba): the boat's Kelvin wake on the waves, reflection over
    the analytic sky, refraction, Fresnel, crest, shore and wake foam, and the hull mask, which shows
    the scene without water inside a hull and sets alpha 0 there, so that a blended water mesh
    (three.js, ``transparent``) leaves the opaque boat's pixels exactly as they were. ``rest_xz`` /
    ``world_xz``: the water particle's rest and displaced positions (the crest foam follows the
    Jacobian at rest, its texture and the wake the water)."""
    # a 16-sample loop; in the material per vertex (all its inputs are), interpolated
    wake = kelvin_wake(world_xz, wg.time(), boat_path()).named("wake")
    # the wake's slopes added to the waves' (the normal as a height-field gradient, -dh/dx, 1, -dh/dz)
    gradient = world_normal / world_normal.y
    normal = wg.normalize(wg.vec3(gradient.x - wake.y, 1.0, gradient.z - wake.z)).named("wake_normal")
    water = water_surface("planar", world_normal=normal, sky="analytic")
    foam_color = wg.uniform("foam_color", wg.vec3, (1.5, 1.55, 1.6),
                            doc="colour of the foam, linear RGB in the analytic sky's (HDR) units")
    foam = wg.max(surface_foam(rest_xz, wg.view_position(), world_xz, wave_amplitude()), wake.w)
    foamed = with_foam(water, foam, foam_color)
    scene = wg.texture("scene_color", "color", doc="the scene rendered without water")
    backdrop = scene.sample(wg.screen_uv()).rgb.named("backdrop")
    return hull_masked(foamed, backdrop, wg.view_position())


@wg.material
def harbour_water() -> dict[str, wg.Value]:
    """Gerstner ocean on a clipmap that follows the camera: planar reflection over the analytic sky,
    refraction, Fresnel, crest and shore foam, no water inside the hull."""
    surface = clipmap_world_xz(wg.vertex_position(), wg.vertex_uv(), wg.camera_position().xz)
    rest = surface.xy.named("rest_xz")  # the water particle's world (x, z) at rest
    amplitude = wave_amplitude()
    offset = gerstner_offset(rest, wg.time(), amplitude).named("offset")
    normal = gerstner_normal(rest, wg.time(), amplitude).named("normal")
    displaced = (rest + offset.xz).named("displaced_xz")
    color = harbour_color(wg.per_fragment(wg.normalize(normal)), rest, displaced)
    surface_point = (wg.vec3(rest.x, 0.0, rest.y) + offset).named("surface_point")  # world = object space
    return {"position": surface_point, "normal": normal, "color": color}


@wg.graph
def harbour() -> wg.Value:
    """The harbour water as a full-screen pass over the standard scene (water where the G-buffer has it)."""
    world_point = view_to_world_point(wg.view_position()).named("world_point")
    rest = gerstner_rest_point(world_point.xz, wg.time(), wave_amplitude()).named("rest")
    normal = gerstner_normal(rest, wg.time(), wave_amplitude()).named("world_normal")
    water = harbour_color(normal, rest, world_point.xz).rgb
    scene = wg.texture("scene_color", "color", doc="the scene rendered without water")
    covered = wg.length(wg.view_normal()) > 0.5
    return wg.vec4(wg.select(covered, water, scene.sample(wg.screen_uv()).rgb), 1.0)
