"""Analytic daylight sky: Rayleigh and Mie single scattering, the model of three.js r187's ``SkyMesh``.

Public signature::

    sky_radiance(direction: vec3, sun_direction: vec3, turbidity: float, rayleigh: float,
                 mie_coefficient: float, mie_directional_g: float, sun_disc: float) -> vec3
    analytic_sky(direction: Value) -> Value      # the same, with the sky_* / sun_direction uniforms
    reflected_sky(view_point: vec3, world_normal: vec3) -> vec3   # along the reflected view ray

Usage::

    from watergraph.nodes.sky import analytic_sky
    reflected = wg.reflect(wg.normalize(world_view_ray), world_normal)
    colour = analytic_sky(reflected)             # linear RGB; HDR (tone-map it as SkyMesh users do)

The model (Preetham, Shirley & Smits 1999, as three.js's ``SkyMesh`` and ``Sky`` implement it; world
+Y is up, as in r187, which has no ``up`` uniform):

* **Extinction coefficients.** Air molecules scatter with the total Rayleigh coefficient
  ``8 pi^3 (n^2 - 1)^2 (6 + 3 p_n) / (3 N lambda^4 (6 - 7 p_n))`` (n = 1.0003, N = 2.545e25 /m^3,
  depolarisation p_n = 0.035) at the primaries lambda = 680, 550, 450 nm; aerosols with the total Mie
  coefficient ``0.434 c pi (2 pi / lambda)^(v - 2) K`` (Junge exponent v = 4, K = 0.686, 0.678,
  0.666, concentration c = 0.2 turbidity 1e-17). Both are computed below from those formulas
  (:data:`TOTAL_RAYLEIGH`, :data:`MIE_CONSTANT`), in 1/m. ``rayleigh`` and ``mie_coefficient`` scale
  them; the sun fade lowers the Rayleigh factor by ``1 - exp(sun_direction.y / 450000)`` (negligible
  for a unit vector: SkyMesh reads its un-normalised ``sunPosition.y``, so pass the same vector).
* **Optical length.** The path through a homogeneous atmosphere of zenith thickness 8.4 km (Rayleigh)
  and 1.25 km (Mie) along a ray at zenith angle z is ``thickness / (cos z + 0.15 (93.885 - z)^-1.253)``
  with z in degrees (Kasten's relative air mass); below the horizon z is held at 90 degrees.
  Transmittance: ``F_ex = exp(-(beta_R s_R + beta_M s_M))``.
* **Phase functions.** Rayleigh ``3 / (16 pi) (1 + mu^2)`` and Henyey-Greenstein
  ``(1 - g^2) / (4 pi (1 - 2 g mu + g^2)^1.5)``, both normalised over the sphere. Like SkyMesh, the
  sky evaluates the Rayleigh phase at ``mu' = (1 + cos theta) / 2`` rather than at ``cos theta``
  (a remapping that brightens the half of the sky facing the sun); :func:`rayleigh_phase` itself is
  the physical function.
* **Sun.** Irradiance ``1000 max(0, 1 - exp(-(pi / 1.95 - z_sun) / 1.5))`` (fades out just past
  sunset, the "earth shadow" cut-off at 92.3 degrees). The sun disc: every direction within
  0.5333 degrees of the sun's centre (SkyMesh compares the angle from the centre with the sun's
  apparent *diameter*, so the disc has twice the real sun's size), full within 0.391 degrees and
  fading linearly in cos theta (over 2e-5) to 0 at 0.533 degrees, radiance
  ``760 min(E_sun F_ex, 80)``, times ``sun_disc``.
* **Tone curve (SkyMesh's, kept).** In-scattering ``L_in = (E_sun beta(theta) / beta (1 - F_ex))^1.5``,
  multiplied towards sunset by ``mix(1, (E_sun beta(theta) / beta F_ex)^0.5, clamp((1 - sun.y)^5))``;
  a night floor ``0.1 F_ex``; everything times 0.04; plus a constant (0, 0.0003, 0.00075).

Output: linear RGB radiance in SkyMesh's units (about 0.05 to 10 in the sky, up to 6e4 in the sun
disc), for the renderer's tone mapping to compress; nothing is clamped. Clouds (r187's procedural
cloud layer) are not part of this node; the SkyMesh comparison sets its ``cloudCoverage`` to 0.
"""

