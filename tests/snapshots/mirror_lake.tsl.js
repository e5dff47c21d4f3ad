// watergraph 0.1.0: graph 'mirror_lake' from examples/mirror_lake.py:17
// target: three.js TSL, three 0.187.0 (r187). Generated code: edit the Python graph, not this file.
// Planar-mirror water over the standard scene.

import { REVISION, WebGPUCoordinateSystem } from 'three';
import { Const, Fn, add, cameraProjectionMatrix, cameraProjectionMatrixInverse, cameraViewMatrix, cameraWorldMatrix, clamp, cos, distance, div, dot, exp, float, floor, greaterThan, greaterThanEqual, ivec2, length, lessThan, mix, mul, negate, normalView, normalize, oneMinus, positionView, pow, saturate, screenUV, select, sub, textureSize, time as threeTime, uniform, vec2, vec3, vec4, viewportDepthTexture, viewportSharedTexture } from 'three/tsl';

/** The three.js release this module was generated for and tested against. */
export const THREE_VERSION = '0.187.0';
const wgRevisionCheck = { done: false };

// Depth is read at the nearest texel, clamped to the edge (never filtered). The texel is found from
// the bottom-left-origin uv and its row then flipped, exactly as the GLSL and WGSL output do.
const wgDepthAt = ( depthMap, uv ) => {
	const size = ivec2( textureSize( depthMap ) );
	const texel = clamp( ivec2( floor( mul( uv, vec2( size ) ) ) ), ivec2( 0 ), sub( size, 1 ) );
	return depthMap.load( ivec2( texel.x, sub( sub( size.y, 1 ), texel.y ) ) ).x;
};

// screen-oriented uv (origin bottom-left) to three.js texture coordinates (origin top-left).
const wgTextureUv = ( uv ) => vec2( uv.x, oneMinus( uv.y ) );

// The renderer's clip-space depth convention, read when three.js builds the shader:
// on WebGPU the NDC z is the depth itself, on WebGL it is depth * 2 - 1 (as in the GLSL and WGSL).
// Pure: a bundler drops it with the factory when the factory is unused.
const wgViewFromDepth = /*#__PURE__*/ Fn( ( [ uv, depth, inverseProjection ], builder ) => {
	const ndcZ = builder.renderer.coordinateSystem === WebGPUCoordinateSystem ? depth : sub( mul( depth, 2.0 ), 1.0 );
	const view = mul( inverseProjection, vec4( sub( mul( uv, 2.0 ), 1.0 ), ndcZ, 1.0 ) );
	return div( view.xyz, view.w );
} );

/**
 * Builds the 'mirror_lake' graph. Every input defaults to the matching three.js node; pass your
 * own nodes to override them. Returns the colour node and the uniforms (drive them with `.value`).
 */
