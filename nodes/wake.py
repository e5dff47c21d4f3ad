"""Kelvin ship wakes from a boat's recent path: the 19.47-degree V of deep-water waves and a foam trail.

Public signature and use::

    path = boat_path()                                 # uniform 'boat_path': vec4[16], newest first
    wake = kelvin_wake(world_xz, wg.time(), path)      # vec4(height m, dh/dx, dh/dz, foam 0..1)
    normal = wake_normal(wake)                         # world-space unit normal of the wake alone

(It works in either stage of a material: displace by the height per vertex, shade the normal and foam per fragment.)

**The path.** ``boat_path`` is a uniform array of :data:`PATH_SAMPLES` vec4 samples
``(x m, z m, emission time s, strength)``, sample 0 the newest (the boat now), each next one older.
``strength`` 0 marks an unused slot (a boat that has only just started), 1 a full-size wake. The
application shifts the array along as the boat moves (a ring of the last 16 positions, say one
every 0.5 s). The boat's velocity at sample k is the central difference of its neighbours
(``path[k - 1]`` and ``path[k + 1]``; at the ends the clamped index makes it one-sided).

**The waves (physics).** A disturbance made at P, tau seconds ago, radiates deep-water waves of every
direction theta (relative to the boat's velocity U there). The waves that keep pace with the boat have
phase speed c = U cos(theta) (deep water: omega^2 = g k, so k = g / c^2), and their energy travels at
the group speed c / 2: after tau it lies at P + (c tau / 2)(cos theta, sin theta), a circle through P
of diameter U tau / 2 along the velocity. Over all the emission points of a straight run those circles
have an envelope, the cusp line, through the boat at half-angle arcsin((U tau / 4) / (3 U tau / 4))
= arcsin(1/3) = 19.47 degrees; there two ring crossings merge, so the summed amplitude peaks there (a
caustic). Each path sample contributes one ring: a Gaussian band of width ``ring_width`` about its
circle, whose amplitude fades with age in closed form,
``a(tau) = amplitude * exp(-tau / lifetime) * sqrt(ring_width / (ring_width + U tau / 4))``
(viscous decay times the 2-D spreading of a ring's energy over its growing radius), carrying a local
plane wave ``cos(k |x - P| - omega tau)`` with k = g / c^2 and omega = g / c. The hull filters out
waves much shorter than itself: c is kept above 0.35 U and the steep short waves (cos theta < 0.5)
fade out. The slopes are the height's exact gradient: the envelope's and the hull filter's change
and the phase's change with direction count as much as the plane wave's own ``-a sin(phase) k n``
here (a ring narrower than its wavelength), so that slope alone is not the surface's.

**The foam trail.** Along the path polyline, foam of half-width ``foam_width * (1 + 0.2 tau)`` (the
turbulent wake widens as it ages) that fades as ``exp(-tau / foam_lifetime)``, broken up by a
fixed pattern of crossed ripples so it does not read as a painted stripe.
"""

from __future__ import annotations

import math

import watergraph as wg

GRAVITY = 9.81
PATH_SAMPLES = 16
MIN_PHASE_SPEED = 0.35  # of the boat's speed: the hull filters out shorter, slower waves
KELVIN_HALF_ANGLE = math.degrees(math.asin(1.0 / 3.0))
"""The cusp-line half-angle of a deep-water Kelvin wake (degrees): arcsin(1/3) = 19.47."""


def boat_path(name: str = "boat_path", samples: int = PATH_SAMPLES) -> wg.ArrayValue:
    """The boat's recent path as a uniform array: ``samples`` vec4s (x m, z m, time s, strength), newest first.

    All zeros by default: every slot has strength 0, so there is no wake until the application
    writes the path.

    Args:
        name: the uniform's name (identifier); default 'boat_path'.
        samples: the array length, 2..128 (samples); default 16.

    Returns:
        the uniform array (m, m, s, unitless per element).

    Uniforms:
        boat_path: path samples (x m, z m, emission time s, strength 0..1), newest first; default 0.
    """
    path = wg.uniform(name, wg.array(wg.vec4, samples), 0.0,
                      doc="boat path samples (x m, z m, emission time s, strength 0..1), newest first")
    assert isinstance(path, wg.ArrayValue)  # wg.uniform of an array type is an array
    return path


