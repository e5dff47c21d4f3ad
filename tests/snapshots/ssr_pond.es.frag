#version 300 es
// watergraph 0.1.0: graph 'ssr_pond' from examples/ssr_pond.py:18
// target: glsl-es. Generated code: edit the Python graph, not this file.
// Screen-space-reflection water over the standard scene.
precision highp float;
precision highp int;
precision highp sampler2D;

uniform float wg_camera_near;
uniform mat4 wg_inverse_projection;
uniform mat4 wg_inverse_view;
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

out vec4 wg_frag_color;

// Per-pixel builtins, set first thing in main() so functions can read them.
vec2 wg_screen_uv;
vec3 wg_view_normal;
vec3 wg_view_position;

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

// view_to_world_point (defined at watergraph/nodes/projection.py:42): A view-space point in world space.
vec3 view_to_world_point(vec3 view_point) {
    return (wg_inverse_view * vec4(view_point, 1.0)).xyz;
}

// wave_normal (defined at watergraph/nodes/waves.py:58): World-space unit normal of the analytic surface: normalize(-dh/dx, 1, -dh/dz).
vec3 wave_normal(vec2 xz, float time_, float amplitude_scale) {
    vec2 tmp = vec2(0.9393727, 0.3428978) * (amplitude_scale * 0.02 * 2.026834 * cos(mod(2.026834 * dot(vec2(0.9393727, 0.3428978), xz) - 4.459063 * time_, 6.2831855))) + vec2(0.62161, -0.7833269) * (amplitude_scale * 0.012 * 3.6959913 * cos(mod(3.6959913 * dot(vec2(0.62161, -0.7833269), xz) - 6.021435 * time_ + 1.3, 6.2831855))) + vec2(-0.5048461, 0.86320937) * (amplitude_scale * 0.008 * 6.756113 * cos(mod(6.756113 * dot(vec2(-0.5048461, 0.86320937), xz) - 8.141098 * time_ + 2.6, 6.2831855)));
    vec2 tmp_2 = tmp + vec2(-0.8568888, -0.5155014) * (amplitude_scale * 0.005 * 11.023132 * cos(mod(11.023132 * dot(vec2(-0.8568888, -0.5155014), xz) - 10.3988905 * time_ + 4.1, 6.2831855)));
    return normalize(vec3(-tmp_2.x, 1.0, -tmp_2.y));
}

// project_to_uv (defined at watergraph/nodes/projection.py:9): Screen uv in [0, 1] at which the camera sees ``view_point`` (x and y only: no depth convention).
vec2 project_to_uv(vec3 view_point) {
    vec4 tmp = wg_projection * vec4(view_point, 1.0);
    return tmp.xy / tmp.w * 0.5 + 0.5;
}

// backdrop_position (defined at watergraph/nodes/extinction.py:30): View-space position of the opaque scene seen at ``uv``.
vec3 backdrop_position(vec2 uv) {
    float scene_depth_texel = wg_depth_at(scene_depth, uv);
    return wg_view_from_depth(uv, scene_depth_texel, wg_inverse_projection);
}

// transmittance (defined at watergraph/nodes/extinction.py:50): Beer-Lambert: the fraction of each channel left after ``path_length`` metres.
vec3 transmittance(float path_length, vec3 sigma) {
    return exp(-sigma * path_length);
}

// refraction (defined at watergraph/nodes/extinction.py:64): The scene seen through the water surface at ``view_point``, extinguished and fogged.
vec3 refraction(vec3 view_point, vec3 world_normal, float offset_strength, vec3 sigma, vec3 fog_color_2) {
    vec2 project_to_uv_out = project_to_uv(view_point);
    vec2 tmp = project_to_uv_out + world_normal.xz * offset_strength;
    vec2 choice = backdrop_position(tmp).z < view_point.z ? tmp : project_to_uv_out;
    float scene_depth_texel = wg_depth_at(scene_depth, choice);
    vec4 scene_color_texel = texture(scene_color, choice);
    vec3 tmp_2 = scene_color_texel.xyz;
    vec3 transmittance_out = transmittance(distance(wg_view_from_depth(choice, scene_depth_texel, wg_inverse_projection), view_point), sigma);
    return scene_depth_texel >= 1.0 ? tmp_2 : tmp_2 * transmittance_out + fog_color_2 * (1.0 - transmittance_out);
}

