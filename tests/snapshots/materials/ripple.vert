#version 330 core
// watergraph 0.1.0: graph 'ripple' from tests/stage_graphs.py:14
// target: glsl. Generated code: edit the Python graph, not this file.
// A plane displaced by a ripple; colour from its height and its view-space normal.

// Mesh attributes (object space), at fixed locations for every renderer.
layout(location = 0) in vec3 wg_vertex_position;

uniform mat4 wg_model_matrix;
uniform mat4 wg_projection;
uniform float wg_time;
uniform mat4 wg_view;

// Varyings, read interpolated by the .frag shader.
out vec3 v_view_normal;  // view_normal
out vec3 v_interpolated;

// ripple_height (defined at tests/stage_graphs.py:8): A travelling sine ripple, 0.1 m high.
float ripple_height(float x, float time_) {
    return 0.1 * sin(2.0 * x + time_);
}

void main() {
    float vertex_position_x = wg_vertex_position.x;
    float height = ripple_height(vertex_position_x, wg_time);
    vec3 position_ = vec3(vertex_position_x, wg_vertex_position.y + height, wg_vertex_position.z);
    vec3 normal_ = normalize(vec3(-(0.2 * cos(2.0 * vertex_position_x + wg_time)), 1.0, 0.0));
    vec3 view_position = (wg_view * (wg_model_matrix * vec4(position_, 1.0))).xyz;
    vec4 clip_position = wg_projection * vec4(view_position, 1.0);
    vec3 view_normal = normalize((wg_view * (wg_model_matrix * vec4(normal_, 0.0))).xyz);
    v_view_normal = view_normal;
    v_interpolated = vec3(height * 2.0);
    gl_Position = clip_position;
}
