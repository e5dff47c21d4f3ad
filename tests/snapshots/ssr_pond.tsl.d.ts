// watergraph 0.1.0: types of graph 'ssr_pond' from watergraph/examples/ssr_pond.py:20
// three 0.187.0, @types/three 0.187.0. Generated: edit the Python graph, not this file.

import type { Node, TextureNode, UniformNode, Vector3 } from 'three/webgpu';

/** The three.js release this module was generated for and tested against. */
export declare const THREE_VERSION: '0.187.0';

/** The inputs of createSsrPond: each defaults to the matching three.js node unless marked required. */
export interface Options {
	/** color texture node: the scene rendered without water. Default: the renderer's viewport texture. */
	sceneColor?: TextureNode;
	/** depth texture node: window depth of the scene without water, in [0, 1]. Default: the renderer's viewport texture. */
	sceneDepth?: TextureNode;
	/** builtin camera_near; default: cameraNear */
	cameraNear?: Node<'float'>;
	/** builtin inverse_projection; default: cameraProjectionMatrixInverse */
	inverseProjection?: Node<'mat4'>;
	/** builtin projection; default: cameraProjectionMatrix */
	projection?: Node<'mat4'>;
	/** builtin resolution; default: screenSize */
	resolution?: Node<'vec2'>;
	/** builtin screen_uv; default: vec2( screenUV.x, oneMinus( screenUV.y ) ) */
	screenUv?: Node<'vec2'>;
	/** builtin time; default: time */
	time?: Node<'float'>;
	/** builtin view; default: cameraViewMatrix */
	viewMatrix?: Node<'mat4'>;
	/** builtin view_normal; default: normalView */
	viewNormal?: Node<'vec3'>;
	/** builtin view_position; default: positionView */
	viewPosition?: Node<'vec3'>;
	/** builtin world_position; default: positionWorld */
	worldPosition?: Node<'vec3'>;
}

/** The uniforms of 'ssr_pond': set `.value` to drive them. */
export interface Uniforms {
	/** absorption per channel, 1/m */
	extinction: UniformNode<'vec3', Vector3>;
	/** in-scattered water colour */
	fogColor: UniformNode<'vec3', Vector3>;
	/** index of refraction of the water; range 1..2 */
	ior: UniformNode<'float', number>;
	/** refraction uv offset per normal.xz; range 0..0.2 */
	refractionOffset: UniformNode<'float', number>;
	/** fallback where SSR misses */
	skyColor: UniformNode<'vec3', Vector3>;
	/** longest reflected ray, m; range 1..100 */
	ssrMaxDistance: UniformNode<'float', number>;
	/** SSR stride control inside the 64-step cap; range 0.1..1 */
	ssrQuality: UniformNode<'float', number>;
	/** hit tolerance, pixels; range 0.5..16 */
	ssrThickness: UniformNode<'float', number>;
	/** scale of the analytic wave train; range 0..4 */
	waveAmplitude: UniformNode<'float', number>;
}

export interface Result {
	/** The graph's colour, for a NodeMaterial's colorNode. */
	colorNode: Node<'vec4'>;
	uniforms: Uniforms;
}

/** Screen-space-reflection water over the standard scene. */
export declare function createSsrPond( options?: Options ): Result;
