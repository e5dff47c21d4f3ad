// watergraph 0.1.0: graph 'mirror_lake' from watergraph/examples/mirror_lake.py:17
// target: wgsl. Generated code: edit the Python graph, not this file.
// Planar-mirror water over the standard scene.

struct Uniforms {
    wg_inverse_projection: mat4x4f,  // offset 0
    wg_projection: mat4x4f,  // offset 64
    wg_resolution: vec2f,  // offset 128
    wg_time: f32,  // offset 136
    wg_view: mat4x4f,  // offset 144
    distortion_strength: f32,  // offset 208; reflection uv offset per unit normal.xz; range 0..2
    extinction: vec3f,  // offset 224; absorption per channel, 1/m
    fog_color: vec3f,  // offset 240; in-scattered water colour
    ior: f32,  // offset 252; index of refraction of the water; range 1..2
    refraction_offset: f32,  // offset 256; refraction uv offset per normal.xz; range 0..0.2
    wave_amplitude: f32,  // offset 260; scale of the analytic wave train; range 0..4
}  // 272 bytes

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var reflection: texture_2d<f32>;  // colour texture, filterable
@group(0) @binding(2) var reflection_sampler: sampler;  // linear, clamp-to-edge
@group(0) @binding(3) var scene_color: texture_2d<f32>;  // colour texture, filterable
@group(0) @binding(4) var scene_color_sampler: sampler;  // linear, clamp-to-edge
@group(0) @binding(5) var scene_depth: texture_2d<f32>;  // depth as r32float, read with textureLoad
@group(0) @binding(6) var wg_view_position_map: texture_2d<f32>;  // G-buffer: view_position per pixel (rgba32float, xyz)
@group(0) @binding(7) var wg_view_normal_map: texture_2d<f32>;  // G-buffer: view_normal per pixel (rgba32float, xyz)
@group(0) @binding(8) var wg_world_position_map: texture_2d<f32>;  // G-buffer: world_position per pixel (rgba32float, xyz)

// Per-pixel builtins, set first thing in the fragment entry point so functions can read them.
var<private> wg_screen_uv: vec2f;
var<private> wg_view_normal: vec3f;
var<private> wg_view_position: vec3f;
var<private> wg_world_position: vec3f;

// Depth is read at the nearest texel, clamped to the edge (never filtered).
fn wg_depth_at(depth_map: texture_2d<f32>, uv: vec2f) -> f32 {
    let size = vec2i(textureDimensions(depth_map));
    let texel = clamp(vec2i(floor(uv * vec2f(size))), vec2i(0), size - 1);
    return textureLoad(depth_map, vec2i(texel.x, size.y - 1 - texel.y), 0).x;
}

// GLSL mod (floored): WGSL's % truncates toward zero, which differs on negatives.
fn wg_mod_f32(x: f32, y: f32) -> f32 {
    return x - y * floor(x / y);
}

// screen-oriented uv (origin bottom-left) to WebGPU texture coordinates (row 0 at the top).
fn wg_texture_uv(uv: vec2f) -> vec2f {
    return vec2f(uv.x, 1.0 - uv.y);
}

// WebGPU clip space: NDC z = depth (the depth range convention lives here).
fn wg_view_from_depth(uv: vec2f, depth: f32, inverse_projection: mat4x4f) -> vec3f {
    let clip = vec4f(uv * 2.0 - 1.0, depth, 1.0);
    let view = inverse_projection * clip;
    return view.xyz / view.w;
}

