"""nodes/slopes.py: exact normals and Jacobians derived from the height or displacement function,
against the hand-written nodes of nodes/waves.py and the Gerstner closed form in float64."""

from __future__ import annotations

import numpy as np

import watergraph as wg
from watergraph.nodes import slopes, waves

from .test_derivative import gerstner_closed_form

RNG = np.random.default_rng(2028)


@wg.function
def derived_wave_normal(xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.vec3:
    return slopes.normal_from_height(waves.wave_height, xz, time, amplitude_scale)


@wg.function
def derived_gerstner_normal(rest_xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.vec3:
    return slopes.normal_from_displacement(waves.gerstner_offset, rest_xz, time, amplitude_scale)


@wg.function
def derived_gerstner_jacobian(rest_xz: wg.vec2, time: wg.float, amplitude_scale: wg.float) -> wg.float:
    return slopes.displacement_jacobian(waves.gerstner_offset, rest_xz, time, amplitude_scale)


@wg.graph
def slopes_normal_family() -> wg.vec4:
    """The derived normals on screen, for bench/shader_cost.py's table."""
    xz = wg.screen_uv() * 10.0
    return wg.vec4(derived_gerstner_normal(xz, wg.time(), 1.0) + derived_wave_normal(xz, wg.time(), 1.0),
                   derived_gerstner_jacobian(xz, wg.time(), 1.0))


def test_the_normal_of_the_sine_waves_height_is_the_hand_written_one():
    xz = RNG.uniform(-30, 30, size=(256, 2)).astype(np.float32)
    derived = wg.sample(derived_wave_normal, xz=xz, time=5.5, amplitude_scale=1.0)
    hand = wg.sample(waves.wave_normal, xz=xz, time=5.5, amplitude_scale=1.0)
    # the same exact gradient, summed in another order: float32 rounding of slopes below 0.2
    np.testing.assert_allclose(derived, hand, atol=1e-6)
    flat = wg.sample(derived_wave_normal, xz=xz, time=5.5, amplitude_scale=0.0)
    np.testing.assert_array_equal(flat, np.tile([0.0, 1.0, 0.0], (256, 1)))


def test_the_gerstner_normal_and_jacobian_from_the_displacement():
    rest = RNG.uniform(-20, 20, size=(256, 2))
    dpdx, dpdz = gerstner_closed_form(rest, 2.25)
    exact = np.cross(dpdz, dpdx)
    exact /= np.linalg.norm(exact, axis=1, keepdims=True)
    derived = wg.sample(derived_gerstner_normal, rest_xz=rest.astype(np.float32), time=2.25, amplitude_scale=1.0)
    np.testing.assert_allclose(derived, exact, atol=2e-5)  # float32 phases of |x| < 20 m (test_derivative)
    jacobian = wg.sample(derived_gerstner_jacobian, rest_xz=rest.astype(np.float32), time=2.25, amplitude_scale=1.0)
    np.testing.assert_allclose(jacobian, dpdx[:, 0] * dpdz[:, 2] - dpdz[:, 0] * dpdx[:, 2], atol=2e-5)
    hand = wg.sample(waves.gerstner_jacobian, rest_xz=rest.astype(np.float32), time=2.25, amplitude_scale=1.0)
    np.testing.assert_allclose(jacobian, hand, atol=2e-6)
