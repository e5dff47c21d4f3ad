"""GLSL functions in the style of real shader code, written for the GLSL-import tests.

Each entry: a name, the GLSL source (one or more functions), the GLSL expression that shows it on
screen (``uv`` is the screen position in [0, 1]) and the same expression with the imported module
``m`` in Python. Inputs are kept where every GPU computes the same to well under 1/255.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import watergraph as wg


@dataclass(frozen=True)
class Entry:
    name: str
    source: str
    glsl: str  # a vec4 expression of `uv` using the functions
    python: Callable[[Any, wg.Value], wg.Value]
    tolerance: dict[str, float] | None = None


# fract-of-product hashes are chaotic by design: one float32 rounding difference moves a product
# across an integer and the hash jumps from ~1 to ~0. llvmpipe's OpenGL fuses a*b+c into an FMA,
# NumPy, lavapipe (wgpu) and SwiftShader (Chromium) do not; measured at 48x32: 6 of 1536 pixels for
# hash12 (one cell), 5.4% for the six-octave fbm built on it. Every other entry agrees to 1/255.
CHAOTIC = {"max_fraction_over": 0.06, "max_abs": 1.0, "flip_mean": 0.05}


HASH = """
// Dave Hoskins' hash without sine (2014): fract-of-products, no transcendental error.
float hash12(vec2 p) {
    vec3 p3 = fract(vec3(p.xyx) * 0.1031);
    p3 += dot(p3, p3.yzx + 33.33);
    return fract((p3.x + p3.y) * p3.z);
}
"""

ENTRIES = [
    Entry("hash12", HASH, "vec4(vec3(hash12(floor(uv * 16.0))), 1.0)",
          lambda m, uv: wg.vec4(wg.vec3(m.hash12(wg.floor(uv * 16.0))), 1.0), CHAOTIC),
    Entry("hash22", """
vec2 hash22(vec2 p) {
    vec3 p3 = fract(vec3(p.xyx) * vec3(0.1031, 0.1030, 0.0973));
    p3 += dot(p3, p3.yzx + 33.33);
    return fract((p3.xx + p3.yz) * p3.zy);
}
""", "vec4(hash22(floor(uv * 8.0)), 0.5, 1.0)", lambda m, uv: wg.vec4(m.hash22(wg.floor(uv * 8.0)), 0.5, 1.0)),
    Entry("value_noise", HASH + """
float valueNoise(vec2 p) {
    vec2 i = floor(p);
    vec2 f = fract(p);
    vec2 u = f * f * (3.0 - 2.0 * f);   // smoothstep-shaped weights
    float a = hash12(i);
    float b = hash12(i + vec2(1.0, 0.0));
    float c = hash12(i + vec2(0.0, 1.0));
    float d = hash12(i + vec2(1.0, 1.0));
    return mix(mix(a, b, u.x), mix(c, d, u.x), u.y);
}
""", "vec4(vec3(valueNoise(uv * 6.0)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.valueNoise(uv * 6.0)), 1.0)),
    Entry("fbm_with_break", HASH + """
#define OCTAVES 6
float noise(vec2 p) {
    vec2 i = floor(p); vec2 f = fract(p);
    vec2 u = f * f * (3.0 - 2.0 * f);
    return mix(mix(hash12(i), hash12(i + vec2(1, 0)), u.x), mix(hash12(i + vec2(0, 1)), hash12(i + vec2(1, 1)), u.x),
               u.y);
}
float fbm(vec2 p) {
    float sum = 0.0;
    float amplitude = 0.5;
    for (int i = 0; i < OCTAVES; i++) {
        sum += amplitude * noise(p);
        if (amplitude < 0.05) break;          // the last octaves are below visibility
        p = p * 2.02 + vec2(1.7, 9.2);
        amplitude *= 0.5;
    }
    return sum;
}
""", "vec4(vec3(fbm(uv * 3.0)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.fbm(uv * 3.0)), 1.0), CHAOTIC),
    Entry("simplex2d", """