from __future__ import annotations

import math

import watergraph as wg

from ._glossary import BUILTINS, documented, pick

PRIMARY_WAVELENGTHS = (680e-9, 550e-9, 450e-9)
"""Red, green and blue primaries of the model (m)."""
_AIR_IOR, _MOLECULES_PER_M3, _DEPOLARISATION = 1.0003, 2.545e25, 0.035
_MIE_K, _JUNGE_V = (0.686, 0.678, 0.666), 4.0

TOTAL_RAYLEIGH = tuple(
    8.0 * math.pi**3 * (_AIR_IOR**2 - 1.0) ** 2 * (6.0 + 3.0 * _DEPOLARISATION)
    / (3.0 * _MOLECULES_PER_M3 * wavelength**4 * (6.0 - 7.0 * _DEPOLARISATION))
    for wavelength in PRIMARY_WAVELENGTHS)
"""Total Rayleigh scattering coefficient of air at the primaries (1/m)."""
MIE_CONSTANT = tuple(math.pi * (2.0 * math.pi / wavelength) ** (_JUNGE_V - 2.0) * k
                     for wavelength, k in zip(PRIMARY_WAVELENGTHS, _MIE_K, strict=True))
"""pi (2 pi / lambda)^(v - 2) K per primary (1/m^2): times 0.434 c, the total Mie coefficient."""
RAYLEIGH_ZENITH_LENGTH = 8.4e3
"""Thickness of the homogeneous molecular atmosphere (m)."""
MIE_ZENITH_LENGTH = 1.25e3
"""Thickness of the homogeneous aerosol layer (m)."""
SUN_IRRADIANCE = 1000.0
"""Sun intensity at the zenith, in SkyMesh's units."""
SUN_CUTOFF_ANGLE = math.pi / 1.95
"""Sun zenith angle at which its light is gone (rad, 92.3 degrees)."""
SUN_FADE_STEEPNESS = 1.5
"""How fast the sun's light fades towards the cut-off (rad)."""
SUN_DISC_COS = math.cos(math.radians(32.0 / 60.0))
"""Cosine of the sun disc's angular radius, 32 arcminutes (0.99995668)."""
SUN_DISC_RIM = 50000.0
"""Slope of the disc's rim in 1 / cos theta: 2e-5 wide in cos theta, from 0.391 to 0.533 degrees."""
EXPOSURE = 0.04
"""SkyMesh's scale from scattered light to output radiance."""
SKY_FLOOR = (0.0, 0.0003, 0.00075)
"""Radiance added everywhere (linear RGB), SkyMesh's night-sky tint."""

DEFAULT_SUN_DIRECTION = (0.0, 0.42261826, -0.90630779)
"""Default sun: 25 degrees above the horizon, towards -z (unit vector)."""


@wg.function
def rayleigh_phase(cos_theta: wg.float) -> wg.float:
    """Rayleigh phase function 3 / (16 pi) (1 + cos^2 theta), normalised over the sphere.

    Args:
        cos_theta: cosine of the scattering angle (unitless, [-1, 1]).

    Returns:
        the phase function (1/sr); its integral over the sphere is 1.
    """
    return 3.0 / (16.0 * math.pi) * (1.0 + cos_theta * cos_theta)


@wg.function
def henyey_greenstein_phase(cos_theta: wg.float, g: wg.float) -> wg.float:
    """Henyey-Greenstein phase function (1 - g^2) / (4 pi (1 - 2 g cos theta + g^2)^1.5).

    Args:
        cos_theta: cosine of the scattering angle (unitless, [-1, 1]).
        g: asymmetry, the mean cosine of the scattering angle; 0 isotropic, towards 1 forward (unitless, (-1, 1)).

    Returns:
        the phase function (1/sr); its integral over the sphere is 1.
    """
    g2 = g * g
    return (1.0 - g2) / (4.0 * math.pi) / wg.pow(1.0 - 2.0 * g * cos_theta + g2, 1.5)


