// binary16 -> float (F. Giesen, half_to_float, public domain)
float wg_half_value(uint h) {
    uint magnitude = (h & 0x7fffu) << 13u;
    uint exponent = magnitude & 0x0f800000u;
    magnitude += 0x38000000u;
    if (exponent == 0x0f800000u) {
        magnitude += 0x38000000u;
    } else if (exponent == 0u) {
        magnitude = floatBitsToUint(uintBitsToFloat(magnitude + 0x00800000u) - uintBitsToFloat(0x38800000u));
    }
    return uintBitsToFloat(magnitude | ((h & 0x8000u) << 16u));
}
vec2 wg_unpack_half2x16(uint p) {
    return vec2(wg_half_value(p & 0xffffu), wg_half_value(p >> 16u));
}
