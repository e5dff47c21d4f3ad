// watergraph 0.1.0: graph 'ssr_pond' from watergraph/examples/ssr_pond.py:20
// target: wgsl. Generated code: edit the Python graph, not this file.
// Screen-space-reflection water over the standard scene.

struct Uniforms {
    wg_camera_near: f32,  // offset 0
    wg_inverse_projection: mat4x4f,  // offset 16
    wg_projection: mat4x4f,  // offset 80
    wg_resolution: vec2f,  // offset 144
    wg_time: f32,  // offset 152
    wg_view: mat4x4f,  // offset 160
    extinction: vec3f,  // offset 224; absorption per channel, 1/m
    fog_color: vec3f,  // offset 240; in-scattered water colour
    ior: f32,  // offset 252; index of refraction of the water; range 1..2
    refraction_offset: f32,  // offset 256; refraction uv offset per normal.xz; range 0..0.2
    sky_color: vec3f,  // offset 272; fallback where SSR misses
    ssr_max_distance: f32,  // offset 284; longest reflected ray, m; range 1..100
    ssr_quality: f32,  // offset 288; SSR stride control inside the 64-step cap; range 0.1..1
    ssr_thickness: f32,  // offset 292; hit tolerance, pixels; range 0.5..16
    wave_amplitude: f32,  // offset 296; scale of the analytic wave train; range 0..4
}  // 304 bytes

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var scene_color: texture_2d<f32>;  // colour texture, filterable
@group(0) @binding(2) var scene_color_sampler: sampler;  // linear, clamp-to-edge
@group(0) @binding(3) var scene_depth: texture_2d<f32>;  // depth as r32float, read with textureLoad
@group(0) @binding(4) var wg_view_position_map: texture_2d<f32>;  // G-buffer: view_position per pixel (rgba32float, xyz)
@group(0) @binding(5) var wg_view_normal_map: texture_2d<f32>;  // G-buffer: view_normal per pixel (rgba32float, xyz)
@group(0) @binding(6) var wg_world_position_map: texture_2d<f32>;  // G-buffer: world_position per pixel (rgba32float, xyz)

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
    let tmp_2: vec2f = tmp.xy;
    let tmp_3: f32 = tmp.w;
    let project_to_uv_out: vec2f = tmp_2 / tmp_3 * 0.5 + 0.5;
    let world_position_xz: vec2f = wg_world_position.xz;
    // inlined wave_normal (defined at watergraph/nodes/waves.py:58)
    let tmp_4: vec2f = vec2f(0.9393727, 0.3428978) * (u.wave_amplitude * 0.02 * 2.026834 * cos(wg_mod_f32(2.026834 * dot(vec2f(0.9393727, 0.3428978), world_position_xz) - 4.459063 * u.wg_time, 6.2831855))) + vec2f(0.62161, -0.7833269) * (u.wave_amplitude * 0.012 * 3.6959913 * cos(wg_mod_f32(3.6959913 * dot(vec2f(0.62161, -0.7833269), world_position_xz) - 6.021435 * u.wg_time + 1.3, 6.2831855))) + vec2f(-0.5048461, 0.86320937) * (u.wave_amplitude * 0.008 * 6.756113 * cos(wg_mod_f32(6.756113 * dot(vec2f(-0.5048461, 0.86320937), world_position_xz) - 8.141098 * u.wg_time + 2.6, 6.2831855)));
    let tmp_5: vec2f = tmp_4 + vec2f(-0.8568888, -0.5155014) * (u.wave_amplitude * 0.005 * 11.023132 * cos(wg_mod_f32(11.023132 * dot(vec2f(-0.8568888, -0.5155014), world_position_xz) - 10.3988905 * u.wg_time + 4.1, 6.2831855)));
    let world_normal: vec3f = normalize(vec3f(-tmp_5.x, 1.0, -tmp_5.y));
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    let tmp_6: vec2f = project_to_uv_out + world_normal.xz * u.refraction_offset;
    // inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
    let scene_depth_texel: f32 = wg_depth_at(scene_depth, tmp_6);
    let backdrop_position_out: vec3f = wg_view_from_depth(tmp_6, scene_depth_texel, u.wg_inverse_projection);
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    let view_position_z: f32 = wg_view_position.z;
    let choice: vec2f = select(project_to_uv_out, tmp_6, (backdrop_position_out.z < view_position_z));
    let scene_depth_texel_2: f32 = wg_depth_at(scene_depth, choice);
    let scene_color_texel: vec4f = textureSample(scene_color, scene_color_sampler, wg_texture_uv(choice));
    let tmp_7: vec3f = scene_color_texel.xyz;
    // inlined transmittance (defined at watergraph/nodes/extinction.py:50)
    let transmittance_out: vec3f = exp(-u.extinction * distance(wg_view_from_depth(choice, scene_depth_texel_2, u.wg_inverse_projection), wg_view_position));
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    let refracted: vec3f = select(tmp_7 * transmittance_out + u.fog_color * (1.0 - transmittance_out), tmp_7, scene_depth_texel_2 >= 1.0);
    // inlined project_to_pixel (defined at watergraph/nodes/ssr.py:57)
    let tmp_8: f32 = 1.0 / tmp_3;
    let start_pixel: vec3f = vec3f((tmp_2 * tmp_8 * 0.5 + 0.5) * u.wg_resolution, tmp_8);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    let start_pixel_xy: vec2f = start_pixel.xy;
    let dir: vec3f = normalize(wg_view_position);
    // inlined world_to_view_direction (defined at watergraph/nodes/projection.py:26)
    let normal_: vec3f = normalize((u.wg_view * vec4f(world_normal, 0.0)).xyz);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    let ray_direction: vec3f = normalize(reflect(dir, normal_));
    let ray_direction_z: f32 = ray_direction.z;
    let ray_length: f32 = select(u.ssr_max_distance, min(u.ssr_max_distance, (-u.wg_camera_near * 1.01 - view_position_z) / ray_direction_z), ray_direction_z > 0.0);
    let tmp_9: vec3f = wg_view_position + ray_direction * ray_length;
    // inlined project_to_pixel (defined at watergraph/nodes/ssr.py:57)
    let tmp_10: vec4f = u.wg_projection * vec4f(tmp_9, 1.0);
    let tmp_11: f32 = 1.0 / tmp_10.w;
    let end_pixel: vec3f = vec3f((tmp_10.xy * tmp_11 * 0.5 + 0.5) * u.wg_resolution, tmp_11);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    let tmp_12: vec2f = end_pixel.xy - start_pixel_xy;
    // inlined screen_exit_fraction (defined at watergraph/nodes/ssr.py:246)
    let tmp_13: f32 = tmp_12.x;
    let start_pixel_x: f32 = start_pixel.x;
    let tmp_14: f32 = tmp_12.y;
    let resolution_y: f32 = u.wg_resolution.y;
    let start_pixel_y: f32 = start_pixel.y;
    let screen_clip: f32 = min(min(select(start_pixel_x, u.wg_resolution.x - start_pixel_x, tmp_13 >= 0.0) / max(abs(tmp_13), 1.0e-6), select(start_pixel_y, resolution_y - start_pixel_y, tmp_14 >= 0.0) / max(abs(tmp_14), 1.0e-6)), 1.0);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    let pixel_delta: vec2f = tmp_12 * screen_clip;
    let pixel_length: f32 = max(max(abs(pixel_delta.x), abs(pixel_delta.y)), 1.0);
    let step_fraction: f32 = max(pixel_length / (64.0 * clamp(u.ssr_quality, 0.05, 1.0)), 1.0) / pixel_length;
    let start_pixel_z: f32 = start_pixel.z;
    let tmp_15: f32 = view_position_z * start_pixel_z;
    let end_pixel_z: f32 = end_pixel.z;
    let end_z_over_w: f32 = mix(tmp_15, tmp_9.z * end_pixel_z, screen_clip);
    let end_inverse_w: f32 = mix(start_pixel_z, end_pixel_z, screen_clip);
    let tmp_16: f32 = (u.wg_projection * vec4f(0.0, 1.0, 0.0, 0.0)).y * resolution_y;
    let dir_2: vec3f = normalize(wg_view_normal);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    // loop 'coarse_march' at watergraph/nodes/ssr.py:196: at most 64 iterations
    var last_miss: f32 = 0.0;
    var crossing: f32 = 0.0;
    var miss_point: vec3f = wg_view_position;
    var cross_point: vec3f = wg_view_position;
    var earlier_point: vec3f = wg_view_position;
    var crossed: bool = false;
    for (var i: i32 = 0; i < 64; i++) {
        let crossing_next: f32 = min(f32(i + 1) * step_fraction, 1.0);
        let tmp_17: vec2f = (start_pixel_xy + pixel_delta * crossing_next) / u.wg_resolution;
        let tmp_18: f32 = tmp_17.x;
        let tmp_19: f32 = tmp_17.y;
        let tmp_20: bool = tmp_18 >= 0.0 && tmp_18 <= 1.0 && tmp_19 >= 0.0 && tmp_19 <= 1.0;
        // inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
        let ray_z: f32 = mix(tmp_15, end_z_over_w, crossing_next) / mix(start_pixel_z, end_inverse_w, crossing_next);
        // inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
        let scene_depth_texel_3: f32 = wg_depth_at(scene_depth, tmp_17);
        let backdrop_position_out_2: vec3f = wg_view_from_depth(tmp_17, scene_depth_texel_3, u.wg_inverse_projection);
        // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
        let backdrop_position_out_z: f32 = backdrop_position_out_2.z;
        let tmp_21: f32 = crossing_next - step_fraction;
        // inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
        let swept_from_z: f32 = mix(tmp_15, end_z_over_w, tmp_21) / mix(start_pixel_z, end_inverse_w, tmp_21);
        // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
        let tmp_22: f32 = 2.0 * abs(backdrop_position_out_z) / tmp_16;
        let miss_point_z: f32 = miss_point.z;
        let extended_surface: vec3f = vec3f(miss_point.xy, 2.0 * miss_point_z - earlier_point.z);
        let extended_surface_z: f32 = extended_surface.z;
        let tmp_23: f32 = 2.0 * abs(extended_surface_z) / tmp_16;
        let crossed_next: bool = tmp_20 && ((ray_z <= backdrop_position_out_z && backdrop_position_out_z <= swept_from_z + u.ssr_thickness * tmp_22 && dot(backdrop_position_out_2 - wg_view_position, dir_2) > 0.5 * tmp_22) || (i >= 2 && swept_from_z > miss_point_z && (ray_z <= extended_surface_z && extended_surface_z <= swept_from_z + u.ssr_thickness * tmp_23 && dot(extended_surface - wg_view_position, dir_2) > 0.5 * tmp_23)));
        let last_miss_next: f32 = select(crossing_next, last_miss, crossed_next);
        let miss_point_next: vec3f = select(backdrop_position_out_2, miss_point, crossed_next);
        let earlier_point_next: vec3f = select(miss_point, earlier_point, crossed_next);
        let stop: bool = crossed_next || !tmp_20 || crossing_next >= 1.0;
        last_miss = last_miss_next;
        crossing = crossing_next;
        miss_point = miss_point_next;
        cross_point = backdrop_position_out_2;
        earlier_point = earlier_point_next;
        crossed = crossed_next;
        if (stop) {
            break;
        }
    }
    // inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
    let bracket_ray_z: f32 = mix(tmp_15, end_z_over_w, last_miss) / mix(start_pixel_z, end_inverse_w, last_miss);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    // loop 'bisection' at watergraph/nodes/ssr.py:215: at most 6 iterations
    var miss: f32 = last_miss;
    var hit: f32 = crossing;
    var miss_point_2: vec3f = miss_point;
    var hit_point: vec3f = cross_point;
    for (var i_2: i32 = 0; i_2 < 6; i_2++) {
        let tmp_24: f32 = (miss + hit) * 0.5;
        // inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
        let ray_depth_at_out: f32 = mix(tmp_15, end_z_over_w, tmp_24) / mix(start_pixel_z, end_inverse_w, tmp_24);
        // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
        let tmp_25: vec2f = (start_pixel_xy + pixel_delta * tmp_24) / u.wg_resolution;
        // inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
        let scene_depth_texel_4: f32 = wg_depth_at(scene_depth, tmp_25);
        let backdrop_position_out_3: vec3f = wg_view_from_depth(tmp_25, scene_depth_texel_4, u.wg_inverse_projection);
        // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
        let backdrop_position_out_z_2: f32 = backdrop_position_out_3.z;
        let tmp_26: f32 = 2.0 * abs(backdrop_position_out_z_2) / tmp_16;
        let tmp_27: bool = ray_depth_at_out <= backdrop_position_out_z_2 && backdrop_position_out_z_2 <= bracket_ray_z + u.ssr_thickness * tmp_26 && dot(backdrop_position_out_3 - wg_view_position, dir_2) > 0.5 * tmp_26;
        let miss_next: f32 = select(tmp_24, miss, tmp_27);
        let hit_next: f32 = select(hit, tmp_24, tmp_27);
        let miss_point_next_2: vec3f = select(backdrop_position_out_3, miss_point_2, tmp_27);
        let hit_point_next: vec3f = select(hit_point, backdrop_position_out_3, tmp_27);
        miss = miss_next;
        hit = hit_next;
        miss_point_2 = miss_point_next_2;
        hit_point = hit_point_next;
    }
    let tmp_28: vec2f = (start_pixel_xy + pixel_delta * hit) / u.wg_resolution;
    let scene_color_texel_2: vec4f = textureSampleLevel(scene_color, scene_color_sampler, wg_texture_uv(tmp_28), 0.0);
    let tmp_29: vec3f = hit_point - wg_view_position;
    let distance_to_ray: f32 = length(cross(tmp_29, ray_direction));
    let tmp_30: f32 = 2.0 * abs(hit_point.z) / tmp_16;
    let tmp_31: vec3f = cross(cross(ray_direction, wg_view_position), hit_point - miss_point_2);
    let tmp_32: f32 = tmp_28.x;
    let tmp_33: f32 = tmp_28.y;
    let confidence: f32 = select(0.0, smoothstep(0.0, 0.05, min(min(tmp_32, 1.0 - tmp_32), min(tmp_33, 1.0 - tmp_33))) * (1.0 - smoothstep(0.7 * u.ssr_max_distance, u.ssr_max_distance, distance(hit_point, wg_view_position))), crossed && max(distance_to_ray, length(cross(miss_point_2 - wg_view_position, ray_direction))) <= u.ssr_thickness * tmp_30 && dot(select(tmp_31, -tmp_31, dot(tmp_31, -hit_point) < 0.0), ray_direction) <= 0.0 && dot(tmp_29, dir_2) > 0.5 * tmp_30 && dot(ray_direction, dir_2) > 0.0);
    let ssr: vec4f = vec4f(scene_color_texel_2.xyz, confidence);
    let reflected: vec3f = mix(u.sky_color, ssr.xyz, ssr.w);
    // inlined f0_from_ior (defined at watergraph/nodes/fresnel.py:15)
    let tmp_34: f32 = (u.ior - 1.0) / (u.ior + 1.0);
    let f0_from_ior_out: f32 = tmp_34 * tmp_34;
    // inlined fresnel_schlick (defined at watergraph/nodes/fresnel.py:29)
    let fresnel: f32 = f0_from_ior_out + (1.0 - f0_from_ior_out) * pow(1.0 - saturate(dot(-dir, normal_)), 5.0);
    let scene_color_texel_3: vec4f = textureSampleLevel(scene_color, scene_color_sampler, wg_texture_uv(wg_screen_uv), 0.0);
    return vec4f(select(scene_color_texel_3.xyz, mix(refracted, reflected, fresnel), length(wg_view_normal) > 0.5), 1.0);
}
