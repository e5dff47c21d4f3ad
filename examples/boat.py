"""Boat: Gerstner water displaced per vertex, and a hull that floats on the very same waves.

The material moves the water mesh's vertices (``nodes.waves.gerstner_offset``) and shades the
surface with the planar reflection, refraction and Fresnel of the existing water nodes
(``nodes.water.water_surface``), fed the analytic Gerstner normal. The same wave functions compile
to the ``js`` target (``CPU_FUNCTIONS``): the browser demo (``?water=boat``) floats a boat with them
every frame (``nodes.buoyancy``: a least-squares plane through the heights under the hull's sample
points, then a damped step), and ``watergraph.sample`` gives the same numbers in Python.

``watergraph compile examples/boat.py --target all --out build/out`` writes ``boat_water.vert``,
``.frag``, ``.es.vert``, ``.es.frag``, ``.wgsl`` and ``.tsl.js``. The water mesh must be placed by
translation only (no rotation or scale): the waves are computed in world space and added in object
space.
"""

import watergraph as wg
from watergraph.nodes.buoyancy import HULL_POINTS, damped_pose_velocity, hull_point_world, hull_water_plane
from watergraph.nodes.water import water_surface
from watergraph.nodes.waves import gerstner_height, gerstner_normal, gerstner_offset, gerstner_rest_point

HULL = HULL_POINTS
CPU_FUNCTIONS = [gerstner_offset, gerstner_rest_point, gerstner_height, hull_water_plane, hull_point_world,
                 damped_pose_velocity]


@wg.material
def boat_water() -> dict[str, wg.Value]:
    """Gerstner waves on a mesh, planar reflection + refraction + Fresnel."""
    p = wg.vertex_position()
    world = (wg.model_matrix() @ wg.vec4(p, 1.0)).xyz.named("world")
    amplitude = wg.uniform("wave_amplitude", wg.float, 1.0, doc="scale of the Gerstner waves", range=(0.0, 4.0))
    offset = gerstner_offset(world.xz, wg.time(), amplitude).named("offset")
    normal = gerstner_normal(world.xz, wg.time(), amplitude).named("normal")
    color = water_surface("planar", world_normal=wg.per_fragment(wg.normalize(normal)))
    return {"position": p + offset, "normal": normal, "color": color}
