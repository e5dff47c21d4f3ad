// watergraph 0.1.0: graph 'mirror_lake' from watergraph/examples/mirror_lake.py:17
// target: three.js TSL, three 0.187.0 (r187). Generated code: edit the Python graph, not this file.
// Planar-mirror water over the standard scene.

import { REVISION, WebGPUCoordinateSystem } from 'three';
import { Fn, add, cameraProjectionMatrix, cameraProjectionMatrixInverse, cameraViewMatrix, clamp, cos, distance, div, dot, exp, float, floor, greaterThan, greaterThanEqual, ivec2, length, lessThan, mix, mul, negate, normalView, normalize, oneMinus, positionView, positionWorld, pow, saturate, screenUV, select, sub, textureSize, time as threeTime, uniform, vec2, vec3, vec4, viewportDepthTexture, viewportSharedTexture } from 'three/tsl';
/** @import { Node, NodeBuilder, TextureNode } from 'three/webgpu' */
/** @import { Options, Result } from './mirror_lake.tsl.js' */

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
 * Builds the 'mirror_lake' graph. Every input defaults to the matching three.js node; pass your
 * own nodes to override them. Returns the colour node and the uniforms (drive them with `.value`).
 *
 * @param {Partial<Options>} [options] the inputs (types: the .tsl.d.ts beside this file)
 * @returns {Result}
 */
