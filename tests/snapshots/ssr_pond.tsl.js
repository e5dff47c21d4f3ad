// watergraph 0.1.0: graph 'ssr_pond' from watergraph/examples/ssr_pond.py:20
// target: three.js TSL, three 0.187.0 (r187). Generated code: edit the Python graph, not this file.
// Screen-space-reflection water over the standard scene.

import { REVISION, WebGPUCoordinateSystem } from 'three';
import { Break, Fn, If, Loop, abs, add, and, bool, cameraNear as threeCameraNear, cameraProjectionMatrix, cameraProjectionMatrixInverse, cameraViewMatrix, clamp, cos, cross, distance, div, dot, exp, float, floor, greaterThan, greaterThanEqual, int, ivec2, length, lessThan, lessThanEqual, max, min, mix, mul, negate, normalView, normalize, not, oneMinus, or, positionView, positionWorld, pow, reflect, saturate, screenSize, screenUV, select, smoothstep, sub, textureSize, time as threeTime, uniform, vec2, vec3, vec4, viewportDepthTexture, viewportSharedTexture } from 'three/tsl';
/** @import { Node, NodeBuilder, TextureNode } from 'three/webgpu' */
/** @import { Options, Result } from './ssr_pond.tsl.js' */

/** The three.js release this module was generated for and tested against. */
export const THREE_VERSION = '0.187.0';
const wgRevisionCheck = { done: false };

// Depth is read at the nearest texel, clamped to the edge (never filtered). The texel is found from
// the bottom-left-origin uv and its row then flipped, exactly as the GLSL and WGSL output do.
/** @type {( depthMap: TextureNode, uv: Node<'vec2'> ) => Node<'float'>} */
const wgDepthAt = ( depthMap, uv ) => {
	const size = ivec2( wgTextureSize( depthMap ) );
	const texel = wgClampIvec2( ivec2( floor( mul( uv, vec2( size ) ) ) ), ivec2( 0 ), sub( size, 1 ) );
	return depthMap.load( ivec2( texel.x, sub( sub( size.y, 1 ), texel.y ) ) ).x;
};

// min, max and clamp of integers: three.js's MathNode takes them; @types/three 0.187 types them
// for float operands only (its own "TODO Allow int/uint"), so each integer signature the module uses
// is declared on an alias of three's function (a cast through unknown: the two types are unrelated).
const wgClampIvec2 = /** @type {( a: Node<'ivec2'>, b: Node<'ivec2'>, c: Node<'ivec2'> ) => Node<'ivec2'>} */ ( /** @type {unknown} */ ( clamp ) );

// Loop from 0 to count - 1, its index named `name` in the shader and in the body's argument (three's
// LoopNode.js reads `name`; @types/three 0.187 does not declare it, so the range is passed as the
// type it declares: an upcast, not a cast to something it is not).
/** @type {( count: number, name: string, body: ( index: Record<string, Node<'int'>> ) => void ) => void} */
const wgLoop = ( count, name, body ) => {
	const range = { start: int( 0 ), end: int( count ), type: 'int', condition: '<', name };
	Loop( /** @type {{ start: Node<'int'>, end: Node<'int'> }} */ ( range ), body );
};

// GLSL mod (floored): TSL's mod follows the backend's %, which truncates on WebGPU. A JS helper
// takes x once, so its node is shared (three.js gives a node used twice one temporary).
/** @type {( x: Node<'float'>, y: Node<'float'> ) => Node<'float'>} */
const wgMod = ( x, y ) => sub( x, mul( y, floor( div( x, y ) ) ) );

// A texture's size in texels: three.js's textureSize() node is a uvec2 (TextureSizeNode.js), which
// @types/three 0.187 declares without a node type, so this one cast (through unknown, as TypeScript
// asks for unrelated types) states the type three.js gives it.
/** @type {( map: TextureNode ) => Node<'uvec2'>} */
const wgTextureSize = ( map ) => /** @type {Node<'uvec2'>} */ ( /** @type {unknown} */ ( textureSize( map ) ) );

