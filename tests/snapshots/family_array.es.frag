#version 300 es
// watergraph 0.1.0: graph 'family_array' from tests/op_graphs.py:135
// target: glsl-es. Generated code: edit the Python graph, not this file.
// Uniform arrays: a weighted sum over a loop index that runs past the end (clamped), a per-pixel
precision highp float;
precision highp int;
precision highp sampler2D;

uniform vec2 wg_resolution;
uniform vec4[5] points;  // five RGBA points
uniform vec2[2] shifts;
uniform vec3[2] tints;
uniform float[3] weights;  // blend weights

out vec4 wg_frag_color;

// Per-pixel builtins, set first thing in main() so functions can read them.
vec2 wg_screen_uv;

void main() {
    wg_screen_uv = gl_FragCoord.xy / wg_resolution;
    // loop 'weighted' at tests/op_graphs.py:148: at most 7 iterations
    vec4 acc = vec4(0.0);
    for (int i = 0; i < 7; ++i) {
        vec4 acc_next = acc + points[clamp(i, 0, 4)] * weights[clamp(i, 0, 2)];
        acc = acc_next;
    }
    float screen_uv_y = wg_screen_uv.y;
    wg_frag_color = points[clamp(int(wg_screen_uv.x * 7.0) - 1, 0, 4)] * 0.5 + acc * 0.2 + vec4(tints[1] + tints[0] * screen_uv_y, 0.0) + vec4(shifts[0] * screen_uv_y + shifts[1], 0.0, 0.0);
}