// world_to_view_direction (defined at watergraph/nodes/projection.py:26): A world-space direction in view space (the view matrix without translation).
vec3 world_to_view_direction(vec3 direction) {
    return normalize((wg_view * vec4(direction, 0.0)).xyz);
}

// project_to_pixel (defined at watergraph/nodes/ssr.py:43): (pixel x, pixel y, 1/w) of a view-space point; pixels from the bottom-left corner.
vec3 project_to_pixel(vec3 view_point) {
    vec4 tmp = wg_projection * vec4(view_point, 1.0);
    float tmp_2 = 1.0 / tmp.w;
    return vec3((tmp.xy * tmp_2 * 0.5 + 0.5) * wg_resolution, tmp_2);
}

// ray_depth_at (defined at watergraph/nodes/ssr.py:63): View z of the ray at ``fraction`` of its screen-space length: z/w and 1/w are linear, z is not.
float ray_depth_at(float fraction, float start_z_over_w, float end_z_over_w, float start_inverse_w, float end_inverse_w) {
    return mix(start_z_over_w, end_z_over_w, fraction) / mix(start_inverse_w, end_inverse_w, fraction);
}

// screen_reflection (defined at watergraph/nodes/ssr.py:83): Reflected colour (rgb) and confidence (a, in [0, 1]) for the surface point ``view_point``.
vec4 screen_reflection(vec3 view_point, vec3 view_normal, vec3 surface_normal, float max_distance, float quality, float thickness, float edge_fade) {
    vec3 start_pixel = project_to_pixel(view_point);
    vec2 start_pixel_xy = start_pixel.xy;
    vec3 ray_direction = normalize(reflect(normalize(view_point), view_normal));
    float ray_direction_z = ray_direction.z;
    float view_point_z = view_point.z;
    float ray_length = ray_direction_z > 0.0 ? min(max_distance, (-wg_camera_near * 1.01 - view_point_z) / ray_direction_z) : max_distance;
    vec3 tmp = view_point + ray_direction * ray_length;
    vec3 end_pixel = project_to_pixel(tmp);
    vec2 tmp_2 = end_pixel.xy - start_pixel_xy;
    float pixel_length = max(max(abs(tmp_2.x), abs(tmp_2.y)), 1.0);
    float step_fraction = max(pixel_length / (64.0 * clamp(quality, 0.05, 1.0)), 1.0) / pixel_length;
    float start_pixel_z = start_pixel.z;
    float tmp_3 = view_point_z * start_pixel_z;
    float end_pixel_z = end_pixel.z;
    float tmp_4 = tmp.z * end_pixel_z;
    // loop 'coarse_march' at watergraph/nodes/ssr.py:159: at most 64 iterations
    float last_miss = 0.0;
    float crossing = 0.0;
    vec3 miss_point = view_point;
    vec3 cross_point = view_point;
    bool crossed = false;
    for (int i = 0; i < 64; ++i) {
        float crossing_next = min(float(i + 1) * step_fraction, 1.0);
        vec2 tmp_5 = (start_pixel_xy + tmp_2 * crossing_next) / wg_resolution;
        float tmp_6 = tmp_5.x;
        float tmp_7 = tmp_5.y;
        bool tmp_8 = tmp_6 >= 0.0 && tmp_6 <= 1.0 && tmp_7 >= 0.0 && tmp_7 <= 1.0;
        vec3 cross_point_next = backdrop_position(tmp_5);
        bool crossed_next = tmp_8 && ray_depth_at(crossing_next, tmp_3, tmp_4, start_pixel_z, end_pixel_z) <= cross_point_next.z;
        float last_miss_next = crossed_next ? last_miss : crossing_next;
        vec3 miss_point_next = crossed_next ? miss_point : cross_point_next;
        bool stop = crossed_next || !tmp_8 || crossing_next >= 1.0;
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
    float miss = last_miss;
    float hit = crossing;
    vec3 miss_point_2 = miss_point;
    vec3 hit_point = cross_point;
    for (int i_2 = 0; i_2 < 6; ++i_2) {
        float tmp_9 = (miss + hit) * 0.5;
        vec3 backdrop_position_out = backdrop_position((start_pixel_xy + tmp_2 * tmp_9) / wg_resolution);
        bool tmp_10 = ray_depth_at(tmp_9, tmp_3, tmp_4, start_pixel_z, end_pixel_z) <= backdrop_position_out.z;
        float miss_next = tmp_10 ? miss : tmp_9;
        float hit_next = tmp_10 ? tmp_9 : hit;
        vec3 miss_point_next_2 = tmp_10 ? miss_point_2 : backdrop_position_out;
        vec3 hit_point_next = tmp_10 ? backdrop_position_out : hit_point;
        miss = miss_next;
        hit = hit_next;
        miss_point_2 = miss_point_next_2;
        hit_point = hit_point_next;
    }
    vec2 tmp_11 = (start_pixel_xy + tmp_2 * hit) / wg_resolution;
    vec4 scene_color_texel = texture(scene_color, tmp_11);
    vec3 tmp_12 = hit_point - view_point;
    float distance_to_ray = length(cross(tmp_12, ray_direction));
    float tmp_13 = 2.0 * abs(hit_point.z) / ((wg_projection * vec4(0.0, 1.0, 0.0, 0.0)).y * wg_resolution.y);
    vec3 tmp_14 = cross(cross(ray_direction, view_point), hit_point - miss_point_2);
    float tmp_15 = tmp_11.x;
    float tmp_16 = tmp_11.y;
    float confidence = crossed && distance_to_ray <= thickness * tmp_13 && dot(dot(tmp_14, -hit_point) < 0.0 ? -tmp_14 : tmp_14, ray_direction) <= 0.0 && dot(tmp_12, surface_normal) > 0.5 * tmp_13 ? smoothstep(0.0, edge_fade, min(min(tmp_15, 1.0 - tmp_15), min(tmp_16, 1.0 - tmp_16))) * (1.0 - smoothstep(0.7 * max_distance, max_distance, distance(hit_point, view_point))) : 0.0;
    return vec4(scene_color_texel.xyz, confidence);
}

// f0_from_ior (defined at watergraph/nodes/fresnel.py:15): Normal-incidence reflectance ((n - 1) / (n + 1))^2 for light arriving from air.
float f0_from_ior(float ior_2) {
    float tmp = (ior_2 - 1.0) / (ior_2 + 1.0);
    return tmp * tmp;
}

// fresnel_schlick (defined at watergraph/nodes/fresnel.py:29): Schlick: F0 + (1 - F0)(1 - cos theta)^5; exact at 0 and 90 degrees, and for water at most
float fresnel_schlick(float cos_theta, float f0) {
    return f0 + (1.0 - f0) * pow(1.0 - clamp(cos_theta, 0.0, 1.0), 5.0);
}

void main() {
    wg_screen_uv = gl_FragCoord.xy / wg_resolution;
    wg_view_normal = texelFetch(wg_view_normal_map, ivec2(gl_FragCoord.xy), 0).xyz;
    wg_view_position = texelFetch(wg_view_position_map, ivec2(gl_FragCoord.xy), 0).xyz;
    vec3 world_point = view_to_world_point(wg_view_position);
    vec3 world_normal = wave_normal(world_point.xz, wg_time, wave_amplitude);
    vec3 refracted = refraction(wg_view_position, world_normal, refraction_offset, extinction, fog_color);
    vec3 normal = world_to_view_direction(world_normal);
    vec4 ssr = screen_reflection(wg_view_position, normal, normalize(wg_view_normal), ssr_max_distance, ssr_quality, ssr_thickness, 0.05);
    vec3 reflected = mix(sky_color, ssr.xyz, ssr.w);
    float fresnel = fresnel_schlick(dot(-normalize(wg_view_position), normal), f0_from_ior(ior));
    vec4 scene_color_texel = texture(scene_color, wg_screen_uv);
    wg_frag_color = vec4(length(wg_view_normal) > 0.5 ? mix(refracted, reflected, fresnel) : scene_color_texel.xyz, 1.0);
}
