// Depth is read at the nearest texel, clamped to the edge (never filtered).
float wg_depth_at(sampler2D depth_map, vec2 uv) {
    ivec2 size = textureSize(depth_map, 0);
    ivec2 texel = clamp(ivec2(floor(uv * vec2(size))), ivec2(0), size - 1);
    return texelFetch(depth_map, texel, 0).x;
}
