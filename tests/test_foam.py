"""Foam: the Gerstner Jacobian against finite differences and its closed form, crest and shoreline foam
against formulas, and the procedural foam texture.

Expected numbers come from float64 NumPy computed here: an independent Gerstner displacement
(np.cos of the full phase, no exact reductions) differentiated by central differences, the
one-wave closed form J = 1 - Q k A sin(theta), and smoothstep written out.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import watergraph as wg
from watergraph.nodes.waves import (
    GERSTNER_WAVES,
    gerstner_jacobian,
    gerstner_jacobian_of,
    gerstner_offset,
)


def numpy_gerstner_offset(xz: np.ndarray, time: float, scale: float, waves=GERSTNER_WAVES) -> np.ndarray:
    """(dx, height, dz) in float64, from the wave table alone (the formula in nodes/waves.py's comment)."""
    out = np.zeros((len(xz), 3))
    for amplitude, period_x, period_z, period_t, phase, steepness in waves:
        kx, kz = 2 * math.pi / period_x, 2 * math.pi / period_z
        k = math.hypot(kx, kz)
        theta = kx * xz[:, 0] + kz * xz[:, 1] - 2 * math.pi * time / period_t + 2 * math.pi * phase
        a = scale * amplitude
        out[:, 0] += steepness * kx / k * a * np.cos(theta)
        out[:, 1] += a * np.sin(theta)
        out[:, 2] += steepness * kz / k * a * np.cos(theta)
    return out


def finite_difference_jacobian(xz: np.ndarray, time: float, scale: float, waves=GERSTNER_WAVES,
                               h: float = 1e-4) -> np.ndarray:
    """det d(x + Dx, z + Dz)/d(x, z) by central differences of :func:`numpy_gerstner_offset`."""
    def moved(dx: float, dz: float) -> np.ndarray:
        p = xz + np.array([dx, dz])
        return p + numpy_gerstner_offset(p, time, scale, waves)[:, [0, 2]]

    d_dx = (moved(h, 0) - moved(-h, 0)) / (2 * h)
    d_dz = (moved(0, h) - moved(0, -h)) / (2 * h)
    return d_dx[:, 0] * d_dz[:, 1] - d_dz[:, 0] * d_dx[:, 1]


POINTS = np.random.default_rng(16).uniform(-60.0, 60.0, (512, 2))


def test_the_independent_offset_is_the_nodes_offset():
    """Guards the finite-difference test below: it differentiates the same displacement."""
    found = wg.sample(gerstner_offset, rest_xz=POINTS, time=7.5, amplitude_scale=1.0)
    assert np.abs(found - numpy_gerstner_offset(POINTS, 7.5, 1.0)).max() < 2e-5  # float32 sums of ~1 m


@pytest.mark.parametrize("scale", [1.0, 3.5])
def test_jacobian_matches_central_differences(scale):
    """Tolerance 2e-5: float32 evaluation (~1e-7 per term, four waves) plus the differences' own
    truncation, h^2/6 |d^3| ~ 1e-8 * k^3 A < 1e-7 for these waves, and rounding 1e-16 / 1e-4."""
    found = wg.sample(gerstner_jacobian, rest_xz=POINTS, time=7.5, amplitude_scale=scale)
    expected = finite_difference_jacobian(POINTS, 7.5, scale)
    assert np.abs(found - expected).max() < 2e-5
    assert expected.max() - expected.min() > 0.2 * scale  # the waves really squeeze and stretch


def one_wave(amplitude: float, steepness: float) -> tuple:
    """A wave of 10 m along the x axis and 12.8 m along z, period 2.5 s (exact binary fractions)."""
    return (amplitude, 10.0, 12.8, 2.5, 0.125, steepness)


def one_wave_jacobian(wave: tuple):
    """A graph function of the Jacobian of ``wave`` alone, through the node's own closed form."""
    amplitude, period_x, period_z, period_t, phase, steepness = wave
    kx, kz = 2 * math.pi / period_x, 2 * math.pi / period_z
    k = math.hypot(kx, kz)
    constants = [(amplitude, period_x, period_z, period_t, phase, steepness, k, kx / k, kz / k)]

    @wg.function
    def single_jacobian(rest_xz: wg.vec2, time: wg.float) -> wg.float:
        """The Jacobian of one wave."""
        return gerstner_jacobian_of(rest_xz, time, 1.0, constants)

    return single_jacobian


@pytest.mark.parametrize("qka", [0.6, 1.3])
def test_one_wave_is_the_closed_form_and_folds_exactly_when_qka_exceeds_one(qka):
    k = math.hypot(2 * math.pi / 10.0, 2 * math.pi / 12.8)
    wave = one_wave(0.5, qka / (k * 0.5))
    function = one_wave_jacobian(wave)
    found = wg.sample(function, rest_xz=POINTS, time=3.0)
    theta = (2 * math.pi * (POINTS[:, 0] / 10.0 + POINTS[:, 1] / 12.8 - 3.0 / 2.5 + 0.125))
    closed_form = 1.0 - qka * np.sin(theta)
    # float32: the phase sum reaches ~3 cycles, one ulp of it is 2.4e-7 cycles = 1.5e-6 rad, times Q k A
    assert np.abs(found - closed_form).max() < 2.4e-6 * qka * 2
    assert np.abs(found - finite_difference_jacobian(POINTS, 3.0, 1.0, [wave])).max() < 2e-5
    clear = np.abs(closed_form) > 1e-4  # away from J = 0 itself, where float32 may round either way
    assert np.array_equal((found < 0)[clear], (closed_form < 0)[clear])
    if qka > 1.0:
        assert (found < 0).mean() > 0.1  # sin(theta) > 1 / 1.3 on about 22% of the phase
    else:
        assert found.min() >= 1.0 - qka - 1e-6


def test_still_water_is_undistorted():
    found = wg.sample(gerstner_jacobian, rest_xz=POINTS[:16], time=2.0, amplitude_scale=0.0)
    assert np.array_equal(found, np.ones(16, np.float32))
