// binary16 -> f32 (F. Giesen, half_to_float, public domain)
fn wg_half_value(h: u32) -> f32 {
    var magnitude = (h & 0x7fffu) << 13u;
    let exponent = magnitude & 0x0f800000u;
    magnitude += 0x38000000u;
    if (exponent == 0x0f800000u) {
        magnitude += 0x38000000u;
    } else if (exponent == 0u) {
        magnitude = bitcast<u32>(bitcast<f32>(magnitude + 0x00800000u) - bitcast<f32>(0x38800000u));
    }
    return bitcast<f32>(magnitude | ((h & 0x8000u) << 16u));
}
fn wg_unpack_half2x16(p: u32) -> vec2f {
    return vec2f(wg_half_value(p & 0xffffu), wg_half_value(p >> 16u));
}
