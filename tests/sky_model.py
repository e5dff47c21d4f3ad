"""An independent float64 NumPy evaluation of the daylight model that nodes/sky.py implements.

Written from the formulas (Preetham et al. 1999 as three.js's SkyMesh arranges them; see the
nodes/sky.py docstring), with every coefficient computed here from its physical definition, so that
the node's float32 graph is checked against arithmetic it does not share.
"""

from __future__ import annotations

import numpy as np

WAVELENGTHS = np.array([680e-9, 550e-9, 450e-9])


def total_rayleigh() -> np.ndarray:
    n, molecules, depolarisation = 1.0003, 2.545e25, 0.035
    return (8 * np.pi**3 * (n * n - 1) ** 2 * (6 + 3 * depolarisation)
            / (3 * molecules * WAVELENGTHS**4 * (6 - 7 * depolarisation)))


def mie_constant() -> np.ndarray:
    return np.pi * (2 * np.pi / WAVELENGTHS) ** 2 * np.array([0.686, 0.678, 0.666])


def relative_air_mass(up_cos: np.ndarray) -> np.ndarray:
    zenith = np.arccos(np.maximum(up_cos, 0.0))
    return 1.0 / (np.cos(zenith) + 0.15 * (93.885 - np.degrees(zenith)) ** -1.253)


def sky(direction: np.ndarray, sun_position: np.ndarray, turbidity: float = 2.0, rayleigh: float = 1.0,
        mie_coefficient: float = 0.005, g: float = 0.8, sun_disc: float = 1.0) -> np.ndarray:
    """Radiance (..., 3) along ``direction`` (..., 3), float64."""
    view = np.asarray(direction, np.float64)
    view = view / np.linalg.norm(view, axis=-1, keepdims=True)
    sun_position = np.asarray(sun_position, np.float64)
    sun = sun_position / np.linalg.norm(sun_position)
    sun_e = 1000.0 * max(0.0, 1.0 - np.exp(-(np.pi / 1.95 - np.arccos(np.clip(sun[1], -1, 1))) / 1.5))
    fade = 1.0 - np.clip(1.0 - np.exp(sun_position[1] / 450000.0), 0.0, 1.0)
    beta_r = total_rayleigh() * (rayleigh - (1.0 - fade))
    beta_m = 0.434 * (0.2 * turbidity * 1e-17) * mie_constant() * mie_coefficient
    mass = relative_air_mass(view[..., 1])[..., None]
    extinction = np.exp(-(beta_r * 8.4e3 * mass + beta_m * 1.25e3 * mass))
    cos_theta = (view @ sun)[..., None]
    mu = cos_theta * 0.5 + 0.5
    rayleigh_phase = 3 / (16 * np.pi) * (1 + mu**2)
    mie_phase = (1 - g * g) / (4 * np.pi * (1 - 2 * g * cos_theta + g * g) ** 1.5)
    source = sun_e * (beta_r * rayleigh_phase + beta_m * mie_phase) / (beta_r + beta_m)
    inscattered = (source * (1 - extinction)) ** 1.5
    sunset = np.clip((1 - sun[1]) ** 5, 0, 1)
    inscattered = inscattered * (1 + (np.sqrt(source * extinction) - 1) * sunset)
    rim = np.clip((cos_theta - np.cos(np.radians(32 / 60))) * 50000, 0, 1) * sun_disc
    disc = np.minimum(sun_e * extinction, 80) * 760 * rim
    return (inscattered + 0.1 * extinction) * 0.04 + disc + np.array([0.0, 0.0003, 0.00075])


def sun_vector(elevation_degrees: float, azimuth_degrees: float = 0.0) -> np.ndarray:
    """Unit vector towards the sun: elevation above the horizon, azimuth from -z towards +x."""
    e, a = np.radians(elevation_degrees), np.radians(azimuth_degrees)
    return np.array([np.sin(a) * np.cos(e), np.sin(e), -np.cos(a) * np.cos(e)])