def _sample_terms(xz: wg.Value, time: wg.Value, newer: wg.Value, sample: wg.Value, older: wg.Value,
                  amplitude: float, ring_width: float, lifetime: float) -> tuple[wg.Value, wg.Value]:
    """One path sample's ring: (height, dh/dx, dh/dz, envelope) and nothing else."""
    origin = sample.xy.named("origin")
    since = (time - sample.z).named("since_emission")
    alive = wg.step(0.0, since) * sample.w  # a future or unused sample adds nothing
    age = wg.max(since, 0.0).named("age")  # and its terms stay finite
    velocity = ((newer.xy - older.xy) / wg.max(newer.z - older.z, 1e-3)).named("velocity")
    speed = wg.length(velocity).named("speed")
    heading = (velocity / wg.max(speed, 1e-4)).named("heading")
    # the stationary waves' energy circle: diameter U tau / 2 along the heading
    radius = (speed * age * 0.25).named("ring_radius")
    to_centre = (xz - (origin + heading * radius)).named("to_ring_centre")
    from_centre = wg.length(to_centre)
    off_ring = ((from_centre - radius) / ring_width).named("off_ring")
    band = wg.exp(-off_ring * off_ring)
    fade = wg.exp(-age / lifetime) * wg.sqrt(ring_width / (ring_width + radius))
    offset = (xz - origin).named("offset")
    distance = wg.length(offset).named("distance")
    reach = wg.max(distance, 1e-4)
    direction = (offset / reach).named("direction")
    cos_theta = wg.dot(direction, heading).named("cos_theta")
    hull_filter = wg.smoothstep(0.25, 0.5, cos_theta)
    phase_speed = (wg.max(speed * cos_theta, speed * MIN_PHASE_SPEED) + 1e-3).named("phase_speed")
    wavenumber = (GRAVITY / (phase_speed * phase_speed)).named("wavenumber")
    phase = wg.mod(wavenumber * distance - GRAVITY / phase_speed * age, 2.0 * math.pi).named("phase")
    envelope = (alive * fade * band).named("ring_envelope")
    wave = (amplitude * envelope * hull_filter).named("wave_amplitude")
    # the exact gradient of wave * cos(phase) (see tests/test_wake_slopes.py for why the plane wave's
    # slope alone is not enough): d band = band * -2 off_ring n_centre / ring_width, d hull_filter =
    # smoothstep' d cos_theta, d cos_theta = (heading - cos_theta direction) / distance, and
    # d phase = k direction + k (age - 2 distance / c) d c with d c = speed d cos_theta above the clamp
    d_band = to_centre * (-2.0 * off_ring / (ring_width * wg.max(from_centre, 1e-4)))
    ramp = wg.saturate((cos_theta - 0.25) / 0.25)
    d_cos = ((heading - direction * cos_theta) / reach).named("d_cos_theta")
    d_speed = wg.step(speed * MIN_PHASE_SPEED, speed * cos_theta) * speed
    d_phase = direction * wavenumber + d_cos * (d_speed * wavenumber * (age - 2.0 * distance / phase_speed))
    sine, cosine = wg.sin(phase), wg.cos(phase)
    d_amplitude = (d_band * hull_filter + d_cos * (24.0 * ramp * (1.0 - ramp))) * (amplitude * alive * fade * band)
    slope = (d_amplitude * cosine - d_phase * (wave * sine)).named("ring_slope")
    return wg.vec4(wave * cosine, slope, envelope), age


def _trail_foam(xz: wg.Value, sample: wg.Value, older: wg.Value, age: wg.Value, time: wg.Value,
                foam_width: float, foam_lifetime: float) -> wg.Value:
    """Foam of the path segment from this sample to the next older one (0..1)."""
    start = sample.xy
    along = (older.xy - start).named("segment")
    t = wg.saturate(wg.dot(xz - start, along) / wg.max(wg.dot(along, along), 1e-6)).named("along_segment")
    closest_age = wg.mix(age, time - older.z, t).named("trail_age")
    gap = wg.distance(xz, start + along * t)
    trail_age = wg.max(closest_age, 0.0).named("trail_age_clamped")
    half_width = (foam_width * (1.0 + 0.2 * trail_age)).named("trail_half_width")
    core = 1.0 - wg.smoothstep(0.35 * half_width, half_width, gap)
    alive = wg.step(0.0, closest_age) * wg.min(sample.w, older.w)
    return core * alive * wg.exp(-trail_age / foam_lifetime)


