// One page, one scene, one water plane: three.js's WaterMesh against the watergraph module that does
// what it does (tests/watermesh_like.py), on whichever three.js backend the caller asks for.
// window.wgCompare( options ) returns the fragment and vertex shaders three.js built for each, and
// frame times measured alternately, one frame of each per round (each frame is followed by a 1-pixel
// read-back, so the time is the GPU's too, not only the submission; see measure()).

import * as THREE from 'three/webgpu';
import { reflector, texture, uniform, vec3 } from 'three/tsl';
import { WaterMesh } from 'three/addons/objects/WaterMesh.js';

function normalTexture( size, flat ) {

	// A tileable ripple normal map (RGB = 0.5 + 0.5 n): the same texture object for both waters.
	const data = new Uint8Array( size * size * 4 );
	for ( let y = 0; y < size; y ++ ) {

		for ( let x = 0; x < size; x ++ ) {

			const u = ( x + 0.5 ) / size * 2 * Math.PI, v = ( y + 0.5 ) / size * 2 * Math.PI;
			const dx = flat ? 0 : 0.35 * Math.cos( 3 * u + 2 * v ) + 0.2 * Math.cos( 5 * u - v );
			const dy = flat ? 0 : 0.25 * Math.sin( 2 * u - 3 * v ) - 0.15 * Math.cos( u + 4 * v );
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

function buildScene() {

	const scene = new THREE.Scene();
	scene.background = new THREE.Color( 0.62, 0.74, 0.90 );
	scene.add( new THREE.AmbientLight( 0xffffff, 0.9 ) );
	const sun = new THREE.DirectionalLight( 0xffffff, 1.6 );
	sun.position.set( 4, 8, 4.5 );
	scene.add( sun );
	const boxes = [ [ [ 1.5, 0.2, - 4 ], [ 1, 2.3, 1 ], 0xcc2e26 ], [ [ - 3.5, 1, - 6.2 ], [ 0.4, 3.2, 0.4 ], 0x734d2e ],
		[ [ - 3.5, 2.15, - 6 ], [ 3.4, 0.9, 3.2 ], 0x338033 ], [ [ 0, 0.2, - 25 ], [ 80, 1.5, 28 ], 0x548c40 ] ];
	for ( const [ position, size, color ] of boxes ) {

		const mesh = new THREE.Mesh( new THREE.BoxGeometry( ...size ), new THREE.MeshLambertMaterial( { color } ) );
		mesh.position.set( ...position );
		scene.add( mesh );

	}

	return scene;

}

async function measure( renderer, scene, camera, target, waters, rounds, framesPerRound ) {

	// Frames of each water alternate, the order alternating too, so that both see the same load on a
	// shared machine. A round times framesPerRound frames of each and keeps each water's fastest: a
	// neighbour's burst only ever adds time, so the minimum is the frame's own cost; the two minima of
	// a round give one ratio.
	const names = Object.keys( waters );
	const times = Object.fromEntries( names.map( ( name ) => [ name, [] ] ) );
	const show = ( name ) => { for ( const other of names ) waters[ other ].visible = other === name; };
	// The frame ends when the GPU has drawn it. On WebGPU a 1-pixel read-back (mapAsync) says so. On
	// WebGL2, three.js's asynchronous read-back polls its fence once per requestAnimationFrame, which
	// rounds every frame up to a multiple of 16.7 ms (two waters in the same tick gave a ratio of
	// exactly 1): a synchronous 1-pixel readPixels waits for the same work without that rounding.
	const gl = renderer.backend.isWebGLBackend ? renderer.backend.gl : null;
	const pixel = new Uint8Array( 4 );
	const frame = async () => {

		const start = performance.now();
		renderer.render( scene, camera );
		if ( gl ) {

			gl.readPixels( 0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel );

		} else {

			await renderer.readRenderTargetPixelsAsync( target, 0, 0, 1, 1 );

		}

		return performance.now() - start;

	};

	renderer.setRenderTarget( target );
	for ( const name of names ) {  // not timed: compile, upload, settle

		show( name );
		for ( let i = 0; i < 2; i ++ ) await frame();

	}

	const error = gl ? gl.getError() : 0;  // a refused readPixels would not have waited for anything
	if ( error !== 0 ) throw new Error( `the WebGL2 read-back that ends a frame failed: GL error ${ error }` );

	for ( let round = 0; round < rounds; round ++ ) {

		const fastest = Object.fromEntries( names.map( ( name ) => [ name, Infinity ] ) );
		for ( let pass = 0; pass < framesPerRound; pass ++ ) {

			for ( const name of ( round * framesPerRound + pass ) % 2 === 0 ? names : [ ...names ].reverse() ) {

				show( name );
				fastest[ name ] = Math.min( fastest[ name ], await frame() );

			}

		}

		for ( const name of names ) times[ name ].push( fastest[ name ] );

	}

	renderer.setRenderTarget( null );
	return times;

}

window.wgCompare = async ( { backend, module, rounds = 30, framesPerRound = 1, resolutionScale = 0.5, flat = false,
	extras = {}, baseline = null, plain = false } ) => {

	const canvas = document.getElementById( 'view' );
	const renderer = new THREE.WebGPURenderer( { canvas, antialias: false, forceWebGL: backend === 'webgl2' } );
	renderer.setPixelRatio( 1 );
	renderer.setSize( canvas.width, canvas.height, false );
	await renderer.init();
	const actual = renderer.backend.isWebGPUBackend ? 'webgpu' : 'webgl2';
	if ( actual !== backend ) throw new Error( `asked for ${ backend }, three.js runs ${ actual }` );

	const scene = buildScene();
	const camera = new THREE.PerspectiveCamera( 50, canvas.width / canvas.height, 0.1, 200 );
	camera.position.set( 0, 2.2, 7 );
	camera.lookAt( 0, 0.2, - 4 );
	const normals = normalTexture( 256, flat );

	const waterMesh = new WaterMesh( new THREE.PlaneGeometry( 80, 80 ), { waterNormals: normals, resolutionScale } );
	waterMesh.rotation.x = - Math.PI / 2;
	scene.add( waterMesh );

	const emittedWater = async ( url ) => {

		const { createWatermeshLike } = await import( url );
		const mirror = reflector( { resolutionScale } );
		const built = createWatermeshLike( { waterNormals: texture( normals ), reflection: mirror } );
		const material = new THREE.NodeMaterial();
		material.colorNode = built.colorNode;
		material.opacityNode = uniform( 1.0 );  // WaterMesh reads its alpha uniform: the same here
		material.transparent = true;
		const mesh = new THREE.Mesh( new THREE.PlaneGeometry( 80, 80 ), material );
		mesh.rotation.x = - Math.PI / 2;
		mesh.add( mirror.target );
		scene.add( mesh );
		return mesh;

	};
	const waters = { watermesh: waterMesh, watergraph: await emittedWater( module ) };
	// An older build of the same fixture, timed in the same rounds (an A/B in one page).
	if ( baseline ) waters.baseline = await emittedWater( baseline );
	if ( plain ) {

		// The same plane in one flat colour, no reflector: what a frame costs without the water's shading
		// and its mirror pass, so that a ratio of whole frames can be read as a ratio of the water's part.
		const material = new THREE.NodeMaterial();
		material.colorNode = vec3( 0.2, 0.3, 0.4 );
		material.transparent = true;
		const mesh = new THREE.Mesh( new THREE.PlaneGeometry( 80, 80 ), material );
		mesh.rotation.x = - Math.PI / 2;
		scene.add( mesh );
		waters.plain = mesh;

	}

	const shaders = {};
	for ( const [ name, mesh ] of Object.entries( waters ) ) {

		for ( const other of Object.values( waters ) ) other.visible = other === mesh;
		const { fragmentShader, vertexShader } = await renderer.debug.getShaderAsync( scene, camera, mesh );
		shaders[ name ] = { fragment: fragmentShader, vertex: vertexShader };

	}

	// Other emitted modules (the examples), on the same plane: their generated shader sizes only.
	for ( const [ name, url ] of Object.entries( extras ) ) {

		const factory = Object.values( await import( url ) ).find( ( v ) => typeof v === 'function' );
		const extraMirror = reflector( { resolutionScale } );
		const extraMaterial = new THREE.NodeMaterial();
		extraMaterial.colorNode = factory( { reflection: extraMirror } ).colorNode;
		extraMaterial.transparent = true;
		const mesh = new THREE.Mesh( new THREE.PlaneGeometry( 80, 80 ), extraMaterial );
		mesh.rotation.x = - Math.PI / 2;
		mesh.add( extraMirror.target );
		scene.add( mesh );
		for ( const other of Object.values( waters ) ) other.visible = false;
		const { fragmentShader, vertexShader } = await renderer.debug.getShaderAsync( scene, camera, mesh );
		shaders[ name ] = { fragment: fragmentShader, vertex: vertexShader };
		scene.remove( mesh );

	}

	const target = new THREE.RenderTarget( canvas.width, canvas.height );
	const times = await measure( renderer, scene, camera, target, waters, rounds, framesPerRound );
	window.wgShow = async ( name ) => {

		for ( const [ other, mesh ] of Object.entries( waters ) ) mesh.visible = other === name;
		// The same moment for both pictures: both waters scroll with three.js's frame time.
		const frame = renderer._nodes.nodeFrame;
		frame.time = 1.25;
		frame.lastTime = performance.now();
		renderer.render( scene, camera );
		for ( let i = 0; i < 2; i ++ ) await new Promise( ( resolve ) => requestAnimationFrame( resolve ) );

	};
	return { backend: actual, revision: THREE.REVISION, shaders, times };

};

window.wgCompareReady = true;
