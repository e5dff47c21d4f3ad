"""SSR pond: screen-space reflection water with the same refraction layer as the mirror lake.

Only the reflection differs from ``mirror_lake.py``: a 64-step DDA march through the depth buffer
with 6 bisection steps, falling back to a sky colour where it misses. It cannot show what the main
camera does not see (the underside of the tree's canopy): compare the two examples' renders.

Its conformance tolerance drops the per-pixel bound (``max_abs`` 1.0 instead of 8/255; the bound
of 0.1% of pixels over 1/255 and the FLIP bound stay): a ray that grazes an edge can hit on one GPU
and miss on another after a last-bit difference, which changes that pixel's reflection completely.
Measured with the sweep rule and the two-tap confirmation (nodes/ssr.py): no pixel over 8/255 on
any backend at 128x96 or 256x256 (largest difference 1.4/255); before them, on SwiftShader
(Chromium's WebGL2 and WebGPU, three.js on both) 1 pixel of 12,288 at 128x96 and 2 of 65,536 at
256x256 flipped. The bound stays relaxed: a grazing hit can still flip.
"""

import watergraph as wg
from watergraph.nodes.water import water_or_scene


@wg.graph(tolerance={"max_abs": 1.0})
def ssr_pond() -> wg.Value:
    """Screen-space-reflection water over the standard scene."""
    return water_or_scene(reflection="ssr")
