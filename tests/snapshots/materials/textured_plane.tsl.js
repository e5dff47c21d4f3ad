// watergraph 0.1.0: material 'textured_plane' from tests/stage_graphs.py:27
// target: three.js TSL, three 0.187.0 (r187). Generated code: edit the Python graph, not this file.
// An undisplaced plane showing a texture at its interpolated uv, darkened along screen x.

import { REVISION } from 'three';
import { Fn, add, float, mul, oneMinus, positionGeometry, screenUV, sub, uv as threeUv, varying, vec2, vec4 } from 'three/tsl';
/** @import { Node } from 'three/webgpu' */
/** @import { Options, Result } from './textured_plane.tsl.js' */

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

// screen-oriented uv (origin bottom-left) to three.js texture coordinates (origin top-left):
// (u, 1 - v), exactly, written so that uv is read once (three.js gives a node read twice a temporary).
/** @type {( uv: Node<'vec2'> ) => Node<'vec2'>} */
const wgTextureUv = ( uv ) => add( mul( uv, vec2( 1.0, - 1.0 ) ), vec2( 0.0, 1.0 ) );

/**
 * Builds the 'textured_plane' material. Set the returned nodes on a NodeMaterial:
 * `material.positionNode = positionNode` (object space, as three.js expects),
 * `material.colorNode = colorNode`. Every input defaults to the matching three.js node.
 *
 * @param {Partial<Options>} [options] the inputs (types: the .tsl.d.ts beside this file)
 * @returns {Result}
 */
export function createTexturedPlane( {
	picture,  // color texture node: any colour texture
	screenUv = vec2( screenUV.x, oneMinus( screenUV.y ) ),  // builtin screen_uv
	vertexPosition = positionGeometry,  // builtin vertex_position
	vertexUv = threeUv(),  // builtin vertex_uv
} = {} ) {

	if ( ! wgRevisionCheck.done && REVISION !== '187' ) console.warn( 'createTexturedPlane: generated for three r187 (0.187.0), running r' + REVISION );
	wgRevisionCheck.done = true;

	if ( picture === undefined ) throw new Error( 'createTexturedPlane: the texture node `picture` is required' );

	const uniforms = {
	};

	// The vertex stage: three.js builds these nodes into its vertex shader (positionNode, varying()).
	const positionNode = vertexPosition;
	const v_vertex_uv = varying( vertexUv, 'v_vertex_uv' );

	// The fragment stage.
	const colorNode = Fn( () => {
		const picture_texel = picture.sample( wgTextureUv( v_vertex_uv ) );
		return vec4( mul( picture_texel.xyz, sub( float( 1.0 ), mul( float( 0.5 ), screenUv.x ) ) ), float( 1.0 ) );
	} )();

	return { positionNode, colorNode, uniforms: wgStrictUniforms( uniforms, 'createTexturedPlane' ) };
}
