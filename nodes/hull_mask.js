// The hull mask for three.js: the depth of each hull's closed volume, rendered from the main camera,
// that a watergraph water material with a `hullDepth` input (watergraph.nodes.hull) reads to draw no
// water inside a boat (types: hull_mask.d.ts beside this file; both ship in the watergraph wheel,
// watergraph/nodes/). Use:
//
//   import { createHullMask, hullVolumeGeometry, addHullVolume, renderHullMask } from './hull_mask.js';
//   const mask = createHullMask( width, height );                 // a render target with a depth texture
//   addHullVolume( boat, hullVolumeGeometry( outline, -0.8, 0.6 ) ); // keel to gunwale, lid on; moves with the boat
//   const water = createHarbourWater( { hullDepth: texture( mask.depthTexture ) } );
//   // every frame, before the scene render (the volume is on its own layer: no other camera draws it):
//   renderHullMask( renderer, scene, camera, mask );
//
// The volume must be closed and cover the hull's opening: water behind its nearest face is dropped
// (inside the hull there must be none, and what lies behind the hull the hull itself hides).

import * as THREE from 'three/webgpu';

/** The layer the hull volumes live on: the main camera does not draw them, renderHullMask draws only them. */
export const HULL_MASK_LAYER = 31;

/** A render target with a float depth texture, the size of the view the water is drawn in. */
export function createHullMask( width, height ) {

	const depthTexture = new THREE.DepthTexture( width, height, THREE.FloatType );
	depthTexture.minFilter = depthTexture.magFilter = THREE.NearestFilter;
	const target = new THREE.RenderTarget( width, height, { depthBuffer: true, depthTexture } );
	const material = new THREE.MeshBasicNodeMaterial( { colorWrite: false } );  // depth only, front faces
	return {
		target, depthTexture, material,
		setSize( w, h ) { target.setSize( w, h ); },
		dispose() { target.dispose(); material.dispose(); },
	};

}

/**
 * A closed prism: the convex outline `[[x, z], ...]` (m, body space, any order) from `bottom` to
 * `top` (m), both ends capped, wound counter-clockwise seen from outside.
 */
export function hullVolumeGeometry( outline, bottom, top ) {

	const cx = outline.reduce( ( s, p ) => s + p[ 0 ], 0 ) / outline.length;
	const cz = outline.reduce( ( s, p ) => s + p[ 1 ], 0 ) / outline.length;
	const ring = [ ...outline ].sort( ( a, b ) => Math.atan2( a[ 1 ] - cz, a[ 0 ] - cx ) - Math.atan2( b[ 1 ] - cz, b[ 0 ] - cx ) );
	const positions = [];
	const triangle = ( a, b, c ) => positions.push( ...a, ...b, ...c );
	const n = ring.length;
	for ( let i = 0; i < n; i ++ ) {

		const [ x0, z0 ] = ring[ i ];
		const [ x1, z1 ] = ring[ ( i + 1 ) % n ];
		// increasing angle in (x, z) turns clockwise seen from +y, so the lid is wound c -> b -> a
		triangle( [ cx, top, cz ], [ x1, top, z1 ], [ x0, top, z0 ] );
		triangle( [ cx, bottom, cz ], [ x0, bottom, z0 ], [ x1, bottom, z1 ] );
		triangle( [ x0, bottom, z0 ], [ x1, top, z1 ], [ x1, bottom, z1 ] );
		triangle( [ x0, bottom, z0 ], [ x0, top, z0 ], [ x1, top, z1 ] );

	}

	const geometry = new THREE.BufferGeometry();
	geometry.setAttribute( 'position', new THREE.Float32BufferAttribute( positions, 3 ) );
	geometry.computeVertexNormals();
	return geometry;

}

/** Adds the volume to `parent` (the boat: it follows its pose) on HULL_MASK_LAYER only; returns the mesh. */
export function addHullVolume( parent, geometry ) {

	const volume = new THREE.Mesh( geometry, new THREE.MeshBasicNodeMaterial( { colorWrite: false } ) );
	volume.layers.set( HULL_MASK_LAYER );
	volume.frustumCulled = false;
	parent.add( volume );
	return volume;

}

/** Renders the depth of everything on HULL_MASK_LAYER seen by `camera` into `mask.target` (cleared to 1). */
export function renderHullMask( renderer, scene, camera, mask ) {

	const layers = camera.layers.mask;
	const { overrideMaterial, background } = scene;
	const previous = renderer.getRenderTarget();
	camera.layers.set( HULL_MASK_LAYER );
	scene.overrideMaterial = mask.material;
	scene.background = null;
	try {

		renderer.setRenderTarget( mask.target );
		renderer.clear();
		renderer.render( scene, camera );

	} finally {

		renderer.setRenderTarget( previous );
		camera.layers.mask = layers;
		scene.overrideMaterial = overrideMaterial;
		scene.background = background;

	}

}
