// watergraph 0.1.0: types of graph 'convention_probe' from tests/op_graphs.py:124
// three 0.187.0, @types/three 0.187.0. Generated: edit the Python graph, not this file.

import type { Node, TextureNode } from 'three/webgpu';

/** The three.js release this module was generated for and tested against. */
export declare const THREE_VERSION: '0.187.0';

/** The inputs of createConventionProbe: each defaults to the matching three.js node unless marked required. */
export interface Options {
	/** color texture node. */
	gradient: TextureNode;
	/** builtin screen_uv; default: vec2( screenUV.x, oneMinus( screenUV.y ) ) */
	screenUv?: Node<'vec2'>;
}

/** The uniforms of 'convention_probe': set `.value` to drive them. */
export interface Uniforms {
}

export interface Result {
	/** The graph's colour, for a NodeMaterial's colorNode. */
	colorNode: Node<'vec4'>;
	uniforms: Uniforms;
}

/** screen_uv in red/green; in blue/alpha the gradient texture sampled at the centre of the texel */
export declare function createConventionProbe( options: Options ): Result;
