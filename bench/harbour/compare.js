// One page, one harbour (the browser demo's ?water=harbour scene: ground, island, boat, SkyMesh sky),
// two waters on the same sea: the emitted harbour_water material with its hull-mask pass, and three.js's
// own WaterMesh (its sky the same SkyMesh). window.wgCompareHarbour( { backend, rounds } ) returns the
// frame times, measured alternately, one frame of each per round, each followed by a 1-pixel read-back
// (so the GPU's work is inside the time).

import * as THREE from 'three/webgpu';
import { WaterMesh } from 'three/addons/objects/WaterMesh.js';
import { addHarbour } from '/site/harbour.js';

function normalTexture( size ) {

	// A tileable ripple normal map (RGB = 0.5 + 0.5 n) for WaterMesh's waterNormals.
	const data = new Uint8Array( size * size * 4 );
	for ( let y = 0; y < size; y ++ ) {

		for ( let x = 0; x < size; x ++ ) {

			const u = ( x + 0.5 ) / size * 2 * Math.PI, v = ( y + 0.5 ) / size * 2 * Math.PI;
			const dx = 0.35 * Math.cos( 3 * u + 2 * v ) + 0.2 * Math.cos( 5 * u - v );
			const dy = 0.25 * Math.sin( 2 * u - 3 * v ) - 0.15 * Math.cos( u + 4 * v );
			const length = Math.hypot( dx, dy, 1 );
			const i = 4 * ( y * size + x );
			data[ i ] = Math.round( 255 * ( 0.5 - 0.5 * dx / length ) );
			data[ i + 1 ] = Math.round( 255 * ( 0.5 - 0.5 * dy / length ) );
			data[ i + 2 ] = Math.round( 255 * ( 0.5 + 0.5 / length ) );
			data[ i + 3 ] = 255;

		}

	}

	const map = new THREE.DataTexture( data, size, size, THREE.RGBAFormat );
	map.wrapS = map.wrapT = THREE.RepeatWrapping;
	map.magFilter = map.minFilter = THREE.LinearFilter;
	map.needsUpdate = true;
	return map;

}

window.wgCompareHarbour = async ( { backend, rounds = 20 } ) => {

	const canvas = document.getElementById( 'view' );
	const renderer = new THREE.WebGPURenderer( { canvas, antialias: false, forceWebGL: backend === 'webgl2' } );
	renderer.setPixelRatio( 1 );
	renderer.setSize( canvas.width, canvas.height, false );
	await renderer.init();
	const actual = renderer.backend.isWebGPUBackend ? 'webgpu' : 'webgl2';
	if ( actual !== backend ) throw new Error( `asked for ${ backend }, three.js runs ${ actual }` );

	const scene = new THREE.Scene();
	const camera = new THREE.PerspectiveCamera( 50, canvas.width / canvas.height, 0.1, 100 );
	const harbour = await addHarbour( { renderer, scene, camera, frozenTime: 1.25, demo: {} } );
	// WaterMesh on a plane as large as the clipmap's reach, its reflector at the same resolution, the sun
	// where the harbour's is
	const waterMesh = new WaterMesh( new THREE.PlaneGeometry( 256, 256 ), { waterNormals: normalTexture( 256 ), resolutionScale: 1 } );
	waterMesh.rotation.x = - Math.PI / 2;
	waterMesh.sunDirection.value.copy( harbour.uniforms.sunDirection.value );
	scene.add( waterMesh );

	const target = new THREE.RenderTarget( canvas.width, canvas.height, { type: THREE.HalfFloatType } );
	const frames = {
		harbour: { show: () => { harbour.water.visible = true; waterMesh.visible = false; }, draw: harbour.draw },
		watermesh: { show: () => { harbour.water.visible = false; waterMesh.visible = true; }, draw: () => renderer.render( scene, camera ) },
	};
	const frame = async ( name ) => {

		frames[ name ].show();
		const start = performance.now();
		frames[ name ].draw();
		await renderer.readRenderTargetPixelsAsync( target, 0, 0, 1, 1 );
		return performance.now() - start;

	};

	renderer.setRenderTarget( target );
	for ( const name of Object.keys( frames ) ) for ( let i = 0; i < 2; i ++ ) await frame( name );  // compile, settle
	const times = { harbour: [], watermesh: [] };
	for ( let round = 0; round < rounds; round ++ ) {

		for ( const name of round % 2 === 0 ? [ 'harbour', 'watermesh' ] : [ 'watermesh', 'harbour' ] ) times[ name ].push( await frame( name ) );

	}

	renderer.setRenderTarget( null );
	return { backend: actual, revision: THREE.REVISION, times };

};

window.wgCompareReady = true;
