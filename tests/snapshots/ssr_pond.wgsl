// watergraph 0.1.0: graph 'ssr_pond' from examples/ssr_pond.py:18
// target: wgsl. Generated code: edit the Python graph, not this file.
// Screen-space-reflection water over the standard scene.

struct Uniforms {
    wg_camera_near: f32,  // offset 0
    wg_inverse_projection: mat4x4f,  // offset 16
    wg_inverse_view: mat4x4f,  // offset 80
    wg_projection: mat4x4f,  // offset 144
    wg_resolution: vec2f,  // offset 208
    wg_time: f32,  // offset 216
    wg_view: mat4x4f,  // offset 224
    extinction: vec3f,  // offset 288; absorption per channel, 1/m
    fog_color: vec3f,  // offset 304; in-scattered water colour
    ior: f32,  // offset 316; index of refraction of the water; range 1..2
    refraction_offset: f32,  // offset 320; refraction uv offset per normal.xz; range 0..0.2
    sky_color: vec3f,  // offset 336; fallback where SSR misses
    ssr_max_distance: f32,  // offset 348; longest reflected ray, m; range 1..100
    ssr_quality: f32,  // offset 352; SSR stride control inside the 64-step cap; range 0.1..1
    ssr_thickness: f32,  // offset 356; hit tolerance, pixels; range 0.5..16
    wave_amplitude: f32,  // offset 360; scale of the analytic wave train; range 0..4
}  // 368 bytes

@group(0) @binding(0) var<uniform> u: Uniforms;
@group(0) @binding(1) var scene_color: texture_2d<f32>;  // colour texture, filterable
@group(0) @binding(2) var scene_color_sampler: sampler;  // linear, clamp-to-edge
@group(0) @binding(3) var scene_depth: texture_2d<f32>;  // depth as r32float, read with textureLoad
@group(0) @binding(4) var wg_view_position_map: texture_2d<f32>;  // G-buffer: view_position per pixel (rgba32float, xyz)
@group(0) @binding(5) var wg_view_normal_map: texture_2d<f32>;  // G-buffer: view_normal per pixel (rgba32float, xyz)

// Per-pixel builtins, set first thing in the fragment entry point so functions can read them.
var<private> wg_screen_uv: vec2f;
var<private> wg_view_normal: vec3f;
var<private> wg_view_position: vec3f;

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

// view_to_world_point (defined at watergraph/nodes/projection.py:42): A view-space point in world space.
fn view_to_world_point(view_point: vec3f) -> vec3f {
    return (u.wg_inverse_view * vec4f(view_point, 1.0)).xyz;
}

// wave_normal (defined at watergraph/nodes/waves.py:58): World-space unit normal of the analytic surface: normalize(-dh/dx, 1, -dh/dz).
fn wave_normal(xz: vec2f, time_: f32, amplitude_scale: f32) -> vec3f {
    let tmp: vec2f = vec2f(0.9393727, 0.3428978) * (amplitude_scale * 0.02 * 2.026834 * cos(wg_mod_f32(2.026834 * dot(vec2f(0.9393727, 0.3428978), xz) - 4.459063 * time_, 6.2831855))) + vec2f(0.62161, -0.7833269) * (amplitude_scale * 0.012 * 3.6959913 * cos(wg_mod_f32(3.6959913 * dot(vec2f(0.62161, -0.7833269), xz) - 6.021435 * time_ + 1.3, 6.2831855))) + vec2f(-0.5048461, 0.86320937) * (amplitude_scale * 0.008 * 6.756113 * cos(wg_mod_f32(6.756113 * dot(vec2f(-0.5048461, 0.86320937), xz) - 8.141098 * time_ + 2.6, 6.2831855)));
    let tmp_2: vec2f = tmp + vec2f(-0.8568888, -0.5155014) * (amplitude_scale * 0.005 * 11.023132 * cos(wg_mod_f32(11.023132 * dot(vec2f(-0.8568888, -0.5155014), xz) - 10.3988905 * time_ + 4.1, 6.2831855)));
    return normalize(vec3f(-tmp_2.x, 1.0, -tmp_2.y));
}

// project_to_uv (defined at watergraph/nodes/projection.py:9): Screen uv in [0, 1] at which the camera sees ``view_point`` (x and y only: no depth convention).
fn project_to_uv(view_point: vec3f) -> vec2f {
    let tmp: vec4f = u.wg_projection * vec4f(view_point, 1.0);
    return tmp.xy / tmp.w * 0.5 + 0.5;
}

// backdrop_position (defined at watergraph/nodes/extinction.py:30): View-space position of the opaque scene seen at ``uv``.
fn backdrop_position(uv: vec2f) -> vec3f {
    let scene_depth_texel: f32 = wg_depth_at(scene_depth, uv);
    return wg_view_from_depth(uv, scene_depth_texel, u.wg_inverse_projection);
}

// transmittance (defined at watergraph/nodes/extinction.py:50): Beer-Lambert: the fraction of each channel left after ``path_length`` metres.
fn transmittance(path_length: f32, sigma: vec3f) -> vec3f {
    return exp(-sigma * path_length);
}

