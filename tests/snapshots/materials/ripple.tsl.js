// watergraph 0.1.0: material 'ripple' from tests/stage_graphs.py:14
// target: three.js TSL, three 0.187.0 (r187). Generated code: edit the Python graph, not this file.
// A plane displaced by a ripple; colour from its height and its view-space normal.

import { REVISION } from 'three';
import { Fn, add, cameraViewMatrix, cos, float, modelWorldMatrix, mul, negate, normalize, positionGeometry, saturate, sin, time as threeTime, transformNormalToView, uniform, varying, vec3, vec4 } from 'three/tsl';
/** @import { Node } from 'three/webgpu' */
/** @import { Options, Result } from './ripple.tsl.js' */

/** The three.js release this module was generated for and tested against. */
export const THREE_VERSION = '0.187.0';
const wgRevisionCheck = { done: false };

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

/**
 * Builds the 'ripple' material. Set the returned nodes on a NodeMaterial:
 * `material.positionNode = positionNode` (object space, as three.js expects),
 * `material.normalNode = normalNode` (view space),
 * `material.colorNode = colorNode`. Every input defaults to the matching three.js node.
 *
 * @param {Options} [options] the inputs (types: the .tsl.d.ts beside this file)
 * @returns {Result}
 */
export function createRipple( {
	modelMatrix = modelWorldMatrix,  // builtin model_matrix
	time = threeTime,  // builtin time
	vertexPosition = positionGeometry,  // builtin vertex_position
	viewMatrix = cameraViewMatrix,  // builtin view
} = {} ) {

	if ( ! wgRevisionCheck.done && REVISION !== '187' ) console.warn( 'createRipple: generated for three r187 (0.187.0), running r' + REVISION );
	wgRevisionCheck.done = true;

	const uniforms = {
		tint: uniform( vec3( 0.1, 0.4, 0.6 ) ).setName( 'wg_tint' ),  // water tint
	};
	const tint = uniforms.tint;

	// ripple_height (defined at tests/stage_graphs.py:8): A travelling sine ripple, 0.1 m high.
	const ripple_height = Fn( ( /** @type {[ Node<'float'>, Node<'float'> ]} */ [ x, time_ ] ) => {
		return mul( float( 0.1 ), sin( add( mul( float( 2.0 ), x ), time_ ) ) );
	}, { name: 'ripple_height', type: 'float', inputs: [ { name: 'x', type: 'float' }, { name: 'time_', type: 'float' } ] } );

	// The vertex stage: three.js builds these nodes into its vertex shader (positionNode, varying()).
	const vertex_position_x = vertexPosition.x;
	const height = ripple_height( vertex_position_x, time );
	const position_ = vec3( vertex_position_x, add( vertexPosition.y, height ), vertexPosition.z );
	const normal_ = normalize( vec3( negate( mul( float( 0.2 ), cos( add( mul( float( 2.0 ), vertex_position_x ), time ) ) ) ), float( 1.0 ), float( 0.0 ) ) );
	const view_normal = normalize( mul( viewMatrix, mul( modelMatrix, vec4( normal_, float( 0.0 ) ) ) ).xyz );
	const positionNode = position_;
	const v_view_normal = varying( view_normal, 'v_view_normal' );
	const v_interpolated = varying( vec3( mul( height, float( 2.0 ) ) ), 'v_interpolated' );
	const normalNode = normalize( transformNormalToView( varying( normal_, 'v_wg_normal' ) ) );

	// The fragment stage.
	const colorNode = Fn( () => {
		return vec4( add( mul( tint, add( float( 0.4 ), mul( float( 0.6 ), saturate( normalize( v_view_normal ).z ) ) ) ), v_interpolated ), float( 1.0 ) );
	} )();

	return { positionNode, normalNode, colorNode, uniforms: wgStrictUniforms( uniforms, 'createRipple' ) };
}
