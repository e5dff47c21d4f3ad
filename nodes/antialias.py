"""FXAA as a graph: Timothy Lottes' FXAA 3.11, the *console* variant (``FXAA_PC_CONSOLE``).

Chosen over the 3.11 quality preset because its cost is fixed and small (9 filtered reads in the
reference, no edge search loop), which suits a pass that runs after fog on every pixel. The steps follow the published
description in FXAA 3.11's header (NVIDIA, 2011), with its default console settings:

1. Luma at the centre and at the four corners half a pixel away (each the bilinear value between
   four pixels): ``luma = dot(rgb, (0.299, 0.587, 0.114))``; ``1/384`` is added to the north-east
   luma so that a flat area never yields a zero direction.
2. Early exit: if the local contrast ``max - min`` (corners and centre) is below
   ``max(edge_threshold_min, max_luma * edge_threshold)`` (0.05 and 0.125), the pixel is kept.
3. Edge direction from the corner differences: ``dir = (SW - NE + SE - NW, SW - NE - (SE - NW))``
   in the reference's texture space, whose y points down; here y points up, so its y is negated.
   Normalised (``dir1``); two reads half a pixel along ``+-dir1`` give the two-tap blend ``A``.
4. ``dir2 = clamp(dir1 / (min(|dir1.x|, |dir1.y|) * edge_sharpness), -2, 2)`` (sharpness 8) reaches
   further along near-axis-aligned edges: two reads at ``+-dir2`` two pixels away, and
   ``B = (N2 + P2) / 4 + A / 4``.
5. If ``B``'s luma falls outside the corners' luma range, the long taps crossed another edge: the
   result is ``A / 2``; else ``B``.

Filtering is done here, in float, from texel loads: the reference reads each corner and each tap
along the edge with one filtered fetch, but a GPU that filters RGBA8 in 8-bit fixed point (llvmpipe:
moderngl, wgpu) rounds those weights and values, and steps 2 and 5 compare lumas with thresholds:
with the sampler, the FXAA pass alone (same input on every backend) came out more than 1/255 off on
1.5% of the lake frame's pixels on llvmpipe (up to 23/255 where a threshold flipped) and on none
on SwiftShader; with loads, no backend differs from the reference at all.

Texture reads per fragment: 25 colour (the 3x3 block gives the centre and the four corners; each of
the 4 taps along the edge is 4 texel loads); the centre is read through the sampler at its texel
centre, the other 24 are loads. Alpha passes through from the centre texel.
"""

from __future__ import annotations

import watergraph as wg

from .fog import FRAME_COLOR

LUMA_WEIGHTS = (0.299, 0.587, 0.114)
EDGE_THRESHOLD = 0.125
EDGE_THRESHOLD_MIN = 0.05
EDGE_SHARPNESS = 8.0


@wg.function
def luma(rgb: wg.vec3) -> wg.float:
    """Rec. 601 luma, the weights FXAA's reference shader uses when luma is not in alpha.

    Args:
        rgb: a colour (linear RGB).

    Returns:
        its luma (unitless, [0, 1] for colours in [0, 1]).
    """
    return wg.dot(rgb, wg.vec3(*LUMA_WEIGHTS))


def bilinear(frame: wg.TextureValue, uv: wg.Value) -> wg.Value:
    """The bilinear value of ``frame`` at ``uv`` from its four texels (clamped to the edge), in float:
    the same on every backend, where a sampler's filtering precision is not (see the module).

    Args:
        frame: a colour texture the size of the render target (texture).
        uv: screen position, origin bottom-left (uv, [0, 1]).

    Returns:
        the filtered texel value (the texture's channels, rgba).
    """
    position = uv * wg.resolution() - 0.5
    base = wg.floor(position)
    weight = position - base
    low = wg.ivec2(base)
    below = wg.mix(frame.load(low), frame.load(low + wg.ivec2(1, 0)), weight.x)
    above = wg.mix(frame.load(low + wg.ivec2(0, 1)), frame.load(low + wg.ivec2(1, 1)), weight.x)
    return wg.mix(below, above, weight.y)


def fxaa_console(frame: wg.TextureValue, uv: wg.Value) -> wg.Value:
    """The anti-aliased colour (rgba) of ``frame`` at ``uv`` (FXAA 3.11 console, see the module).

    ``uv`` must be this fragment's own screen position (the corners come from its 3x3 texels).

    Args:
        frame: the frame to anti-alias, the size of the render target (texture).
        uv: this fragment's screen position, origin bottom-left (uv, [0, 1]).

    Returns:
        the anti-aliased colour (linear RGBA).
    """
    texel = 1.0 / wg.resolution()
    here = wg.ivec2(wg.floor(uv * wg.resolution()))
    block = {(dx, dy): frame.load(here + wg.ivec2(dx, dy)) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dx or dy}
    # The centre through the sampler, at its texel centre (exact on every backend): a colour texture
    # that is only ever loaded leaves its sampler binding unused, which the WGSL harness cannot bind.
    centre = block[(0, 0)] = frame.sample((wg.to_float(here) + 0.5) / wg.resolution())

    def corner(dx: int, dy: int) -> wg.Value:  # the bilinear value half a pixel away, from its 4 texels
        return (block[(0, 0)] + block[(dx, 0)] + block[(0, dy)] + block[(dx, dy)]) * 0.25

    corners = [corner(dx, dy) for dx, dy in ((-1, 1), (1, 1), (-1, -1), (1, -1))]  # NW, NE, SW, SE (y up)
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
    two_tap = bilinear(frame, uv - near) + bilinear(frame, uv + near)
    sharpness = wg.min(wg.abs(direction.x), wg.abs(direction.y)) * EDGE_SHARPNESS
    reach = wg.clamp(direction / sharpness, -2.0, 2.0) * texel * 2.0
    four_tap = (bilinear(frame, uv - reach) + bilinear(frame, uv + reach)) * 0.25 + two_tap * 0.25
    luma_b = luma(four_tap.rgb)
    crossed = (luma_b < luma_min) | (luma_b > luma_max)
    blended = wg.select(crossed, two_tap.rgb * 0.5, four_tap.rgb)
    return wg.vec4(wg.select(flat, centre.rgb, blended), centre.a)


def fxaa() -> wg.Value:
    """The anti-aliasing pass: FXAA 3.11 console over the previous pass's colour.

    Returns:
        the anti-aliased frame (linear RGBA).

    Textures:
        frame_color: the previous pass's colour (linear RGBA).

    Builtins:
        resolution: the render target's size in pixels.
        screen_uv: this fragment's screen position.
    """
    frame = wg.texture(FRAME_COLOR, "color", doc="the previous pass's colour")
    return fxaa_console(frame, wg.screen_uv())


__all__ = ["EDGE_SHARPNESS", "EDGE_THRESHOLD", "EDGE_THRESHOLD_MIN", "fxaa", "fxaa_console", "luma"]
