// OpenGL clip space: NDC z = depth * 2 - 1 (the depth range convention lives here).
vec3 wg_view_from_depth(vec2 uv, float depth, mat4 inverse_projection) {
    vec4 clip = vec4(uv * 2.0 - 1.0, depth * 2.0 - 1.0, 1.0);
    vec4 view = inverse_projection * clip;
    return view.xyz / view.w;
}
