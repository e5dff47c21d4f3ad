"""The graph the Vite app test packages: a tint ramp whose every pixel follows from a formula."""

import watergraph as wg


@wg.graph
def tint_ramp() -> wg.Value:
    """tint * gain * screen_uv.x: a horizontal ramp, the same on every row."""
    tint = wg.uniform("tint_color", wg.vec3, (1.0, 1.0, 1.0), doc="ramp colour at the right edge")
    gain = wg.uniform("gain", wg.float, 1.0, doc="scale")
    return wg.vec4(tint * gain * wg.screen_uv().x, 1.0)
