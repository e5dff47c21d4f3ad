"""SSR pond: screen-space reflection water with the same refraction layer as the mirror lake.

Only the reflection differs from ``mirror_lake.py``: a 64-step DDA march through the depth buffer
with 6 bisection steps, falling back to a sky colour where it misses. It cannot show what the main
camera does not see (the underside of the tree's canopy): compare the two examples' renders.
"""

from watergraph.nodes.water import water_or_scene

import watergraph as wg


@wg.graph
def ssr_pond() -> wg.Value:
    """Screen-space-reflection water over the standard scene."""
    return water_or_scene(reflection="ssr")