@wg.function
def optical_length(up_cos: wg.float) -> wg.float:
    """Relative air mass of a ray: 1 / (cos z + 0.15 (93.885 - z)^-1.253), z its zenith angle in degrees.

    Kasten's formula: 1 at the zenith, about 38 at the horizon; a ray below the horizon is held at
    z = 90 degrees (the formula's singularity lies at 93.885).

    Args:
        up_cos: the ray's direction's y, the cosine of its zenith angle (unitless, [-1, 1]).

    Returns:
        the path length through the atmosphere in zenith thicknesses (unitless, >= 1).
    """
    above = wg.max(up_cos, 0.0)
    zenith_degrees = wg.acos(above) * (180.0 / math.pi)
    return 1.0 / (above + 0.15 * wg.pow(93.885 - zenith_degrees, -1.253))


@wg.function
def sun_intensity(sun_up_cos: wg.float) -> wg.float:
    """The sun's intensity, fading out as it sets: 1000 max(0, 1 - exp(-(pi / 1.95 - z) / 1.5)).

    Args:
        sun_up_cos: the sun direction's y, the cosine of its zenith angle z (unitless, [-1, 1]).

    Returns:
        the sun's intensity (SkyMesh's units, 0..1000; 0 once the sun is 2.3 degrees below the horizon).
    """
    zenith = wg.acos(wg.clamp(sun_up_cos, -1.0, 1.0))
    return SUN_IRRADIANCE * wg.max(0.0, 1.0 - wg.exp(-(SUN_CUTOFF_ANGLE - zenith) / SUN_FADE_STEEPNESS))


@wg.function
def sky_radiance(direction: wg.vec3, sun_direction: wg.vec3, turbidity: wg.float, rayleigh: wg.float,
                 mie_coefficient: wg.float, mie_directional_g: wg.float, sun_disc: wg.float) -> wg.vec3:
    """Radiance of the clear sky seen along ``direction`` (world space, y up), see the module docstring.

    Args:
        direction: view direction, from the eye into the sky, any length (world space, y up).
        sun_direction: towards the sun, normalised here; pass SkyMesh's sunPosition (world space, unit vector).
        turbidity: haze, the Mie concentration factor; SkyMesh's default 2 (unitless, 1..20).
        rayleigh: factor on the molecular scattering; SkyMesh's default 1 (unitless, 0..4).
        mie_coefficient: factor on the aerosol scattering; SkyMesh's default 0.005 (unitless, 0..0.1).
        mie_directional_g: Henyey-Greenstein asymmetry of the aerosol glow; SkyMesh's default 0.8 (unitless, [0, 1)).
        sun_disc: 1 draws the solar disc, 0 hides it (fraction, [0, 1]).

    Returns:
        the sky's radiance (linear RGB, SkyMesh's units, unclamped HDR).
    """
    view = wg.normalize(direction).named("sky_view")
    sun = wg.normalize(sun_direction).named("sun")
    sun_e = sun_intensity(sun.y).named("sun_intensity")
    # SkyMesh's sun fade f = 1 - clamp(1 - exp(y / 450000)) lowers the factor by 1 - f
    fade = wg.clamp(1.0 - wg.exp(sun_direction.y / 450000.0), 0.0, 1.0)
    beta_r = wg.vec3(*TOTAL_RAYLEIGH) * (rayleigh - fade)
    beta_m = wg.vec3(*MIE_CONSTANT) * (0.434 * 0.2e-17 * turbidity * mie_coefficient)
    beta_r, beta_m = beta_r.named("beta_rayleigh"), beta_m.named("beta_mie")

    air_mass = optical_length(view.y)
    extinction = wg.exp(-(beta_r * (RAYLEIGH_ZENITH_LENGTH * air_mass) + beta_m * (MIE_ZENITH_LENGTH * air_mass)))
    extinction = extinction.named("sky_transmittance")

    cos_theta = wg.dot(view, sun).named("sun_cos")
    scattered = beta_r * rayleigh_phase(cos_theta * 0.5 + 0.5) + beta_m * henyey_greenstein_phase(
        cos_theta, mie_directional_g)
    source = (sun_e * scattered / (beta_r + beta_m)).named("sky_source")
    inscattered = wg.pow(source * (1.0 - extinction), 1.5)
    sunset = wg.clamp(wg.pow(1.0 - sun.y, 5.0), 0.0, 1.0)
    inscattered = inscattered * wg.mix(wg.vec3(1.0), wg.pow(source * extinction, 0.5), sunset)
    night = extinction * 0.1

    rim = wg.clamp((cos_theta - SUN_DISC_COS) * SUN_DISC_RIM, 0.0, 1.0) * sun_disc
    disc = wg.min(extinction * sun_e, 80.0) * (760.0 * rim)
    return (inscattered + night) * EXPOSURE + disc + wg.vec3(*SKY_FLOOR)


