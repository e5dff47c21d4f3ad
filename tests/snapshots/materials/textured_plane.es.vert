#version 300 es
// watergraph 0.1.0: graph 'textured_plane' from tests/stage_graphs.py:27
// target: glsl-es. Generated code: edit the Python graph, not this file.
// An undisplaced plane showing a texture at its interpolated uv, darkened along screen x.
precision highp float;
precision highp int;

// Mesh attributes (object space), at fixed locations for every renderer.
layout(location = 0) in vec3 wg_vertex_position;
layout(location = 2) in vec2 wg_vertex_uv;

uniform mat4 wg_model_matrix;
uniform mat4 wg_projection;
uniform mat4 wg_view;

// Varyings, read interpolated by the .frag shader.
out vec2 v_vertex_uv;  // vertex_uv

void main() {
    vec3 view_position = (wg_view * (wg_model_matrix * vec4(wg_vertex_position, 1.0))).xyz;
    vec4 clip_position = wg_projection * vec4(view_position, 1.0);
    v_vertex_uv = wg_vertex_uv;
    gl_Position = clip_position;
}
