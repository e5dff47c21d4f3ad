"""Multi-point buoyancy: a hull sampled at points, a least-squares water plane, a damped rigid-body step.

As production ocean libraries float a boat: the hull is a set of sample points in body space (x
forward, z to starboard, metres, about the centre of flotation); the water height is sampled under
each point (:func:`~.waves.gerstner_height`, which undoes the horizontal Gerstner motion); a plane
``h = heave + bx * tan(pitch) + bz * tan(roll)`` is fitted to those heights by least squares in
body coordinates (:func:`hull_water_plane`); and a critically damped spring moves the boat's
(heave, pitch, roll) towards that plane (:func:`damped_pose_velocity`), so it pitches and rolls with
inertia instead of snapping. Both are ``@wg.function`` s: they run in Python through
``watergraph.sample`` and in the browser through the emitted ``js`` module.
"""

from __future__ import annotations

import numpy as np

import watergraph as wg

from .waves import gerstner_height

HULL_POINTS = (
    (2.2, 0.0), (1.4, -0.55), (1.4, 0.55), (0.0, -0.8), (0.0, 0.8), (-1.5, -0.75), (-1.5, 0.75), (-2.0, 0.0),
)
"""Body-space (x forward, z starboard) sample points of a 4.2 m by 1.6 m hull's waterline."""


def plane_fit_weights(points: tuple[tuple[float, float], ...] = HULL_POINTS) -> np.ndarray:
    """The least-squares weights W (3, n): (heave, slope x, slope z) = W @ heights, for these points."""
    design = np.array([[1.0, x, z] for x, z in points])
    return np.linalg.pinv(design)


@wg.function
def hull_water_plane(center_xz: wg.vec2, yaw: wg.float, time: wg.float, amplitude_scale: wg.float) -> wg.vec3:
    """The water plane under the hull at world ``center_xz`` heading ``yaw`` (rad, about +y):
    (heave m, pitch rad, roll rad), least squares through the heights at :data:`HULL_POINTS`.

    Args:
        center_xz: the hull's centre on the rest plane, world space (m).
        yaw: heading about +y (rad).
        time: time since the start (s).
        amplitude_scale: factor on every wave's amplitude (unitless).

    Returns:
        heave (m), pitch (rad) and roll (rad) of the fitted water plane.
    """
    weights = plane_fit_weights()
    forward = wg.vec2(wg.cos(yaw), wg.sin(yaw))
    starboard = wg.vec2(-wg.sin(yaw), wg.cos(yaw))
    fit = wg.vec3(0.0, 0.0, 0.0)
    for index, (x, z) in enumerate(HULL_POINTS):
        height = gerstner_height(center_xz + forward * x + starboard * z, time, amplitude_scale)
        fit = fit + wg.vec3(*(float(w) for w in weights[:, index])) * height
    return wg.vec3(fit.x, wg.atan2(fit.y, 1.0), wg.atan2(fit.z, 1.0))


@wg.function
def hull_point_world(center_xz: wg.vec2, yaw: wg.float, body_xz: wg.vec2) -> wg.vec2:
    """World (x, z) of the body-space hull point ``body_xz``.

    Args:
        center_xz: the hull's centre on the rest plane, world space (m).
        yaw: heading about +y (rad).
        body_xz: the point in the hull's body frame (m).

    Returns:
        the point's world (x, z) (m).
    """
    forward = wg.vec2(wg.cos(yaw), wg.sin(yaw))
    starboard = wg.vec2(-wg.sin(yaw), wg.cos(yaw))
    return center_xz + forward * body_xz.x + starboard * body_xz.y


@wg.function
def damped_pose_velocity(pose: wg.vec3, velocity: wg.vec3, target: wg.vec3, stiffness: wg.float,
                         dt: wg.float) -> wg.vec3:
    """One semi-implicit Euler step of a critically damped spring towards ``target``: the new velocity.
    (The caller then moves ``pose += velocity * dt``.) ``stiffness`` is the natural frequency, 1/s.

    Args:
        pose: the current heave, pitch and roll (m, rad).
        velocity: its rate of change (m/s, rad/s).
        target: the pose the spring pulls towards (m, rad).
        stiffness: the spring's natural frequency (1/s).
        dt: the time step (s).

    Returns:
        the new velocity (m/s, rad/s).
    """
    acceleration = (target - pose) * (stiffness * stiffness) - velocity * (2.0 * stiffness)
    return velocity + acceleration * dt


__all__ = ["HULL_POINTS", "damped_pose_velocity", "hull_point_world", "hull_water_plane", "plane_fit_weights"]
