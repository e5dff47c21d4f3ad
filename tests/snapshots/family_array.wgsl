// watergraph 0.1.0: graph 'family_array' from tests/op_graphs.py:135
// target: wgsl. Generated code: edit the Python graph, not this file.
// Uniform arrays: a weighted sum over a loop index that runs past the end (clamped), a per-pixel

struct Uniforms {
    wg_resolution: vec2f,  // offset 0
    points: array<vec4f, 5>,  // offset 16; five RGBA points
    shifts: array<vec4f, 2>,  // offset 96
    tints: array<vec4f, 2>,  // offset 128
    weights: array<vec4f, 3>,  // offset 160; blend weights
}  // 208 bytes

@group(0) @binding(0) var<uniform> u: Uniforms;

// Per-pixel builtins, set first thing in the fragment entry point so functions can read them.
var<private> wg_screen_uv: vec2f;

// A full-screen triangle, so the module renders on its own.
@vertex
fn wg_vertex(@builtin(vertex_index) index: u32) -> @builtin(position) vec4f {
    let corner = vec2f(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4f(corner * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn wg_fragment(@builtin(position) wg_position: vec4f) -> @location(0) vec4f {
    wg_screen_uv = vec2f(wg_position.x / u.wg_resolution.x, 1.0 - wg_position.y / u.wg_resolution.y);
    // loop 'weighted' at tests/op_graphs.py:148: at most 7 iterations
    var acc: vec4f = vec4f(0.0);
    for (var i: i32 = 0; i < 7; i++) {
        let acc_next: vec4f = acc + u.points[clamp(i, 0, 4)] * u.weights[clamp(i, 0, 2)].x;
        acc = acc_next;
    }
    let screen_uv_y: f32 = wg_screen_uv.y;
    return u.points[clamp(i32(wg_screen_uv.x * 7.0) - 1, 0, 4)] * 0.5 + acc * 0.2 + vec4f(u.tints[1].xyz + u.tints[0].xyz * screen_uv_y, 0.0) + vec4f(u.shifts[0].xy * screen_uv_y + u.shifts[1].xy, 0.0, 0.0);
}