export function createMirrorLake( {
	reflection = null,  // color texture node: mirrored-camera render of the world above the water
	sceneColor = viewportSharedTexture(),  // color texture node: the scene rendered without water
	sceneDepth = viewportDepthTexture(),  // depth texture node: window depth of the scene without water, in [0, 1]
	inverseProjection = cameraProjectionMatrixInverse,  // builtin inverse_projection
	inverseView = cameraWorldMatrix,  // builtin inverse_view
	projection = cameraProjectionMatrix,  // builtin projection
	screenUv = vec2( screenUV.x, oneMinus( screenUV.y ) ),  // builtin screen_uv
	time = threeTime,  // builtin time
	viewMatrix = cameraViewMatrix,  // builtin view
	viewNormal = normalView,  // builtin view_normal
	viewPosition = positionView,  // builtin view_position
} = {} ) {

	if ( ! wgRevisionCheck.done && REVISION !== '187' ) console.warn( 'createMirrorLake: generated for three r187 (0.187.0), running r' + REVISION );
	wgRevisionCheck.done = true;

	if ( reflection === null ) throw new Error( 'createMirrorLake: the texture node `reflection` is required' );

	const uniforms = {
		distortionStrength: uniform( float( 0.35 ) ).setName( 'wg_distortion_strength' ),  // reflection uv offset per unit normal.xz; range 0..2
		extinction: uniform( vec3( 0.34, 0.0565, 0.00922 ) ).setName( 'wg_extinction' ),  // absorption per channel, 1/m
		fogColor: uniform( vec3( 0.02, 0.09, 0.11 ) ).setName( 'wg_fog_color' ),  // in-scattered water colour
		ior: uniform( float( 1.333 ) ).setName( 'wg_ior' ),  // index of refraction of the water; range 1..2
		refractionOffset: uniform( float( 0.03 ) ).setName( 'wg_refraction_offset' ),  // refraction uv offset per normal.xz; range 0..0.2
		waveAmplitude: uniform( float( 1.0 ) ).setName( 'wg_wave_amplitude' ),  // scale of the analytic wave train; range 0..4
	};
	const distortion_strength = uniforms.distortionStrength;
	const extinction = uniforms.extinction;
	const fog_color = uniforms.fogColor;
	const ior = uniforms.ior;
	const refraction_offset = uniforms.refractionOffset;
	const wave_amplitude = uniforms.waveAmplitude;

	// view_to_world_point (defined at watergraph/nodes/projection.py:42): A view-space point in world space.
	const view_to_world_point = Fn( ( [ view_point ] ) => {
		return mul( inverseView, vec4( view_point, float( 1.0 ) ) ).xyz;
	}, { name: 'view_to_world_point', type: 'vec3', inputs: [ { name: 'view_point', type: 'vec3' } ] } );

	// wave_normal (defined at watergraph/nodes/waves.py:58): World-space unit normal of the analytic surface: normalize(-dh/dx, 1, -dh/dz).
	const wave_normal = Fn( ( [ xz, time_, amplitude_scale ] ) => {
		const tmp = Const( add( add( mul( vec2( 0.9393727, 0.3428978 ), mul( mul( mul( amplitude_scale, float( 0.02 ) ), float( 2.026834 ) ), cos( sub( sub( mul( float( 2.026834 ), dot( vec2( 0.9393727, 0.3428978 ), xz ) ), mul( float( 4.459063 ), time_ ) ), mul( float( 6.2831855 ), floor( div( sub( mul( float( 2.026834 ), dot( vec2( 0.9393727, 0.3428978 ), xz ) ), mul( float( 4.459063 ), time_ ) ), float( 6.2831855 ) ) ) ) ) ) ) ), mul( vec2( 0.62161, -0.7833269 ), mul( mul( mul( amplitude_scale, float( 0.012 ) ), float( 3.6959913 ) ), cos( sub( add( sub( mul( float( 3.6959913 ), dot( vec2( 0.62161, -0.7833269 ), xz ) ), mul( float( 6.021435 ), time_ ) ), float( 1.3 ) ), mul( float( 6.2831855 ), floor( div( add( sub( mul( float( 3.6959913 ), dot( vec2( 0.62161, -0.7833269 ), xz ) ), mul( float( 6.021435 ), time_ ) ), float( 1.3 ) ), float( 6.2831855 ) ) ) ) ) ) ) ) ), mul( vec2( -0.5048461, 0.86320937 ), mul( mul( mul( amplitude_scale, float( 0.008 ) ), float( 6.756113 ) ), cos( sub( add( sub( mul( float( 6.756113 ), dot( vec2( -0.5048461, 0.86320937 ), xz ) ), mul( float( 8.141098 ), time_ ) ), float( 2.6 ) ), mul( float( 6.2831855 ), floor( div( add( sub( mul( float( 6.756113 ), dot( vec2( -0.5048461, 0.86320937 ), xz ) ), mul( float( 8.141098 ), time_ ) ), float( 2.6 ) ), float( 6.2831855 ) ) ) ) ) ) ) ) ), 'tmp' );
		const tmp_2 = Const( add( tmp, mul( vec2( -0.8568888, -0.5155014 ), mul( mul( mul( amplitude_scale, float( 0.005 ) ), float( 11.023132 ) ), cos( sub( add( sub( mul( float( 11.023132 ), dot( vec2( -0.8568888, -0.5155014 ), xz ) ), mul( float( 10.3988905 ), time_ ) ), float( 4.1 ) ), mul( float( 6.2831855 ), floor( div( add( sub( mul( float( 11.023132 ), dot( vec2( -0.8568888, -0.5155014 ), xz ) ), mul( float( 10.3988905 ), time_ ) ), float( 4.1 ) ), float( 6.2831855 ) ) ) ) ) ) ) ) ), 'tmp_2' );
		return normalize( vec3( negate( tmp_2.x ), float( 1.0 ), negate( tmp_2.y ) ) );
	}, { name: 'wave_normal', type: 'vec3', inputs: [ { name: 'xz', type: 'vec2' }, { name: 'time_', type: 'float' }, { name: 'amplitude_scale', type: 'float' } ] } );

	// project_to_uv (defined at watergraph/nodes/projection.py:9): Screen uv in [0, 1] at which the camera sees ``view_point`` (x and y only: no depth convention).
	const project_to_uv = Fn( ( [ view_point ] ) => {
		const tmp = Const( mul( projection, vec4( view_point, float( 1.0 ) ) ), 'tmp' );
		return add( mul( div( tmp.xy, tmp.w ), float( 0.5 ) ), float( 0.5 ) );
	}, { name: 'project_to_uv', type: 'vec2', inputs: [ { name: 'view_point', type: 'vec3' } ] } );

	// backdrop_position (defined at watergraph/nodes/extinction.py:30): View-space position of the opaque scene seen at ``uv``.
	const backdrop_position = Fn( ( [ uv ] ) => {
		const scene_depth_texel = Const( wgDepthAt( sceneDepth, uv ), 'scene_depth_texel' );
		return wgViewFromDepth( uv, scene_depth_texel, inverseProjection );
	}, { name: 'backdrop_position', type: 'vec3', inputs: [ { name: 'uv', type: 'vec2' } ] } );

	// transmittance (defined at watergraph/nodes/extinction.py:50): Beer-Lambert: the fraction of each channel left after ``path_length`` metres.
	const transmittance = Fn( ( [ path_length, sigma ] ) => {
		return exp( mul( negate( sigma ), path_length ) );
	}, { name: 'transmittance', type: 'vec3', inputs: [ { name: 'path_length', type: 'float' }, { name: 'sigma', type: 'vec3' } ] } );

	// refraction (defined at watergraph/nodes/extinction.py:64): The scene seen through the water surface at ``view_point``, extinguished and fogged.
	const refraction = Fn( ( [ view_point, world_normal, offset_strength, sigma, fog_color_2 ] ) => {
		const project_to_uv_out = Const( project_to_uv( view_point ), 'project_to_uv_out' );
		const tmp = Const( add( project_to_uv_out, mul( world_normal.xz, offset_strength ) ), 'tmp' );
		const choice = Const( select( lessThan( backdrop_position( tmp ).z, view_point.z ), tmp, project_to_uv_out ), 'choice' );
		const scene_depth_texel = Const( wgDepthAt( sceneDepth, choice ), 'scene_depth_texel' );
		const scene_color_texel = Const( sceneColor.sample( wgTextureUv( choice ) ), 'scene_color_texel' );
		const tmp_2 = Const( scene_color_texel.xyz, 'tmp_2' );
		const transmittance_out = Const( transmittance( distance( wgViewFromDepth( choice, scene_depth_texel, inverseProjection ), view_point ), sigma ), 'transmittance_out' );
		return select( greaterThanEqual( scene_depth_texel, float( 1.0 ) ), tmp_2, add( mul( tmp_2, transmittance_out ), mul( fog_color_2, sub( float( 1.0 ), transmittance_out ) ) ) );
	}, { name: 'refraction', type: 'vec3', inputs: [ { name: 'view_point', type: 'vec3' }, { name: 'world_normal', type: 'vec3' }, { name: 'offset_strength', type: 'float' }, { name: 'sigma', type: 'vec3' }, { name: 'fog_color_2', type: 'vec3' } ] } );

	// reflection_uv (defined at watergraph/nodes/reflector.py:19): Where to read the mirror image for the surface point ``view_point`` (view space, m).
	const reflection_uv = Fn( ( [ view_point, world_normal, strength ] ) => {
		const project_to_uv_out = Const( project_to_uv( view_point ), 'project_to_uv_out' );
		return add( vec2( sub( float( 1.0 ), project_to_uv_out.x ), project_to_uv_out.y ), mul( world_normal.xz, mul( strength, add( float( 0.001 ), div( float( 1.0 ), length( view_point ) ) ) ) ) );
	}, { name: 'reflection_uv', type: 'vec2', inputs: [ { name: 'view_point', type: 'vec3' }, { name: 'world_normal', type: 'vec3' }, { name: 'strength', type: 'float' } ] } );

	// planar_reflection (defined at watergraph/nodes/reflector.py:40): The mirror image's colour at the distorted, mirrored screen position.
	const planar_reflection = Fn( ( [ view_point, world_normal, strength ] ) => {
		const reflection_texel = Const( reflection.sample( wgTextureUv( reflection_uv( view_point, world_normal, strength ) ) ), 'reflection_texel' );
		return reflection_texel.xyz;
	}, { name: 'planar_reflection', type: 'vec3', inputs: [ { name: 'view_point', type: 'vec3' }, { name: 'world_normal', type: 'vec3' }, { name: 'strength', type: 'float' } ] } );

	// world_to_view_direction (defined at watergraph/nodes/projection.py:26): A world-space direction in view space (the view matrix without translation).
	const world_to_view_direction = Fn( ( [ direction ] ) => {
		return normalize( mul( viewMatrix, vec4( direction, float( 0.0 ) ) ).xyz );
	}, { name: 'world_to_view_direction', type: 'vec3', inputs: [ { name: 'direction', type: 'vec3' } ] } );

	// f0_from_ior (defined at watergraph/nodes/fresnel.py:15): Normal-incidence reflectance ((n - 1) / (n + 1))^2 for light arriving from air.
	const f0_from_ior = Fn( ( [ ior_2 ] ) => {
		const tmp = Const( div( sub( ior_2, float( 1.0 ) ), add( ior_2, float( 1.0 ) ) ), 'tmp' );
		return mul( tmp, tmp );
	}, { name: 'f0_from_ior', type: 'float', inputs: [ { name: 'ior_2', type: 'float' } ] } );

	// fresnel_schlick (defined at watergraph/nodes/fresnel.py:29): Schlick: F0 + (1 - F0)(1 - cos theta)^5; exact at 0 and 90 degrees, and for water at most
	const fresnel_schlick = Fn( ( [ cos_theta, f0 ] ) => {
		return add( f0, mul( sub( float( 1.0 ), f0 ), pow( sub( float( 1.0 ), saturate( cos_theta ) ), float( 5.0 ) ) ) );
	}, { name: 'fresnel_schlick', type: 'float', inputs: [ { name: 'cos_theta', type: 'float' }, { name: 'f0', type: 'float' } ] } );

	const colorNode = Fn( () => {
		const world_point = Const( view_to_world_point( viewPosition ), 'world_point' );
		const world_normal = Const( wave_normal( world_point.xz, time, wave_amplitude ), 'world_normal' );
		const refracted = Const( refraction( viewPosition, world_normal, refraction_offset, extinction, fog_color ), 'refracted' );
		const reflected = Const( planar_reflection( viewPosition, world_normal, distortion_strength ), 'reflected' );
		const normal = Const( world_to_view_direction( world_normal ), 'normal' );
		const fresnel = Const( fresnel_schlick( dot( negate( normalize( viewPosition ) ), normal ), f0_from_ior( ior ) ), 'fresnel' );
		const scene_color_texel = Const( sceneColor.sample( wgTextureUv( screenUv ) ), 'scene_color_texel' );
		return vec4( select( greaterThan( length( viewNormal ), float( 0.5 ) ), mix( refracted, reflected, fresnel ), scene_color_texel.xyz ), float( 1.0 ) );
	} )();

	return { colorNode, uniforms };
}
