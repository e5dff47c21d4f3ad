"""Screen-space reflection: march the reflected view ray through the depth buffer.

How it works (view space, metres; screen in pixels):

1. Reflect the view ray off the (wave) normal; clip the reflected segment to ``max_distance`` and
   to just before the near plane, so both ends project in front of the camera.
2. Project the segment's ends to pixels and clip the pixel segment to the screen (the slab rule per
   axis, as McGuire & Mara, JCGT 3(4) 2014, and three.js's SSRNode do): z/w and 1/w are linear in
   screen space, so the clipped end's depth is an interpolation. Only then is the stride chosen: a
   DDA along the longer screen axis with at most :data:`COARSE_STEPS` (64) taps and never more than
   one per pixel; ``quality`` in (0, 1] sets the stride inside that cap (stride = clipped length /
   (64 quality) pixels, at least 1), so no tap is spent off screen.
3. The ray's depth at each tap is interpolated perspective-correctly: view z over w and 1/w are
   linear in screen space, never view z itself.
4. A tap is a candidate when the ray has *crossed* a surface in the last step: it is behind the depth
   buffer there, and the surface lies inside the depth span the ray swept during that step (plus
   ``thickness`` pixels), and above the water plane. A surface nearer than that is an occluder the
   ray passed behind, not through (a ray passing just above an edge): the march goes on. A tap is
   also a candidate when the surface of the last two taps, extended by one step, lies inside the
   swept span while this tap sees past it: a long stride jumped from in front of a surface to past
   its edge. The first candidate is refined by :data:`REFINE_STEPS` (6) bisection steps between the
   last non-candidate tap and it, by the same rule.
5. The candidate is confirmed against *both* refined taps: the depth-buffer points at the last miss
   and at the hit each lie within ``thickness`` pixels of the reflected ray (measured in view space
   at that depth; one pixel spans ``2 |z| / (P[1][1] height)`` metres). A bracket that straddles a
   silhouette has one side far off the ray, so a ray grazing an edge is not a hit on it. Hits on
   surfaces facing away from the ray are rejected (the surface's tangent inside the plane of camera
   and ray comes from the two refined taps: no extra depth read); so are hits not above the water
   plane (by half a pixel), and rays heading under it.
6. Confidence fades towards the screen edges and with the travelled distance; 0 is a miss.

Thickness: the water uses 1.5 pixels. With the two-tap confirmation the tolerance only has to cover
the nearest-texel depth read (half a pixel) and one pixel of surface slope; measured on the analytic
edge scenes (``bench/ssr_edges.py``), 3 pixels adds no hit there and keeps a few false hits.

Depth reads per fragment: at most 64 + 6; colour reads: 1.

The "wrong side" limitation: the depth buffer holds only what the main camera saw. A reflection of
something the camera cannot see -- the underside of a branch over the water, the back of a box, an
object behind the camera or off screen -- does not exist on the screen, so SSR reports a miss
(confidence 0) where a real mirror would show it; the water composition then falls back to the
planar reflection or a sky colour. Thin objects can also let a ray pass behind them; the sweep rule
marches on behind them. A ray passing within one stride of an edge without touching it is reported
as a miss (the bracket straddles the edge and fails the confirmation), never as a hit on the edge.
"""

from __future__ import annotations

import watergraph as wg

from .extinction import backdrop_position

COARSE_STEPS = 64
REFINE_STEPS = 6


@wg.function
def project_to_pixel(view_point: wg.vec3) -> wg.vec3:
    """(pixel x, pixel y, 1/w) of a view-space point; pixels from the bottom-left corner.

    Args:
        view_point: a point in view space (m).

    Returns:
        pixel x and y from the bottom-left corner (pixels) and 1/w of its clip position (1/m).

    Builtins:
        projection: view space to clip space.
        resolution: the render target's size in pixels.
    """
    clip = wg.projection() * wg.vec4(view_point, 1.0)
    inverse_w = 1.0 / clip.w
    pixel = (clip.xy * inverse_w * 0.5 + 0.5) * wg.resolution()
    return wg.vec3(pixel, inverse_w)


