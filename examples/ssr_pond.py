"""SSR pond: screen-space reflection water with the same refraction layer as the mirror lake.

Only the reflection differs from ``mirror_lake.py``: a 64-step DDA march through the depth buffer
with 6 bisection steps, falling back to a sky colour where it misses. It cannot show what the main
camera does not see (the underside of the tree's canopy): compare the two examples' renders.

Its conformance tolerance allows one pixel in a few thousand to differ by a whole reflection
(``max_abs`` 32/255 instead of 8/255; the 0.1% bound on pixels over 1/255 is unchanged): a ray that
grazes an edge turns a last-bit difference in a GPU's ``sin`` (the waves) into a hit on one backend
and a miss on another. Measured at 256x256: 1 such pixel of 65,536 on SwiftShader, none on llvmpipe.
"""

from watergraph.nodes.water import water_or_scene

import watergraph as wg


@wg.graph(tolerance={"max_abs": 32.0 / 255.0})
def ssr_pond() -> wg.Value:
    """Screen-space-reflection water over the standard scene."""
    return water_or_scene(reflection="ssr")
