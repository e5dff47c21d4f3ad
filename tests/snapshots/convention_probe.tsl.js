// watergraph 0.1.0: graph 'convention_probe' from tests/op_graphs.py:124
// target: three.js TSL, three 0.187.0 (r187). Generated code: edit the Python graph, not this file.
// screen_uv in red/green; in blue/alpha the gradient texture sampled at the centre of the texel

import { REVISION } from 'three';
import { Fn, add, div, float, floor, mul, oneMinus, screenUV, textureSize, vec2, vec4 } from 'three/tsl';
/** @import { Node, TextureNode } from 'three/webgpu' */
/** @import { Options, Result } from './convention_probe.tsl.js' */

/** The three.js release this module was generated for and tested against. */
export const THREE_VERSION = '0.187.0';
const wgRevisionCheck = { done: false };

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

/**
 * Builds the 'convention_probe' graph. Every input defaults to the matching three.js node; pass your
 * own nodes to override them. Returns the colour node and the uniforms (drive them with `.value`).
 *
 * @param {Partial<Options>} [options] the inputs (types: the .tsl.d.ts beside this file)
 * @returns {Result}
 */
export function createConventionProbe( {
	gradient,  // color texture node
	screenUv = vec2( screenUV.x, oneMinus( screenUV.y ) ),  // builtin screen_uv
} = {} ) {

	if ( ! wgRevisionCheck.done && REVISION !== '187' ) console.warn( 'createConventionProbe: generated for three r187 (0.187.0), running r' + REVISION );
	wgRevisionCheck.done = true;

	if ( gradient === undefined ) throw new Error( 'createConventionProbe: the texture node `gradient` is required' );

	const uniforms = {
	};

	const colorNode = Fn( () => {
		const tmp = vec2( wgTextureSize( gradient ) ).toConst( 'tmp' );
		const gradient_texel = gradient.sample( wgTextureUv( div( add( floor( mul( screenUv, tmp ) ), float( 0.5 ) ), tmp ) ) );
		return vec4( screenUv.x, screenUv.y, gradient_texel.x, gradient_texel.y );
	} )();

	return { colorNode, uniforms: wgStrictUniforms( uniforms, 'createConventionProbe' ) };
}
