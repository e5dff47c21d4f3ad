// watergraph 0.1.0: types of material 'textured_plane' from tests/stage_graphs.py:27
// three 0.187.0, @types/three 0.187.0. Generated: edit the Python graph, not this file.

import type { Node, TextureNode } from 'three/webgpu';

/** The three.js release this module was generated for and tested against. */
export declare const THREE_VERSION: '0.187.0';

/** The inputs of createTexturedPlane: each defaults to the matching three.js node unless marked required. */
export interface Options {
	/** color texture node: any colour texture. */
	picture: TextureNode;
	/** builtin screen_uv; default: vec2( screenUV.x, oneMinus( screenUV.y ) ) */
	screenUv?: Node<'vec2'>;
	/** builtin vertex_position; default: positionGeometry */
	vertexPosition?: Node<'vec3'>;
	/** builtin vertex_uv; default: uv() */
	vertexUv?: Node<'vec2'>;
}

/** The uniforms of 'textured_plane': set `.value` to drive them. */
export interface Uniforms {
}

export interface Result {
	/** The displaced vertex position in object space, for a NodeMaterial's positionNode. */
	positionNode: Node<'vec3'>;
	/** The material's colour, for a NodeMaterial's colorNode. */
	colorNode: Node<'vec4'>;
	uniforms: Uniforms;
}

/** An undisplaced plane showing a texture at its interpolated uv, darkened along screen x. */
export declare function createTexturedPlane( options: Options ): Result;
