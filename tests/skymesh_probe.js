// Renders three.js's own SkyMesh (r187, TSL) into float render targets, for tests/test_sky_skymesh.py.
//
// One job: a backend ('webgpu' | 'webgl2') and a list of views, each a SkyMesh setting (sun vector,
// turbidity, rayleigh, mieCoefficient, mieDirectionalG) and a camera (vertical fov, size, look
// direction). The sky box is drawn from a camera at the origin into an RGBA float target, so the
// colour node's output comes back as the float32 values it computed: a render target that is not the
// renderer's output gets no tone mapping and no output colour-space conversion. Each view returns
// its pixels (base64 float32, rows in the backend's read-back order), the view direction SkyMesh's
// colour node saw at each pixel (rendered by a sibling material on SkyMesh's own vertex node), and the
// camera's matrixWorld and projectionMatrixInverse (for the exact pixel-centre directions).

import * as THREE from 'three/webgpu';
import { cameraPosition, normalize, positionWorld, vec4 } from 'three/tsl';
import { SkyMesh } from '/three/examples/jsm/objects/SkyMesh.js';

function encode( floats ) {

	const bytes = new Uint8Array( floats.buffer, floats.byteOffset, floats.byteLength );
	let text = '';
	for ( let i = 0; i < bytes.length; i += 0x8000 ) text += String.fromCharCode( ...bytes.subarray( i, i + 0x8000 ) );
	return btoa( text );

}

export async function renderSkyMesh( job ) {

	const renderer = new THREE.WebGPURenderer( { forceWebGL: job.backend === 'webgl2', antialias: false } );
	await renderer.init();
	const actual = renderer.backend.isWebGPUBackend ? 'webgpu' : 'webgl2';
	if ( actual !== job.backend ) throw new Error( `three.js started its ${ actual } backend, not ${ job.backend }` );
	renderer.toneMapping = THREE.NoToneMapping;

	const sky = new SkyMesh();
	sky.scale.setScalar( 1000 );
	sky.cloudCoverage.value = 0;  // r187's cloud layer is not part of the scattering model
	const scene = new THREE.Scene();
	scene.add( sky );
	// The same box through SkyMesh's own vertex node, coloured with the direction its colour node
	// computes (normalize( positionWorld - cameraPosition )): the rasteriser's view directions.
	// Encoded as 0.5 + 0.5 d, since the material's output clamps negative colours to 0.
	const skyMaterial = sky.material;
	const probe = new THREE.NodeMaterial();
	probe.side = THREE.BackSide;
	probe.depthWrite = false;
	probe.vertexNode = sky.material.vertexNode;
	probe.colorNode = vec4( normalize( positionWorld.sub( cameraPosition ) ).mul( 0.5 ).add( 0.5 ), 1.0 );

	const results = [];
	for ( const view of job.views ) {

		sky.sunPosition.value.fromArray( view.sun );
		sky.turbidity.value = view.turbidity;
		sky.rayleigh.value = view.rayleigh;
		sky.mieCoefficient.value = view.mieCoefficient;
		sky.mieDirectionalG.value = view.mieDirectionalG;
		sky.showSunDisc.value = 1;

		const camera = new THREE.PerspectiveCamera( view.fov, view.width / view.height, 0.1, 10000 );
		camera.lookAt( new THREE.Vector3().fromArray( view.look ) );
		camera.updateMatrixWorld( true );

		const target = new THREE.RenderTarget( view.width, view.height, { type: THREE.FloatType, format: THREE.RGBAFormat, depthBuffer: false } );
		target.texture.minFilter = target.texture.magFilter = THREE.NearestFilter;
		renderer.setRenderTarget( target );
		sky.material = skyMaterial;
		renderer.render( scene, camera );
		const pixels = await renderer.readRenderTargetPixelsAsync( target, 0, 0, view.width, view.height );
		sky.material = probe;
		renderer.render( scene, camera );
		const directions = await renderer.readRenderTargetPixelsAsync( target, 0, 0, view.width, view.height );
		renderer.setRenderTarget( null );
		target.dispose();
		results.push( {
			pixels: encode( new Float32Array( pixels ) ),
			directions: encode( new Float32Array( directions ) ),
			rowOrder: actual === 'webgpu' ? 'top-first' : 'bottom-first',
			matrixWorld: camera.matrixWorld.elements.slice(),
			projectionMatrixInverse: camera.projectionMatrixInverse.elements.slice(),
		} );

	}

	sky.geometry.dispose();
	skyMaterial.dispose();
	probe.dispose();
	renderer.dispose();
	return results;

}