@wg.function
def ray_depth_at(fraction: wg.float, start_z_over_w: wg.float, end_z_over_w: wg.float, start_inverse_w: wg.float,
                 end_inverse_w: wg.float) -> wg.float:
    """View z of the ray at ``fraction`` of its screen-space length: z/w and 1/w are linear, z is not.

    Args:
        fraction: position along the projected segment, 0 at the start, 1 at the end (unitless).
        start_z_over_w: view z over clip w at the start (unitless).
        end_z_over_w: view z over clip w at the end (unitless).
        start_inverse_w: 1 / clip w at the start (1/m).
        end_inverse_w: 1 / clip w at the end (1/m).

    Returns:
        the ray's view-space z there (m, negative in front of the camera).
    """
    z_over_w = wg.mix(start_z_over_w, end_z_over_w, fraction)
    inverse_w = wg.mix(start_inverse_w, end_inverse_w, fraction)
    return z_over_w / inverse_w


@wg.function
def screen_reflection(view_point: wg.vec3, view_normal: wg.vec3, surface_normal: wg.vec3, max_distance: wg.float,
                      quality: wg.float, thickness: wg.float, edge_fade: wg.float) -> wg.vec4:
    """Reflected colour (rgb) and confidence (a, in [0, 1]) for the surface point ``view_point``.

    ``view_normal`` is the shading (wave) normal that reflects the ray; ``surface_normal`` is the
    geometric normal of the water plane: a reflected ray lives above that plane, so a depth-buffer
    point that is not above it (the bed under a grazing ray) is never a hit.

    Args:
        view_point: the water surface point in view space (m).
        view_normal: the shading (wave) normal in view space (unit vector).
        surface_normal: the water plane's geometric normal in view space (unit vector).
        max_distance: longest reflected ray; the examples use 30 (m).
        quality: stride control inside the 64-tap cap, 1 = one tap per pixel where it fits (unitless, (0, 1]).
        thickness: how far from the ray a depth-buffer point may lie and still be a hit (pixels).
        edge_fade: width of the fade-out towards the screen edges; the examples use 0.05 (uv).

    Returns:
        the reflected colour (linear RGB) and its confidence in alpha (fraction, 0 = miss).

    Textures:
        scene_color: the scene rendered without water (linear RGB).
        scene_depth: window depth of the scene without water (depth, [0, 1]).

    Builtins:
        camera_near: near plane distance.
        inverse_projection: clip space to view space.
        projection: view space to clip space.
        resolution: the render target's size in pixels.
    """
    scene_color = wg.texture("scene_color", "color", doc="the scene rendered without water")
    resolution = wg.resolution()
    view_ray = wg.normalize(view_point)
    direction = wg.normalize(wg.reflect(view_ray, view_normal)).named("ray_direction")

    # 1. clip the segment: stop 1% short of the near plane when the ray heads towards the camera.
    near_limit = -wg.camera_near() * 1.01
    to_near = (near_limit - view_point.z) / direction.z
    length = wg.select(direction.z > 0.0, wg.min(max_distance, to_near), max_distance).named("ray_length")
    end_point = view_point + direction * length

    # 2. the screen-space segment, clipped to the screen (z/w and 1/w are linear in screen space, so
    #    the clipped end's depth is an interpolation), and the stride along its longer axis.
    start = project_to_pixel(view_point).named("start_pixel")
    unclipped = project_to_pixel(end_point).named("end_pixel")
    full_delta = unclipped.xy - start.xy
    clip = screen_exit_fraction(start.xy, full_delta, resolution).named("screen_clip")
    delta = (full_delta * clip).named("pixel_delta")
    start_z_over_w = view_point.z * start.z
    end_z_over_w = wg.mix(start_z_over_w, end_point.z * unclipped.z, clip).named("end_z_over_w")
    end_inverse_w = wg.mix(start.z, unclipped.z, clip).named("end_inverse_w")
    pixels = wg.max(wg.max(wg.abs(delta.x), wg.abs(delta.y)), 1.0).named("pixel_length")
    stride = wg.max(pixels / (COARSE_STEPS * wg.clamp(quality, 0.05, 1.0)), 1.0)
    step_fraction = (stride / pixels).named("step_fraction")

    def ray_z_at(fraction: wg.Value) -> wg.Value:
        return ray_depth_at(fraction, start_z_over_w, end_z_over_w, start.z, end_inverse_w)

    def sample_at(fraction: wg.Value) -> tuple[wg.Value, wg.Value, wg.Value]:
        uv = (start.xy + delta * fraction) / resolution
        inside = (uv.x >= 0.0) & (uv.x <= 1.0) & (uv.y >= 0.0) & (uv.y <= 1.0)
        return ray_z_at(fraction), backdrop_position(uv), inside

    def within_sweep(ray_z: wg.Value, swept_from_z: wg.Value, scene_point: wg.Value) -> wg.Value:
        """The ray is behind the depth buffer, and the surface there lies inside the depth span the
        ray swept since ``swept_from_z`` (plus ``thickness`` pixels): it crossed that surface. A
        surface nearer than that is an occluder the ray passed behind, not through: march on."""
        size = pixel_size_at(scene_point.z)
        above_water = wg.dot(scene_point - view_point, surface_normal) > 0.5 * size
        return (ray_z <= scene_point.z) & (scene_point.z <= swept_from_z + thickness * size) & above_water

    # 3. coarse march: state = last tap that is not a candidate and first candidate (fractions and
    #    depth-buffer points), the depth-buffer point one tap before the last miss, whether there is a
    #    candidate, whether it is finished.
    def march(i: wg.Value, last_miss: wg.Value, crossing: wg.Value, miss_point: wg.Value, cross_point: wg.Value,
              earlier_point: wg.Value, crossed: wg.Value, finished: wg.Value) -> tuple[wg.Value, ...]:
        fraction = wg.min(wg.to_float(i + 1) * step_fraction, 1.0)
        ray_z, scene_point, inside = sample_at(fraction)
        ray_z = ray_z.named("ray_z")
        swept_from_z = ray_z_at(fraction - step_fraction).named("swept_from_z")
        behind = within_sweep(ray_z, swept_from_z, scene_point)
        # The surface seen at the last two taps, extended by one step (its depth linear per step),
        # lies inside the depth the ray swept, but this tap sees past it: the surface ended inside
        # the step, and the ray may have crossed it just before its edge (a long stride jumps over
        # that). A receding surface (the top of a wall seen from above) recedes in the extension too.
        extended = wg.vec3(miss_point.xy, 2.0 * miss_point.z - earlier_point.z).named("extended_surface")
        grazed = (i >= 2) & (swept_from_z > miss_point.z) & within_sweep(ray_z, swept_from_z, extended)
        candidate = inside & (behind | grazed)
        return (
            wg.select(candidate, last_miss, fraction),
            fraction,
            wg.select(candidate, miss_point, scene_point),
            scene_point,
            wg.select(candidate, earlier_point, miss_point),
            candidate,
            candidate | ~inside | (fraction >= 1.0),
        )

    last_miss, crossing, first_miss_point, first_cross_point, _, crossed, _ = wg.loop(
        COARSE_STEPS, (0.0, 0.0, view_point, view_point, view_point, False, False), march,
        until=lambda i, miss, cross, miss_p, cross_p, earlier_p, hit, done: done, name="coarse_march",
    )

    # 4. bisection between the last non-crossing tap and the crossing, by the same rule.
    swept_from = ray_z_at(last_miss).named("bracket_ray_z")

    def refine(i: wg.Value, miss: wg.Value, hit: wg.Value, miss_point: wg.Value, hit_point: wg.Value) -> tuple:
        middle = (miss + hit) * 0.5
        ray_z, scene_point, _ = sample_at(middle)
        behind = within_sweep(ray_z, swept_from, scene_point)
        return (
            wg.select(behind, miss, middle),
            wg.select(behind, middle, hit),
            wg.select(behind, miss_point, scene_point),
            wg.select(behind, scene_point, hit_point),
        )

    _, hit_fraction, miss_point, hit_point = wg.loop(
        REFINE_STEPS, (last_miss, crossing, first_miss_point, first_cross_point), refine, name="bisection"
    )

    # 5. confirm against both refined taps: each depth-buffer point within `thickness` pixels of the
    #    ray (a silhouette leaves the bracket straddling a depth jump: one side is far off the ray);
    #    the surface faces the ray; the hit is above the water plane.
    hit_uv = (start.xy + delta * hit_fraction) / resolution
    pixel_size = pixel_size_at(hit_point.z)
    off_ray = wg.length(wg.cross(hit_point - view_point, direction)).named("distance_to_ray")
    miss_off_ray = wg.length(wg.cross(miss_point - view_point, direction))
    close_enough = wg.max(off_ray, miss_off_ray) <= thickness * pixel_size
    plane_normal = wg.cross(direction, view_point)
    tangent = hit_point - miss_point
    hit_normal = wg.cross(plane_normal, tangent)
    hit_normal = wg.select(wg.dot(hit_normal, -hit_point) < 0.0, -hit_normal, hit_normal)
    faces_ray = wg.dot(hit_normal, direction) <= 0.0
    above_surface = wg.dot(hit_point - view_point, surface_normal) > 0.5 * pixel_size
    rises = wg.dot(direction, surface_normal) > 0.0  # a ray heading under the water hits nothing above it
    confirmed = crossed & close_enough & faces_ray & above_surface & rises

    # 6. fades
    border = wg.min(wg.min(hit_uv.x, 1.0 - hit_uv.x), wg.min(hit_uv.y, 1.0 - hit_uv.y))
    edge = wg.smoothstep(0.0, edge_fade, border)
    travelled = wg.distance(hit_point, view_point)
    distance_fade = 1.0 - wg.smoothstep(0.7 * max_distance, max_distance, travelled)
    confidence = wg.select(confirmed, edge * distance_fade, 0.0).named("confidence")
    color = scene_color.sample(hit_uv).rgb
    return wg.vec4(color, confidence)