// refraction (defined at watergraph/nodes/extinction.py:64): The scene seen through the water surface at ``view_point``, extinguished and fogged.
fn refraction(view_point: vec3f, world_normal: vec3f, offset_strength: f32, sigma: vec3f, fog_color_2: vec3f) -> vec3f {
    let project_to_uv_out: vec2f = project_to_uv(view_point);
    let tmp: vec2f = project_to_uv_out + world_normal.xz * offset_strength;
    let choice: vec2f = select(project_to_uv_out, tmp, backdrop_position(tmp).z < view_point.z);
    let scene_depth_texel: f32 = wg_depth_at(scene_depth, choice);
    let scene_color_texel: vec4f = textureSampleLevel(scene_color, scene_color_sampler, wg_texture_uv(choice), 0.0);
    let tmp_2: vec3f = scene_color_texel.xyz;
    let transmittance_out: vec3f = transmittance(distance(wg_view_from_depth(choice, scene_depth_texel, u.wg_inverse_projection), view_point), sigma);
    return select(tmp_2 * transmittance_out + fog_color_2 * (1.0 - transmittance_out), tmp_2, scene_depth_texel >= 1.0);
}

// world_to_view_direction (defined at watergraph/nodes/projection.py:26): A world-space direction in view space (the view matrix without translation).
fn world_to_view_direction(direction: vec3f) -> vec3f {
    return normalize((u.wg_view * vec4f(direction, 0.0)).xyz);
}

// project_to_pixel (defined at watergraph/nodes/ssr.py:43): (pixel x, pixel y, 1/w) of a view-space point; pixels from the bottom-left corner.
fn project_to_pixel(view_point: vec3f) -> vec3f {
    let tmp: vec4f = u.wg_projection * vec4f(view_point, 1.0);
    let tmp_2: f32 = 1.0 / tmp.w;
    return vec3f((tmp.xy * tmp_2 * 0.5 + 0.5) * u.wg_resolution, tmp_2);
}

// ray_depth_at (defined at watergraph/nodes/ssr.py:63): View z of the ray at ``fraction`` of its screen-space length: z/w and 1/w are linear, z is not.
fn ray_depth_at(fraction: f32, start_z_over_w: f32, end_z_over_w: f32, start_inverse_w: f32, end_inverse_w: f32) -> f32 {
    return mix(start_z_over_w, end_z_over_w, fraction) / mix(start_inverse_w, end_inverse_w, fraction);
}

