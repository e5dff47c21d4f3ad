// The second panel: the same water from the raw emitted shader, outside three.js. WGSL when three.js
// runs on WebGPU, GLSL ES 3.00 when it runs on WebGL2. The inputs are the very scene textures three.js
// rendered (colour, depth, the reflector's mirror image) plus a G-buffer of the water surface, and
// the camera and uniforms of the three.js view, so the two panels can be compared by eye.

import * as THREE from 'three/webgpu';
import { depth, normalView, positionView, positionWorld, vec4 } from 'three/tsl';
import { encode, renderWebGL2, renderWebGPU } from '/harness/harness.js';

async function readTopFirst( renderer, target, backend, width, height ) {

	const pixels = await renderer.readRenderTargetPixelsAsync( target, 0, 0, width, height );
	const channels = pixels.length / ( width * height );
	const out = new pixels.constructor( pixels.length );
	const row = width * channels;
	for ( let y = 0; y < height; y ++ ) {

		const source = backend === 'webgpu' ? y : height - 1 - y;  // the WebGL backend reads bottom-first
		out.set( pixels.subarray( source * row, ( source + 1 ) * row ), y * row );

	}

	return out;

}

function halfToFloat( halves ) {

	return Float32Array.from( halves, ( h ) => THREE.DataUtils.fromHalfFloat( h ) );

}

async function renderPass( renderer, scene, camera, target, material, { background = null, clear = [ 0, 0, 0, 0 ] } = {} ) {

	const savedBackground = scene.background;
	const savedOverride = scene.overrideMaterial;
	const savedClear = renderer.getClearColor( new THREE.Color() );
	const savedAlpha = renderer.getClearAlpha();
	scene.background = background;
	scene.overrideMaterial = material;
	renderer.setClearColor( new THREE.Color( clear[ 0 ], clear[ 1 ], clear[ 2 ] ), clear[ 3 ] );
	renderer.setRenderTarget( target );
	renderer.render( scene, camera );
	renderer.setRenderTarget( null );
	scene.background = savedBackground;
	scene.overrideMaterial = savedOverride;
	renderer.setClearColor( savedClear, savedAlpha );

}

function builtinValue( name, camera, size, frozenTime ) {

	switch ( name ) {

		case 'resolution': return [ size[ 0 ], size[ 1 ] ];
		case 'time': return [ frozenTime ?? performance.now() / 1000 ];
		case 'camera_near': return [ camera.near ];
		case 'camera_far': return [ camera.far ];
		case 'camera_position': return camera.position.toArray();
		case 'projection': return camera.projectionMatrix.toArray();  // column-major, as both APIs want
		case 'inverse_projection': return camera.projectionMatrixInverse.toArray();
		case 'view': return camera.matrixWorldInverse.toArray();
		case 'inverse_view': return camera.matrixWorld.toArray();
		default: throw new Error( `no value for builtin ${ name }` );

	}

}

function uniformValue( uniform, node ) {

	if ( node && node.isArrayBufferNode ) return node.array.flatMap( ( e ) => ( typeof e === 'number' ? [ e ] : e.toArray() ) );
	const v = node ? node.value : null;
	if ( v === null || v === undefined ) return uniform.default;
	if ( typeof v === 'number' ) return [ v ];
	return v.toArray();

}

function packStruct( fields, size, lengths ) {

	const buffer = new ArrayBuffer( size );
	const floats = new Float32Array( buffer );
	const ints = new Int32Array( buffer );
	for ( const field of fields ) {

		const base = field.offset / 4;
		const length = lengths[ field.name ];
		if ( length ) {  // a uniform array: element k in the 16-byte slot k (array<vec4f, N>)

			const width = field.value.length / length;
			field.value.forEach( ( x, i ) => { floats[ base + Math.floor( i / width ) * 4 + ( i % width ) ] = x; } );

		} else if ( field.type === 'mat3' ) {

			for ( let c = 0; c < 3; c ++ ) for ( let r = 0; r < 3; r ++ ) floats[ base + c * 4 + r ] = field.value[ c * 3 + r ];

		} else if ( field.type === 'int' ) {

			ints[ base ] = field.value[ 0 ];

		} else {

			field.value.forEach( ( x, i ) => { floats[ base + i ] = x; } );

		}

	}

	return buffer;

}

