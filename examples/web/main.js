// The watergraph browser demo: a small scene whose water plane's material is the emitted TSL module.
// URL parameters (a link reproduces a view): water=mirror|ssr|boat|harbour|none, backend=webgpu|webgl2,
// time=<seconds> freezes the waves (for tests and screenshots), raw=0 hides the raw-shader panel,
// post=msaa|fxaa runs the lake frame's post-processing in a RenderPipeline: a 4x MSAA scene pass then
// fog (MSAA before fog), or a single-sampled scene pass, fog, then FXAA (FXAA after fog).

import * as THREE from 'three/webgpu';
import { pass, reflector, uniform } from 'three/tsl';
import { renderRawPanel } from './raw_panel.js';
import { addBoat } from './boat.js';
import { addHarbour } from './harbour.js';

const started = performance.now();
const params = new URLSearchParams( location.search );
const waterKind = params.get( 'water' ) ?? 'mirror';
const backendName = params.get( 'backend' ) ?? 'webgpu';
const frozenTime = params.has( 'time' ) ? Number( params.get( 'time' ) ) : null;
const post = params.get( 'post' ) ?? 'none';
const status = document.getElementById( 'status' );
const modules = { mirror: './generated/mirror_lake.tsl.js', ssr: './generated/ssr_pond.tsl.js' };

const demo = { ready: false, errors: [], water: waterKind, requestedBackend: backendName, post };
window.wgDemo = demo;

for ( const [ id, value ] of [ [ 'water', waterKind ], [ 'backend', backendName ], [ 'post', post ] ] ) {

	const select = document.getElementById( id );
	select.value = value;
	select.addEventListener( 'change', () => {

		params.set( id, select.value );
		location.search = params.toString();

	} );

}

function box( low, high, color, underside = null ) {

	const size = high.map( ( h, i ) => h - low[ i ] );
	const geometry = new THREE.BoxGeometry( ...size );
	const side = new THREE.MeshLambertMaterial( { color: new THREE.Color( ...color ) } );
	// BoxGeometry's material groups: +x, -x, +y, -y, +z, -z. The underside (-y) may have its own colour.
	const bottom = underside ? new THREE.MeshBasicMaterial( { color: new THREE.Color( ...underside ) } ) : side;
	const mesh = new THREE.Mesh( geometry, [ side, side, side, bottom, side, side ] );
	mesh.position.set( ...low.map( ( l, i ) => l + size[ i ] / 2 ) );
	return mesh;

}

function buildScene() {

	const scene = new THREE.Scene();
	scene.background = new THREE.Color( 0.62, 0.74, 0.90 );
	scene.add( new THREE.AmbientLight( 0xffffff, 0.9 ) );
	const sun = new THREE.DirectionalLight( 0xffffff, 1.6 );
	sun.position.set( 4, 8, 4.5 );
	scene.add( sun );

	const floor = new THREE.Mesh( new THREE.PlaneGeometry( 80, 80 ), new THREE.MeshLambertMaterial( { color: 0xd9c79a } ) );
	floor.rotation.x = - Math.PI / 2 + Math.atan( 0.15 );  // slopes down away from the camera, as the fixture floor
	floor.position.set( 0, - 1.25, 0 );
	scene.add( floor );
	scene.add( box( [ - 40, - 4, - 40 ], [ 40, 0.45, - 11 ], [ 0.33, 0.55, 0.25 ] ) );  // far bank
	scene.add( box( [ 1, - 1.5, - 4.5 ], [ 2, 0.8, - 3.5 ], [ 0.8, 0.18, 0.15 ] ) );  // red box in the water
	scene.add( box( [ - 2.6, - 1.6, - 2.2 ], [ - 1.6, - 0.7, - 1.2 ], [ 0.95, 0.8, 0.15 ] ) );  // yellow, under water
	scene.add( box( [ - 3.7, - 1, - 6.4 ], [ - 3.3, 2.2, - 6 ], [ 0.45, 0.3, 0.18 ] ) );  // tree trunk
	// The canopy overhangs the water; its underside is magenta and only a mirror can show it.
	scene.add( box( [ - 5.2, 1.7, - 7.6 ], [ - 1.8, 2.6, - 4.4 ], [ 0.2, 0.5, 0.2 ], [ 0.9, 0.15, 0.75 ] ) );
	return scene;

}

