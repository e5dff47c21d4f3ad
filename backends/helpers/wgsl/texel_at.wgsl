// Texel fetch at bottom-left-origin coordinates, clamped to the edge.
fn wg_texel_at(map: texture_2d<f32>, texel: vec2i) -> vec4f {
    let size = vec2i(textureDimensions(map));
    let clamped = clamp(texel, vec2i(0), size - 1);
    return textureLoad(map, vec2i(clamped.x, size.y - 1 - clamped.y), 0);
}
