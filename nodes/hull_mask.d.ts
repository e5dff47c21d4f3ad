// Types of hull_mask.js: the hull mask for three.js (see the top of that file).
import type { BufferGeometry, Camera, DepthTexture, Mesh, MeshBasicNodeMaterial, Object3D, RenderTarget, Renderer, Scene } from 'three/webgpu';

/** The layer the hull volumes live on: the main camera does not draw them, renderHullMask draws only them. */
export const HULL_MASK_LAYER: 31;

/** What createHullMask returns: the depth target the water's `hullDepth` reads (`texture( mask.depthTexture )`). */
export interface HullMask {
	target: RenderTarget;
	depthTexture: DepthTexture;
	/** The depth-only material the volumes are drawn with. */
	material: MeshBasicNodeMaterial;
	setSize( width: number, height: number ): void;
	dispose(): void;
}

/** A render target with a float depth texture, the size of the view the water is drawn in. */
export function createHullMask( width: number, height: number ): HullMask;

/**
 * A closed prism: the convex outline `[[x, z], ...]` (m, body space, any order) from `bottom` to
 * `top` (m), both ends capped, wound counter-clockwise seen from outside.
 */
export function hullVolumeGeometry( outline: ReadonlyArray<readonly [ number, number ]>, bottom: number, top: number ): BufferGeometry;

/** Adds the volume to `parent` (the boat: it follows its pose) on HULL_MASK_LAYER only; returns the mesh. */
export function addHullVolume( parent: Object3D, geometry: BufferGeometry ): Mesh;

/** Renders the depth of everything on HULL_MASK_LAYER seen by `camera` into `mask.target` (cleared to 1). */
export function renderHullMask( renderer: Renderer, scene: Scene, camera: Camera, mask: HullMask ): void;