// 2D simplex noise after Ian McEwan / Ashima Arts (MIT): permutations by mod 289 on exact integers.
vec3 mod289(vec3 x) { return x - floor(x * (1.0 / 289.0)) * 289.0; }
vec2 mod289v2(vec2 x) { return x - floor(x * (1.0 / 289.0)) * 289.0; }
vec3 permute(vec3 x) { return mod289(((x * 34.0) + 1.0) * x); }
float snoise(vec2 v) {
    const vec4 C = vec4(0.211324865405187, 0.366025403784439, -0.577350269189626, 0.024390243902439);
    vec2 i = floor(v + dot(v, C.yy));
    vec2 x0 = v - i + dot(i, C.xx);
    vec2 i1 = (x0.x > x0.y) ? vec2(1.0, 0.0) : vec2(0.0, 1.0);
    vec4 x12 = x0.xyxy + C.xxzz;
    x12.xy -= i1;
    i = mod289v2(i);
    vec3 p = permute(permute(i.y + vec3(0.0, i1.y, 1.0)) + i.x + vec3(0.0, i1.x, 1.0));
    vec3 m = max(0.5 - vec3(dot(x0, x0), dot(x12.xy, x12.xy), dot(x12.zw, x12.zw)), 0.0);
    m = m * m;
    m = m * m;
    vec3 x = 2.0 * fract(p * C.www) - 1.0;
    vec3 h = abs(x) - 0.5;
    vec3 ox = floor(x + 0.5);
    vec3 a0 = x - ox;
    m *= 1.79284291400159 - 0.85373472095314 * (a0 * a0 + h * h);
    vec3 g;
    g.x = a0.x * x0.x + h.x * x0.y;
    g.yz = a0.yz * x12.xz + h.yz * x12.yw;
    return 130.0 * dot(m, g);
}
""", "vec4(vec3(snoise(uv * 4.0) * 0.5 + 0.5), 1.0)",
          lambda m, uv: wg.vec4(wg.vec3(m.snoise(uv * 4.0) * 0.5 + 0.5), 1.0)),
    Entry("gerstner_struct_array", """
struct Wave { vec2 direction; float amplitude; float wavelength; };
const float TAU = 6.2831853;
vec3 gerstner(vec2 position, float time) {
    Wave waves[3];
    waves[0] = Wave(normalize(vec2(1.0, 0.3)), 0.08, 1.9);
    waves[1] = Wave(normalize(vec2(-0.4, 1.0)), 0.05, 1.1);
    waves[2] = Wave(normalize(vec2(0.7, -0.8)), 0.03, 0.6);
    vec3 offset = vec3(0.0);
    for (int i = 0; i < 3; i++) {
        float k = TAU / waves[i].wavelength;
        float phase = k * dot(waves[i].direction, position) - sqrt(9.81 * k) * time;
        float steepness = 0.6 / (k * 3.0);
        offset.xz += waves[i].direction * steepness * cos(phase);
        offset.y += waves[i].amplitude * sin(phase);
    }
    return offset;
}
""", "vec4(gerstner(uv * 3.0, 0.7) * 2.0 + 0.5, 1.0)",
          lambda m, uv: wg.vec4(m.gerstner(uv * 3.0, 0.7) * 2.0 + 0.5, 1.0)),
    Entry("rgb2hsv", """
vec3 rgb2hsv(vec3 c) {
    vec4 K = vec4(0.0, -1.0 / 3.0, 2.0 / 3.0, -1.0);
    vec4 p = c.g < c.b ? vec4(c.bg, K.wz) : vec4(c.gb, K.xy);
    vec4 q = c.r < p.x ? vec4(p.xyw, c.r) : vec4(c.r, p.yzx);
    float d = q.x - min(q.w, q.y);
    float e = 1.0e-10;
    return vec3(abs(q.z + (q.w - q.y) / (6.0 * d + e)), d / (q.x + e), q.x);
}
""", "vec4(rgb2hsv(vec3(uv, 1.0 - uv.x)), 1.0)", lambda m, uv: wg.vec4(m.rgb2hsv(wg.vec3(uv, 1.0 - uv.x)), 1.0)),
    Entry("hsv2rgb", """
vec3 hsv2rgb(vec3 c) {
    vec4 K = vec4(1.0, 2.0 / 3.0, 1.0 / 3.0, 3.0);
    vec3 p = abs(fract(c.xxx + K.xyz) * 6.0 - K.www);
    return c.z * mix(K.xxx, clamp(p - K.xxx, 0.0, 1.0), c.y);
}
""", "vec4(hsv2rgb(vec3(uv.x, uv.y, 0.9)), 1.0)", lambda m, uv: wg.vec4(m.hsv2rgb(wg.vec3(uv.x, uv.y, 0.9)), 1.0)),
    Entry("srgb_to_linear", """