// A full-screen triangle, so the module renders on its own.
@vertex
fn wg_vertex(@builtin(vertex_index) index: u32) -> @builtin(position) vec4f {
    let corner = vec2f(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4f(corner * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn wg_fragment(@builtin(position) wg_position: vec4f) -> @location(0) vec4f {
    let wg_texel = vec2i(floor(wg_position.xy));
    wg_screen_uv = vec2f(wg_position.x / u.wg_resolution.x, 1.0 - wg_position.y / u.wg_resolution.y);
    wg_view_normal = textureLoad(wg_view_normal_map, wg_texel, 0).xyz;
    wg_view_position = textureLoad(wg_view_position_map, wg_texel, 0).xyz;
    wg_world_position = textureLoad(wg_world_position_map, wg_texel, 0).xyz;
    // inlined project_to_uv (defined at watergraph/nodes/projection.py:9)
    let tmp: vec4f = u.wg_projection * vec4f(wg_view_position, 1.0);
    let project_to_uv_out: vec2f = tmp.xy / tmp.w * 0.5 + 0.5;
    let world_position_xz: vec2f = wg_world_position.xz;
    // inlined wave_normal (defined at watergraph/nodes/waves.py:58)
    let tmp_2: vec2f = vec2f(0.9393727, 0.3428978) * (u.wave_amplitude * 0.02 * 2.026834 * cos(wg_mod_f32(2.026834 * dot(vec2f(0.9393727, 0.3428978), world_position_xz) - 4.459063 * u.wg_time, 6.2831855))) + vec2f(0.62161, -0.7833269) * (u.wave_amplitude * 0.012 * 3.6959913 * cos(wg_mod_f32(3.6959913 * dot(vec2f(0.62161, -0.7833269), world_position_xz) - 6.021435 * u.wg_time + 1.3, 6.2831855))) + vec2f(-0.5048461, 0.86320937) * (u.wave_amplitude * 0.008 * 6.756113 * cos(wg_mod_f32(6.756113 * dot(vec2f(-0.5048461, 0.86320937), world_position_xz) - 8.141098 * u.wg_time + 2.6, 6.2831855)));
    let tmp_3: vec2f = tmp_2 + vec2f(-0.8568888, -0.5155014) * (u.wave_amplitude * 0.005 * 11.023132 * cos(wg_mod_f32(11.023132 * dot(vec2f(-0.8568888, -0.5155014), world_position_xz) - 10.3988905 * u.wg_time + 4.1, 6.2831855)));
    let world_normal: vec3f = normalize(vec3f(-tmp_3.x, 1.0, -tmp_3.y));
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    let world_normal_xz: vec2f = world_normal.xz;
    let tmp_4: vec2f = project_to_uv_out + world_normal_xz * u.refraction_offset;
    // inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
    let scene_depth_texel: f32 = wg_depth_at(scene_depth, tmp_4);
    let backdrop_position_out: vec3f = wg_view_from_depth(tmp_4, scene_depth_texel, u.wg_inverse_projection);
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    let choice: vec2f = select(project_to_uv_out, tmp_4, (backdrop_position_out.z < wg_view_position.z));
    let scene_depth_texel_2: f32 = wg_depth_at(scene_depth, choice);
    let scene_color_texel: vec4f = textureSample(scene_color, scene_color_sampler, wg_texture_uv(choice));
    let tmp_5: vec3f = scene_color_texel.xyz;
    // inlined transmittance (defined at watergraph/nodes/extinction.py:50)
    let transmittance_out: vec3f = exp(-u.extinction * distance(wg_view_from_depth(choice, scene_depth_texel_2, u.wg_inverse_projection), wg_view_position));
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    let refracted: vec3f = select(tmp_5 * transmittance_out + u.fog_color * (1.0 - transmittance_out), tmp_5, scene_depth_texel_2 >= 1.0);
    // inlined reflection_uv (defined at watergraph/nodes/reflector.py:26)
    let reflection_uv_out: vec2f = vec2f(1.0 - project_to_uv_out.x, project_to_uv_out.y) + world_normal_xz * (u.distortion_strength * (0.001 + 1.0 / length(wg_view_position)));
    // inlined planar_reflection (defined at watergraph/nodes/reflector.py:43)
    let reflection_texel: vec4f = textureSample(reflection, reflection_sampler, wg_texture_uv(reflection_uv_out));
    let reflected: vec3f = reflection_texel.xyz;
    // inlined f0_from_ior (defined at watergraph/nodes/fresnel.py:15)
    let tmp_6: f32 = (u.ior - 1.0) / (u.ior + 1.0);
    let f0_from_ior_out: f32 = tmp_6 * tmp_6;
    // inlined world_to_view_direction (defined at watergraph/nodes/projection.py:26)
    let normal_: vec3f = normalize((u.wg_view * vec4f(world_normal, 0.0)).xyz);
    // inlined fresnel_schlick (defined at watergraph/nodes/fresnel.py:29)
    let fresnel: f32 = f0_from_ior_out + (1.0 - f0_from_ior_out) * pow(1.0 - saturate(dot(-normalize(wg_view_position), normal_)), 5.0);
    let scene_color_texel_2: vec4f = textureSample(scene_color, scene_color_sampler, wg_texture_uv(wg_screen_uv));
    return vec4f(select(scene_color_texel_2.xyz, mix(refracted, reflected, fresnel), length(wg_view_normal) > 0.5), 1.0);
}