// screen_reflection (defined at watergraph/nodes/ssr.py:83): Reflected colour (rgb) and confidence (a, in [0, 1]) for the surface point ``view_point``.
fn screen_reflection(view_point: vec3f, view_normal: vec3f, surface_normal: vec3f, max_distance: f32, quality: f32, thickness: f32, edge_fade: f32) -> vec4f {
    let start_pixel: vec3f = project_to_pixel(view_point);
    let start_pixel_xy: vec2f = start_pixel.xy;
    let ray_direction: vec3f = normalize(reflect(normalize(view_point), view_normal));
    let ray_direction_z: f32 = ray_direction.z;
    let view_point_z: f32 = view_point.z;
    let ray_length: f32 = select(max_distance, min(max_distance, (-u.wg_camera_near * 1.01 - view_point_z) / ray_direction_z), ray_direction_z > 0.0);
    let tmp: vec3f = view_point + ray_direction * ray_length;
    let end_pixel: vec3f = project_to_pixel(tmp);
    let tmp_2: vec2f = end_pixel.xy - start_pixel_xy;
    let pixel_length: f32 = max(max(abs(tmp_2.x), abs(tmp_2.y)), 1.0);
    let step_fraction: f32 = max(pixel_length / (64.0 * clamp(quality, 0.05, 1.0)), 1.0) / pixel_length;
    let start_pixel_z: f32 = start_pixel.z;
    let tmp_3: f32 = view_point_z * start_pixel_z;
    let end_pixel_z: f32 = end_pixel.z;
    let tmp_4: f32 = tmp.z * end_pixel_z;
    // loop 'coarse_march' at watergraph/nodes/ssr.py:159: at most 64 iterations
    var last_miss: f32 = 0.0;
    var crossing: f32 = 0.0;
    var miss_point: vec3f = view_point;
    var cross_point: vec3f = view_point;
    var crossed: bool = false;
    for (var i: i32 = 0; i < 64; i++) {
        let crossing_next: f32 = min(f32(i + 1) * step_fraction, 1.0);
        let tmp_5: vec2f = (start_pixel_xy + tmp_2 * crossing_next) / u.wg_resolution;
        let tmp_6: f32 = tmp_5.x;
        let tmp_7: f32 = tmp_5.y;
        let tmp_8: bool = tmp_6 >= 0.0 && tmp_6 <= 1.0 && tmp_7 >= 0.0 && tmp_7 <= 1.0;
        let cross_point_next: vec3f = backdrop_position(tmp_5);
        let crossed_next: bool = tmp_8 && ray_depth_at(crossing_next, tmp_3, tmp_4, start_pixel_z, end_pixel_z) <= cross_point_next.z;
        let last_miss_next: f32 = select(crossing_next, last_miss, crossed_next);
        let miss_point_next: vec3f = select(cross_point_next, miss_point, crossed_next);
        let stop: bool = crossed_next || !tmp_8 || crossing_next >= 1.0;
        last_miss = last_miss_next;
        crossing = crossing_next;
        miss_point = miss_point_next;
        cross_point = cross_point_next;
        crossed = crossed_next;
        if (stop) {
            break;
        }
    }
    // loop 'bisection' at watergraph/nodes/ssr.py:176: at most 6 iterations
    var miss: f32 = last_miss;
    var hit: f32 = crossing;
    var miss_point_2: vec3f = miss_point;
    var hit_point: vec3f = cross_point;
    for (var i_2: i32 = 0; i_2 < 6; i_2++) {
        let tmp_9: f32 = (miss + hit) * 0.5;
        let backdrop_position_out: vec3f = backdrop_position((start_pixel_xy + tmp_2 * tmp_9) / u.wg_resolution);
        let tmp_10: bool = ray_depth_at(tmp_9, tmp_3, tmp_4, start_pixel_z, end_pixel_z) <= backdrop_position_out.z;
        let miss_next: f32 = select(tmp_9, miss, tmp_10);
        let hit_next: f32 = select(hit, tmp_9, tmp_10);
        let miss_point_next_2: vec3f = select(backdrop_position_out, miss_point_2, tmp_10);
        let hit_point_next: vec3f = select(hit_point, backdrop_position_out, tmp_10);
        miss = miss_next;
        hit = hit_next;
        miss_point_2 = miss_point_next_2;
        hit_point = hit_point_next;
    }
    let tmp_11: vec2f = (start_pixel_xy + tmp_2 * hit) / u.wg_resolution;
    let scene_color_texel: vec4f = textureSampleLevel(scene_color, scene_color_sampler, wg_texture_uv(tmp_11), 0.0);
    let tmp_12: vec3f = hit_point - view_point;
    let distance_to_ray: f32 = length(cross(tmp_12, ray_direction));
    let tmp_13: f32 = 2.0 * abs(hit_point.z) / ((u.wg_projection * vec4f(0.0, 1.0, 0.0, 0.0)).y * u.wg_resolution.y);
    let tmp_14: vec3f = cross(cross(ray_direction, view_point), hit_point - miss_point_2);
    let tmp_15: f32 = tmp_11.x;
    let tmp_16: f32 = tmp_11.y;
    let confidence: f32 = select(0.0, smoothstep(0.0, edge_fade, min(min(tmp_15, 1.0 - tmp_15), min(tmp_16, 1.0 - tmp_16))) * (1.0 - smoothstep(0.7 * max_distance, max_distance, distance(hit_point, view_point))), crossed && distance_to_ray <= thickness * tmp_13 && dot(select(tmp_14, -tmp_14, dot(tmp_14, -hit_point) < 0.0), ray_direction) <= 0.0 && dot(tmp_12, surface_normal) > 0.5 * tmp_13);
    return vec4f(scene_color_texel.xyz, confidence);
}

// f0_from_ior (defined at watergraph/nodes/fresnel.py:15): Normal-incidence reflectance ((n - 1) / (n + 1))^2 for light arriving from air.
fn f0_from_ior(ior_2: f32) -> f32 {
    let tmp: f32 = (ior_2 - 1.0) / (ior_2 + 1.0);
    return tmp * tmp;
}

// fresnel_schlick (defined at watergraph/nodes/fresnel.py:29): Schlick: F0 + (1 - F0)(1 - cos theta)^5; exact at 0 and 90 degrees, and for water at most
fn fresnel_schlick(cos_theta: f32, f0: f32) -> f32 {
    return f0 + (1.0 - f0) * pow(1.0 - saturate(cos_theta), 5.0);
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
    wg_view_normal = textureLoad(wg_view_normal_map, vec2i(floor(wg_position.xy)), 0).xyz;
    wg_view_position = textureLoad(wg_view_position_map, vec2i(floor(wg_position.xy)), 0).xyz;
    let world_point: vec3f = view_to_world_point(wg_view_position);
    let world_normal: vec3f = wave_normal(world_point.xz, u.wg_time, u.wave_amplitude);
    let refracted: vec3f = refraction(wg_view_position, world_normal, u.refraction_offset, u.extinction, u.fog_color);
    let normal: vec3f = world_to_view_direction(world_normal);
    let ssr: vec4f = screen_reflection(wg_view_position, normal, normalize(wg_view_normal), u.ssr_max_distance, u.ssr_quality, u.ssr_thickness, 0.05);
    let reflected: vec3f = mix(u.sky_color, ssr.xyz, ssr.w);
    let fresnel: f32 = fresnel_schlick(dot(-normalize(wg_view_position), normal), f0_from_ior(u.ior));
    let scene_color_texel: vec4f = textureSample(scene_color, scene_color_sampler, wg_texture_uv(wg_screen_uv));
    return vec4f(select(scene_color_texel.xyz, mix(refracted, reflected, fresnel), length(wg_view_normal) > 0.5), 1.0);
}
