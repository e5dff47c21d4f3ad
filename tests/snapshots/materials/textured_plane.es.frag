#version 300 es
// watergraph 0.1.0: graph 'textured_plane' from tests/stage_graphs.py:27
// target: glsl-es. Generated code: edit the Python graph, not this file.
// An undisplaced plane showing a texture at its interpolated uv, darkened along screen x.
precision highp float;
precision highp int;
precision highp sampler2D;

uniform vec2 wg_resolution;
uniform sampler2D picture;  // color texture: any colour texture

// Varyings: written per vertex by the .vert shader, interpolated.
in vec2 v_vertex_uv;  // vertex_uv

out vec4 wg_frag_color;

// Per-pixel builtins, set first thing in main() so functions can read them.
vec2 wg_screen_uv;

void main() {
    wg_screen_uv = gl_FragCoord.xy / wg_resolution;
    vec4 picture_texel = texture(picture, v_vertex_uv);
    wg_frag_color = vec4(picture_texel.xyz * (1.0 - 0.5 * wg_screen_uv.x), 1.0);
}
