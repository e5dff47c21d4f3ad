// watergraph 0.1.0: types of graph 'family_array' from tests/op_graphs.py:135
// three 0.187.0, @types/three 0.187.0. Generated: edit the Python graph, not this file.

import type { Node, UniformArrayNode } from 'three/webgpu';

/** The three.js release this module was generated for and tested against. */
export declare const THREE_VERSION: '0.187.0';

/** The inputs of createFamilyArray: each defaults to the matching three.js node unless marked required. */
export interface Options {
	/** builtin screen_uv; default: vec2( screenUV.x, oneMinus( screenUV.y ) ) */
	screenUv?: Node<'vec2'>;
}

/** The uniforms of 'family_array': set `.value` to drive them. */
export interface Uniforms {
	/** five RGBA points; vec4[5]: set the elements of `.array` */
	points: UniformArrayNode<'vec4'>;
	/** vec2[2]: set the elements of `.array` */
	shifts: UniformArrayNode<'vec2'>;
	/** vec3[2]: set the elements of `.array` */
	tints: UniformArrayNode<'vec3'>;
	/** blend weights; float[3]: set the elements of `.array` */
	weights: UniformArrayNode<'float'>;
}

export interface Result {
	/** The graph's colour, for a NodeMaterial's colorNode. */
	colorNode: Node<'vec4'>;
	uniforms: Uniforms;
}

/** Uniform arrays: a weighted sum over a loop index that runs past the end (clamped), a per-pixel */
export declare function createFamilyArray( options?: Options ): Result;