# The uniforms analytic_sky declares (and reflected_sky through it), for their docstrings.
_UNIFORMS = {
    "sun_direction": "towards the sun (world space, unit vector), default (0, 0.422618, -0.906308).",
    "sky_turbidity": "haze (unitless, 1..20), default 2.",
    "sky_rayleigh": "molecular scattering factor (unitless, 0..4), default 1.",
    "sky_mie_coefficient": "aerosol scattering factor (unitless, 0..0.1), default 0.005.",
    "sky_mie_directional_g": "aerosol glow asymmetry (unitless, 0..0.999), default 0.8.",
    "sky_sun_disc": "1 draws the solar disc, 0 hides it (fraction, 0..1), default 1.",
}


@documented(uniforms=_UNIFORMS)
def analytic_sky(direction: wg.Value) -> wg.Value:
    """:func:`sky_radiance` along ``direction`` with its parameters as uniforms (SkyMesh's defaults).

    Args:
        direction: view direction into the sky, any length (world space, y up).

    Returns:
        the sky's radiance (linear RGB, SkyMesh's units, unclamped HDR).
    """
    sun = wg.uniform("sun_direction", wg.vec3, DEFAULT_SUN_DIRECTION, doc="towards the sun, world space")
    turbidity = wg.uniform("sky_turbidity", wg.float, 2.0, doc="haze of the analytic sky", range=(1.0, 20.0))
    rayleigh = wg.uniform("sky_rayleigh", wg.float, 1.0, doc="molecular scattering factor", range=(0.0, 4.0))
    mie = wg.uniform("sky_mie_coefficient", wg.float, 0.005, doc="aerosol scattering factor", range=(0.0, 0.1))
    g = wg.uniform("sky_mie_directional_g", wg.float, 0.8, doc="aerosol glow asymmetry", range=(0.0, 0.999))
    disc = wg.uniform("sky_sun_disc", wg.float, 1.0, doc="1 draws the solar disc, 0 hides it", range=(0.0, 1.0))
    return sky_radiance(direction, sun, turbidity, rayleigh, mie, g, disc).named("sky")


@wg.function
@documented(uniforms=_UNIFORMS, builtins=pick(BUILTINS, "inverse_view"))
def reflected_sky(view_point: wg.vec3, world_normal: wg.vec3) -> wg.vec3:
    """:func:`analytic_sky` along the view ray through ``view_point`` reflected off ``world_normal``.

    What a mirror-like surface shows where nothing else is reflected: the fallback where SSR misses
    and the planar mirror's sky (:func:`watergraph.nodes.water.water_surface`, ``sky="analytic"``).

    Args:
        view_point: the surface point in view space (m).
        world_normal: the surface (wave) normal in world space (unit vector).

    Returns:
        the sky's radiance along the reflected ray (linear RGB, SkyMesh's units, unclamped HDR).
    """
    world_ray = (wg.inverse_view() * wg.vec4(view_point, 0.0)).xyz  # eye to surface, in world space
    return analytic_sky(wg.reflect(wg.normalize(world_ray), world_normal)).named("reflected_sky")
