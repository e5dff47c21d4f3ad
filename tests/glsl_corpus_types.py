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
    Entry("inverse_matrices", """
// inverse() of mat2 / mat3 / mat4 (WGSL has none: a helper; TSL's inverse; GLSL's builtin)
float inverseCheck(vec2 uv) {
    mat2 a = mat2(2.0 + uv.x, 0.5, -0.25, 1.5 + uv.y);
    mat3 b = mat3(1.5, uv.x, 0.2, -0.3, 2.0 + uv.y, 0.1, 0.25, 0.4, 1.25);
    mat4 c = mat4(2.0, 0.1, uv.y, 0.0, 0.3, 1.5 + uv.x, 0.0, 0.2, -0.4, 0.0, 1.0, 0.1, 0.5, uv.x, -0.5, 1.0);
    vec2 p = inverse(a) * vec2(1.0, uv.y);
    vec3 q = inverse(b) * vec3(uv, 0.5);
    vec4 r = inverse(c) * vec4(uv, 0.25, 1.0);
    return dot(p, vec2(0.5)) + dot(q, vec3(0.25)) + dot(r, vec4(0.2)) + determinant(inverse(a)) * 0.1
        + determinant(c) * 0.05;
}
""", "vec4(vec3(inverseCheck(uv) * 0.5 + 0.25), 1.0)",
          lambda m, uv: wg.vec4(wg.vec3(m.inverseCheck(uv) * 0.5 + 0.25), 1.0)),
    Entry("packing_round_trips", """
#extension GL_ARB_shading_language_packing : require
// every packing builtin; the packed bits are shown too (the low byte of their xor)
vec4 packs(vec2 uv) {
    vec4 colour = vec4(uv, 1.0 - uv.x, uv.x * uv.y);
    uint n8 = packUnorm4x8(colour);
    uint s8 = packSnorm4x8(colour * 2.0 - 1.0);
    uint n16 = packUnorm2x16(uv);
    uint s16 = packSnorm2x16(uv - 0.5);
    uint h = packHalf2x16(uv * 4.0 - 2.0);
    vec4 back = unpackUnorm4x8(n8) + (unpackSnorm4x8(s8) + 1.0) * 0.5;
    vec2 more = unpackUnorm2x16(n16) + unpackSnorm2x16(s16) + unpackHalf2x16(h) * 0.25;
    float bitsShown = float((n8 ^ s8 ^ n16 ^ s16 ^ h) & 255u) / 255.0;
    return vec4(back.xy * 0.5, more.x * 0.25 + more.y * 0.25, bitsShown);
}
""", "packs(uv)", lambda m, uv: m.packs(uv)),
    Entry("nan_and_inf", """
// isnan / isinf on the float's bits: NaN and -inf made from bits (every target keeps them), and from
// arithmetic (sqrt(-x), 1/0, exp overflow, 0/0: undefined in GLSL and indeterminate in WGSL, but
// IEEE on llvmpipe, lavapipe and SwiftShader, which all give NaN / inf here)
vec4 special(vec2 uv) {
    float zero = uv.x * 0.0;
    float nan = uintBitsToFloat(0x7fc00000u + uint(zero));
    float inf = uintBitsToFloat(0xff800000u + uint(zero));
    bvec2 n = isnan(vec2(nan, uv.y));
    float made = float(isnan(sqrt(-1.0 - uv.x))) + float(isinf(1.0 / zero)) + float(isinf(exp(100.0 + uv.y)))
        + float(isnan(zero / zero));
    return vec4(isnan(nan) ? 1.0 : 0.0, isinf(inf) ? 1.0 : 0.0, float(n.y) + float(isinf(uv.x)) + made * 0.25,
                any(isnan(vec3(uv, inf))) ? 0.5 : 0.25);
}
""", "special(uv)", lambda m, uv: m.special(uv)),
    Entry("continue_everywhere", """
#pragma watergraph loop_limit 16
// continue in a loop with a non-constant bound (the step still runs), in a do-while (the condition
// still runs) and inside a switch in a loop (it ends the switch and continues the loop)
float skips(vec2 uv) {
    float sum = 0.0;
    int n = int(uv.x * 8.0) + 3;
    for (int i = 0; i < n; i++) {
        if (i == 1) continue;
        sum += float(i) * 0.05;
        if (sum > 0.6 + uv.y) continue;
        sum += 0.01;
    }
    int k = 0;
    do {
        k++;
        if (k % 2 == 0) continue;
        sum += 0.02;
    } while (k < int(uv.y * 6.0) + 1);
    for (int j = 0; j < 6; j++) {
        switch (j % 3) {
            case 0:
                sum += 0.03;
                if (uv.x > 0.5) continue;
                sum += 0.01;
                break;
            case 1:
                continue;
            default:
                sum -= 0.02;
        }
        sum += 0.005;
    }
    return sum;
}
""", "vec4(vec3(skips(uv) * 0.5), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.skips(uv) * 0.5), 1.0)),
    Entry("global_variables", """
// global variables written by functions: an RNG state (as path tracers keep one), an accumulator, an
// array element; written under an if, in a loop with a break, and read after each call
uint rngState = 12345u;
float total = 0.0;
vec2 offsets[2] = vec2[2](vec2(0.1, 0.2), vec2(0.3, 0.4));
float nextRandom() {
    rngState = rngState * 747796405u + 2891336453u;
    uint word = ((rngState >> ((rngState >> 28u) + 4u)) ^ rngState) * 277803737u;
    return float((word >> 22u) ^ word) / 4294967295.0;
}
void accumulate(float x) { total += x; offsets[1].x += x * 0.1; }
vec4 globalsShow(vec2 uv) {
    rngState += uint(uv.x * 16.0) + uint(uv.y * 16.0) * 16u;
    float a = nextRandom();
    if (uv.x > 0.5) {
        accumulate(a);
    }
    for (int i = 0; i < 3; i++) {
        accumulate(nextRandom() * 0.25);
        if (total > 0.6) break;
    }
    return vec4(a, total * 0.5, offsets[1].x, nextRandom());
}
""", "globalsShow(uv)", lambda m, uv: m.globalsShow(uv)),
    Entry("non_square_matrices", """
// matCxR with C != R: constructors, products both ways and with square matrices, transpose,
// outerProduct, matrixCompMult, column and element writes, negation (lowered column by column)
mat3x2 project(vec2 uv) {
    return mat3x2(1.0 + uv.x, 0.2, -0.3, 1.0 + uv.y, 0.1, 0.4);
}
vec4 nonSquare(vec2 uv) {
    mat3x2 a = project(uv);
    mat2x3 b = transpose(a);
    mat2x3 c = mat2x3(vec3(uv, 0.5), vec3(0.25));
    c[1] = c[1] * 2.0 - vec3(uv.y);
    c[0].z += 0.125;
    mat2 square = a * b;
    mat3 big = b * a;
    vec2 p = a * vec3(uv, 1.0);
    vec3 q = vec2(0.5, uv.x) * a;
    mat4x3 d = mat4x3(1.0 + uv.x);
    mat3x4 e = outerProduct(vec4(uv, 0.5, 1.0), vec3(0.2, uv.y, 0.3));
    mat3 f = mat3(e * d) + mat3(matrixCompMult(c, c + 1.0));
    mat2x4 g = mat2x4(mat2(uv.x, 0.1, 0.2, uv.y));
    float sum = square[0].x + square[1].y * 0.5 + big[2].z + p.x * 0.25 + q.z + f[1][1] * 0.1 + g[1].y;
    return vec4(fract(sum), p.y * 0.5, q.x * 0.25, (-c)[1].x * 0.5 + 0.5);
}
""", "nonSquare(uv)", lambda m, uv: m.nonSquare(uv)),
]
