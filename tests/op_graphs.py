"""Small graphs that together use every op of the op table, one graph per op family.

The values are kept in ranges where every op is well defined (no log of a negative, no pow of a
negative base), so the NumPy reference and every backend must agree closely.
"""

from __future__ import annotations

import watergraph as wg


def _uv() -> wg.Value:
    return wg.screen_uv()


@wg.graph
def family_arithmetic() -> wg.Value:
    uv = _uv()
    a = uv.x * 2.0 - 0.5
    b = uv.y + 0.25
    i = wg.to_int(uv.x * 10.0) + wg.ivec2(3, -7).y
    j = wg.to_int(uv.y * 9.0) - 4
    quotient = wg.to_float(i / wg.select(j == 0, 1, j)) * 0.1  # int division truncates toward zero
    v = wg.vec3(a, b, -a) * 0.5 + wg.vec3(0.25) - wg.vec3(b) / 4.0
    return wg.vec4((-v).zyx * -1.0 + quotient, 1.0)


@wg.function
def smooth_pulse(x: wg.float, width: wg.float) -> wg.float:
    """A function so the family also exercises call and param."""
    return wg.smoothstep(0.0, width, x) * (1.0 - wg.smoothstep(1.0 - width, 1.0, x))


@wg.graph
def family_common() -> wg.Value:
    uv = _uv()
    x = uv.x * 4.0 - 2.0
    r = wg.fract(x) * 0.5 + wg.abs(x) * 0.1 + wg.sign(x) * 0.1
    g = wg.mod(x, 0.7) + wg.floor(x) * 0.05 + wg.ceil(x) * 0.05
    b = wg.clamp(x, -0.5, 0.5) + wg.min(x, 0.3) * 0.2 + wg.max(x, -0.3) * 0.2
    s = wg.step(0.0, x) * 0.3 + wg.saturate(x) * 0.2
    m = wg.mix(wg.vec3(r, g, b), wg.vec3(s), uv.y)
    bias = wg.uniform("bias", wg.float, 0.3, doc="an offset, so the family also exercises uniforms")
    return wg.vec4(m * 0.5 + bias, smooth_pulse(uv.y, 0.3))


@wg.graph
def family_exponential() -> wg.Value:
    uv = _uv()
    x = uv.x * 3.0 + 0.1
    return wg.vec4(wg.sqrt(x) * 0.3 + wg.inversesqrt(x) * 0.1, wg.pow(x, 1.7) * 0.05 + wg.exp(-x) * 0.3,
                   wg.exp2(-x) * 0.4 + wg.log(x) * 0.1 + 0.2, wg.log2(x) * 0.1 + 0.5)


@wg.graph
def family_trigonometry() -> wg.Value:
    uv = _uv()
    angle = (uv.x - 0.5) * 6.0
    y = uv.y * 2.0 - 1.0
    return wg.vec4(wg.sin(angle) * 0.4 + 0.5, wg.cos(angle) * 0.4 + wg.tan(angle * 0.2) * 0.2 + 0.5,
                   wg.asin(y * 0.9) * 0.2 + wg.acos(y * 0.9) * 0.1 + 0.3, wg.atan2(y, uv.x - 0.5) * 0.15 + 0.5)


@wg.graph
def family_geometry() -> wg.Value:
    uv = _uv()
    p = wg.vec3(uv.x - 0.5, uv.y - 0.5, 0.75)
    n = wg.normalize(wg.vec3(0.1, 1.0, 0.2))
    r = wg.reflect(wg.normalize(p), n)
    t = wg.refract(wg.normalize(p), n, 1.0 / 1.33)
    c = wg.cross(p, n)
    d = wg.dot(p, n) + wg.length(p) * 0.2 + wg.distance(p, n) * 0.1
    return wg.vec4(r * 0.3 + 0.5 + c * 0.1, d * 0.3) * 0.5 + wg.vec4(t * 0.2, 0.25)


@wg.graph
def family_comparison_logic() -> wg.Value:
    uv = _uv()
    a = (uv.x < 0.3) | (uv.x >= 0.8)
    b = (uv.y > 0.5) & ~(uv.y <= 0.6)
    c = (wg.to_int(uv.x * 8.0) == 3) | (wg.to_int(uv.y * 8.0) != 2)
    return wg.vec4(wg.to_float(a), wg.select(b, 0.75, 0.25), wg.to_float(c) * 0.5, 1.0)


