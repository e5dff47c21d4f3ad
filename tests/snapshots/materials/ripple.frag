#version 330 core
// watergraph 0.1.0: graph 'ripple' from tests/stage_graphs.py:14
// target: glsl. Generated code: edit the Python graph, not this file.
// A plane displaced by a ripple; colour from its height and its view-space normal.

uniform vec2 wg_resolution;
uniform vec3 tint;  // water tint

// Varyings: written per vertex by the .vert shader, interpolated.
in vec3 v_view_normal;  // view_normal
in vec3 v_interpolated;

out vec4 wg_frag_color;

void main() {
    wg_frag_color = vec4(tint * (0.4 + 0.6 * clamp(normalize(v_view_normal).z, 0.0, 1.0)) + v_interpolated, 1.0);
}