float channelToLinear(float c) { return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4); }
vec3 srgbToLinear(vec3 c) { return vec3(channelToLinear(c.r), channelToLinear(c.g), channelToLinear(c.b)); }
""", "vec4(srgbToLinear(vec3(uv, 0.5)), 1.0)", lambda m, uv: wg.vec4(m.srgbToLinear(wg.vec3(uv, 0.5)), 1.0)),
    Entry("linear_to_srgb", """
vec3 linearToSrgb(vec3 c) {
    vec3 low = c * 12.92;
    vec3 high = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
    return mix(high, low, step(c, vec3(0.0031308)));
}
""", "vec4(linearToSrgb(vec3(uv * uv, 0.25)), 1.0)", lambda m, uv: wg.vec4(m.linearToSrgb(wg.vec3(uv * uv, 0.25)), 1.0)),
    Entry("luminance_const", """
const vec3 REC709 = vec3(0.2126, 0.7152, 0.0722);
float luminance(vec3 rgb) { return dot(rgb, REC709); }
vec3 desaturate(vec3 rgb, float amount) { return mix(rgb, vec3(luminance(rgb)), amount); }
""", "vec4(desaturate(vec3(uv, 0.3), uv.x), 1.0)", lambda m, uv: wg.vec4(m.desaturate(wg.vec3(uv, 0.3), uv.x), 1.0)),
    Entry("ycocg", """
vec3 rgbToYCoCg(vec3 c) {
    return vec3(0.25 * c.r + 0.5 * c.g + 0.25 * c.b, 0.5 * c.r - 0.5 * c.b, -0.25 * c.r + 0.5 * c.g - 0.25 * c.b);
}
vec3 yCoCgToRgb(vec3 c) { return vec3(c.x + c.y - c.z, c.x + c.z, c.x - c.y - c.z); }
""", "vec4(yCoCgToRgb(rgbToYCoCg(vec3(uv, 0.4)) * vec3(1.0, 0.5, 1.2)), 1.0)",
          lambda m, uv: wg.vec4(m.yCoCgToRgb(m.rgbToYCoCg(wg.vec3(uv, 0.4)) * wg.vec3(1.0, 0.5, 1.2)), 1.0)),
    Entry("aces_tonemap", """
// Krzysztof Narkowicz's ACES filmic fit.
vec3 aces(vec3 x) {
    const float a = 2.51; const float b = 0.03; const float c = 2.43; const float d = 0.59; const float e = 0.14;
    return clamp((x * (a * x + b)) / (x * (c * x + d) + e), 0.0, 1.0);
}
""", "vec4(aces(vec3(uv * 4.0, 2.0)), 1.0)", lambda m, uv: wg.vec4(m.aces(wg.vec3(uv * 4.0, 2.0)), 1.0)),
    Entry("pack_unpack", """
// A [0, 1) value in two 8-bit channels, and back.
vec2 packUnit(float v) {
    vec2 enc = fract(v * vec2(1.0, 255.0));
    enc.x -= enc.y / 255.0;
    return enc;
}
float unpackUnit(vec2 enc) { return dot(enc, vec2(1.0, 1.0 / 255.0)); }
""", "vec4(packUnit(uv.x * 0.99), unpackUnit(packUnit(uv.y * 0.99)), 1.0)",
          lambda m, uv: wg.vec4(m.packUnit(uv.x * 0.99), m.unpackUnit(m.packUnit(uv.y * 0.99)), 1.0)),
    Entry("octahedral_normal", """
vec2 signNotZero(vec2 v) { return vec2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0); }
vec2 octEncode(vec3 n) {
    vec2 p = n.xy * (1.0 / (abs(n.x) + abs(n.y) + abs(n.z)));
    return (n.z <= 0.0) ? ((1.0 - abs(p.yx)) * signNotZero(p)) : p;
}
vec3 octDecode(vec2 e) {
    vec3 v = vec3(e.xy, 1.0 - abs(e.x) - abs(e.y));
    if (v.z < 0.0) v.xy = (1.0 - abs(v.yx)) * signNotZero(v.xy);
    return normalize(v);
}
""", "vec4(octDecode(octEncode(normalize(vec3(uv * 2.0 - 1.0, uv.x - 0.6)))) * 0.5 + 0.5, 1.0)",
          lambda m, uv: wg.vec4(m.octDecode(m.octEncode(wg.normalize(wg.vec3(uv * 2.0 - 1.0, uv.x - 0.6)))) * 0.5
                                + 0.5, 1.0)),
    Entry("loop_continue_break", """
