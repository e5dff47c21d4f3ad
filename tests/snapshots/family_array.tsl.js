// watergraph 0.1.0: graph 'family_array' from tests/op_graphs.py:135
// target: three.js TSL, three 0.187.0 (r187). Generated code: edit the Python graph, not this file.
// Uniform arrays: a weighted sum over a loop index that runs past the end (clamped), a per-pixel

import { REVISION, Vector2, Vector3, Vector4 } from 'three';
import { Fn, Loop, add, clamp, float, int, mul, oneMinus, screenUV, sub, uniformArray, vec2, vec4 } from 'three/tsl';
/** @import { Node, UniformArrayNode } from 'three/webgpu' */
/** @import { Options, Result } from './family_array.tsl.js' */

/** The three.js release this module was generated for and tested against. */
export const THREE_VERSION = '0.187.0';
const wgRevisionCheck = { done: false };

// An element of a uniformArray: three.js's UniformArrayElementNode has the array's element type;
// @types/three 0.187 declares it as Node<string>, so each element type the module reads has one
// typed read (a cast through unknown, stating the type three.js gives it).
/** @type {( array: UniformArrayNode<'float'>, index: Node<'int'> ) => Node<'float'>} */
const wgElementFloat = ( array, index ) => /** @type {Node<'float'>} */ ( /** @type {unknown} */ ( array.element( index ) ) );
/** @type {( array: UniformArrayNode<'vec2'>, index: Node<'int'> ) => Node<'vec2'>} */
const wgElementVec2 = ( array, index ) => /** @type {Node<'vec2'>} */ ( /** @type {unknown} */ ( array.element( index ) ) );
/** @type {( array: UniformArrayNode<'vec3'>, index: Node<'int'> ) => Node<'vec3'>} */
const wgElementVec3 = ( array, index ) => /** @type {Node<'vec3'>} */ ( /** @type {unknown} */ ( array.element( index ) ) );
/** @type {( array: UniformArrayNode<'vec4'>, index: Node<'int'> ) => Node<'vec4'>} */
const wgElementVec4 = ( array, index ) => /** @type {Node<'vec4'>} */ ( /** @type {unknown} */ ( array.element( index ) ) );

// min, max and clamp of integers: three.js's MathNode takes them; @types/three 0.187 types them
// for float operands only (its own "TODO Allow int/uint"), so each integer signature the module uses
// is declared on an alias of three's function (a cast through unknown: the two types are unrelated).
const wgClampInt = /** @type {( a: Node<'int'>, b: Node<'int'>, c: Node<'int'> ) => Node<'int'>} */ ( /** @type {unknown} */ ( clamp ) );

// Loop from 0 to count - 1, its index named `name` in the shader and in the body's argument (three's
// LoopNode.js reads `name`; @types/three 0.187 does not declare it, so the range is passed as the
// type it declares: an upcast, not a cast to something it is not).
/** @type {( count: number, name: string, body: ( index: Record<string, Node<'int'>> ) => void ) => void} */
const wgLoop = ( count, name, body ) => {
	const range = { start: int( 0 ), end: int( count ), type: 'int', condition: '<', name };
	Loop( /** @type {{ start: Node<'int'>, end: Node<'int'> }} */ ( range ), body );
};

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
 * Builds the 'family_array' graph. Every input defaults to the matching three.js node; pass your
 * own nodes to override them. Returns the colour node and the uniforms (drive them with `.value`).
 *
 * @param {Options} [options] the inputs (types: the .tsl.d.ts beside this file)
 * @returns {Result}
 */
export function createFamilyArray( {
	screenUv = vec2( screenUV.x, oneMinus( screenUV.y ) ),  // builtin screen_uv
} = {} ) {

	if ( ! wgRevisionCheck.done && REVISION !== '187' ) console.warn( 'createFamilyArray: generated for three r187 (0.187.0), running r' + REVISION );
	wgRevisionCheck.done = true;

	const uniforms = {
		points: /** @type {UniformArrayNode<'vec4'>} */ ( uniformArray( [ new Vector4( 0.1, 0.2, 0.3, 0.4 ), new Vector4( 0.5, 0.1, 0.9, 0.2 ), new Vector4( 0.3, 0.7, 0.2, 0.6 ), new Vector4( 0.8, 0.4, 0.6, 0.1 ), new Vector4( 0.2, 0.9, 0.5, 0.7 ) ], 'vec4' ).setName( 'wg_points' ) ),  // five RGBA points
		shifts: /** @type {UniformArrayNode<'vec2'>} */ ( uniformArray( [ new Vector2( 0.05, -0.05 ), new Vector2( 0.1, 0.02 ) ], 'vec2' ).setName( 'wg_shifts' ) ),
		tints: /** @type {UniformArrayNode<'vec3'>} */ ( uniformArray( [ new Vector3( 0.1, 0.0, 0.2 ), new Vector3( 0.0, 0.15, 0.05 ) ], 'vec3' ).setName( 'wg_tints' ) ),
		weights: /** @type {UniformArrayNode<'float'>} */ ( uniformArray( [ 0.5, 0.3, 0.2 ], 'float' ).setName( 'wg_weights' ) ),  // blend weights
	};
	const points = uniforms.points;
	const shifts = uniforms.shifts;
	const tints = uniforms.tints;
	const weights = uniforms.weights;

	const colorNode = Fn( () => {
		// loop 'weighted' at tests/op_graphs.py:148: at most 7 iterations
		const acc = vec4( 0.0 ).toVar( 'acc' );
		wgLoop( 7, 'i', ( { i } ) => {
			const acc_next = add( acc, mul( wgElementVec4( points, wgClampInt( i, int( 0 ), int( 4 ) ) ), wgElementFloat( weights, wgClampInt( i, int( 0 ), int( 2 ) ) ) ) ).toConst( 'acc_next' );
			acc.assign( acc_next );
		} );
		const screen_uv_y = screenUv.y.toConst( 'screen_uv_y' );
		return add( add( add( mul( wgElementVec4( points, wgClampInt( sub( int( mul( screenUv.x, float( 7.0 ) ) ), int( 1 ) ), int( 0 ), int( 4 ) ) ), float( 0.5 ) ), mul( acc, float( 0.2 ) ) ), vec4( add( wgElementVec3( tints, int( 1 ) ), mul( wgElementVec3( tints, int( 0 ) ), screen_uv_y ) ), float( 0.0 ) ) ), vec4( add( mul( wgElementVec2( shifts, int( 0 ) ), screen_uv_y ), wgElementVec2( shifts, int( 1 ) ) ), float( 0.0 ), float( 0.0 ) ) );
	} )();

	return { colorNode, uniforms: wgStrictUniforms( uniforms, 'createFamilyArray' ) };
}