@wg.graph
def family_matrix() -> wg.Value:
    uv = _uv()
    m = wg.mat3(wg.vec3(0.8, 0.1, 0.0), wg.vec3(-0.1, 0.9, 0.2), wg.vec3(0.05, 0.0, 0.7))
    v = wg.vec3(uv.x, uv.y, 0.5)
    w = m * v + wg.transpose(m) @ v * 0.5 + v * m * 0.25
    p4 = wg.projection() * wg.vec4(uv.x - 0.5, uv.y - 0.5, -2.0, 1.0)
    mm = wg.matmul(wg.inverse_projection(), wg.projection()) * wg.vec4(v, 1.0)
    return wg.vec4(w * 0.4, 1.0) + wg.vec4(p4.xy / p4.w * 0.1, mm.z * 0.1, 0.0)


@wg.graph
def family_texture() -> wg.Value:
    uv = _uv()
    gradient = wg.texture("gradient", "color", doc="the probe gradient")
    depth = wg.texture("scene_depth", "depth")
    a = gradient.sample(uv)
    b = gradient.sample_level(uv * 0.5, 0.0)
    tiled = wg.texture("tiles", "color", wrap="repeat").sample(uv * 2.5 - 0.3)
    size = gradient.size()
    texel = gradient.load(wg.to_int(uv * size))
    view = wg.view_from_depth(uv, depth.sample(uv), wg.inverse_projection())
    # The repeat-wrapped sample goes to alpha: every backend is compared on it texel for texel, while
    # FLIP (RGB only, and oversensitive to sub-1/255 noise along this texture's hard seams) is not.
    return wg.vec4(a.r * 0.5 + b.g * 0.25 + texel.b, texel.rg * 0.5 + size / 64.0,
                   wg.fract(view.z * 0.1) * 0.5 + tiled.r * 0.5)


def _loop_body(i: wg.Value, total: wg.Value, count: wg.Value) -> tuple[wg.Value, wg.Value]:
    return total + wg.to_float(i) * 0.01, count + 1.0


@wg.graph
def family_loop() -> wg.Value:
    uv = _uv()
    total, steps = wg.loop(32, (0.0, 0.0), _loop_body, until=lambda i, total, count: total > uv.x)
    return wg.vec4(total, steps / 32.0, uv.y, 1.0)


@wg.graph
def convention_probe() -> wg.Value:
    """screen_uv in red/green; in blue/alpha the gradient texture sampled at the centre of the texel
    under uv, so filtering weights are exactly 0 and 1 and every backend must agree bit for bit."""
    uv = _uv()
    gradient = wg.texture("gradient", "color")
    size = gradient.size()
    texel = gradient.sample((wg.floor(uv * size) + 0.5) / size)
    return wg.vec4(uv.x, uv.y, texel.r, texel.g)


@wg.graph
def family_array() -> wg.Value:
    """Uniform arrays: a weighted sum over a loop index that runs past the end (clamped), a per-pixel
    index from -1 to 5 into a 5-element array (both ends clamp), constant indices, float, vec2,
    vec3 and vec4 elements."""
    uv = _uv()
    points = wg.uniform("points", wg.array(wg.vec4, 5), [[0.1, 0.2, 0.3, 0.4], [0.5, 0.1, 0.9, 0.2],
                                                          [0.3, 0.7, 0.2, 0.6], [0.8, 0.4, 0.6, 0.1],
                                                          [0.2, 0.9, 0.5, 0.7]], doc="five RGBA points")
    weights = wg.uniform("weights", wg.array(wg.float, 3), [0.5, 0.3, 0.2], doc="blend weights")
    shifts = wg.uniform("shifts", wg.array(wg.vec2, 2), [[0.05, -0.05], [0.1, 0.02]])
    tints = wg.uniform("tints", wg.array(wg.vec3, 2), [[0.1, 0.0, 0.2], [0.0, 0.15, 0.05]])
    picked = points[wg.to_int(uv.x * 7.0) - 1]  # -1..5 across the screen
    total = wg.loop(7, wg.vec4(0.0), lambda i, acc: acc + points[i] * weights[i], name="weighted", labels=["acc"])
    tint = wg.vec4(tints[1] + tints[0] * uv.y, 0.0)
    return picked * 0.5 + total * 0.2 + tint + wg.vec4(shifts[0] * uv.y + shifts[1], 0.0, 0.0)


OP_FAMILY_GRAPHS = [family_arithmetic, family_common, family_exponential, family_trigonometry, family_geometry,
                    family_comparison_logic, family_matrix, family_texture, family_loop, family_array]
