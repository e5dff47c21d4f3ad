"""Fresnel reflectance of the air-water interface: Schlick's approximation and the exact formula.

``cos_theta`` is the cosine of the angle between the view direction and the surface normal
(1 looking straight down, 0 at grazing). Water's index of refraction is 1.333 (visible light,
20 degrees C), which gives F0 = ((n - 1) / (n + 1))^2 = 0.0204.
"""

from __future__ import annotations

import watergraph as wg

WATER_IOR = 1.333


@wg.function
def f0_from_ior(ior: wg.float) -> wg.float:
    """Normal-incidence reflectance ((n - 1) / (n + 1))^2 for light arriving from air.

    Args:
        ior: index of refraction of the medium, water 1.333 (unitless).

    Returns:
        F0, the reflectance at normal incidence (fraction, [0, 1]).
    """
    ratio = (ior - 1.0) / (ior + 1.0)
    return ratio * ratio


@wg.function
def fresnel_schlick(cos_theta: wg.float, f0: wg.float) -> wg.float:
    """Schlick: F0 + (1 - F0)(1 - cos theta)^5; exact at 0 and 90 degrees, and for water at most
    0.06 below the exact curve in between (largest near 80 degrees from the normal).

    Args:
        cos_theta: cosine of the angle between view direction and normal, clamped to [0, 1] (unitless).
        f0: reflectance at normal incidence (fraction, [0, 1]).

    Returns:
        the reflectance (fraction, [0, 1]).
    """
    return f0 + (1.0 - f0) * wg.pow(1.0 - wg.saturate(cos_theta), 5.0)


@wg.function
def fresnel_dielectric(cos_theta: wg.float, ior: wg.float) -> wg.float:
    """Exact unpolarised reflectance of a dielectric seen from air (the reference for Schlick).

    With c = cos theta and g = sqrt(n^2 - 1 + c^2):
    F = 1/2 (g - c)^2 / (g + c)^2 * (1 + (c (g + c) - 1)^2 / (c (g - c) + 1)^2).

    Args:
        cos_theta: cosine of the angle between view direction and normal, clamped to [0, 1] (unitless).
        ior: index of refraction of the medium, water 1.333 (unitless).

    Returns:
        the unpolarised reflectance (fraction, [0, 1]).
    """
    c = wg.saturate(cos_theta)
    g = wg.sqrt(wg.max(ior * ior - 1.0 + c * c, 0.0))
    a = (g - c) / (g + c)
    b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0)
    return 0.5 * a * a * (1.0 + b * b)