export function createMirrorLake( {
	reflection,  // color texture node: mirrored-camera render of the world above the water
	sceneColor = viewportSharedTexture(),  // color texture node: the scene rendered without water
	sceneDepth = viewportDepthTexture(),  // depth texture node: window depth of the scene without water, in [0, 1]
	inverseProjection = cameraProjectionMatrixInverse,  // builtin inverse_projection
	projection = cameraProjectionMatrix,  // builtin projection
	screenUv = vec2( screenUV.x, oneMinus( screenUV.y ) ),  // builtin screen_uv
	time = threeTime,  // builtin time
	viewMatrix = cameraViewMatrix,  // builtin view
	viewNormal = normalView,  // builtin view_normal
	viewPosition = positionView,  // builtin view_position
	worldPosition = positionWorld,  // builtin world_position
} = {} ) {

	if ( ! wgRevisionCheck.done && REVISION !== '187' ) console.warn( 'createMirrorLake: generated for three r187 (0.187.0), running r' + REVISION );
	wgRevisionCheck.done = true;

	if ( reflection === undefined ) throw new Error( 'createMirrorLake: the texture node `reflection` is required' );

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

	const colorNode = Fn( () => {
		// inlined project_to_uv (defined at watergraph/nodes/projection.py:9)
		const tmp = mul( projection, vec4( viewPosition, float( 1.0 ) ) ).toConst( 'tmp' );
		const project_to_uv_out = add( mul( div( tmp.xy, tmp.w ), float( 0.5 ) ), float( 0.5 ) ).toConst( 'project_to_uv_out' );
		const world_position_xz = worldPosition.xz.toConst( 'world_position_xz' );
		// inlined wave_normal (defined at watergraph/nodes/waves.py:58)
		const tmp_2 = add( add( mul( vec2( 0.9393727, 0.3428978 ), mul( mul( mul( wave_amplitude, float( 0.02 ) ), float( 2.026834 ) ), cos( wgMod( sub( mul( float( 2.026834 ), dot( vec2( 0.9393727, 0.3428978 ), world_position_xz ) ), mul( float( 4.459063 ), time ) ), float( 6.2831855 ) ) ) ) ), mul( vec2( 0.62161, -0.7833269 ), mul( mul( mul( wave_amplitude, float( 0.012 ) ), float( 3.6959913 ) ), cos( wgMod( add( sub( mul( float( 3.6959913 ), dot( vec2( 0.62161, -0.7833269 ), world_position_xz ) ), mul( float( 6.021435 ), time ) ), float( 1.3 ) ), float( 6.2831855 ) ) ) ) ) ), mul( vec2( -0.5048461, 0.86320937 ), mul( mul( mul( wave_amplitude, float( 0.008 ) ), float( 6.756113 ) ), cos( wgMod( add( sub( mul( float( 6.756113 ), dot( vec2( -0.5048461, 0.86320937 ), world_position_xz ) ), mul( float( 8.141098 ), time ) ), float( 2.6 ) ), float( 6.2831855 ) ) ) ) ) ).toConst( 'tmp_2' );
		const tmp_3 = add( tmp_2, mul( vec2( -0.8568888, -0.5155014 ), mul( mul( mul( wave_amplitude, float( 0.005 ) ), float( 11.023132 ) ), cos( wgMod( add( sub( mul( float( 11.023132 ), dot( vec2( -0.8568888, -0.5155014 ), world_position_xz ) ), mul( float( 10.3988905 ), time ) ), float( 4.1 ) ), float( 6.2831855 ) ) ) ) ) ).toConst( 'tmp_3' );
		const world_normal = normalize( vec3( negate( tmp_3.x ), float( 1.0 ), negate( tmp_3.y ) ) ).toConst( 'world_normal' );
		// inlined refraction (defined at watergraph/nodes/extinction.py:64)
		const world_normal_xz = world_normal.xz.toConst( 'world_normal_xz' );
		const tmp_4 = add( project_to_uv_out, mul( world_normal_xz, refraction_offset ) ).toConst( 'tmp_4' );
		// inlined backdrop_position (defined at watergraph/nodes/extinction.py:30)
		const scene_depth_texel = wgDepthAt( sceneDepth, tmp_4 );
		const backdrop_position_out = wgViewFromDepth( tmp_4, scene_depth_texel, inverseProjection ).toConst( 'backdrop_position_out' );
		// inlined refraction (defined at watergraph/nodes/extinction.py:64)
		const choice = select( lessThan( backdrop_position_out.z, viewPosition.z ), tmp_4, project_to_uv_out ).toConst( 'choice' );
		const scene_depth_texel_2 = wgDepthAt( sceneDepth, choice );
		const scene_color_texel = sceneColor.sample( wgTextureUv( choice ) );
		const tmp_5 = scene_color_texel.xyz.toConst( 'tmp_5' );
		// inlined transmittance (defined at watergraph/nodes/extinction.py:50)
		const transmittance_out = exp( mul( negate( extinction ), distance( wgViewFromDepth( choice, scene_depth_texel_2, inverseProjection ), viewPosition ) ) ).toConst( 'transmittance_out' );
		// inlined refraction (defined at watergraph/nodes/extinction.py:64)
		const refracted = select( greaterThanEqual( scene_depth_texel_2, float( 1.0 ) ), tmp_5, add( mul( tmp_5, transmittance_out ), mul( fog_color, sub( float( 1.0 ), transmittance_out ) ) ) ).toConst( 'refracted' );
		// inlined reflection_uv (defined at watergraph/nodes/reflector.py:26)
		const reflection_uv_out = add( vec2( sub( float( 1.0 ), project_to_uv_out.x ), project_to_uv_out.y ), mul( world_normal_xz, mul( distortion_strength, add( float( 0.001 ), div( float( 1.0 ), length( viewPosition ) ) ) ) ) ).toConst( 'reflection_uv_out' );
		// inlined planar_reflection (defined at watergraph/nodes/reflector.py:43)
		const reflection_texel = reflection.sample( wgTextureUv( reflection_uv_out ) );
		const reflected = reflection_texel.xyz.toConst( 'reflected' );
		// inlined f0_from_ior (defined at watergraph/nodes/fresnel.py:15)
		const tmp_6 = div( sub( ior, float( 1.0 ) ), add( ior, float( 1.0 ) ) ).toConst( 'tmp_6' );
		const f0_from_ior_out = mul( tmp_6, tmp_6 ).toConst( 'f0_from_ior_out' );
		// inlined world_to_view_direction (defined at watergraph/nodes/projection.py:26)
		const normal_ = normalize( mul( viewMatrix, vec4( world_normal, float( 0.0 ) ) ).xyz ).toConst( 'normal_' );
		// inlined fresnel_schlick (defined at watergraph/nodes/fresnel.py:29)
		const fresnel = add( f0_from_ior_out, mul( sub( float( 1.0 ), f0_from_ior_out ), pow( sub( float( 1.0 ), saturate( dot( negate( normalize( viewPosition ) ), normal_ ) ) ), float( 5.0 ) ) ) ).toConst( 'fresnel' );
		const scene_color_texel_2 = sceneColor.sample( wgTextureUv( screenUv ) );
		return vec4( select( greaterThan( length( viewNormal ), float( 0.5 ) ), mix( refracted, reflected, fresnel ), scene_color_texel_2.xyz ), float( 1.0 ) );
	} )();

	return { colorNode, uniforms: wgStrictUniforms( uniforms, 'createMirrorLake' ) };
}
