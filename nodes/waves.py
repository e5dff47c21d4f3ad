"""Wave surfaces: a sum of sines, Gerstner (trochoidal) displacement, scrolling normal-map taps.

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


# --- Gerstner (trochoidal) waves: displaced geometry, the same on the GPU and the CPU ------------------
#
# Each wave is given by its spatial periods along x and z (m), its time period (s), its amplitude (m),
# its phase (cycles) and its steepness Q (0: a sine, 1: the sharpest crest without loops). The periods
# are chosen as short binary fractions (multiples of 1/16 m and 1/64 s): then ``mod(x, period)`` is
# *exact* in float32 for |x| up to 2 km and t up to hours (n * period is exact, and Sterbenz's lemma
# makes x - n * period exact), so the phase loses nothing to the size of x, z or t on any target. The
# wave number and direction follow from the two spatial periods; the time periods are the deep-water
# dispersion omega = sqrt(g k) rounded to 1/64 s (within 0.3% of it). Derived from (wavelength m,
# direction rad): (40, 0.3), (17, -0.7), (7.3, 1.9), (3.1, -2.4).
# (amplitude m, period along x m, period along z m, period s, phase cycles, steepness)
GERSTNER_WAVES = (
    (0.50, 41.875, 135.375, 5.0625, 0.00, 0.9),
    (0.22, 22.25, -26.375, 3.296875, 0.21, 0.8),
    (0.08, -22.5625, 7.6875, 2.15625, 0.57, 0.7),
    (0.035, -4.1875, -4.5625, 1.40625, 0.83, 0.6),
)
REST_POINT_ITERATIONS = 8


def gerstner_constants() -> list[tuple[float, ...]]:
    """Per wave: amplitude, period x, period z, period t, phase, steepness, wave number k, direction x, z."""
    table: list[tuple[float, ...]] = []
    for amplitude, period_x, period_z, period_t, phase, steepness in GERSTNER_WAVES:
        kx, kz = 2.0 * math.pi / period_x, 2.0 * math.pi / period_z
        k = math.hypot(kx, kz)
        table.append((amplitude, period_x, period_z, period_t, phase, steepness, k, kx / k, kz / k))
    return table


def gerstner_lipschitz() -> float:
    """L = sum Q k A: a bound on how much the horizontal displacement can stretch distances (< 1)."""
    return sum(q * k * a for a, _, _, _, _, q, k, _, _ in gerstner_constants())


def rest_point_error_bound(iterations: int = REST_POINT_ITERATIONS, amplitude_scale: float = 1.0) -> float:
    """Bound (m) on the height error of :func:`gerstner_height` from stopping the fixed-point solve.

    The solve iterates p <- w - H(p) from p = w, where H is the horizontal displacement. H is
    Lipschitz with L = s * sum Q k A < 1 (s the amplitude scale), so the error after n steps is at
    most L^n |p* - w| <= L^n s sum Q A, and the height, whose slope is at most s sum k A, is off by
    at most s sum k A * L^n * s sum Q A. (float32 rounding of p adds about |w| * 6e-8 * slope.)
    """
    table = gerstner_constants()
    lipschitz = amplitude_scale * gerstner_lipschitz()
    reach = amplitude_scale * sum(q * a for a, _, _, _, _, q, _, _, _ in table)
    slope = amplitude_scale * sum(k * a for a, _, _, _, _, _, k, _, _ in table)
    return slope * lipschitz ** iterations * reach


@wg.function
def sin_cos_turns(turns: wg.float) -> wg.vec2:
    """(sin, cos) of ``2 pi turns``, to about 1e-7 on every target.

    GPUs' own sin/cos differ by up to ~2e-4 (SwiftShader, measured), too coarse for heights that
    must agree to 1e-4 m. So: reduce to the nearest quarter turn (exact in float32: q / 4 is a short
    binary fraction), evaluate Taylor polynomials on [-pi/4, pi/4] (truncation error below 3e-9 for
    sin, 3e-8 for cos), rotate by the quadrant.

    Args:
        turns: the angle in whole turns, 1 = 2 pi rad (turns).

    Returns:
        (sin, cos) of the angle (unitless).
    """
    fraction = wg.fract(turns)
    quarter = wg.floor(fraction * 4.0 + 0.5)
    x = (fraction - quarter * 0.25) * (2.0 * math.pi)
    x2 = x * x
    sine = x * (1.0 + x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362880.0)))))
    cosine = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40320.0))))
    quadrant = wg.mod(quarter, 4.0)
    first = wg.select(quadrant == 1.0, wg.vec2(cosine, -sine), wg.vec2(sine, cosine))
    second = wg.select(quadrant == 3.0, wg.vec2(-cosine, sine), wg.vec2(-sine, -cosine))
    return wg.select(quadrant < 1.5, first, second)


@wg.tangent_of(sin_cos_turns)
@wg.function
def _sin_cos_turns_tangent(turns: wg.float, d_turns: wg.float) -> wg.vec2:
    """What ``wg.derivative`` and ``wg.gradient`` use for a call of :func:`sin_cos_turns`: d(sin, cos)
    = 2 pi d_turns (cos, -sin), from the (sin, cos) the call computes anyway (the derivatives of its
    polynomials would be two more polynomials, equal to these within their truncation error)."""
    turn = sin_cos_turns(turns)
    return (2.0 * math.pi * d_turns) * wg.vec2(turn.y, -turn.x)


def _gerstner_cycles(rest_xz: wg.Value, time: wg.Value, period_x: float, period_z: float, period_t: float,
                     phase: float) -> wg.Value:
    """One wave's phase theta / (2 pi) at ``rest_xz``: exact reductions first (see GERSTNER_WAVES),
    then the sum of fractions in cycles."""
    return (wg.mod(rest_xz.x, period_x) / period_x + wg.mod(rest_xz.y, period_z) / period_z
            - wg.mod(time, period_t) / period_t + phase)


def _gerstner_terms(rest_xz: wg.Value, time: wg.Value, amplitude_scale: wg.Value) -> tuple[wg.Value, wg.Value]:
    """The displacement (dx, height, dz) of the rest point ``rest_xz`` and the surface normal there."""
    offset = wg.vec3(0.0, 0.0, 0.0)
    slope = wg.vec3(0.0, 0.0, 0.0)  # sum of D.x k A cos, Q k A sin, D.z k A cos
    for amplitude, period_x, period_z, period_t, phase, steepness, k, dx, dz in gerstner_constants():
        cycles = _gerstner_cycles(rest_xz, time, period_x, period_z, period_t, phase)
        a = amplitude_scale * amplitude
        turn = sin_cos_turns(cycles)
        sine, cosine = turn.x, turn.y
        offset = offset + wg.vec3(steepness * dx, 0.0, steepness * dz) * (a * cosine) + wg.vec3(0.0, 1.0, 0.0) * (
            a * sine)
        slope = slope + wg.vec3(dx * k * cosine, steepness * k * sine, dz * k * cosine) * a
    normal = wg.normalize(wg.vec3(-slope.x, 1.0 - slope.y, -slope.z))
    return offset, normal


@wg.function
def gerstner_offset(rest_xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.vec3:
    """Displacement (m) of the water particle at rest at world ``rest_xz``: (dx, height, dz).

    Args:
        rest_xz: the particle's rest position on the plane, world space (m).
        time: time since the start (s).
        amplitude_scale: factor on every wave's amplitude, 0 = still water (unitless).

    Returns:
        (dx, height, dz) of the particle (m).
    """
    offset, _ = _gerstner_terms(rest_xz, time, amplitude_scale)
    return offset


@wg.function
def gerstner_normal(rest_xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.vec3:
    """World-space unit normal of the displaced surface at the particle at rest at ``rest_xz``.

    Args:
        rest_xz: the particle's rest position on the plane, world space (m).
        time: time since the start (s).
        amplitude_scale: factor on every wave's amplitude, 0 = still water (unitless).

    Returns:
        the surface normal in world space, y up (unit vector).
    """
    _, normal = _gerstner_terms(rest_xz, time, amplitude_scale)
    return normal


@wg.function
def gerstner_rest_point(world_xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.vec2:
    """The rest point whose particle is displaced to world ``world_xz`` (fixed-point iterations;
    error bound: :func:`rest_point_error_bound`).

    Args:
        world_xz: a world position on the plane (m).
        time: time since the start (s).
        amplitude_scale: factor on every wave's amplitude, 0 = still water (unitless).

    Returns:
        the rest position whose particle is displaced there (m).
    """
    rest = world_xz
    for _ in range(REST_POINT_ITERATIONS):
        rest = world_xz - gerstner_offset(rest, time, amplitude_scale).xz
    return rest


@wg.function
def gerstner_height(world_xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.float:
    """Height (m) of the displaced water surface above world ``world_xz`` at ``time``.

    Args:
        world_xz: a world position on the plane (m).
        time: time since the start (s).
        amplitude_scale: factor on every wave's amplitude, 0 = still water (unitless).

    Returns:
        the height above the rest plane (m).
    """
    return gerstner_offset(gerstner_rest_point(world_xz, time, amplitude_scale), time, amplitude_scale).y



def gerstner_jacobian_of(rest_xz: wg.Value, time: wg.Value, amplitude_scale: wg.Value,
                         waves: list[tuple[float, ...]]) -> wg.Value:
    """:func:`gerstner_jacobian` for any wave table in the :func:`gerstner_constants` layout.

    Each wave moves the particle by Q A d cos(theta) horizontally, theta = k d.x - omega t + phase, so
    with s_i = Q k A sin(theta_i) the derivative of the horizontal map is I - sum s_i d_i d_i^T and
    J = (1 - sum s dx^2)(1 - sum s dz^2) - (sum s dx dz)^2. One wave alone gives J = 1 - Q k A
    sin(theta), negative (the surface folds over itself, the crest loops) exactly where Q k A > 1.

    Args:
        rest_xz: the particle's rest position on the plane, world space (m).
        time: time since the start (s).
        amplitude_scale: factor on every wave's amplitude, 0 = still water (unitless).
        waves: per wave (amplitude, period x, period z, period t, phase, steepness, k, direction x, z),
            as :func:`gerstner_constants` gives them (m, m, m, s, cycles, unitless, rad/m, unit vector).

    Returns:
        the Jacobian determinant of the horizontal displacement (unitless, 1 = undistorted).
    """
    squeeze = wg.vec3(0.0, 0.0, 0.0)  # sum of s dx^2, s dx dz, s dz^2
    for amplitude, period_x, period_z, period_t, phase, steepness, k, dx, dz in waves:
        sine = sin_cos_turns(_gerstner_cycles(rest_xz, time, period_x, period_z, period_t, phase)).x
        squeeze = squeeze + wg.vec3(dx * dx, dx * dz, dz * dz) * (steepness * k * amplitude * amplitude_scale * sine)
    return (1.0 - squeeze.x) * (1.0 - squeeze.z) - squeeze.y * squeeze.y


@wg.function
def gerstner_jacobian(rest_xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.float:
    """J = det d(x + Dx, z + Dz) / d(x, z) of the Gerstner waves: how the surface's area is squeezed.

    J = 1 on still water, J < 1 where the horizontal motion squeezes the surface together (the
    crests), J > 1 where it stretches it (the troughs), J < 0 where it folds over itself. The
    default waves have sum Q k A = 0.23 (:func:`gerstner_lipschitz`), so J stays within
    (1 -+ 0.23)^2 at amplitude_scale 1 (sampled: 0.79..1.24); the foam thresholds of :mod:`.foam`
    are set on that scale.
    Closed form: :func:`gerstner_jacobian_of`.

    Args:
        rest_xz: the particle's rest position on the plane, world space (m).
        time: time since the start (s).
        amplitude_scale: factor on every wave's amplitude, 0 = still water (unitless).

    Returns:
        the Jacobian determinant of the horizontal displacement (unitless, 1 = undistorted).
    """
    return gerstner_jacobian_of(rest_xz, time, amplitude_scale, gerstner_constants())
