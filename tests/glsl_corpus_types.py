"""GLSL-import corpus entries for the integer vector types (``uvec2..4``, ``ivec3``, ``ivec4``), in the
style of the hash functions people paste: each runs on every backend against the same GLSL as written
(tests/test_glsl_import.py). Written for these tests; the algorithms are the published ones, cited.

Integer hashes are exact on every target (32-bit wrap-around is specified by GLSL ES 3.00, WGSL and
SPIR-V alike), so these entries use the default tolerance: a hash that differed by one bit would
show as a whole band of wrong colour.
"""

from __future__ import annotations

import watergraph as wg

from .glsl_corpus import Entry

TYPE_ENTRIES = [
    Entry("uvec3_pcg3d_hash", """
// PCG3D (Jarzynski and Olano, "Hash Functions for GPU Rendering", JCGT 9(3), 2020): a 3D -> 3D hash
// on uvec3, componentwise arithmetic that wraps, a shift by a scalar amount, and a float made of bits.
uvec3 pcg3d(uvec3 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.z;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v ^= v >> 16u;
    v.x += v.y * v.z;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    return v;
}
vec3 hash33(vec3 p) {
    uvec3 h = pcg3d(uvec3(ivec3(floor(p))));
    return uintBitsToFloat((h >> 9u) | uvec3(0x3f800000u)) - 1.0;
}
""", "vec4(hash33(vec3(uv * 12.0, 7.0)), 1.0)", lambda m, uv: wg.vec4(m.hash33(wg.vec3(uv * 12.0, 7.0)), 1.0)),
    Entry("uvec2_xxhash_and_bits", """
// xxhash32 for 2D input (after Jarzynski and Olano 2020's xxhash32 listing): uvec2 in, uint out;
// floatBitsToUint on a vec2, a uvec2 built from a uint and an ivec2 converted.
uint xxhash32(uvec2 p) {
    const uint PRIME32_2 = 2246822519u, PRIME32_3 = 3266489917u;
    const uint PRIME32_4 = 668265263u, PRIME32_5 = 374761393u;
    uint h32 = p.y + PRIME32_5 + p.x * PRIME32_3;
    h32 = PRIME32_4 * ((h32 << 17) | (h32 >> (32 - 17)));
    h32 = PRIME32_2 * (h32 ^ (h32 >> 15));
    h32 = PRIME32_3 * (h32 ^ (h32 >> 13));
    return h32 ^ (h32 >> 16);
}
vec4 xxShow(vec2 uv) {
    ivec2 cell = ivec2(uv * 16.0);
    uint h = xxhash32(uvec2(cell));
    uvec2 exponent = (floatBitsToUint(uv * 4.0 + 0.5) >> 23u) & uvec2(0xffu);
    uvec2 pair = uvec2(h, h >> 8u) & 255u;
    bvec2 high = greaterThanEqual(pair, uvec2(128u));
    return vec4(vec2(pair) / 255.0, float(exponent.x + exponent.y - 252u) * 0.125, any(high) ? 1.0 : 0.5);
}
""", "xxShow(uv)", lambda m, uv: m.xxShow(uv)),
    Entry("ivec_integer_lattice", """
// Integer lattice arithmetic on ivec3 / ivec4: componentwise min/max/clamp/abs/sign, %, bit operations
// and shifts on signed vectors, comparisons to a bvec, swizzles and conversions both ways.
ivec4 lattice(ivec3 cell, int salt) {
    ivec3 folded = abs(cell - 5) % 4 + sign(cell - ivec3(3)) * 2;
    ivec4 wide = ivec4(folded, salt) ^ (ivec4(cell.zyx, -salt) << 2);
    wide = clamp(wide, ivec4(-20), ivec4(20, 30, 40, 50));
    return max(min(wide, ivec4(15)), -ivec4(9)) + (wide >> 1 & ivec4(1, 3, 7, 15));
}
vec4 latticeShow(vec2 uv) {
    ivec4 v = lattice(ivec3(ivec2(uv * 10.0), 3), 6);
    bvec4 odd = equal(v & 1, ivec4(1));
    uvec4 asUnsigned = uvec4(v + 16);
    return vec4(vec3(v.xyz + 9) / 30.0, float(asUnsigned.w) / 40.0 + (odd.x ? 0.125 : 0.0));
}
""", "latticeShow(uv)", lambda m, uv: m.latticeShow(uv)),
]
