// watergraph 0.1.0: graph 'ssr_pond' from examples/ssr_pond.py:18
// target: three.js TSL, three 0.187.0 (r187). Generated code: edit the Python graph, not this file.
// Screen-space-reflection water over the standard scene.

import { REVISION, WebGPUCoordinateSystem } from 'three';
import { Break, Const, Fn, If, Loop, Var, abs, add, and, bool, cameraNear as threeCameraNear, cameraProjectionMatrix, cameraProjectionMatrixInverse, cameraViewMatrix, cameraWorldMatrix, clamp, cos, cross, distance, div, dot, exp, float, floor, greaterThan, greaterThanEqual, int, ivec2, length, lessThan, lessThanEqual, max, min, mix, mul, negate, normalView, normalize, not, oneMinus, or, positionView, pow, reflect, saturate, screenSize, screenUV, select, smoothstep, sub, textureSize, time as threeTime, uniform, vec2, vec3, vec4, viewportDepthTexture, viewportSharedTexture } from 'three/tsl';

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
 * Builds the 'ssr_pond' graph. Every input defaults to the matching three.js node; pass your
 * own nodes to override them. Returns the colour node and the uniforms (drive them with `.value`).
 */
export function createSsrPond( {
	sceneColor = viewportSharedTexture(),  // color texture node: the scene rendered without water
	sceneDepth = viewportDepthTexture(),  // depth texture node: window depth of the scene without water, in [0, 1]
	cameraNear = threeCameraNear,  // builtin camera_near
	inverseProjection = cameraProjectionMatrixInverse,  // builtin inverse_projection
	inverseView = cameraWorldMatrix,  // builtin inverse_view
	projection = cameraProjectionMatrix,  // builtin projection
	resolution = screenSize,  // builtin resolution
	screenUv = vec2( screenUV.x, oneMinus( screenUV.y ) ),  // builtin screen_uv
	time = threeTime,  // builtin time
	viewMatrix = cameraViewMatrix,  // builtin view
	viewNormal = normalView,  // builtin view_normal
	viewPosition = positionView,  // builtin view_position
} = {} ) {

	if ( ! wgRevisionCheck.done && REVISION !== '187' ) console.warn( 'createSsrPond: generated for three r187 (0.187.0), running r' + REVISION );
	wgRevisionCheck.done = true;

	const uniforms = {
		extinction: uniform( vec3( 0.34, 0.0565, 0.00922 ) ).setName( 'wg_extinction' ),  // absorption per channel, 1/m
		fogColor: uniform( vec3( 0.02, 0.09, 0.11 ) ).setName( 'wg_fog_color' ),  // in-scattered water colour
		ior: uniform( float( 1.333 ) ).setName( 'wg_ior' ),  // index of refraction of the water; range 1..2
		refractionOffset: uniform( float( 0.03 ) ).setName( 'wg_refraction_offset' ),  // refraction uv offset per normal.xz; range 0..0.2
		skyColor: uniform( vec3( 0.52, 0.68, 0.86 ) ).setName( 'wg_sky_color' ),  // fallback where SSR misses
		ssrMaxDistance: uniform( float( 30.0 ) ).setName( 'wg_ssr_max_distance' ),  // longest reflected ray, m; range 1..100
		ssrQuality: uniform( float( 1.0 ) ).setName( 'wg_ssr_quality' ),  // SSR stride control inside the 64-step cap; range 0.1..1
		ssrThickness: uniform( float( 3.0 ) ).setName( 'wg_ssr_thickness' ),  // hit tolerance, pixels; range 0.5..16
		waveAmplitude: uniform( float( 1.0 ) ).setName( 'wg_wave_amplitude' ),  // scale of the analytic wave train; range 0..4
	};
	const extinction = uniforms.extinction;
	const fog_color = uniforms.fogColor;
	const ior = uniforms.ior;
	const refraction_offset = uniforms.refractionOffset;
	const sky_color = uniforms.skyColor;
	const ssr_max_distance = uniforms.ssrMaxDistance;
	const ssr_quality = uniforms.ssrQuality;
	const ssr_thickness = uniforms.ssrThickness;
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

	// world_to_view_direction (defined at watergraph/nodes/projection.py:26): A world-space direction in view space (the view matrix without translation).
	const world_to_view_direction = Fn( ( [ direction ] ) => {
		return normalize( mul( viewMatrix, vec4( direction, float( 0.0 ) ) ).xyz );
	}, { name: 'world_to_view_direction', type: 'vec3', inputs: [ { name: 'direction', type: 'vec3' } ] } );

	// project_to_pixel (defined at watergraph/nodes/ssr.py:43): (pixel x, pixel y, 1/w) of a view-space point; pixels from the bottom-left corner.
	const project_to_pixel = Fn( ( [ view_point ] ) => {
		const tmp = Const( mul( projection, vec4( view_point, float( 1.0 ) ) ), 'tmp' );
		const tmp_2 = Const( div( float( 1.0 ), tmp.w ), 'tmp_2' );
		return vec3( mul( add( mul( mul( tmp.xy, tmp_2 ), float( 0.5 ) ), float( 0.5 ) ), resolution ), tmp_2 );
	}, { name: 'project_to_pixel', type: 'vec3', inputs: [ { name: 'view_point', type: 'vec3' } ] } );

	// ray_depth_at (defined at watergraph/nodes/ssr.py:63): View z of the ray at ``fraction`` of its screen-space length: z/w and 1/w are linear, z is not.
	const ray_depth_at = Fn( ( [ fraction, start_z_over_w, end_z_over_w, start_inverse_w, end_inverse_w ] ) => {
		return div( mix( start_z_over_w, end_z_over_w, fraction ), mix( start_inverse_w, end_inverse_w, fraction ) );
	}, { name: 'ray_depth_at', type: 'float', inputs: [ { name: 'fraction', type: 'float' }, { name: 'start_z_over_w', type: 'float' }, { name: 'end_z_over_w', type: 'float' }, { name: 'start_inverse_w', type: 'float' }, { name: 'end_inverse_w', type: 'float' } ] } );

	// screen_reflection (defined at watergraph/nodes/ssr.py:83): Reflected colour (rgb) and confidence (a, in [0, 1]) for the surface point ``view_point``.
	const screen_reflection = Fn( ( [ view_point, view_normal, surface_normal, max_distance, quality, thickness, edge_fade ] ) => {
		const start_pixel = Const( project_to_pixel( view_point ), 'start_pixel' );
		const start_pixel_xy = Const( start_pixel.xy, 'start_pixel_xy' );
		const ray_direction = Const( normalize( reflect( normalize( view_point ), view_normal ) ), 'ray_direction' );
		const ray_direction_z = Const( ray_direction.z, 'ray_direction_z' );
		const view_point_z = Const( view_point.z, 'view_point_z' );
		const ray_length = Const( select( greaterThan( ray_direction_z, float( 0.0 ) ), min( max_distance, div( sub( mul( negate( cameraNear ), float( 1.01 ) ), view_point_z ), ray_direction_z ) ), max_distance ), 'ray_length' );
		const tmp = Const( add( view_point, mul( ray_direction, ray_length ) ), 'tmp' );
		const end_pixel = Const( project_to_pixel( tmp ), 'end_pixel' );
		const tmp_2 = Const( sub( end_pixel.xy, start_pixel_xy ), 'tmp_2' );
		const pixel_length = Const( max( max( abs( tmp_2.x ), abs( tmp_2.y ) ), float( 1.0 ) ), 'pixel_length' );
		const step_fraction = Const( div( max( div( pixel_length, mul( float( 64.0 ), clamp( quality, float( 0.05 ), float( 1.0 ) ) ) ), float( 1.0 ) ), pixel_length ), 'step_fraction' );
		const start_pixel_z = Const( start_pixel.z, 'start_pixel_z' );
		const tmp_3 = Const( mul( view_point_z, start_pixel_z ), 'tmp_3' );
		const end_pixel_z = Const( end_pixel.z, 'end_pixel_z' );
		const tmp_4 = Const( mul( tmp.z, end_pixel_z ), 'tmp_4' );
		// loop 'coarse_march' at watergraph/nodes/ssr.py:159: at most 64 iterations
		const last_miss = Var( float( 0.0 ), 'last_miss' );
		const crossing = Var( float( 0.0 ), 'crossing' );
		const miss_point = Var( view_point, 'miss_point' );
		const cross_point = Var( view_point, 'cross_point' );
		const crossed = Var( bool( false ), 'crossed' );
		Loop( { start: int( 0 ), end: int( 64 ), type: 'int', condition: '<', name: 'i' }, ( { i } ) => {
			const crossing_next = Const( min( mul( float( add( i, int( 1 ) ) ), step_fraction ), float( 1.0 ) ), 'crossing_next' );
			const tmp_5 = Const( div( add( start_pixel_xy, mul( tmp_2, crossing_next ) ), resolution ), 'tmp_5' );
			const tmp_6 = Const( tmp_5.x, 'tmp_6' );
			const tmp_7 = Const( tmp_5.y, 'tmp_7' );
			const tmp_8 = Const( and( and( and( greaterThanEqual( tmp_6, float( 0.0 ) ), lessThanEqual( tmp_6, float( 1.0 ) ) ), greaterThanEqual( tmp_7, float( 0.0 ) ) ), lessThanEqual( tmp_7, float( 1.0 ) ) ), 'tmp_8' );
			const cross_point_next = Const( backdrop_position( tmp_5 ), 'cross_point_next' );
			const crossed_next = Const( and( tmp_8, lessThanEqual( ray_depth_at( crossing_next, tmp_3, tmp_4, start_pixel_z, end_pixel_z ), cross_point_next.z ) ), 'crossed_next' );
			const last_miss_next = Const( select( crossed_next, last_miss, crossing_next ), 'last_miss_next' );
			const miss_point_next = Const( select( crossed_next, miss_point, cross_point_next ), 'miss_point_next' );
			const stop = Const( or( or( crossed_next, not( tmp_8 ) ), greaterThanEqual( crossing_next, float( 1.0 ) ) ), 'stop' );
			last_miss.assign( last_miss_next );
			crossing.assign( crossing_next );
			miss_point.assign( miss_point_next );
			cross_point.assign( cross_point_next );
			crossed.assign( crossed_next );
			If( stop, () => {
				Break();
			} );
		} );
		// loop 'bisection' at watergraph/nodes/ssr.py:176: at most 6 iterations
		const miss = Var( last_miss, 'miss' );
		const hit = Var( crossing, 'hit' );
		const miss_point_2 = Var( miss_point, 'miss_point_2' );
		const hit_point = Var( cross_point, 'hit_point' );
		Loop( { start: int( 0 ), end: int( 6 ), type: 'int', condition: '<', name: 'i_2' }, ( { i_2 } ) => {
			const tmp_9 = Const( mul( add( miss, hit ), float( 0.5 ) ), 'tmp_9' );
			const backdrop_position_out = Const( backdrop_position( div( add( start_pixel_xy, mul( tmp_2, tmp_9 ) ), resolution ) ), 'backdrop_position_out' );
			const tmp_10 = Const( lessThanEqual( ray_depth_at( tmp_9, tmp_3, tmp_4, start_pixel_z, end_pixel_z ), backdrop_position_out.z ), 'tmp_10' );
			const miss_next = Const( select( tmp_10, miss, tmp_9 ), 'miss_next' );
			const hit_next = Const( select( tmp_10, tmp_9, hit ), 'hit_next' );
			const miss_point_next_2 = Const( select( tmp_10, miss_point_2, backdrop_position_out ), 'miss_point_next_2' );
			const hit_point_next = Const( select( tmp_10, backdrop_position_out, hit_point ), 'hit_point_next' );
			miss.assign( miss_next );
			hit.assign( hit_next );
			miss_point_2.assign( miss_point_next_2 );
			hit_point.assign( hit_point_next );
		} );
		const tmp_11 = Const( div( add( start_pixel_xy, mul( tmp_2, hit ) ), resolution ), 'tmp_11' );
		const scene_color_texel = Const( sceneColor.sample( wgTextureUv( tmp_11 ) ), 'scene_color_texel' );
		const tmp_12 = Const( sub( hit_point, view_point ), 'tmp_12' );
		const distance_to_ray = Const( length( cross( tmp_12, ray_direction ) ), 'distance_to_ray' );
		const tmp_13 = Const( div( mul( float( 2.0 ), abs( hit_point.z ) ), mul( mul( projection, vec4( 0.0, 1.0, 0.0, 0.0 ) ).y, resolution.y ) ), 'tmp_13' );
		const tmp_14 = Const( cross( cross( ray_direction, view_point ), sub( hit_point, miss_point_2 ) ), 'tmp_14' );
		const tmp_15 = Const( tmp_11.x, 'tmp_15' );
		const tmp_16 = Const( tmp_11.y, 'tmp_16' );
		const confidence = Const( select( and( and( and( crossed, lessThanEqual( distance_to_ray, mul( thickness, tmp_13 ) ) ), lessThanEqual( dot( select( lessThan( dot( tmp_14, negate( hit_point ) ), float( 0.0 ) ), negate( tmp_14 ), tmp_14 ), ray_direction ), float( 0.0 ) ) ), greaterThan( dot( tmp_12, surface_normal ), mul( float( 0.5 ), tmp_13 ) ) ), mul( smoothstep( float( 0.0 ), edge_fade, min( min( tmp_15, sub( float( 1.0 ), tmp_15 ) ), min( tmp_16, sub( float( 1.0 ), tmp_16 ) ) ) ), sub( float( 1.0 ), smoothstep( mul( float( 0.7 ), max_distance ), max_distance, distance( hit_point, view_point ) ) ) ), float( 0.0 ) ), 'confidence' );
		return vec4( scene_color_texel.xyz, confidence );
	}, { name: 'screen_reflection', type: 'vec4', inputs: [ { name: 'view_point', type: 'vec3' }, { name: 'view_normal', type: 'vec3' }, { name: 'surface_normal', type: 'vec3' }, { name: 'max_distance', type: 'float' }, { name: 'quality', type: 'float' }, { name: 'thickness', type: 'float' }, { name: 'edge_fade', type: 'float' } ] } );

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
		const normal = Const( world_to_view_direction( world_normal ), 'normal' );
		const ssr = Const( screen_reflection( viewPosition, normal, normalize( viewNormal ), ssr_max_distance, ssr_quality, ssr_thickness, float( 0.05 ) ), 'ssr' );
		const reflected = Const( mix( sky_color, ssr.xyz, ssr.w ), 'reflected' );
		const fresnel = Const( fresnel_schlick( dot( negate( normalize( viewPosition ) ), normal ), f0_from_ior( ior ) ), 'fresnel' );
		const scene_color_texel = Const( sceneColor.sample( wgTextureUv( screenUv ) ), 'scene_color_texel' );
		return vec4( select( greaterThan( length( viewNormal ), float( 0.5 ) ), mix( refracted, reflected, fresnel ), scene_color_texel.xyz ), float( 1.0 ) );
	} )();

	return { colorNode, uniforms };
}