@wg.function
def screen_exit_fraction(start: wg.vec2, delta: wg.vec2, resolution: wg.vec2) -> wg.float:
    """How much of the pixel segment ``start + delta t`` (t in [0, 1]) stays on the screen.

    ``start`` is on the screen; the answer is the first exit through a screen edge (the slab rule
    per axis), or 1 when the segment ends on the screen.

    Args:
        start: the segment's start, from the bottom-left corner (pixels).
        delta: the segment from start to end (pixels).
        resolution: the screen's size (pixels).

    Returns:
        the fraction t of the segment before it leaves the screen (unitless, [0, 1]).
    """
    room_x = wg.select(delta.x >= 0.0, resolution.x - start.x, start.x)
    room_y = wg.select(delta.y >= 0.0, resolution.y - start.y, start.y)
    exit_x = room_x / wg.max(wg.abs(delta.x), 1e-6)
    exit_y = room_y / wg.max(wg.abs(delta.y), 1e-6)
    return wg.min(wg.min(exit_x, exit_y), 1.0)


def pixel_size_at(view_z: wg.Value) -> wg.Value:
    """View-space size of one pixel at depth ``view_z`` (``2 |z| / (P[1][1] height)``).

    Args:
        view_z: view-space depth, negative in front of the camera (m).

    Returns:
        the height one pixel spans there (m), from the projection and resolution builtins.
    """
    return 2.0 * wg.abs(view_z) / (_focal_y() * wg.resolution().y)


def _focal_y() -> wg.Value:
    """P[1][1] of the projection (cot(fov_y / 2)), read as column 1, row 1."""
    column = wg.projection() * wg.vec4(0.0, 1.0, 0.0, 0.0)
    return column.y
