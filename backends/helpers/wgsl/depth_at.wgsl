// Depth is read at the nearest texel, clamped to the edge (never filtered).
fn wg_depth_at(depth_map: texture_2d<f32>, uv: vec2f) -> f32 {
    let size = vec2i(textureDimensions(depth_map));
    let texel = clamp(vec2i(floor(uv * vec2f(size))), vec2i(0), size - 1);
    return textureLoad(depth_map, vec2i(texel.x, size.y - 1 - texel.y), 0).x;
}