// The factory's `uniforms`, refusing a key spelled the Python way: `uniforms.wave_amplitude` (the
// graph's name, as `watergraph list` prints it) would read undefined, and `.value = ...` on it fail with
// a TypeError that names neither key. Reading a key that is one of the keys but for underscores and
// case throws an Error naming that key; any other absent key reads undefined, so `uniforms.ssrQuality?.value`
// still asks whether the graph has the uniform. Setting an absent key, or a key itself rather than its
// `.value`, throws (naming the key to use, or listing them).
/** @type {( factory: string, uniforms: object, key: string ) => string | undefined} */
const wgRightUniformKey = ( factory, uniforms, key ) => {

	const plain = ( /** @type {string} */ k ) => k.replace( /_/g, '' ).toLowerCase();
	const right = Object.keys( uniforms ).find( ( k ) => plain( k ) === plain( key ) );
	return right === undefined ? undefined : factory + '(): uniforms has no key \'' + key + '\': use uniforms.' +
		right + ' (JavaScript keys are camelCase; ' + key + ' is the graph\'s Python name)';

};
/**
 * @template {object} T
 * @param {T} uniforms
 * @param {string} factory
 * @returns {T}
 */
const wgStrictUniforms = ( uniforms, factory ) => new Proxy( uniforms, {
	get( target, key, receiver ) {

		const wrong = typeof key === 'string' && ! ( key in target ) ?
			wgRightUniformKey( factory, target, key ) : undefined;
		if ( wrong !== undefined ) throw new Error( wrong );
		return Reflect.get( target, key, receiver );

	},
	set( target, key ) {

		const name = String( key );
		throw new Error( name in target ? factory + '(): uniforms.' + name + ' is a uniform node: set uniforms.' +
			name + '.value instead' : wgRightUniformKey( factory, target, name ) ??
			factory + '(): uniforms has no key \'' + name + '\'; its keys are ' + Object.keys( target ).join( ', ' ) );

	},
} );

// screen-oriented uv (origin bottom-left) to three.js texture coordinates (origin top-left):
// (u, 1 - v), exactly, written so that uv is read once (three.js gives a node read twice a temporary).
/** @type {( uv: Node<'vec2'> ) => Node<'vec2'>} */
const wgTextureUv = ( uv ) => add( mul( uv, vec2( 1.0, - 1.0 ) ), vec2( 0.0, 1.0 ) );

// The renderer's clip-space depth convention, read when three.js builds the shader:
// on WebGPU the NDC z is the depth itself, on WebGL it is depth * 2 - 1 (as in the GLSL and WGSL).
// Pure: a bundler drops it with the factory when the factory is unused.
const wgViewFromDepth = /*#__PURE__*/ Fn( (
	/** @type {[ Node<'vec2'>, Node<'float'>, Node<'mat4'> ]} */ [ uv, depth, inverseProjection ],
	/** @type {NodeBuilder} */ builder,
) => {
	const ndcZ = builder.renderer.coordinateSystem === WebGPUCoordinateSystem ? depth : sub( mul( depth, 2.0 ), 1.0 );
	const view = mul( inverseProjection, vec4( sub( mul( uv, 2.0 ), 1.0 ), ndcZ, 1.0 ) );
	return div( view.xyz, view.w );
} );

/**
 * Builds the 'ssr_pond' graph. Every input defaults to the matching three.js node; pass your
 * own nodes to override them. Returns the colour node and the uniforms (drive them with `.value`).
 *
 * @param {Options} [options] the inputs (types: the .tsl.d.ts beside this file)
 * @returns {Result}
 */
