// watergraph 0.1.0: graph 'family_array' from tests/op_graphs.py:135
// target: three.js TSL, three 0.187.0 (r187). Generated code: edit the Python graph, not this file.
// Uniform arrays: a weighted sum over a loop index that runs past the end (clamped), a per-pixel

import { REVISION, Vector2, Vector3, Vector4 } from 'three';
import { Const, Fn, Loop, Var, add, clamp, float, int, mul, oneMinus, screenUV, sub, uniformArray, vec2, vec4 } from 'three/tsl';

/** The three.js release this module was generated for and tested against. */
export const THREE_VERSION = '0.187.0';
const wgRevisionCheck = { done: false };

/**
 * Builds the 'family_array' graph. Every input defaults to the matching three.js node; pass your
 * own nodes to override them. Returns the colour node and the uniforms (drive them with `.value`).
 */
export function createFamilyArray( {
	screenUv = vec2( screenUV.x, oneMinus( screenUV.y ) ),  // builtin screen_uv
} = {} ) {

	if ( ! wgRevisionCheck.done && REVISION !== '187' ) console.warn( 'createFamilyArray: generated for three r187 (0.187.0), running r' + REVISION );
	wgRevisionCheck.done = true;

	const uniforms = {
		points: uniformArray( [ new Vector4( 0.1, 0.2, 0.3, 0.4 ), new Vector4( 0.5, 0.1, 0.9, 0.2 ), new Vector4( 0.3, 0.7, 0.2, 0.6 ), new Vector4( 0.8, 0.4, 0.6, 0.1 ), new Vector4( 0.2, 0.9, 0.5, 0.7 ) ], 'vec4' ).setName( 'wg_points' ),  // five RGBA points
		shifts: uniformArray( [ new Vector2( 0.05, -0.05 ), new Vector2( 0.1, 0.02 ) ], 'vec2' ).setName( 'wg_shifts' ),
		tints: uniformArray( [ new Vector3( 0.1, 0.0, 0.2 ), new Vector3( 0.0, 0.15, 0.05 ) ], 'vec3' ).setName( 'wg_tints' ),
		weights: uniformArray( [ 0.5, 0.3, 0.2 ], 'float' ).setName( 'wg_weights' ),  // blend weights
	};
	const points = uniforms.points;
	const shifts = uniforms.shifts;
	const tints = uniforms.tints;
	const weights = uniforms.weights;

	const colorNode = Fn( () => {
		// loop 'weighted' at tests/op_graphs.py:148: at most 7 iterations
		const acc = Var( vec4( 0.0 ), 'acc' );
		Loop( { start: int( 0 ), end: int( 7 ), type: 'int', condition: '<', name: 'i' }, ( { i } ) => {
			const acc_next = Const( add( acc, mul( points.element( clamp( i, int( 0 ), int( 4 ) ) ), weights.element( clamp( i, int( 0 ), int( 2 ) ) ) ) ), 'acc_next' );
			acc.assign( acc_next );
		} );
		const screen_uv_y = Const( screenUv.y, 'screen_uv_y' );
		return add( add( add( mul( points.element( clamp( sub( int( mul( screenUv.x, float( 7.0 ) ) ), int( 1 ) ), int( 0 ), int( 4 ) ) ), float( 0.5 ) ), mul( acc, float( 0.2 ) ) ), vec4( add( tints.element( int( 1 ) ), mul( tints.element( int( 0 ) ), screen_uv_y ) ), float( 0.0 ) ) ), vec4( add( mul( shifts.element( int( 0 ) ), screen_uv_y ), shifts.element( int( 1 ) ) ), float( 0.0 ), float( 0.0 ) ) );
	} )();

	return { colorNode, uniforms };
}
