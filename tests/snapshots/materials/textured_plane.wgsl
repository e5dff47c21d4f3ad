// watergraph 0.1.0: graph 'textured_plane' from tests/stage_graphs.py:27
// target: wgsl. Generated code: edit the Python graph, not this file.
// An undisplaced plane showing a texture at its interpolated uv, darkened along screen x.

struct Uniforms {
    wg_model_matrix: mat4x4f,  // offset 0
    wg_projection: mat4x4f,  // offset 64
    wg_resolution: vec2f,  // offset 128
    wg_view: mat4x4f,  // offset 144
}  // 208 bytes

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var picture: texture_2d<f32>;  // colour texture, filterable
@group(0) @binding(2) var picture_sampler: sampler;  // linear, clamp-to-edge

// Mesh attributes (object space), at fixed locations for every renderer.
struct wg_Attributes {
    @location(0) position: vec3f,
    @location(2) uv: vec2f,
}

// What the vertex stage computes: object-space position and normal, clip position, varyings.
struct wg_VertexOutputs {
    position: vec3f,
    normal: vec3f,
    clip: vec4f,
    v_vertex_uv: vec2f,
}

// The interface between the stages: the clip position and the interpolated varyings.
struct wg_Interface {
    @builtin(position) wg_position: vec4f,
    @location(0) v_vertex_uv: vec2f,  // vertex_uv
}

// The mesh attributes, set first thing in the vertex stage so functions can read them.
var<private> wg_vertex_position: vec3f;
var<private> wg_vertex_uv: vec2f;

// Per-pixel builtins, set first thing in the fragment entry point so functions can read them.
var<private> wg_screen_uv: vec2f;

// screen-oriented uv (origin bottom-left) to WebGPU texture coordinates (row 0 at the top).
fn wg_texture_uv(uv: vec2f) -> vec2f {
    return vec2f(uv.x, 1.0 - uv.y);
}

// The vertex stage as a function, so an entry point of any kind (a vertex probe) can run it.
fn wg_vertex_stage(wg_attributes: wg_Attributes) -> wg_VertexOutputs {
    wg_vertex_position = wg_attributes.position;
    wg_vertex_uv = wg_attributes.uv;
    let view_position: vec3f = (u.wg_view * (u.wg_model_matrix * vec4f(wg_vertex_position, 1.0))).xyz;
    let clip_position: vec4f = u.wg_projection * vec4f(view_position, 1.0);
    return wg_VertexOutputs(wg_vertex_position, vec3f(0.0), clip_position, wg_vertex_uv);
}

@vertex
fn wg_vertex(wg_attributes: wg_Attributes) -> wg_Interface {
    let outputs = wg_vertex_stage(wg_attributes);
    return wg_Interface(outputs.clip, outputs.v_vertex_uv);
}

@fragment
fn wg_fragment(wg_in: wg_Interface) -> @location(0) vec4f {
    wg_screen_uv = vec2f(wg_in.wg_position.x / u.wg_resolution.x, 1.0 - wg_in.wg_position.y / u.wg_resolution.y);
    let picture_texel: vec4f = textureSample(picture, picture_sampler, wg_texture_uv(wg_in.v_vertex_uv));
    return vec4f(picture_texel.xyz * (1.0 - 0.5 * wg_screen_uv.x), 1.0);
}