export function createSsrPond( {
	sceneColor = viewportSharedTexture(),  // color texture node: the scene rendered without water
	sceneDepth = viewportDepthTexture(),  // depth texture node: window depth of the scene without water, in [0, 1]
	cameraNear = threeCameraNear,  // builtin camera_near
	inverseProjection = cameraProjectionMatrixInverse,  // builtin inverse_projection
	projection = cameraProjectionMatrix,  // builtin projection
	resolution = screenSize,  // builtin resolution
	screenUv = vec2( screenUV.x, oneMinus( screenUV.y ) ),  // builtin screen_uv
	time = threeTime,  // builtin time
	viewMatrix = cameraViewMatrix,  // builtin view
	viewNormal = normalView,  // builtin view_normal
	viewPosition = positionView,  // builtin view_position
	worldPosition = positionWorld,  // builtin world_position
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
		ssrThickness: uniform( float( 1.5 ) ).setName( 'wg_ssr_thickness' ),  // hit tolerance, pixels; range 0.5..16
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

	const colorNode = Fn( () => {
		// inlined project_to_uv (defined at watergraph/nodes/projection.py:9)
		const tmp = mul( projection, vec4( viewPosition, float( 1.0 ) ) ).toConst( 'tmp' );
		const tmp_2 = tmp.xy.toConst( 'tmp_2' );
		const tmp_3 = tmp.w.toConst( 'tmp_3' );
		const project_to_uv_out = add( mul( div( tmp_2, tmp_3 ), float( 0.5 ) ), float( 0.5 ) ).toConst( 'project_to_uv_out' );
		const world_position_xz = worldPosition.xz.toConst( 'world_position_xz' );
		// inlined wave_normal (defined at watergraph/nodes/waves.py:58)
		const tmp_4 = add( add( mul( vec2( 0.9393727, 0.3428978 ), mul( mul( mul( wave_amplitude, float( 0.02 ) ), float( 2.026834 ) ), cos( wgMod( sub( mul( float( 2.026834 ), dot( vec2( 0.9393727, 0.3428978 ), world_position_xz ) ), mul( float( 4.459063 ), time ) ), float( 6.2831855 ) ) ) ) ), mul( vec2( 0.62161, -0.7833269 ), mul( mul( mul( wave_amplitude, float( 0.012 ) ), float( 3.6959913 ) ), cos( wgMod( add( sub( mul( float( 3.6959913 ), dot( vec2( 0.62161, -0.7833269 ), world_position_xz ) ), mul( float( 6.021435 ), time ) ), float( 1.3 ) ), float( 6.2831855 ) ) ) ) ) ), mul( vec2( -0.5048461, 0.86320937 ), mul( mul( mul( wave_amplitude, float( 0.008 ) ), float( 6.756113 ) ), cos( wgMod( add( sub( mul( float( 6.756113 ), dot( vec2( -0.5048461, 0.86320937 ), world_position_xz ) ), mul( float( 8.141098 ), time ) ), float( 2.6 ) ), float( 6.2831855 ) ) ) ) ) ).toConst( 'tmp_4' );
		const tmp_5 = add( tmp_4, mul( vec2( -0.8568888, -0.5155014 ), mul( mul( mul( wave_amplitude, float( 0.005 ) ), float( 11.023132 ) ), cos( wgMod( add( sub( mul( float( 11.023132 ), dot( vec2( -0.8568888, -0.5155014 ), world_position_xz ) ), mul( float( 10.3988905 ), time ) ), float( 4.1 ) ), float( 6.2831855 ) ) ) ) ) ).toConst( 'tmp_5' );
		const world_normal = normalize( vec3( negate( tmp_5.x ), float( 1.0 ), negate( tmp_5.y ) ) ).toConst( 'world_normal' );
		// inlined refraction (defined at watergraph/nodes/extinction.py:64)
		const tmp_6 = add( project_to_uv_out, mul( world_normal.xz, refraction_offset ) ).toConst( 'tmp_6' );
		// inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
		const scene_depth_texel = wgDepthAt( sceneDepth, tmp_6 );
		const backdrop_position_out = wgViewFromDepth( tmp_6, scene_depth_texel, inverseProjection ).toConst( 'backdrop_position_out' );
		// inlined refraction (defined at watergraph/nodes/extinction.py:64)
		const view_position_z = viewPosition.z.toConst( 'view_position_z' );
		const choice = select( lessThan( backdrop_position_out.z, view_position_z ), tmp_6, project_to_uv_out ).toConst( 'choice' );
		const scene_depth_texel_2 = wgDepthAt( sceneDepth, choice );
		const scene_color_texel = sceneColor.sample( wgTextureUv( choice ) );
		const tmp_7 = scene_color_texel.xyz.toConst( 'tmp_7' );
		// inlined transmittance (defined at watergraph/nodes/extinction.py:50)
		const transmittance_out = exp( mul( negate( extinction ), distance( wgViewFromDepth( choice, scene_depth_texel_2, inverseProjection ), viewPosition ) ) ).toConst( 'transmittance_out' );
		// inlined refraction (defined at watergraph/nodes/extinction.py:64)
		const refracted = select( greaterThanEqual( scene_depth_texel_2, float( 1.0 ) ), tmp_7, add( mul( tmp_7, transmittance_out ), mul( fog_color, sub( float( 1.0 ), transmittance_out ) ) ) ).toConst( 'refracted' );
		// inlined project_to_pixel (defined at watergraph/nodes/ssr.py:57)
		const tmp_8 = div( float( 1.0 ), tmp_3 ).toConst( 'tmp_8' );
		const start_pixel = vec3( mul( add( mul( mul( tmp_2, tmp_8 ), float( 0.5 ) ), float( 0.5 ) ), resolution ), tmp_8 ).toConst( 'start_pixel' );
		// inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
		const start_pixel_xy = start_pixel.xy.toConst( 'start_pixel_xy' );
		const dir = normalize( viewPosition ).toConst( 'dir' );
		// inlined world_to_view_direction (defined at watergraph/nodes/projection.py:26)
		const normal_ = normalize( mul( viewMatrix, vec4( world_normal, float( 0.0 ) ) ).xyz ).toConst( 'normal_' );
		// inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
		const ray_direction = normalize( reflect( dir, normal_ ) ).toConst( 'ray_direction' );
		const ray_direction_z = ray_direction.z.toConst( 'ray_direction_z' );
		const ray_length = select( greaterThan( ray_direction_z, float( 0.0 ) ), min( ssr_max_distance, div( sub( mul( negate( cameraNear ), float( 1.01 ) ), view_position_z ), ray_direction_z ) ), ssr_max_distance ).toConst( 'ray_length' );
		const tmp_9 = add( viewPosition, mul( ray_direction, ray_length ) ).toConst( 'tmp_9' );
		// inlined project_to_pixel (defined at watergraph/nodes/ssr.py:57)
		const tmp_10 = mul( projection, vec4( tmp_9, float( 1.0 ) ) ).toConst( 'tmp_10' );
		const tmp_11 = div( float( 1.0 ), tmp_10.w ).toConst( 'tmp_11' );
		const end_pixel = vec3( mul( add( mul( mul( tmp_10.xy, tmp_11 ), float( 0.5 ) ), float( 0.5 ) ), resolution ), tmp_11 ).toConst( 'end_pixel' );
		// inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
		const tmp_12 = sub( end_pixel.xy, start_pixel_xy ).toConst( 'tmp_12' );
		// inlined screen_exit_fraction (defined at watergraph/nodes/ssr.py:246)
		const tmp_13 = tmp_12.x.toConst( 'tmp_13' );
		const start_pixel_x = start_pixel.x.toConst( 'start_pixel_x' );
		const tmp_14 = tmp_12.y.toConst( 'tmp_14' );
		const resolution_y = resolution.y.toConst( 'resolution_y' );
		const start_pixel_y = start_pixel.y.toConst( 'start_pixel_y' );
		const screen_clip = min( min( div( select( greaterThanEqual( tmp_13, float( 0.0 ) ), sub( resolution.x, start_pixel_x ), start_pixel_x ), max( abs( tmp_13 ), float( 1.0e-6 ) ) ), div( select( greaterThanEqual( tmp_14, float( 0.0 ) ), sub( resolution_y, start_pixel_y ), start_pixel_y ), max( abs( tmp_14 ), float( 1.0e-6 ) ) ) ), float( 1.0 ) ).toConst( 'screen_clip' );
		// inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
		const pixel_delta = mul( tmp_12, screen_clip ).toConst( 'pixel_delta' );
		const pixel_length = max( max( abs( pixel_delta.x ), abs( pixel_delta.y ) ), float( 1.0 ) ).toConst( 'pixel_length' );
		const step_fraction = div( max( div( pixel_length, mul( float( 64.0 ), clamp( ssr_quality, float( 0.05 ), float( 1.0 ) ) ) ), float( 1.0 ) ), pixel_length ).toConst( 'step_fraction' );
		const start_pixel_z = start_pixel.z.toConst( 'start_pixel_z' );
		const tmp_15 = mul( view_position_z, start_pixel_z ).toConst( 'tmp_15' );
		const end_pixel_z = end_pixel.z.toConst( 'end_pixel_z' );
		const end_z_over_w = mix( tmp_15, mul( tmp_9.z, end_pixel_z ), screen_clip ).toConst( 'end_z_over_w' );
		const end_inverse_w = mix( start_pixel_z, end_pixel_z, screen_clip ).toConst( 'end_inverse_w' );
		const tmp_16 = mul( mul( projection, vec4( 0.0, 1.0, 0.0, 0.0 ) ).y, resolution_y ).toConst( 'tmp_16' );
		const dir_2 = normalize( viewNormal ).toConst( 'dir_2' );
		// inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
		// loop 'coarse_march' at watergraph/nodes/ssr.py:196: at most 64 iterations
		const last_miss = float( 0.0 ).toVar( 'last_miss' );
		const crossing = float( 0.0 ).toVar( 'crossing' );
		const miss_point = viewPosition.toVar( 'miss_point' );
		const cross_point = viewPosition.toVar( 'cross_point' );
		const earlier_point = viewPosition.toVar( 'earlier_point' );
		const crossed = bool( false ).toVar( 'crossed' );
		wgLoop( 64, 'i', ( { i } ) => {
			const crossing_next = min( mul( float( add( i, int( 1 ) ) ), step_fraction ), float( 1.0 ) ).toConst( 'crossing_next' );
			const tmp_17 = div( add( start_pixel_xy, mul( pixel_delta, crossing_next ) ), resolution ).toConst( 'tmp_17' );
			const tmp_18 = tmp_17.x.toConst( 'tmp_18' );
			const tmp_19 = tmp_17.y.toConst( 'tmp_19' );
			const tmp_20 = and( and( and( greaterThanEqual( tmp_18, float( 0.0 ) ), lessThanEqual( tmp_18, float( 1.0 ) ) ), greaterThanEqual( tmp_19, float( 0.0 ) ) ), lessThanEqual( tmp_19, float( 1.0 ) ) ).toConst( 'tmp_20' );
			// inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
			const ray_z = div( mix( tmp_15, end_z_over_w, crossing_next ), mix( start_pixel_z, end_inverse_w, crossing_next ) ).toConst( 'ray_z' );
			// inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
			const scene_depth_texel_3 = wgDepthAt( sceneDepth, tmp_17 );
			const backdrop_position_out_2 = wgViewFromDepth( tmp_17, scene_depth_texel_3, inverseProjection ).toConst( 'backdrop_position_out_2' );
			// inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
			const backdrop_position_out_z = backdrop_position_out_2.z.toConst( 'backdrop_position_out_z' );
			const tmp_21 = sub( crossing_next, step_fraction ).toConst( 'tmp_21' );
			// inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
			const swept_from_z = div( mix( tmp_15, end_z_over_w, tmp_21 ), mix( start_pixel_z, end_inverse_w, tmp_21 ) ).toConst( 'swept_from_z' );
			// inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
			const tmp_22 = div( mul( float( 2.0 ), abs( backdrop_position_out_z ) ), tmp_16 ).toConst( 'tmp_22' );
			const miss_point_z = miss_point.z.toConst( 'miss_point_z' );
			const extended_surface = vec3( miss_point.xy, sub( mul( float( 2.0 ), miss_point_z ), earlier_point.z ) ).toConst( 'extended_surface' );
			const extended_surface_z = extended_surface.z.toConst( 'extended_surface_z' );
			const tmp_23 = div( mul( float( 2.0 ), abs( extended_surface_z ) ), tmp_16 ).toConst( 'tmp_23' );
			const crossed_next = and( tmp_20, or( and( and( lessThanEqual( ray_z, backdrop_position_out_z ), lessThanEqual( backdrop_position_out_z, add( swept_from_z, mul( ssr_thickness, tmp_22 ) ) ) ), greaterThan( dot( sub( backdrop_position_out_2, viewPosition ), dir_2 ), mul( float( 0.5 ), tmp_22 ) ) ), and( and( greaterThanEqual( i, int( 2 ) ), greaterThan( swept_from_z, miss_point_z ) ), and( and( lessThanEqual( ray_z, extended_surface_z ), lessThanEqual( extended_surface_z, add( swept_from_z, mul( ssr_thickness, tmp_23 ) ) ) ), greaterThan( dot( sub( extended_surface, viewPosition ), dir_2 ), mul( float( 0.5 ), tmp_23 ) ) ) ) ) ).toConst( 'crossed_next' );
			const last_miss_next = select( crossed_next, last_miss, crossing_next ).toConst( 'last_miss_next' );
			const miss_point_next = select( crossed_next, miss_point, backdrop_position_out_2 ).toConst( 'miss_point_next' );
			const earlier_point_next = select( crossed_next, earlier_point, miss_point ).toConst( 'earlier_point_next' );
			const stop = or( or( crossed_next, not( tmp_20 ) ), greaterThanEqual( crossing_next, float( 1.0 ) ) ).toConst( 'stop' );
			last_miss.assign( last_miss_next );
			crossing.assign( crossing_next );
			miss_point.assign( miss_point_next );
			cross_point.assign( backdrop_position_out_2 );
			earlier_point.assign( earlier_point_next );
			crossed.assign( crossed_next );
			If( stop, () => {
				Break();
			} );
		} );
		// inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
		const bracket_ray_z = div( mix( tmp_15, end_z_over_w, last_miss ), mix( start_pixel_z, end_inverse_w, last_miss ) ).toConst( 'bracket_ray_z' );
		// inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
		// loop 'bisection' at watergraph/nodes/ssr.py:215: at most 6 iterations
		const miss = last_miss.toVar( 'miss' );
		const hit = crossing.toVar( 'hit' );
		const miss_point_2 = miss_point.toVar( 'miss_point_2' );
		const hit_point = cross_point.toVar( 'hit_point' );
		wgLoop( 6, 'i_2', ( { i_2 } ) => {
			const tmp_24 = mul( add( miss, hit ), float( 0.5 ) ).toConst( 'tmp_24' );
			// inlined ray_depth_at (defined at watergraph/nodes/ssr.py:77)
			const ray_depth_at_out = div( mix( tmp_15, end_z_over_w, tmp_24 ), mix( start_pixel_z, end_inverse_w, tmp_24 ) ).toConst( 'ray_depth_at_out' );
			// inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
			const tmp_25 = div( add( start_pixel_xy, mul( pixel_delta, tmp_24 ) ), resolution ).toConst( 'tmp_25' );
			// inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
			const scene_depth_texel_4 = wgDepthAt( sceneDepth, tmp_25 );
			const backdrop_position_out_3 = wgViewFromDepth( tmp_25, scene_depth_texel_4, inverseProjection ).toConst( 'backdrop_position_out_3' );
			// inlined screen_reflection (defined at watergraph/nodes/ssr.py:97)
			const backdrop_position_out_z_2 = backdrop_position_out_3.z.toConst( 'backdrop_position_out_z_2' );
			const tmp_26 = div( mul( float( 2.0 ), abs( backdrop_position_out_z_2 ) ), tmp_16 ).toConst( 'tmp_26' );
			const tmp_27 = and( and( lessThanEqual( ray_depth_at_out, backdrop_position_out_z_2 ), lessThanEqual( backdrop_position_out_z_2, add( bracket_ray_z, mul( ssr_thickness, tmp_26 ) ) ) ), greaterThan( dot( sub( backdrop_position_out_3, viewPosition ), dir_2 ), mul( float( 0.5 ), tmp_26 ) ) ).toConst( 'tmp_27' );
			const miss_next = select( tmp_27, miss, tmp_24 ).toConst( 'miss_next' );
			const hit_next = select( tmp_27, tmp_24, hit ).toConst( 'hit_next' );
			const miss_point_next_2 = select( tmp_27, miss_point_2, backdrop_position_out_3 ).toConst( 'miss_point_next_2' );
			const hit_point_next = select( tmp_27, backdrop_position_out_3, hit_point ).toConst( 'hit_point_next' );
			miss.assign( miss_next );
			hit.assign( hit_next );
			miss_point_2.assign( miss_point_next_2 );
			hit_point.assign( hit_point_next );
		} );
		const tmp_28 = div( add( start_pixel_xy, mul( pixel_delta, hit ) ), resolution ).toConst( 'tmp_28' );
		const scene_color_texel_2 = sceneColor.sample( wgTextureUv( tmp_28 ) );
		const tmp_29 = sub( hit_point, viewPosition ).toConst( 'tmp_29' );
		const distance_to_ray = length( cross( tmp_29, ray_direction ) ).toConst( 'distance_to_ray' );
		const tmp_30 = div( mul( float( 2.0 ), abs( hit_point.z ) ), tmp_16 ).toConst( 'tmp_30' );
		const tmp_31 = cross( cross( ray_direction, viewPosition ), sub( hit_point, miss_point_2 ) ).toConst( 'tmp_31' );
		const tmp_32 = tmp_28.x.toConst( 'tmp_32' );
		const tmp_33 = tmp_28.y.toConst( 'tmp_33' );
		const confidence = select( and( and( and( and( crossed, lessThanEqual( max( distance_to_ray, length( cross( sub( miss_point_2, viewPosition ), ray_direction ) ) ), mul( ssr_thickness, tmp_30 ) ) ), lessThanEqual( dot( select( lessThan( dot( tmp_31, negate( hit_point ) ), float( 0.0 ) ), negate( tmp_31 ), tmp_31 ), ray_direction ), float( 0.0 ) ) ), greaterThan( dot( tmp_29, dir_2 ), mul( float( 0.5 ), tmp_30 ) ) ), greaterThan( dot( ray_direction, dir_2 ), float( 0.0 ) ) ), mul( smoothstep( float( 0.0 ), float( 0.05 ), min( min( tmp_32, sub( float( 1.0 ), tmp_32 ) ), min( tmp_33, sub( float( 1.0 ), tmp_33 ) ) ) ), sub( float( 1.0 ), smoothstep( mul( float( 0.7 ), ssr_max_distance ), ssr_max_distance, distance( hit_point, viewPosition ) ) ) ), float( 0.0 ) ).toConst( 'confidence' );
		const ssr = vec4( scene_color_texel_2.xyz, confidence ).toConst( 'ssr' );
		const reflected = mix( sky_color, ssr.xyz, ssr.w ).toConst( 'reflected' );
		// inlined f0_from_ior (defined at watergraph/nodes/fresnel.py:15)
		const tmp_34 = div( sub( ior, float( 1.0 ) ), add( ior, float( 1.0 ) ) ).toConst( 'tmp_34' );
		const f0_from_ior_out = mul( tmp_34, tmp_34 ).toConst( 'f0_from_ior_out' );
		// inlined fresnel_schlick (defined at watergraph/nodes/fresnel.py:29)
		const fresnel = add( f0_from_ior_out, mul( sub( float( 1.0 ), f0_from_ior_out ), pow( sub( float( 1.0 ), saturate( dot( negate( dir ), normal_ ) ) ), float( 5.0 ) ) ) ).toConst( 'fresnel' );
		const scene_color_texel_3 = sceneColor.sample( wgTextureUv( screenUv ) );
		return vec4( select( greaterThan( length( viewNormal ), float( 0.5 ) ), mix( refracted, reflected, fresnel ), scene_color_texel_3.xyz ), float( 1.0 ) );
	} )();

	return { colorNode, uniforms: wgStrictUniforms( uniforms, 'createSsrPond' ) };
}
