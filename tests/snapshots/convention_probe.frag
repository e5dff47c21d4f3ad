#version 330 core
// watergraph 0.1.0: graph 'convention_probe' from tests/op_graphs.py:124
// target: glsl. Generated code: edit the Python graph, not this file.
// screen_uv in red/green; in blue/alpha the gradient texture sampled at the centre of the texel

uniform vec2 wg_resolution;
uniform sampler2D gradient;  // color texture

out vec4 wg_frag_color;

// Per-pixel builtins, set first thing in main() so functions can read them.
vec2 wg_screen_uv;

void main() {
    wg_screen_uv = gl_FragCoord.xy / wg_resolution;
    vec2 tmp = vec2(textureSize(gradient, 0));
    vec4 gradient_texel = texture(gradient, (floor(wg_screen_uv * tmp) + 0.5) / tmp);
    wg_frag_color = vec4(wg_screen_uv.x, wg_screen_uv.y, gradient_texel.x, gradient_texel.y);
}