export async function renderRawPanel( { renderer, scene, camera, water, waterKind, frozenTime, backend } ) {

	const graph = waterKind === 'mirror' ? 'mirror_lake' : 'ssr_pond';
	const manifest = await ( await fetch( `./generated/${ graph }.manifest.json` ) ).json();
	const canvas = document.getElementById( 'raw-view' );
	const width = canvas.width;
	const height = canvas.height;
	const size = [ width, height ];
	const started = performance.now();

	// The scene without the water: colour and window depth (the fragment depth three.js writes).
	water.visible = false;
	const colorTarget = new THREE.RenderTarget( width, height );
	await renderPass( renderer, scene, camera, colorTarget, null, { background: scene.background } );
	const floatTarget = new THREE.RenderTarget( width, height, { type: THREE.FloatType } );
	const depthMaterial = new THREE.MeshBasicNodeMaterial();
	depthMaterial.outputNode = vec4( depth, 0, 0, 1 );  // outputNode: raw values, no colour management
	depthMaterial.side = THREE.DoubleSide;
	await renderPass( renderer, scene, camera, floatTarget, depthMaterial, { clear: [ 1, 0, 0, 1 ] } );
	const depthRGBA = await readTopFirst( renderer, floatTarget, backend, width, height );
	const colors = await readTopFirst( renderer, colorTarget, backend, width, height );

	// The water surface's view position, normal and world position where the camera sees it (others write zero).
	const gbuffer = {};
	for ( const [ name, node ] of [ [ 'view_position', positionView ], [ 'view_normal', normalView ], [ 'world_position', positionWorld ] ] ) {

		const occluder = new THREE.MeshBasicNodeMaterial();
		occluder.outputNode = vec4( 0, 0, 0, 0 );
		occluder.side = THREE.DoubleSide;
		const surface = new THREE.MeshBasicNodeMaterial();
		surface.outputNode = vec4( node, 1 );  // negative coordinates must survive: no clamping
		const target = new THREE.RenderTarget( width, height, { type: THREE.FloatType } );
		await renderPass( renderer, scene, camera, target, occluder );  // occluders write depth
		const waterScene = new THREE.Scene();
		const parent = water.parent;
		waterScene.add( water );
		water.visible = true;
		const autoClear = renderer.autoClear;
		renderer.autoClear = false;
		await renderPass( renderer, waterScene, camera, target, surface );
		renderer.autoClear = autoClear;
		parent.add( water );
		water.visible = false;
		gbuffer[ name ] = await readTopFirst( renderer, target, backend, width, height );
		target.dispose();

	}

	water.visible = true;

	const textures = {};
	const depthValues = new Float32Array( width * height );
	for ( let i = 0; i < depthValues.length; i ++ ) depthValues[ i ] = depthRGBA[ i * 4 ];
	for ( const texture of manifest.textures ) {

		if ( texture.name === 'scene_color' ) textures[ texture.name ] = { kind: 'color', width, height, data: colors };
		else if ( texture.name === 'scene_depth' ) textures[ texture.name ] = { kind: 'depth', width, height, data: depthValues };
		else if ( texture.name === 'reflection' ) {

			const reflectorTarget = [ ...findReflector().renderTargets.values() ][ 0 ];
			const raw = await readTopFirst( renderer, reflectorTarget, backend, reflectorTarget.width, reflectorTarget.height );
			const floats = raw instanceof Uint16Array ? halfToFloat( raw ) : raw;
			const bytes = Uint8Array.from( floats, ( f ) => Math.max( 0, Math.min( 255, Math.round( f * 255 ) ) ) );
			textures[ texture.name ] = { kind: 'color', width: reflectorTarget.width, height: reflectorTarget.height, data: bytes };

		} else throw new Error( `the demo has no image for texture ${ texture.name }` );

	}

	for ( const name of [ 'view_position', 'view_normal', 'world_position' ] ) {

		if ( manifest.builtins.includes( name ) ) textures[ `wg_${ name }_map` ] = { kind: 'gbuffer', width, height, data: gbuffer[ name ] };

	}

	const values = {};
	for ( const u of manifest.uniforms ) values[ u.name ] = uniformValue( u, window.wgDemoUniforms?.[ u.key ] );
	for ( const b of manifest.uniformBuiltins ) values[ `wg_${ b }` ] = builtinValue( b, camera, size, frozenTime );

	let result;
	if ( backend === 'webgpu' ) {

		const fields = manifest.wgsl.fields.map( ( f ) => ( { ...f, value: values[ f.name ] } ) );
		const bytes = packStruct( fields, manifest.wgsl.size, manifest.lengths );
		const jobTextures = {};
		for ( const [ name, t ] of Object.entries( textures ) ) jobTextures[ name ] = { ...t, data: encode( t.data ) };
		result = await renderWebGPU( { wgsl: await ( await fetch( `./generated/${ graph }.wgsl` ) ).text(), width, height,
			uniforms: encode( new Uint8Array( bytes ) ), bindings: manifest.wgsl.bindings,
			bindingLayout: manifest.wgsl.bindingLayout, textures: jobTextures },
		renderer.backend.device );

	} else {

		const uniforms = Object.entries( values ).map( ( [ name, value ] ) => ( { name, type: manifest.types[ name ], value,
			length: manifest.lengths[ name ] } ) );
		const jobTextures = Object.entries( textures ).map( ( [ name, t ] ) => {

			// WebGL takes rows bottom-first.
			const row = t.data.length / t.height;
			const flipped = new t.data.constructor( t.data.length );
			for ( let y = 0; y < t.height; y ++ ) flipped.set( t.data.subarray( y * row, ( y + 1 ) * row ), ( t.height - 1 - y ) * row );
			return { name, kind: t.kind, width: t.width, height: t.height, data: encode( flipped ) };

		} );
		result = await renderWebGL2( { vertex: manifest.vertex, fragment: await ( await fetch( `./generated/${ graph }.es.frag` ) ).text(),
			width, height, uniforms, textures: jobTextures } );

	}

	const bytes = Uint8Array.from( atob( result.pixels ), ( c ) => c.charCodeAt( 0 ) );
	const pixels = new Float32Array( bytes.buffer );
	const image = new ImageData( width, height );
	for ( let y = 0; y < height; y ++ ) {

		const source = result.rowOrder === 'top-first' ? y : height - 1 - y;
		for ( let x = 0; x < width * 4; x ++ ) {

			// The shader works in linear colour, like three.js's render targets; the 2D canvas wants sRGB,
			// which three.js applies on its own canvas output.
			const linear = Math.min( 1, Math.max( 0, pixels[ source * width * 4 + x ] ) );
			const encoded = linear <= 0.0031308 ? linear * 12.92 : 1.055 * Math.pow( linear, 1 / 2.4 ) - 0.055;
			image.data[ y * width * 4 + x ] = Math.round( encoded * 255 );

		}

	}

	for ( let i = 3; i < image.data.length; i += 4 ) image.data[ i ] = 255;
	canvas.getContext( '2d' ).putImageData( image, 0, 0 );
	const milliseconds = performance.now() - started;
	document.getElementById( 'raw-caption' ).textContent =
		`raw ${ backend === 'webgpu' ? 'WGSL on WebGPU' : 'GLSL ES 3.00 on WebGL2' } (outside three.js), same scene textures, ${ milliseconds.toFixed( 0 ) } ms`;
	colorTarget.dispose();
	floatTarget.dispose();
	return { milliseconds, language: backend === 'webgpu' ? 'wgsl' : 'glsl-es' };

}

function findReflector() {

	// The reflector node's base node keeps one render target per camera; main.js registers the node.
	const node = window.wgDemoReflector;
	if ( ! node ) throw new Error( 'no reflector registered' );
	return node.reflector;

}
