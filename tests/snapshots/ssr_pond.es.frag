#version 300 es
// watergraph 0.1.0: graph 'ssr_pond' from watergraph/examples/ssr_pond.py:20
// target: glsl-es. Generated code: edit the Python graph, not this file.
// Screen-space-reflection water over the standard scene.
precision highp float;
precision highp int;
precision highp sampler2D;

uniform float wg_camera_near;
uniform mat4 wg_inverse_projection;
uniform mat4 wg_projection;
uniform vec2 wg_resolution;
uniform float wg_time;
uniform mat4 wg_view;
uniform vec3 extinction;  // absorption per channel, 1/m
uniform vec3 fog_color;  // in-scattered water colour
uniform float ior;  // index of refraction of the water; range 1..2
uniform float refraction_offset;  // refraction uv offset per normal.xz; range 0..0.2
uniform vec3 sky_color;  // fallback where SSR misses
uniform float ssr_max_distance;  // longest reflected ray, m; range 1..100
uniform float ssr_quality;  // SSR stride control inside the 64-step cap; range 0.1..1
uniform float ssr_thickness;  // hit tolerance, pixels; range 0.5..16
uniform float wave_amplitude;  // scale of the analytic wave train; range 0..4
uniform sampler2D scene_color;  // color texture: the scene rendered without water
uniform sampler2D scene_depth;  // depth texture: window depth of the scene without water, in [0, 1]
uniform sampler2D wg_view_position_map;  // G-buffer: view_position per pixel (RGBA32F, xyz)
uniform sampler2D wg_view_normal_map;  // G-buffer: view_normal per pixel (RGBA32F, xyz)
uniform sampler2D wg_world_position_map;  // G-buffer: world_position per pixel (RGBA32F, xyz)

out vec4 wg_frag_color;

// Per-pixel builtins, set first thing in main() so functions can read them.
vec2 wg_screen_uv;
vec3 wg_view_normal;
vec3 wg_view_position;
vec3 wg_world_position;

// Depth is read at the nearest texel, clamped to the edge (never filtered).
float wg_depth_at(sampler2D depth_map, vec2 uv) {
    ivec2 size = textureSize(depth_map, 0);
    ivec2 texel = clamp(ivec2(floor(uv * vec2(size))), ivec2(0), size - 1);
    return texelFetch(depth_map, texel, 0).x;
}

// OpenGL clip space: NDC z = depth * 2 - 1 (the depth range convention lives here).
vec3 wg_view_from_depth(vec2 uv, float depth, mat4 inverse_projection) {
    vec4 clip = vec4(uv * 2.0 - 1.0, depth * 2.0 - 1.0, 1.0);
    vec4 view = inverse_projection * clip;
    return view.xyz / view.w;
}