float oddSum(float limit) {
    float total = 0.0;
    for (int i = 0; i < 20; i++) {
        if (mod(float(i), 2.0) < 0.5) continue;   // skip the even ones
        if (total > limit) break;
        total += float(i);
    }
    return total / 100.0;
}
""", "vec4(vec3(oddSum(uv.x * 60.0)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.oddSum(uv.x * 60.0)), 1.0)),
    Entry("inout_parameters", """
void rotateInPlace(inout vec2 p, float angle) {
    float c = cos(angle); float s = sin(angle);
    p = vec2(c * p.x - s * p.y, s * p.x + c * p.y);
}
void splitSigned(float x, out float positive, out float negative) { positive = max(x, 0.0); negative = max(-x, 0.0); }
vec3 swirl(vec2 uv) {
    vec2 p = uv - 0.5;
    rotateInPlace(p, length(p) * 6.0);
    float a; float b;
    splitSigned(p.x, a, b);
    return vec3(a, b, p.y + 0.5);
}
""", "vec4(swirl(uv), 1.0)", lambda m, uv: wg.vec4(m.swirl(uv), 1.0)),
    Entry("ray_sphere_struct", """
struct Ray { vec3 origin; vec3 direction; };
struct Sphere { vec3 center; float radius; };
float intersect(Ray ray, Sphere sphere) {
    vec3 oc = ray.origin - sphere.center;
    float b = dot(oc, ray.direction);
    float c = dot(oc, oc) - sphere.radius * sphere.radius;
    float h = b * b - c;
    if (h < 0.0) return -1.0;
    return -b - sqrt(h);
}
float sphereDepth(vec2 uv) {
    Ray ray = Ray(vec3(0.0), normalize(vec3(uv * 2.0 - 1.0, -1.5)));
    Sphere sphere;
    sphere.center = vec3(0.1, 0.0, -4.0);
    sphere.radius = 1.2;
    float t = intersect(ray, sphere);
    return t < 0.0 ? 0.0 : 1.0 / t;
}
""", "vec4(vec3(sphereDepth(uv)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.sphereDepth(uv)), 1.0)),
    Entry("palette_array", """
vec3 palette(float t) {
    vec3 stops[4] = vec3[4](vec3(0.1, 0.2, 0.5), vec3(0.2, 0.7, 0.6), vec3(0.9, 0.8, 0.3), vec3(0.8, 0.2, 0.2));
    float x = clamp(t, 0.0, 0.999) * 3.0;
    vec3 color = stops[0];
    for (int i = 0; i < 3; i++) {
        float w = clamp(x - float(i), 0.0, 1.0);
        color = mix(color, stops[i + 1], w);
    }
    return color;
}
""", "vec4(palette(uv.x), 1.0)", lambda m, uv: wg.vec4(m.palette(uv.x), 1.0)),
    Entry("bezier_array", """
vec2 bezier(float t) {
    vec2 p[4];
    p[0] = vec2(0.0, 0.0); p[1] = vec2(0.2, 1.0); p[2] = vec2(0.8, -0.5); p[3] = vec2(1.0, 0.4);
    for (int level = 3; level > 0; level--) {
        for (int i = 0; i < 3; i++) {
            if (i < level) p[i] = mix(p[i], p[i + 1], t);
        }
    }
    return p[0];
}
""", "vec4(bezier(uv.x) * 0.5 + 0.25, uv.y, 1.0)", lambda m, uv: wg.vec4(m.bezier(uv.x) * 0.5 + 0.25, uv.y, 1.0)),
    Entry("sdf_smooth_union", """
float sdCircle(vec2 p, float r) { return length(p) - r; }
float sdBox(vec2 p, vec2 b) { vec2 d = abs(p) - b; return length(max(d, 0.0)) + min(max(d.x, d.y), 0.0); }
float smin(float a, float b, float k) {
    float h = clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
    return mix(b, a, h) - k * h * (1.0 - h);
}
float scene(vec2 p) { return smin(sdCircle(p - vec2(0.3, 0.5), 0.18), sdBox(p - vec2(0.65, 0.45), vec2(0.15, 0.1)), 0.1); }
""", "vec4(smoothstep(0.0, 0.02, scene(uv)), abs(scene(uv)), 0.5, 1.0)",
          lambda m, uv: wg.vec4(wg.smoothstep(0.0, 0.02, m.scene(uv)), wg.abs(m.scene(uv)), 0.5, 1.0)),
    Entry("rotation_matrix", """
