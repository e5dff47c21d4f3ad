"""Exact normals and Jacobians of any height or displacement function, derived by the compiler.

A hand-written normal is a second function to keep in step with the height it belongs to; these
nodes differentiate the height (or displacement) itself, with ``wg.gradient`` / ``wg.partials``
(forward mode, exact up to float32 rounding), so a new wave term changes one function, not two.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import watergraph as wg

from ._glossary import documented

_DISPLACEMENT_ARGS = {
    "offset": "a ``@wg.function`` giving the vec3 displacement (m) of the point at rest at a world\nposition (m).",
    "rest_xz": "the point's rest position on the plane, world space (m).",
    "arguments": "the offset function's further arguments, e.g. time (s), in its own units (any).",
}


def normal_from_height(height: Callable[..., wg.Value], xz: wg.Value, *arguments: Any) -> wg.Value:
    """The exact unit normal of the surface y = h(x, z): normalize(-dh/dx, 1, -dh/dz).

    Args:
        height: a ``@wg.function`` h(xz, ...) giving the height (m) at a world position (m).
        xz: the world position on the rest plane (m).
        arguments: the height function's further arguments, e.g. time (s), in its own units (any).

    Returns:
        the surface normal in world space, y up (unit vector).
    """
    slope = wg.gradient(height(xz, *arguments), xz)
    return wg.normalize(wg.vec3(-slope.x, 1.0, -slope.y))


def _rest_tangents(offset: Callable[..., wg.Value], rest_xz: wg.Value, arguments: tuple[Any, ...]
                   ) -> tuple[wg.Value, wg.Value]:
    """dP/dx and dP/dz of the displaced point P = (x, 0, z) + offset(rest_xz, ...), each built from
    its components (the unit steps added to one component each) so a reader of some components
    leaves the others' sums to DCE."""
    by_x, by_z = wg.partials(offset(rest_xz, *arguments), rest_xz)
    return wg.vec3(by_x.x + 1.0, by_x.y, by_x.z), wg.vec3(by_z.x, by_z.y, by_z.z + 1.0)


@documented(args=_DISPLACEMENT_ARGS)
def normal_from_displacement(offset: Callable[..., wg.Value], rest_xz: wg.Value, *arguments: Any) -> wg.Value:
    """The exact unit normal of a displaced surface (Gerstner waves, say) at the point displaced from
    ``rest_xz``: normalize(dP/dz x dP/dx), P = (x, 0, z) + offset(rest_xz, ...).

    Returns:
        the surface normal in world space, y up (unit vector).
    """
    along_x, along_z = _rest_tangents(offset, rest_xz, arguments)
    return wg.normalize(wg.cross(along_z, along_x))


@documented(args=_DISPLACEMENT_ARGS)
def displacement_jacobian(offset: Callable[..., wg.Value], rest_xz: wg.Value, *arguments: Any) -> wg.Value:
    """J = det d(x + Dx, z + Dz) / d(x, z) of a displacement: how its horizontal motion squeezes
    (J < 1), stretches (J > 1) or folds (J < 0) the surface.

    Returns:
        the Jacobian determinant of the horizontal displacement (unitless, 1 = undistorted).
    """
    along_x, along_z = _rest_tangents(offset, rest_xz, arguments)
    return along_x.x * along_z.z - along_z.x * along_x.z
