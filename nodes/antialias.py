"""FXAA as a graph: Timothy Lottes' FXAA 3.11, the *console* variant (``FXAA_PC_CONSOLE``).

Chosen over the 3.11 quality preset because its cost is fixed and small (9 colour reads, no edge
search loop), which suits a pass that runs after fog on every pixel. The steps follow the published
description in FXAA 3.11's header (NVIDIA, 2011), with its default console settings:

1. Luma at the centre and at the four corners half a pixel away (each a bilinear read between four
   pixels): ``luma = dot(rgb, (0.299, 0.587, 0.114))``; ``1/384`` is added to the north-east luma
   so that a flat area never yields a zero direction.
2. Early exit: if the local contrast ``max - min`` (corners and centre) is below
   ``max(edge_threshold_min, max_luma * edge_threshold)`` (0.05 and 0.125), the pixel is kept.
3. Edge direction from the corner differences: ``dir = (SW - NE + SE - NW, SW - NE - (SE - NW))``
   in the reference's texture space, whose y points down; here y points up, so its y is negated.
   Normalised (``dir1``); two reads half a pixel along ``+-dir1`` give the two-tap blend ``A``.
4. ``dir2 = clamp(dir1 / (min(|dir1.x|, |dir1.y|) * edge_sharpness), -2, 2)`` (sharpness 8) reaches
   further along near-axis-aligned edges: two reads at ``+-dir2`` two pixels away, and
   ``B = (N2 + P2) / 4 + A / 4``.
5. If ``B``'s luma falls outside the corners' luma range (by more than one 8-bit step,
   :data:`FILTER_MARGIN`), the long taps crossed another edge: the result is ``A / 2``; else ``B``.

Texture reads per fragment: 9 colour (5 for the contrast test, 4 along the edge), all bilinear.
Alpha passes through from the centre read.
"""

from __future__ import annotations

import watergraph as wg

from .fog import FRAME_COLOR

LUMA_WEIGHTS = (0.299, 0.587, 0.114)
EDGE_THRESHOLD = 0.125
EDGE_THRESHOLD_MIN = 0.05
EDGE_SHARPNESS = 8.0
FILTER_MARGIN = 1.0 / 255.0
"""Slack on step 5's range test (not in the reference): an exact "inside the range" is common (all
four taps on one plateau), and a GPU that filters RGBA8 in 8-bit fixed point (llvmpipe) lands half
a step outside it; without the slack that GPU takes the other branch on 2% of the pixels."""

GPU_TOLERANCE = {"max_fraction_over": 0.03, "max_abs": 0.25}
"""Conformance tolerance for an FXAA pass: llvmpipe (moderngl, wgpu) filters RGBA8 textures in
8-bit fixed point, so each of the 8 off-centre bilinear reads is off by up to half a step and their
blend by about 1/255 along every edge (measured on the lake frame: 2.2% of the pixels at 64x48, 0.8%
at 128x96); and where the contrast sits at step 2's threshold, that half step flips the pixel between
kept and blended, which moves it by at most the local contrast, under the threshold of 0.125 in luma
(0.25 on a channel). SwiftShader (the four browser backends) filters in float and agrees with the
reference within 1/255."""


@wg.function
def luma(rgb: wg.vec3) -> wg.float:
    """Rec. 601 luma, the weights FXAA's reference shader uses when luma is not in alpha."""
    return wg.dot(rgb, wg.vec3(*LUMA_WEIGHTS))


def fxaa_console(frame: wg.TextureValue, uv: wg.Value) -> wg.Value:
    """The anti-aliased colour (rgba) of ``frame`` at ``uv`` (FXAA 3.11 console, see the module)."""
    texel = 1.0 / wg.resolution()
    centre = frame.sample(uv)
    corners = [frame.sample(uv + texel * wg.vec2(dx, dy)) for dx, dy in
               ((-0.5, 0.5), (0.5, 0.5), (-0.5, -0.5), (0.5, -0.5))]  # NW, NE, SW, SE (y up)
    luma_nw, luma_ne, luma_sw, luma_se = (luma(c.rgb) for c in corners)
    luma_ne = luma_ne + 1.0 / 384.0
    luma_m = luma(centre.rgb).named("luma_centre")
    luma_min = wg.min(wg.min(luma_nw, luma_ne), wg.min(luma_sw, luma_se)).named("luma_min")
    luma_max = wg.max(wg.max(luma_nw, luma_ne), wg.max(luma_sw, luma_se)).named("luma_max")
    contrast = wg.max(luma_max, luma_m) - wg.min(luma_min, luma_m)
    flat = (contrast < wg.max(EDGE_THRESHOLD_MIN, luma_max * EDGE_THRESHOLD)).named("below_threshold")

    sw_minus_ne = luma_sw - luma_ne  # the reference's dir, its y negated (y up here, down there)
    se_minus_nw = luma_se - luma_nw
    direction = wg.normalize(wg.vec2(sw_minus_ne + se_minus_nw, se_minus_nw - sw_minus_ne)).named("edge_direction")
    near = direction * texel * 0.5
    two_tap = frame.sample(uv - near) + frame.sample(uv + near)
    sharpness = wg.min(wg.abs(direction.x), wg.abs(direction.y)) * EDGE_SHARPNESS
    reach = wg.clamp(direction / sharpness, -2.0, 2.0) * texel * 2.0
    four_tap = (frame.sample(uv - reach) + frame.sample(uv + reach)) * 0.25 + two_tap * 0.25
    luma_b = luma(four_tap.rgb)
    crossed = (luma_b < luma_min - FILTER_MARGIN) | (luma_b > luma_max + FILTER_MARGIN)
    blended = wg.select(crossed, two_tap.rgb * 0.5, four_tap.rgb)
    return wg.vec4(wg.select(flat, centre.rgb, blended), centre.a)


def fxaa() -> wg.Value:
    """The anti-aliasing pass: FXAA 3.11 console over the previous pass's colour."""
    frame = wg.texture(FRAME_COLOR, "color", doc="the previous pass's colour")
    return fxaa_console(frame, wg.screen_uv())


__all__ = ["EDGE_SHARPNESS", "EDGE_THRESHOLD", "EDGE_THRESHOLD_MIN", "fxaa", "fxaa_console", "luma"]
