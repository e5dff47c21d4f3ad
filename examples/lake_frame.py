"""The lake frame: SSR water, then depth fog over the whole frame, then FXAA after the fog.

This is the order a production ocean uses with MSAA off: multisampling would resolve edge
fragments against the unfogged background before the fog runs and leave a dark fringe where
geometry meets fog; FXAA after the fog sees the fogged colours and leaves none (see
``tests/test_fringe.py``). ``watergraph compile`` emits each graph; the chain itself is
``lake_frame``, written by ``watergraph.backends.frame_emit.emit_frame``.
"""

import watergraph as wg
from watergraph.nodes.antialias import fxaa_console
from watergraph.nodes.fog import FRAME_COLOR, depth_fog
from watergraph.nodes.water import water_or_scene


@wg.graph(tolerance={"max_abs": 1.0})  # as ssr_pond: an SSR hit may flip to a miss on one GPU
def lake_water() -> wg.Value:
    """Screen-space-reflection water over the standard scene (the frame's first pass)."""
    return water_or_scene(reflection="ssr")


@wg.graph
def lake_fog() -> wg.Value:
    """Exponential height fog over the water pass, by the scene depth; the sky is not fogged."""
    return depth_fog()


@wg.graph
def lake_fxaa() -> wg.Value:
    """FXAA 3.11 console over the fogged frame."""
    return fxaa_console(wg.texture(FRAME_COLOR, "color", doc="the previous pass's colour"), wg.screen_uv())


lake_frame = wg.frame("lake", lake_water, lake_fog, lake_fxaa)