mat3 rotateZ(float angle) {
    float c = cos(angle); float s = sin(angle);
    return mat3(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0);   // columns
}
vec3 spin(vec3 p, float angle) { return rotateZ(angle) * p; }
""", "vec4(spin(vec3(uv - 0.5, 0.5), 0.8) + 0.5, 1.0)", lambda m, uv: wg.vec4(m.spin(wg.vec3(uv - 0.5, 0.5), 0.8) + 0.5, 1.0)),
    Entry("fresnel_schlick", """
float schlick(float cosTheta, float ior) {
    float r0 = (ior - 1.0) / (ior + 1.0);
    r0 *= r0;
    return r0 + (1.0 - r0) * pow(1.0 - clamp(cosTheta, 0.0, 1.0), 5.0);
}
""", "vec4(vec3(schlick(uv.x, 1.333 + uv.y)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.schlick(uv.x, 1.333 + uv.y)), 1.0)),
    Entry("beer_lambert", """
#define ABSORPTION vec3(0.340, 0.0565, 0.00922)
vec3 transmit(vec3 color, float depth) { return color * exp(-ABSORPTION * depth); }
""", "vec4(transmit(vec3(1.0), uv.x * 10.0), 1.0)", lambda m, uv: wg.vec4(m.transmit(wg.vec3(1.0), uv.x * 10.0), 1.0)),
    Entry("remap_defines", """
#define LOW 0.2
#define HIGH (LOW + 0.6)
float inverseLerp(float a, float b, float x) { return (x - a) / (b - a); }
float remap(float x) { return clamp(inverseLerp(LOW, HIGH, x), 0.0, 1.0); }
""", "vec4(vec3(remap(uv.x)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.remap(uv.x)), 1.0)),
    Entry("voronoi_nested_loops", HASH.replace("hash12", "cellHash") + """
float voronoi(vec2 p) {
    vec2 cell = floor(p);
    vec2 f = fract(p);
    float best = 8.0;
    for (int j = -1; j <= 1; j++) {
        for (int i = -1; i <= 1; i++) {
            vec2 offset = vec2(float(i), float(j));
            vec2 point = vec2(cellHash(cell + offset), cellHash(cell + offset + 17.0));
            best = min(best, length(offset + point - f));
        }
    }
    return best;
}
""", "vec4(vec3(voronoi(uv * 5.0)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.voronoi(uv * 5.0)), 1.0)),
    Entry("checker_ternary_early_return", """
float checker(vec2 p, float size) {
    vec2 q = floor(p / size);
    if (size <= 0.0) return 0.5;
    float s = mod(q.x + q.y, 2.0);
    return s < 0.5 ? 0.2 : 0.8;
}
""", "vec4(vec3(checker(uv, 0.125)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.checker(uv, 0.125)), 1.0)),
    Entry("increments_and_compound", """
float series(float x) {
    float acc = 0.0;
    int n = 0;
    for (int i = 1; i <= 6; ++i) {
        acc += pow(x, float(i)) / float(i);
        n++;
    }
    acc /= float(n);
    acc *= 2.0;
    acc -= 0.1;
    return acc;
}
""", "vec4(vec3(series(uv.x)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.series(uv.x)), 1.0)),
    # The constructs added for real code (issue 13); each is compared with the GLSL run as written.
    Entry("while_loop_capped", """
#pragma watergraph loop_limit 16
float halvings(float x) {
    float steps = 0.0;
    float v = 1.0 + x * 100.0;
    while (v > 1.0) { v *= 0.5; steps += 1.0; }
    return steps / 8.0;
}
""", "vec4(vec3(halvings(uv.x)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.halvings(uv.x)), 1.0)),
    Entry("do_while_and_dynamic_for", """
#pragma watergraph loop_limit 8
float counted(vec2 uv) {
    int n = int(uv.x * 7.0);
    float s = 0.0;
    for (int i = 0; i < n; i++) { s += 0.1; }
    int k = 0;
    do { k++; } while (k < n / 2 + int(uv.y * 3.0));
    return s + float(k) * 0.05;
}
""", "vec4(vec3(counted(uv)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.counted(uv)), 1.0)),
    Entry("switch_fallthrough", """
vec3 palette(float x) {
    int band = int(x * 5.0);
    vec3 c = vec3(0.0);
    switch (band) {
        case 0: c.r = 1.0; break;
        case 1: c.g = 1.0;   // falls through into case 2
        case 2: c.b = 1.0; break;
        default: c = vec3(0.5);
    }
    return c;
}
""", "vec4(palette(uv.x), 1.0)", lambda m, uv: wg.vec4(m.palette(uv.x), 1.0)),
    Entry("integer_ops", """
