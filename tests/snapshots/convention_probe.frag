#version 330 core
// watergraph 0.1.0: graph 'convention_probe' from tests/op_graphs.py:120
// target: glsl. Generated code: edit the Python graph, not this file.
// screen_uv in red/green, and a sample of the gradient texture at the same uv in blue/alpha.

uniform vec2 wg_resolution;
uniform sampler2D gradient;  // color texture

out vec4 wg_frag_color;

// Per-pixel builtins, set first thing in main() so functions can read them.
vec2 wg_screen_uv;

void main() {
    wg_screen_uv = gl_FragCoord.xy / wg_resolution;
    vec4 gradient_texel = texture(gradient, wg_screen_uv);
    wg_frag_color = vec4(wg_screen_uv.x, wg_screen_uv.y, gradient_texel.x, gradient_texel.y);
}
