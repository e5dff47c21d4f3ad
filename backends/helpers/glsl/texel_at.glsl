// texelFetch clamped to the edge, so an out-of-range texel is defined on every target.
vec4 wg_texel_at(sampler2D map, ivec2 texel) {
    return texelFetch(map, clamp(texel, ivec2(0), textureSize(map, 0) - 1), 0);
}
