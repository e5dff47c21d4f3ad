// float -> binary16, round to nearest even (F. Giesen, float_to_half_fast3_rtne, public domain)
uint wg_half_bits(float value) {
    uint bits = floatBitsToUint(value);
    uint signBit = (bits >> 16u) & 0x8000u;
    bits &= 0x7fffffffu;
    if (bits >= 0x47800000u) {
        return signBit | (bits > 0x7f800000u ? 0x7e00u : 0x7c00u);
    }
    if (bits < 0x38800000u) {
        return signBit | (floatBitsToUint(uintBitsToFloat(bits) + 0.5) - 0x3f000000u);
    }
    return signBit | ((bits + 0xc8000fffu + ((bits >> 13u) & 1u)) >> 13u);
}
uint wg_pack_half2x16(vec2 v) {
    return wg_half_bits(v.x) | (wg_half_bits(v.y) << 16u);
}
