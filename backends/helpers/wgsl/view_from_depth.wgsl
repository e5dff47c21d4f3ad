// WebGPU clip space: NDC z = depth (the depth range convention lives here).
fn wg_view_from_depth(uv: vec2f, depth: f32, inverse_projection: mat4x4f) -> vec3f {
    let clip = vec4f(uv * 2.0 - 1.0, depth, 1.0);
    let view = inverse_projection * clip;
    return view.xyz / view.w;
}
