#version 300 es
// watergraph 0.1.0: graph 'mirror_lake' from watergraph/examples/mirror_lake.py:17
// target: glsl-es. Generated code: edit the Python graph, not this file.
// Planar-mirror water over the standard scene.
precision highp float;
precision highp int;
precision highp sampler2D;

uniform mat4 wg_inverse_projection;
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
    vec2 project_to_uv_out = tmp.xy / tmp.w * 0.5 + 0.5;
    vec2 world_position_xz = wg_world_position.xz;
    // inlined wave_normal (defined at watergraph/nodes/waves.py:58)
    vec2 tmp_2 = vec2(0.9393727, 0.3428978) * (wave_amplitude * 0.02 * 2.026834 * cos(mod(2.026834 * dot(vec2(0.9393727, 0.3428978), world_position_xz) - 4.459063 * wg_time, 6.2831855))) + vec2(0.62161, -0.7833269) * (wave_amplitude * 0.012 * 3.6959913 * cos(mod(3.6959913 * dot(vec2(0.62161, -0.7833269), world_position_xz) - 6.021435 * wg_time + 1.3, 6.2831855))) + vec2(-0.5048461, 0.86320937) * (wave_amplitude * 0.008 * 6.756113 * cos(mod(6.756113 * dot(vec2(-0.5048461, 0.86320937), world_position_xz) - 8.141098 * wg_time + 2.6, 6.2831855)));
    vec2 tmp_3 = tmp_2 + vec2(-0.8568888, -0.5155014) * (wave_amplitude * 0.005 * 11.023132 * cos(mod(11.023132 * dot(vec2(-0.8568888, -0.5155014), world_position_xz) - 10.3988905 * wg_time + 4.1, 6.2831855)));
    vec3 world_normal = normalize(vec3(-tmp_3.x, 1.0, -tmp_3.y));
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    vec2 world_normal_xz = world_normal.xz;
    vec2 tmp_4 = project_to_uv_out + world_normal_xz * refraction_offset;
    // inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
    float scene_depth_texel = wg_depth_at(scene_depth, tmp_4);
    vec3 backdrop_position_out = wg_view_from_depth(tmp_4, scene_depth_texel, wg_inverse_projection);
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    vec2 choice = backdrop_position_out.z < wg_view_position.z ? tmp_4 : project_to_uv_out;
    float scene_depth_texel_2 = wg_depth_at(scene_depth, choice);
    vec4 scene_color_texel = texture(scene_color, choice);
    vec3 tmp_5 = scene_color_texel.xyz;
    // inlined transmittance (defined at watergraph/nodes/extinction.py:50)
    vec3 transmittance_out = exp(-extinction * distance(wg_view_from_depth(choice, scene_depth_texel_2, wg_inverse_projection), wg_view_position));
    // inlined refraction (defined at watergraph/nodes/extinction.py:64)
    vec3 refracted = scene_depth_texel_2 >= 1.0 ? tmp_5 : tmp_5 * transmittance_out + fog_color * (1.0 - transmittance_out);
    // inlined reflection_uv (defined at watergraph/nodes/reflector.py:26)
    vec2 reflection_uv_out = vec2(1.0 - project_to_uv_out.x, project_to_uv_out.y) + world_normal_xz * (distortion_strength * (0.001 + 1.0 / length(wg_view_position)));
    // inlined planar_reflection (defined at watergraph/nodes/reflector.py:43)
    vec4 reflection_texel = texture(reflection, reflection_uv_out);
    vec3 reflected = reflection_texel.xyz;
    // inlined f0_from_ior (defined at watergraph/nodes/fresnel.py:15)
    float tmp_6 = (ior - 1.0) / (ior + 1.0);
    float f0_from_ior_out = tmp_6 * tmp_6;
    // inlined world_to_view_direction (defined at watergraph/nodes/projection.py:26)
    vec3 normal_ = normalize((wg_view * vec4(world_normal, 0.0)).xyz);
    // inlined fresnel_schlick (defined at watergraph/nodes/fresnel.py:29)
    float fresnel = f0_from_ior_out + (1.0 - f0_from_ior_out) * pow(1.0 - clamp(dot(-normalize(wg_view_position), normal_), 0.0, 1.0), 5.0);
    vec4 scene_color_texel_2 = texture(scene_color, wg_screen_uv);
    wg_frag_color = vec4(length(wg_view_normal) > 0.5 ? mix(refracted, reflected, fresnel) : scene_color_texel_2.xyz, 1.0);
}