float intMath(vec2 uv) {
    int a = int(uv.x * 17.0);
    int b = int(uv.y * 5.0) + 1;
    int r = a % b;
    int m = max(min(a, 12), 3);
    int c = clamp(a - b, 0, 6);
    return float(r) / 5.0 * 0.5 + float(m) / 24.0 + float(abs(c - 3)) / 12.0 + float(sign(b - 3)) * 0.05;
}
""", "vec4(vec3(intMath(uv)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.intMath(uv)), 1.0)),
    Entry("bvec_and_vector_equality", """
vec3 mask(vec3 c) {
    bvec3 big = greaterThan(c, vec3(0.5));
    bvec3 small = not(big);
    float anyBig = any(big) ? 1.0 : 0.0;
    float allSmall = all(small) ? 1.0 : 0.0;
    vec3 picked = mix(c * 0.25, c, big);  // mix with a bvec selects per component
    bool same = floor(c.xy * 4.0) == floor(c.yx * 4.0);
    return picked * 0.5 + vec3(anyBig, allSmall, same ? 1.0 : 0.0) * 0.5 + vec3(equal(c, c)) * 0.01;
}
""", "vec4(mask(vec3(uv, 0.4)), 1.0)", lambda m, uv: wg.vec4(m.mask(wg.vec3(uv, 0.4)), 1.0)),
    Entry("matrix_writes", """
vec3 twist(vec3 p, float a) {
    mat3 m = mat3(1.0);
    m[0] = vec3(cos(a), sin(a), 0.0);
    m[1][0] = -sin(a);
    m[1][1] = cos(a);
    mat3 s = mat3(a * 0.5 + 0.5);   // a non-constant diagonal
    mat3 halved = 0.5 * m;
    return (halved * p) + (s * p) * 0.25 + 0.25;
}
""", "vec4(twist(vec3(uv, 0.5), uv.x * 3.0), 1.0)",
          lambda m, uv: wg.vec4(m.twist(wg.vec3(uv, 0.5), uv.x * 3.0), 1.0)),
    Entry("modf_comma_length_overloads", """
float parts(float x) {
    float whole;
    float f = modf(x * 4.3, whole);
    float arr[3] = float[3](0.1, 0.2, 0.3);
    float t = 0.0;
    for (int i = 0; i < arr.length(); i++) { t += arr[i]; }
    float u = (t = t * 0.5, t + 0.1);
    return f * 0.5 + whole / 8.0 + u * 0.25;
}
float parts(const in vec2 p) { return parts(p.x) * 0.5 + parts(p.y) * 0.5; }
""", "vec4(vec3(parts(uv)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.parts(uv)), 1.0)),
    Entry("uint_pcg_hash_and_bits", """
// PCG hash (Jarzynski and Olano 2020): uint arithmetic that wraps, shifts, xor, a float built from bits
uint pcg(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}
float hashToFloat(vec2 p) {
    uint h = pcg(uint(int(p.x)) + pcg(uint(int(p.y))));
    int low = (int(p.x) << 1) & 6 | (int(p.y) % 3 ^ 1);
    uint mantissa = floatBitsToUint(float(low) * 0.125 + 1.0) & ~0xff800000u;
    return uintBitsToFloat((h >> 9u) | 0x3f800000u) - 1.0 + float(mantissa >> 20u) / 64.0;
}
""", "vec4(vec3(hashToFloat(floor(uv * 16.0))), 1.0)",
          lambda m, uv: wg.vec4(wg.vec3(m.hashToFloat(wg.floor(uv * 16.0))), 1.0)),
    Entry("matrix_builtins_and_int_bits", """
float matrixMath(vec2 uv) {
    mat3 m = mat3(1.0 + uv.x, 0.2, 0.1, 0.3, 1.0 + uv.y, 0.2, 0.1, 0.4, 1.5);
    mat3 o = outerProduct(vec3(uv, 0.5), vec3(0.5, uv.y, uv.x));
    mat3 p = matrixCompMult(m, o);
    mat2 r = mat2(cos(uv.x), sin(uv.x), -sin(uv.x), cos(uv.x) + uv.y);
    int bitsOfHalf = floatBitsToInt(0.5 + uv.x * 0.25);
    float back = intBitsToFloat(bitsOfHalf);
    return determinant(m) * 0.2 + determinant(r) * 0.1 + p[1].y + back * 0.1;
}
""", "vec4(vec3(matrixMath(uv)), 1.0)", lambda m, uv: wg.vec4(wg.vec3(m.matrixMath(uv)), 1.0)),
]
