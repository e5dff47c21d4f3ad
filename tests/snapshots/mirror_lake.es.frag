#version 300 es
// watergraph 0.1.0: graph 'mirror_lake' from examples/mirror_lake.py:17
// target: glsl-es. Generated code: edit the Python graph, not this file.
// Planar-mirror water over the standard scene.
precision highp float;
precision highp int;
precision highp sampler2D;

uniform mat4 wg_inverse_projection;
uniform mat4 wg_inverse_view;
uniform mat4 wg_projection;
uniform vec2 wg_resolution;
uniform float wg_time;
uniform mat4 wg_view;
uniform float distortion_strength;  // reflection uv offset per unit normal.xz; range 0..2
uniform vec3 extinction;  // absorption per channel, 1/m
uniform vec3 fog_color;  // in-scattered water colour
uniform float ior;  // index of refraction of the water; range 1..2
uniform float refraction_offset;  // refraction uv offset per normal.xz; range 0..0.2
uniform float wave_amplitude;  // scale of the analytic wave train; range 0..4
uniform sampler2D reflection;  // color texture: mirrored-camera render of the world above the water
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

// reflection_uv (defined at watergraph/nodes/reflector.py:19): Where to read the mirror image for the surface point ``view_point`` (view space, m).
vec2 reflection_uv(vec3 view_point, vec3 world_normal, float strength) {
    vec2 project_to_uv_out = project_to_uv(view_point);
    return vec2(1.0 - project_to_uv_out.x, project_to_uv_out.y) + world_normal.xz * (strength * (0.001 + 1.0 / length(view_point)));
}

// planar_reflection (defined at watergraph/nodes/reflector.py:40): The mirror image's colour at the distorted, mirrored screen position.
vec3 planar_reflection(vec3 view_point, vec3 world_normal, float strength) {
    vec4 reflection_texel = texture(reflection, reflection_uv(view_point, world_normal, strength));
    return reflection_texel.xyz;
}

// world_to_view_direction (defined at watergraph/nodes/projection.py:26): A world-space direction in view space (the view matrix without translation).
vec3 world_to_view_direction(vec3 direction) {
    return normalize((wg_view * vec4(direction, 0.0)).xyz);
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
    vec3 reflected = planar_reflection(wg_view_position, world_normal, distortion_strength);
    vec3 normal = world_to_view_direction(world_normal);
    float fresnel = fresnel_schlick(dot(-normalize(wg_view_position), normal), f0_from_ior(ior));
    vec4 scene_color_texel = texture(scene_color, wg_screen_uv);
    wg_frag_color = vec4(length(wg_view_normal) > 0.5 ? mix(refracted, reflected, fresnel) : scene_color_texel.xyz, 1.0);
}
