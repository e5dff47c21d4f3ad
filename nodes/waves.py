"""Wave surfaces: an analytic sum of sines (height evaluable on the CPU) and scrolling normal-map taps.

Units: metres and seconds, world space with y up. The analytic waves follow deep-water dispersion,
angular frequency omega = sqrt(g k) with k = 2 pi / wavelength, so their speed is physical. The
height is a plain graph, so ``watergraph.evaluate`` gives it on the CPU (buoyancy, gameplay) with
the same float32 arithmetic the shaders use.
"""

from __future__ import annotations

import math

import watergraph as wg

GRAVITY = 9.81
# (amplitude m, wavelength m, direction angle rad, phase rad): a small, choppy lake.
WAVE_TRAIN = (
    (0.020, 3.1, 0.35, 0.0),
    (0.012, 1.7, -0.90, 1.3),
    (0.008, 0.93, 2.10, 2.6),
    (0.005, 0.57, -2.60, 4.1),
)


def _wave_terms(xz: wg.Value, time: wg.Value, amplitude_scale: wg.Value) -> tuple[wg.Value, wg.Value]:
    """Sum over WAVE_TRAIN of A sin(k d.xz - w t + phi) and of its gradient (dh/dx, dh/dz)."""
    height = wg.constant(0.0)
    gradient = wg.vec2(0.0, 0.0)
    for amplitude, wavelength, angle, phase in WAVE_TRAIN:
        k = 2.0 * math.pi / wavelength
        omega = math.sqrt(GRAVITY * k)
        direction = wg.vec2(math.cos(angle), math.sin(angle))
        # Reduced to [0, 2 pi) first: GPUs evaluate sin/cos of large arguments (here up to ~1000 rad)
        # with errors far above float32's, and each GPU differently.
        argument = wg.mod(k * wg.dot(direction, xz) - omega * time + phase, 2.0 * math.pi)
        a = amplitude_scale * amplitude
        height = height + a * wg.sin(argument)
        gradient = gradient + direction * (a * k * wg.cos(argument))
    return height, gradient


@wg.function
def wave_height(xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.float:
    """Surface height (m) above the rest plane at world position xz (m) and time (s).

    Args:
        xz: world position on the rest plane (m).
        time: time since the start (s).
        amplitude_scale: factor on every wave's amplitude, 0 = still water (unitless).

    Returns:
        the height above the rest plane (m).
    """
    height, _ = _wave_terms(xz, time, amplitude_scale)
    return height


@wg.function
def wave_normal(xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.vec3:
    """World-space unit normal of the analytic surface: normalize(-dh/dx, 1, -dh/dz).

    ``amplitude_scale = 0`` gives the flat normal (0, 1, 0) exactly.

    Args:
        xz: world position on the rest plane (m).
        time: time since the start (s).
        amplitude_scale: factor on every wave's amplitude, 0 = still water (unitless).

    Returns:
        the surface normal in world space, y up (unit vector).
    """
    _, gradient = _wave_terms(xz, time, amplitude_scale)
    return wg.normalize(wg.vec3(-gradient.x, 1.0, -gradient.y))


@wg.function
def normal_map_taps(xz: wg.vec2, time: wg.float, strength: wg.float) -> wg.vec3:
    """World-space normal from four taps of a tangent-space normal map, at four scales and speeds.

    As three.js's WaterMesh does: four scrolled, scaled samples of one tileable map, averaged, then
    swizzled from tangent space (z up) to world space (y up). The map is the ``water_normals``
    texture (RGB = 0.5 + 0.5 n), sampled with wrap REPEAT so the taps tile without a seam.

    Args:
        xz: world position on the rest plane (m).
        time: time since the start (s).
        strength: factor on the map's horizontal components, 1 = as the map is (unitless).

    Returns:
        the surface normal in world space, y up (unit vector).

    Textures:
        water_normals: tileable tangent-space normal map, RGB = 0.5 + 0.5 n (wrap repeat).
    """
    normals = wg.texture("water_normals", "color", doc="tileable tangent-space normal map, RGB = 0.5 + 0.5 n",
                         wrap="repeat")
    taps = (
        (1.0 / 4.3, (0.017, 0.029)),
        (1.0 / 4.7, (-0.019, 0.031)),
        (1.0 / 9.1, (0.0101, 0.0097)),
        (1.0 / 1.9, (-0.0109, -0.0113)),
    )
    total = wg.vec3(0.0, 0.0, 0.0)
    for scale, (u_speed, v_speed) in taps:
        uv = xz * scale + wg.vec2(u_speed, v_speed) * time
        total = total + (normals.sample(uv).xyz * 2.0 - 1.0)
    tangent = total * 0.25
    return wg.normalize(wg.vec3(tangent.x * strength, tangent.z, tangent.y * strength))
