"""Mirror lake: planar-mirror water (reflector + Beer-Lambert refraction + Schlick Fresnel).

Run ``watergraph list examples/mirror_lake.py`` to see its inputs, ``watergraph compile
examples/mirror_lake.py --target all --out build/out`` to get GLSL, WGSL and TSL, and
``watergraph eval examples/mirror_lake.py --out lake.png`` for the NumPy reference image of the
standard test scene.

What to read first: :func:`watergraph.nodes.water.water_surface` (the wiring), then the node
modules it calls. The graph below is the whole shader: the water where the surface is, the scene
elsewhere.
"""

import watergraph as wg
from watergraph.nodes.water import water_or_scene


@wg.graph
def mirror_lake() -> wg.Value:
    """Planar-mirror water over the standard scene."""
    return water_or_scene(reflection="planar")
