// Loads the demo's foam texture (examples/web/foam.png, written by make_foam_texture.py) for the
// foam nodes' required `foamTexture` input: a tiling pattern of foam cover in the red channel.
// The texels are data, not colour: no colour-space conversion, wrap REPEAT in both directions.

import * as THREE from 'three/webgpu';
import { texture } from 'three/tsl';

/**
 * Resolves to a `texture()` node holding the loaded foam texture, ready to pass as
 * `createX( { foamTexture } )`. Rejects (never resolves to an empty texture) if the file cannot load.
 */
export async function loadFoamTexture( url = new URL( './foam.png', import.meta.url ).href ) {

	const map = await new THREE.TextureLoader().loadAsync( url );
	map.colorSpace = THREE.NoColorSpace;
	map.wrapS = map.wrapT = THREE.RepeatWrapping;
	map.needsUpdate = true;
	return texture( map );

}
