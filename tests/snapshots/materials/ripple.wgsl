// watergraph 0.1.0: graph 'ripple' from tests/stage_graphs.py:14
// target: wgsl. Generated code: edit the Python graph, not this file.
// A plane displaced by a ripple; colour from its height and its view-space normal.

struct Uniforms {
    wg_model_matrix: mat4x4f,  // offset 0
    wg_projection: mat4x4f,  // offset 64
    wg_resolution: vec2f,  // offset 128
    wg_time: f32,  // offset 136
    wg_view: mat4x4f,  // offset 144
    tint: vec3f,  // offset 208; water tint
}  // 224 bytes

@group(0) @binding(0) var<uniform> u: Uniforms;

// Mesh attributes (object space), at fixed locations for every renderer.
struct wg_Attributes {
    @location(0) position: vec3f,
}

// What the vertex stage computes: object-space position and normal, clip position, varyings.
struct wg_VertexOutputs {
    position: vec3f,
    normal: vec3f,
    clip: vec4f,
    v_view_normal: vec3f,
    v_interpolated: vec3f,
}

// The interface between the stages: the clip position and the interpolated varyings.
struct wg_Interface {
    @builtin(position) wg_position: vec4f,
    @location(0) v_view_normal: vec3f,  // view_normal
    @location(1) v_interpolated: vec3f,
}

// The mesh attributes, set first thing in the vertex stage so functions can read them.
var<private> wg_vertex_position: vec3f;

// ripple_height (defined at tests/stage_graphs.py:8): A travelling sine ripple, 0.1 m high.
fn ripple_height(x: f32, time_: f32) -> f32 {
    return 0.1 * sin(2.0 * x + time_);
}

// The vertex stage as a function, so an entry point of any kind (a vertex probe) can run it.
fn wg_vertex_stage(wg_attributes: wg_Attributes) -> wg_VertexOutputs {
    wg_vertex_position = wg_attributes.position;
    let vertex_position_x: f32 = wg_vertex_position.x;
    let height: f32 = ripple_height(vertex_position_x, u.wg_time);
    let position_: vec3f = vec3f(vertex_position_x, wg_vertex_position.y + height, wg_vertex_position.z);
    let normal_: vec3f = normalize(vec3f(-(0.2 * cos(2.0 * vertex_position_x + u.wg_time)), 1.0, 0.0));
    let view_position: vec3f = (u.wg_view * (u.wg_model_matrix * vec4f(position_, 1.0))).xyz;
    let clip_position: vec4f = u.wg_projection * vec4f(view_position, 1.0);
    let view_normal: vec3f = normalize((u.wg_view * (u.wg_model_matrix * vec4f(normal_, 0.0))).xyz);
    return wg_VertexOutputs(position_, normal_, clip_position, view_normal, vec3f(height * 2.0));
}

@vertex
fn wg_vertex(wg_attributes: wg_Attributes) -> wg_Interface {
    let outputs = wg_vertex_stage(wg_attributes);
    return wg_Interface(outputs.clip, outputs.v_view_normal, outputs.v_interpolated);
}

@fragment
fn wg_fragment(wg_in: wg_Interface) -> @location(0) vec4f {
    return vec4f(u.tint * (0.4 + 0.6 * saturate(normalize(wg_in.v_view_normal).z)) + wg_in.v_interpolated, 1.0);
}