void main() {
    ivec2 wg_texel = ivec2(gl_FragCoord.xy);
    wg_screen_uv = gl_FragCoord.xy / wg_resolution;
    wg_view_normal = texelFetch(wg_view_normal_map, wg_texel, 0).xyz;
    wg_view_position = texelFetch(wg_view_position_map, wg_texel, 0).xyz;
    wg_world_position = texelFetch(wg_world_position_map, wg_texel, 0).xyz;
    // inlined project_to_uv (defined at watergraph/nodes/projection.py:9)
    vec4 tmp = wg_projection * vec4(wg_view_position, 1.0);
    vec2 tmp_2 = tmp.xy;
    float tmp_3 = tmp.w;
    vec2 project_to_uv_out = tmp_2 / tmp_3 * 0.5 + 0.5;
    vec2 world_position_xz = wg_world_position.xz;
    // inlined wave_normal (defined at watergraph/nodes/waves.py:58)
    vec2 tmp_4 = vec2(0.9393727, 0.3428978) * (wave_amplitude * 0.02 * 2.026834 * cos(mod(2.026834 * dot(vec2(0.9393727, 0.3428978), world_position_xz) - 4.459063 * wg_time, 6.2831855))) + vec2(0.62161, -0.7833269) * (wave_amplitude * 0.012 * 3.6959913 * cos(mod(3.6959913 * dot(vec2(0.62161, -0.7833269), world_position_xz) - 6.021435 * wg_time + 1.3, 6.2831855))) + vec2(-0.5048461, 0.86320937) * (wave_amplitude * 0.008 * 6.756113 * cos(mod(6.756113 * dot(vec2(-0.5048461, 0.86320937), world_position_xz) - 8.141098 * wg_time + 2.6, 6.2831855)));
    vec2 tmp_5 = tmp_4 + vec2(-0.8568888, -0.5155014) * (wave_amplitude * 0.005 * 11.023132 * cos(mod(11.023132 * dot(vec2(-0.8568888, -0.5155014), world_position_xz) - 10.3988905 * wg_time + 4.1, 6.2831855)));
    vec3 world_normal = normalize(vec3(-tmp_5.x, 1.0, -tmp_5.y));
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    vec2 tmp_6 = project_to_uv_out + world_normal.xz * refraction_offset;
    // inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
    float scene_depth_texel = wg_depth_at(scene_depth, tmp_6);
    vec3 backdrop_position_out = wg_view_from_depth(tmp_6, scene_depth_texel, wg_inverse_projection);
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    float view_position_z = wg_view_position.z;
    vec2 choice = backdrop_position_out.z < view_position_z ? tmp_6 : project_to_uv_out;
    float scene_depth_texel_2 = wg_depth_at(scene_depth, choice);
    vec4 scene_color_texel = texture(scene_color, choice);
    vec3 tmp_7 = scene_color_texel.xyz;
    // inlined transmittance (defined at watergraph/nodes/extinction.py:50)
    vec3 transmittance_out = exp(-extinction * distance(wg_view_from_depth(choice, scene_depth_texel_2, wg_inverse_projection), wg_view_position));
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    vec3 refracted = scene_depth_texel_2 >= 1.0 ? tmp_7 : tmp_7 * transmittance_out + fog_color * (1.0 - transmittance_out);
    // inlined project_to_pixel (defined at watergraph/nodes/ssr.py:57)
    float tmp_8 = 1.0 / tmp_3;
    vec3 start_pixel = vec3((tmp_2 * tmp_8 * 0.5 + 0.5) * wg_resolution, tmp_8);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    vec2 start_pixel_xy = start_pixel.xy;
    vec3 dir = normalize(wg_view_position);
    // inlined world_to_view_direction (defined at watergraph/nodes/projection.py:26)
    vec3 normal_ = normalize((wg_view * vec4(world_normal, 0.0)).xyz);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    vec3 ray_direction = normalize(reflect(dir, normal_));
    float ray_direction_z = ray_direction.z;
    float ray_length = ray_direction_z > 0.0 ? min(ssr_max_distance, (-wg_camera_near * 1.01 - view_position_z) / ray_direction_z) : ssr_max_distance;
    vec3 tmp_9 = wg_view_position + ray_direction * ray_length;
    // inlined project_to_pixel (defined at watergraph/nodes/ssr.py:57)
    vec4 tmp_10 = wg_projection * vec4(tmp_9, 1.0);
    float tmp_11 = 1.0 / tmp_10.w;
    vec3 end_pixel = vec3((tmp_10.xy * tmp_11 * 0.5 + 0.5) * wg_resolution, tmp_11);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    vec2 tmp_12 = end_pixel.xy - start_pixel_xy;
    // inlined screen_exit_fraction (defined at watergraph/nodes/ssr.py:246)
    float tmp_13 = tmp_12.x;
    float start_pixel_x = start_pixel.x;
    float tmp_14 = tmp_12.y;
    float resolution_y = wg_resolution.y;
    float start_pixel_y = start_pixel.y;
    float screen_clip = min(min((tmp_13 >= 0.0 ? wg_resolution.x - start_pixel_x : start_pixel_x) / max(abs(tmp_13), 1.0e-6), (tmp_14 >= 0.0 ? resolution_y - start_pixel_y : start_pixel_y) / max(abs(tmp_14), 1.0e-6)), 1.0);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    vec2 pixel_delta = tmp_12 * screen_clip;
    float pixel_length = max(max(abs(pixel_delta.x), abs(pixel_delta.y)), 1.0);
    float step_fraction = max(pixel_length / (64.0 * clamp(ssr_quality, 0.05, 1.0)), 1.0) / pixel_length;
    float start_pixel_z = start_pixel.z;
    float tmp_15 = view_position_z * start_pixel_z;
    float end_pixel_z = end_pixel.z;
    float end_z_over_w = mix(tmp_15, tmp_9.z * end_pixel_z, screen_clip);
    float end_inverse_w = mix(start_pixel_z, end_pixel_z, screen_clip);
    float tmp_16 = (wg_projection * vec4(0.0, 1.0, 0.0, 0.0)).y * resolution_y;
    vec3 dir_2 = normalize(wg_view_normal);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    // loop 'coarse_march' at watergraph/nodes/ssr.py:196: at most 64 iterations
    float last_miss = 0.0;
    float crossing = 0.0;
    vec3 miss_point = wg_view_position;
    vec3 cross_point = wg_view_position;
    vec3 earlier_point = wg_view_position;
    bool crossed = false;
    for (int i = 0; i < 64; ++i) {
        float crossing_next = min(float(i + 1) * step_fraction, 1.0);
        vec2 tmp_17 = (start_pixel_xy + pixel_delta * crossing_next) / wg_resolution;
        float tmp_18 = tmp_17.x;
        float tmp_19 = tmp_17.y;
        bool tmp_20 = tmp_18 >= 0.0 && tmp_18 <= 1.0 && tmp_19 >= 0.0 && tmp_19 <= 1.0;
        // inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
        float ray_z = mix(tmp_15, end_z_over_w, crossing_next) / mix(start_pixel_z, end_inverse_w, crossing_next);
        // inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
        float scene_depth_texel_3 = wg_depth_at(scene_depth, tmp_17);
        vec3 backdrop_position_out_2 = wg_view_from_depth(tmp_17, scene_depth_texel_3, wg_inverse_projection);
        // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
        float backdrop_position_out_z = backdrop_position_out_2.z;
        float tmp_21 = crossing_next - step_fraction;
        // inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
        float swept_from_z = mix(tmp_15, end_z_over_w, tmp_21) / mix(start_pixel_z, end_inverse_w, tmp_21);
        // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
        float tmp_22 = 2.0 * abs(backdrop_position_out_z) / tmp_16;
        float miss_point_z = miss_point.z;
        vec3 extended_surface = vec3(miss_point.xy, 2.0 * miss_point_z - earlier_point.z);
        float extended_surface_z = extended_surface.z;
        float tmp_23 = 2.0 * abs(extended_surface_z) / tmp_16;
        bool crossed_next = tmp_20 && (ray_z <= backdrop_position_out_z && backdrop_position_out_z <= swept_from_z + ssr_thickness * tmp_22 && dot(backdrop_position_out_2 - wg_view_position, dir_2) > 0.5 * tmp_22 || i >= 2 && swept_from_z > miss_point_z && (ray_z <= extended_surface_z && extended_surface_z <= swept_from_z + ssr_thickness * tmp_23 && dot(extended_surface - wg_view_position, dir_2) > 0.5 * tmp_23));
        float last_miss_next = crossed_next ? last_miss : crossing_next;
        vec3 miss_point_next = crossed_next ? miss_point : backdrop_position_out_2;
        vec3 earlier_point_next = crossed_next ? earlier_point : miss_point;
        bool stop = crossed_next || !tmp_20 || crossing_next >= 1.0;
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
    float bracket_ray_z = mix(tmp_15, end_z_over_w, last_miss) / mix(start_pixel_z, end_inverse_w, last_miss);
    // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
    // loop 'bisection' at watergraph/nodes/ssr.py:215: at most 6 iterations
    float miss = last_miss;
    float hit = crossing;
    vec3 miss_point_2 = miss_point;
    vec3 hit_point = cross_point;
    for (int i_2 = 0; i_2 < 6; ++i_2) {
        float tmp_24 = (miss + hit) * 0.5;
        // inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
        float ray_depth_at_out = mix(tmp_15, end_z_over_w, tmp_24) / mix(start_pixel_z, end_inverse_w, tmp_24);
        // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
        vec2 tmp_25 = (start_pixel_xy + pixel_delta * tmp_24) / wg_resolution;
        // inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
        float scene_depth_texel_4 = wg_depth_at(scene_depth, tmp_25);
        vec3 backdrop_position_out_3 = wg_view_from_depth(tmp_25, scene_depth_texel_4, wg_inverse_projection);
        // inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
        float backdrop_position_out_z_2 = backdrop_position_out_3.z;
        float tmp_26 = 2.0 * abs(backdrop_position_out_z_2) / tmp_16;
        bool tmp_27 = ray_depth_at_out <= backdrop_position_out_z_2 && backdrop_position_out_z_2 <= bracket_ray_z + ssr_thickness * tmp_26 && dot(backdrop_position_out_3 - wg_view_position, dir_2) > 0.5 * tmp_26;
        float miss_next = tmp_27 ? miss : tmp_24;
        float hit_next = tmp_27 ? tmp_24 : hit;
        vec3 miss_point_next_2 = tmp_27 ? miss_point_2 : backdrop_position_out_3;
        vec3 hit_point_next = tmp_27 ? backdrop_position_out_3 : hit_point;
        miss = miss_next;
        hit = hit_next;
        miss_point_2 = miss_point_next_2;
        hit_point = hit_point_next;
    }
    vec2 tmp_28 = (start_pixel_xy + pixel_delta * hit) / wg_resolution;
    vec4 scene_color_texel_2 = texture(scene_color, tmp_28);
    vec3 tmp_29 = hit_point - wg_view_position;
    float distance_to_ray = length(cross(tmp_29, ray_direction));
    float tmp_30 = 2.0 * abs(hit_point.z) / tmp_16;
    vec3 tmp_31 = cross(cross(ray_direction, wg_view_position), hit_point - miss_point_2);
    float tmp_32 = tmp_28.x;
    float tmp_33 = tmp_28.y;
    float confidence = crossed && max(distance_to_ray, length(cross(miss_point_2 - wg_view_position, ray_direction))) <= ssr_thickness * tmp_30 && dot(dot(tmp_31, -hit_point) < 0.0 ? -tmp_31 : tmp_31, ray_direction) <= 0.0 && dot(tmp_29, dir_2) > 0.5 * tmp_30 && dot(ray_direction, dir_2) > 0.0 ? smoothstep(0.0, 0.05, min(min(tmp_32, 1.0 - tmp_32), min(tmp_33, 1.0 - tmp_33))) * (1.0 - smoothstep(0.7 * ssr_max_distance, ssr_max_distance, distance(hit_point, wg_view_position))) : 0.0;
    vec4 ssr = vec4(scene_color_texel_2.xyz, confidence);
    vec3 reflected = mix(sky_color, ssr.xyz, ssr.w);
    // inlined f0_from_ior (defined at watergraph/nodes/fresnel.py:15)
    float tmp_34 = (ior - 1.0) / (ior + 1.0);
    float f0_from_ior_out = tmp_34 * tmp_34;
    // inlined fresnel_schlick (defined at watergraph/nodes/fresnel.py:29)
    float fresnel = f0_from_ior_out + (1.0 - f0_from_ior_out) * pow(1.0 - clamp(dot(-dir, normal_), 0.0, 1.0), 5.0);
    vec4 scene_color_texel_3 = texture(scene_color, wg_screen_uv);
    wg_frag_color = vec4(length(wg_view_normal) > 0.5 ? mix(refracted, reflected, fresnel) : scene_color_texel_3.xyz, 1.0);
}