async function main() {

	const canvas = document.getElementById( 'three-view' );
	const renderer = new THREE.WebGPURenderer( { canvas, antialias: false, forceWebGL: backendName === 'webgl2' } );
	renderer.setPixelRatio( 1 );
	renderer.setSize( canvas.width, canvas.height, false );
	await renderer.init();
	demo.backend = renderer.backend.isWebGPUBackend ? 'webgpu' : 'webgl2';
	demo.threeRevision = THREE.REVISION;
	if ( demo.backend !== backendName ) throw new Error( `asked for ${ backendName }, three.js runs ${ demo.backend }` );

	const scene = waterKind === 'harbour' ? new THREE.Scene() : buildScene();  // the harbour builds its own
	const camera = new THREE.PerspectiveCamera( 50, canvas.width / canvas.height, 0.1, 100 );
	camera.position.set( 0, 2.2, 7 );
	camera.lookAt( 0, 0.2, - 4 );

	let uniforms = {};
	let water = null;
	let boat = null;
	let harbour = null;
	if ( waterKind === 'harbour' ) {

		harbour = await addHarbour( { renderer, scene, camera, frozenTime, demo } );  // ocean, island, boat, hull mask
		boat = harbour;
		water = harbour.water;
		uniforms = harbour.uniforms;
		window.wgDemoUniforms = uniforms;

	} else if ( waterKind === 'boat' ) {

		boat = await addBoat( { scene, frozenTime, demo } );  // displaced Gerstner water, a floating boat
		water = boat.water;
		uniforms = boat.uniforms;
		window.wgDemoUniforms = uniforms;

	} else if ( waterKind !== 'none' ) {

		const module = await import( modules[ waterKind ] );
		const factory = Object.values( module ).find( ( v ) => typeof v === 'function' );
		const inputs = {};
		if ( frozenTime !== null ) inputs.time = uniform( frozenTime );
		const geometry = new THREE.PlaneGeometry( 80, 80 );
		water = new THREE.Mesh( geometry );
		water.rotation.x = - Math.PI / 2;
		if ( waterKind === 'mirror' ) {

			// three.js's own planar reflector renders the mirrored camera's view into a target.
			const mirror = reflector( { resolutionScale: 1 } );
			mirror.target.rotateX( - Math.PI / 2 );
			scene.add( mirror.target );
			inputs.reflection = mirror;
			window.wgDemoReflector = mirror;  // the raw panel reads its render target

		}

		const built = factory( inputs );  // scene colour and depth: the factory's viewport defaults
		uniforms = built.uniforms;
		window.wgDemoUniforms = uniforms;  // the raw panel uses the same values
		const material = new THREE.MeshBasicNodeMaterial();
		material.colorNode = built.colorNode;
		material.transparent = true;  // drawn after the opaque scene, which the viewport textures capture
		water.material = material;
		scene.add( water );

	}

	const draw = harbour ? harbour.draw : post === 'none' ? () => renderer.render( scene, camera ) : await postPipeline( renderer, scene, camera );
	bindControls( uniforms );
	demo.uniformNames = Object.keys( uniforms );
	document.getElementById( 'three-caption' ).textContent =
		`three.js r${ THREE.REVISION }, ${ demo.backend === 'webgpu' ? 'WebGPU' : 'WebGL2' } backend, water: ${ waterKind }${ post === 'none' ? '' : `, post: ${ post }` }`;

	draw();
	await new Promise( ( resolve ) => requestAnimationFrame( resolve ) );  // the frame reached the screen
	demo.firstFrameMs = performance.now() - started;
	status.textContent = `first frame after ${ demo.firstFrameMs.toFixed( 0 ) } ms on three.js r${ THREE.REVISION } (${ demo.backend })`;
	if ( frozenTime === null ) {

		renderer.setAnimationLoop( () => {

			boat?.update( ( performance.now() - started ) / 1000 );  // the boat's pose from the emitted js module
			draw();

		} );

	}

	demo.rerender = draw;
	window.wgDemoView = { renderer, scene, camera, water, harbour };

	if ( params.get( 'raw' ) !== '0' && water !== null && post === 'none' && boat === null ) {

		try {

			demo.raw = await renderRawPanel( { renderer, scene, camera, water, waterKind, frozenTime, backend: demo.backend } );

		} catch ( error ) {

			demo.raw = { error: String( error ) };
			document.getElementById( 'raw-caption' ).textContent = `raw panel failed: ${ error }`;
			throw error;

		}

	} else {

		document.getElementById( 'raw-caption' ).textContent = boat !== null ? 'raw panel: full-screen waters only' : 'raw panel off';

	}

	demo.ready = true;

}

// The lake frame's passes after the water (the water is the scene's own material) in three.js's
// RenderPipeline: the scene pass's colour and depth feed the emitted fog; FXAA follows it, or not.
async function postPipeline( renderer, scene, camera ) {

	const { createLakeFrame } = await import( './generated/lake.frame.tsl.js' );
	const pipeline = new THREE.RenderPipeline( renderer );
	const scenePass = pass( scene, camera, { samples: post === 'msaa' ? 4 : 0 } );
	const frame = createLakeFrame( { camera, start: 'lake_fog', input: scenePass.getTextureNode(),
		targets: { scene_depth: scenePass.getTextureNode( 'depth' ) } } );
	pipeline.outputNode = post === 'msaa' ? frame.passes.lake_fog.colorNode : frame.outputNode;
	demo.postUniforms = Object.keys( frame.passes.lake_fog.uniforms );
	window.wgDemoPipeline = pipeline;
	return () => pipeline.render();

}

function bindControls( uniforms ) {

	const range = ( id, read, write ) => {

		const input = document.getElementById( id );
		if ( ! read() && read() !== 0 ) { input.disabled = true; return; }
		input.value = read();
		input.addEventListener( 'input', () => { write( Number( input.value ) ); demo.rerender?.(); } );

	};

	const u = uniforms;
	range( 'distortion_strength', () => u.distortionStrength?.value, ( v ) => { u.distortionStrength.value = v; } );
	range( 'ssr_quality', () => u.ssrQuality?.value, ( v ) => { u.ssrQuality.value = v; } );
	for ( const [ i, channel ] of [ 'r', 'g', 'b' ].entries() ) {

		range( `extinction_${ channel }`, () => u.extinction?.value.getComponent( i ),
			( v ) => { u.extinction.value.setComponent( i, v ); } );

	}

	const fog = document.getElementById( 'fog_color' );
	if ( u.fogColor ) {

		fog.value = '#' + new THREE.Color( u.fogColor.value.x, u.fogColor.value.y, u.fogColor.value.z ).getHexString();
		fog.addEventListener( 'input', () => {

			const c = new THREE.Color( fog.value );
			u.fogColor.value.set( c.r, c.g, c.b );
			demo.rerender?.();

		} );

	} else fog.disabled = true;

}

main().catch( ( error ) => {

	demo.errors.push( String( error && error.stack || error ) );
	status.textContent = `error: ${ error }`;
	status.className = 'error';
	console.error( error );

} );