def _wake_sums(world_xz: wg.Value, time: wg.Value, path: wg.ArrayValue, amplitude: float, ring_width: float,
               lifetime: float, foam_width: float, foam_lifetime: float) -> tuple[wg.Value, wg.Value]:
    def body(i: wg.Value, waves: wg.Value, foam: wg.Value) -> tuple[wg.Value, wg.Value]:
        # past either end the index clamps: the last sample's "older" and the first one's "newer" are
        # the sample itself, so there is no segment beyond the path and the velocity is one-sided
        sample, older, newer = path[i].named("sample"), path[i + 1].named("older"), path[i - 1].named("newer")
        terms, age = _sample_terms(world_xz, time, newer, sample, older, amplitude, ring_width, lifetime)
        return waves + terms, wg.max(foam, _trail_foam(world_xz, sample, older, age, time, foam_width,
                                                       foam_lifetime))

    return wg.loop(len(path), (wg.vec4(0.0), 0.0), body, name="wake_samples", labels=["waves", "foam"])


def _turbulence(world_xz: wg.Value, time: wg.Value) -> wg.Value:
    """A fixed, slowly drifting pattern of crossed ripples in 0.55..1 that breaks the trail up."""
    a = wg.sin(wg.mod(1.9 * world_xz.x + 1.3 * world_xz.y + 0.7 * time, 2.0 * math.pi))
    b = wg.sin(wg.mod(-1.1 * world_xz.x + 2.3 * world_xz.y - 0.5 * time, 2.0 * math.pi))
    return 0.775 + 0.225 * a * b


def kelvin_wake(world_xz: wg.Value, time: wg.Value, path: wg.ArrayValue, amplitude: float = 0.06,
                ring_width: float = 0.8, lifetime: float = 8.0, foam_width: float = 0.9,
                foam_lifetime: float = 5.0) -> wg.Value:
    """The wake of a boat's path at world ``world_xz``: vec4(height, dh/dx, dh/dz, foam).

    Add the height to the water's and the slopes to its gradient (or use :func:`wake_normal`); the
    foam (0..1) goes wherever the material's foam goes. See the module docstring for the model.

    Args:
        world_xz: world position on the rest plane (m).
        time: the time the path's sample times count in (s).
        path: the path samples, as :func:`boat_path` declares them (m, m, s, unitless).
        amplitude: wave amplitude of a fresh ring (m); default 0.06.
        ring_width: width of each ring's band, about the hull's beam (m); default 0.8.
        lifetime: e-folding time of the waves' viscous decay (s); default 8.0.
        foam_width: half-width of the fresh foam trail (m); default 0.9.
        foam_lifetime: e-folding time of the trail's foam (s); default 5.0.

    Returns:
        vec4(height m, dh/dx unitless, dh/dz unitless, foam 0..1 (unitless)).
    """
    waves, foam = _wake_sums(world_xz, time, path, amplitude, ring_width, lifetime, foam_width, foam_lifetime)
    return wg.vec4(waves.xyz, wg.saturate(foam * _turbulence(world_xz, time))).named("kelvin_wake")


def kelvin_envelope(world_xz: wg.Value, time: wg.Value, path: wg.ArrayValue, ring_width: float = 0.8,
                    lifetime: float = 8.0) -> wg.Value:
    """The wave envelope of the wake (the rings' summed amplitude before the waves' phase and the hull
    filter, per unit ``amplitude``): where it peaks is the Kelvin cusp line.

    Args:
        world_xz: world position on the rest plane (m).
        time: the time the path's sample times count in (s).
        path: the path samples, as :func:`boat_path` declares them (m, m, s, unitless).
        ring_width: width of each ring's band (m); default 0.8.
        lifetime: e-folding time of the waves' viscous decay (s); default 8.0.

    Returns:
        the summed ring envelope (unitless; 1 is one fresh ring's peak).
    """
    waves, _ = _wake_sums(world_xz, time, path, 1.0, ring_width, lifetime, 1.0, 1.0)
    return waves.w


def wake_normal(wake: wg.Value) -> wg.Value:
    """The unit normal of the wake's surface alone, normalize(-dh/dx, 1, -dh/dz).

    Args:
        wake: the vec4 of :func:`kelvin_wake` (m, unitless, unitless, unitless).

    Returns:
        the world-space normal, y up (unit vector).
    """
    return wg.normalize(wg.vec3(-wake.y, 1.0, -wake.z))
