// f32 -> binary16, round to nearest even (F. Giesen, float_to_half_fast3_rtne, public domain)
fn wg_half_bits(value: f32) -> u32 {
    var bits = bitcast<u32>(value);
    let signBit = (bits >> 16u) & 0x8000u;
    bits &= 0x7fffffffu;
    if (bits >= 0x47800000u) {
        return signBit | select(0x7c00u, 0x7e00u, bits > 0x7f800000u);
    }
    if (bits < 0x38800000u) {
        return signBit | (bitcast<u32>(bitcast<f32>(bits) + 0.5) - 0x3f000000u);
    }
    return signBit | ((bits + 0xc8000fffu + ((bits >> 13u) & 1u)) >> 13u);
}
fn wg_pack_half2x16(v: vec2f) -> u32 {
    return wg_half_bits(v.x) | (wg_half_bits(v.y) << 16u);
}
