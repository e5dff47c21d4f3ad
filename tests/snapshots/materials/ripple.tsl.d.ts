// watergraph 0.1.0: types of material 'ripple' from tests/stage_graphs.py:14
// three 0.187.0, @types/three 0.187.0. Generated: edit the Python graph, not this file.

import type { Node, UniformNode, Vector3 } from 'three/webgpu';

/** The three.js release this module was generated for and tested against. */
export declare const THREE_VERSION: '0.187.0';

/** The inputs of createRipple: each defaults to the matching three.js node unless marked required. */
export interface Options {
	/** builtin model_matrix; default: modelWorldMatrix */
	modelMatrix?: Node<'mat4'>;
	/** builtin time; default: time */
	time?: Node<'float'>;
	/** builtin vertex_position; default: positionGeometry */
	vertexPosition?: Node<'vec3'>;
	/** builtin view; default: cameraViewMatrix */
	viewMatrix?: Node<'mat4'>;
}

/** The uniforms of 'ripple': set `.value` to drive them. */
export interface Uniforms {
	/** water tint */
	tint: UniformNode<'vec3', Vector3>;
}

export interface Result {
	/** The displaced vertex position in object space, for a NodeMaterial's positionNode. */
	positionNode: Node<'vec3'>;
	/** The normal in view space, for a NodeMaterial's normalNode. */
	normalNode: Node<'vec3'>;
	/** The material's colour, for a NodeMaterial's colorNode. */
	colorNode: Node<'vec4'>;
	uniforms: Uniforms;
}

/** A plane displaced by a ripple; colour from its height and its view-space normal. */
export declare function createRipple( options?: Options ): Result;
