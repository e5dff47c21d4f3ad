// watergraph 0.1.0: graph 'convention_probe' from tests/op_graphs.py:124
// target: wgsl. Generated code: edit the Python graph, not this file.
// screen_uv in red/green; in blue/alpha the gradient texture sampled at the centre of the texel

struct Uniforms {
    wg_resolution: vec2f,  // offset 0
}  // 16 bytes

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var gradient: texture_2d<f32>;  // colour texture, filterable
@group(0) @binding(2) var gradient_sampler: sampler;  // linear, clamp-to-edge

// Per-pixel builtins, set first thing in the fragment entry point so functions can read them.
var<private> wg_screen_uv: vec2f;

// screen-oriented uv (origin bottom-left) to WebGPU texture coordinates (row 0 at the top).
fn wg_texture_uv(uv: vec2f) -> vec2f {
    return vec2f(uv.x, 1.0 - uv.y);
}

// A full-screen triangle, so the module renders on its own.
@vertex
fn wg_vertex(@builtin(vertex_index) index: u32) -> @builtin(position) vec4f {
    let corner = vec2f(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4f(corner * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn wg_fragment(@builtin(position) wg_position: vec4f) -> @location(0) vec4f {
    wg_screen_uv = vec2f(wg_position.x / u.wg_resolution.x, 1.0 - wg_position.y / u.wg_resolution.y);
    let tmp: vec2f = vec2f(textureDimensions(gradient));
    let gradient_texel: vec4f = textureSample(gradient, gradient_sampler, wg_texture_uv((floor(wg_screen_uv * tmp) + 0.5) / tmp));
    return vec4f(wg_screen_uv.x, wg_screen_uv.y, gradient_texel.x, gradient_texel.y);
}
