// Materials on a tessellated plane in the browser: raw WebGL2 and WebGPU draws and vertex probes, and
// three.js (both backends) drawing the emitted TSL material nodes. Driven by watergraph.harness.mesh_browser;
// what it shares with the full-screen harness (harness.js) lives in common.js.

import { decode, device, encode, glCheck, glProgram, glTextures, glUniforms, gpuBindGroup, gpuBindGroupLayout, setThreeUniforms, shaderModule, threeChecked, threeParameters, threeRenderer, threeTextures } from './common.js';
import { createHullMask, HULL_MASK_LAYER, renderHullMask } from '/nodes/hull_mask.js';

const floats = ( base64 ) => new Float32Array( decode( base64 ) );
const ATTRIBUTES = [ [ 'wg_vertex_position', 3, 0 ], [ 'wg_vertex_normal', 3, 12 ], [ 'wg_vertex_uv', 2, 24 ] ];

// --- raw WebGL2 ----------------------------------------------------------------------------------

function glMesh( gl, program, job ) {

	gl.bindVertexArray( gl.createVertexArray() );
	const buffer = gl.createBuffer();
	gl.bindBuffer( gl.ARRAY_BUFFER, buffer );
	gl.bufferData( gl.ARRAY_BUFFER, floats( job.vertices ), gl.STATIC_DRAW );
	for ( const [ name, size, offset ] of ATTRIBUTES ) {

		const location = gl.getAttribLocation( program, name );
		if ( location < 0 ) continue;
		gl.enableVertexAttribArray( location );
		gl.vertexAttribPointer( location, size, gl.FLOAT, false, 32, offset );

	}

}

export async function renderMeshWebGL2( job ) {

	const canvas = document.createElement( 'canvas' );
	canvas.width = job.width;
	canvas.height = job.height;
	const gl = canvas.getContext( 'webgl2', { antialias: false, premultipliedAlpha: false } );
	if ( ! gl ) throw new Error( 'WebGL2 is not available' );
	if ( ! gl.getExtension( 'EXT_color_buffer_float' ) ) throw new Error( 'WebGL2: no float render target' );
	const program = glProgram( gl, job.vertex, job.fragment );
	glUniforms( gl, program, job.uniforms );
	const unit = glTextures( gl, program, job.textures );
	glMesh( gl, program, job );
	const indices = gl.createBuffer();
	gl.bindBuffer( gl.ELEMENT_ARRAY_BUFFER, indices );
	const indexData = new Uint32Array( decode( job.indices ) );
	gl.bufferData( gl.ELEMENT_ARRAY_BUFFER, indexData, gl.STATIC_DRAW );

	const target = gl.createTexture();
	gl.activeTexture( gl.TEXTURE0 + unit );
	gl.bindTexture( gl.TEXTURE_2D, target );
	gl.texImage2D( gl.TEXTURE_2D, 0, gl.RGBA32F, job.width, job.height, 0, gl.RGBA, gl.FLOAT, null );
	const depth = gl.createRenderbuffer();
	gl.bindRenderbuffer( gl.RENDERBUFFER, depth );
	gl.renderbufferStorage( gl.RENDERBUFFER, gl.DEPTH_COMPONENT32F, job.width, job.height );
	const framebuffer = gl.createFramebuffer();
	gl.bindFramebuffer( gl.FRAMEBUFFER, framebuffer );
	gl.framebufferTexture2D( gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0 );
	gl.framebufferRenderbuffer( gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth );
	if ( gl.checkFramebufferStatus( gl.FRAMEBUFFER ) !== gl.FRAMEBUFFER_COMPLETE ) throw new Error( 'incomplete framebuffer' );
	gl.viewport( 0, 0, job.width, job.height );
	gl.clearColor( 0, 0, 0, 0 );
	gl.clearDepth( 1 );
	gl.clear( gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT );
	gl.enable( gl.DEPTH_TEST );
	gl.depthFunc( gl.LESS );
	gl.drawElements( gl.TRIANGLES, indexData.length, gl.UNSIGNED_INT, 0 );
	const pixels = new Float32Array( job.width * job.height * 4 );
	gl.readPixels( 0, 0, job.width, job.height, gl.RGBA, gl.FLOAT, pixels );
	glCheck( gl );
	gl.getExtension( 'WEBGL_lose_context' )?.loseContext();
	return { pixels: encode( pixels ), rowOrder: 'bottom-first' };

}

export async function probeMeshWebGL2( job ) {

	const gl = document.createElement( 'canvas' ).getContext( 'webgl2' );
	if ( ! gl ) throw new Error( 'WebGL2 is not available' );
	const captured = [ 'wg_out_position', 'wg_out_normal', 'gl_Position' ];
	const program = glProgram( gl, job.vertex, job.fragment, captured );
	glUniforms( gl, program, job.uniforms );
	glMesh( gl, program, job );
	const count = job.count;
	const output = gl.createBuffer();
	gl.bindBuffer( gl.TRANSFORM_FEEDBACK_BUFFER, output );
	gl.bufferData( gl.TRANSFORM_FEEDBACK_BUFFER, count * 10 * 4, gl.STATIC_READ );
	const feedback = gl.createTransformFeedback();
	gl.bindTransformFeedback( gl.TRANSFORM_FEEDBACK, feedback );
	gl.bindBufferBase( gl.TRANSFORM_FEEDBACK_BUFFER, 0, output );
	gl.enable( gl.RASTERIZER_DISCARD );
	gl.beginTransformFeedback( gl.POINTS );
	gl.drawArrays( gl.POINTS, 0, count );
	gl.endTransformFeedback();
	gl.disable( gl.RASTERIZER_DISCARD );
	gl.bindTransformFeedback( gl.TRANSFORM_FEEDBACK, null );
	const data = new Float32Array( count * 10 );
	gl.getBufferSubData( gl.TRANSFORM_FEEDBACK_BUFFER, 0, data );
	glCheck( gl );
	gl.getExtension( 'WEBGL_lose_context' )?.loseContext();
	return { values: encode( data ) };

}

// --- raw WebGPU ----------------------------------------------------------------------------------

function gpuBuffer( gpu, data, usage ) {

	const buffer = gpu.createBuffer( { size: Math.ceil( data.byteLength / 4 ) * 4, usage: usage | GPUBufferUsage.COPY_DST } );
	gpu.queue.writeBuffer( buffer, 0, data );
	return buffer;

}

async function readBuffer( gpu, encoder, source, size ) {

	const readback = gpu.createBuffer( { size, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ } );
	encoder.copyBufferToBuffer( source, 0, readback, 0, size );
	gpu.queue.submit( [ encoder.finish() ] );
	await readback.mapAsync( GPUMapMode.READ );
	const data = new Uint8Array( readback.getMappedRange() ).slice();
	readback.unmap();
	readback.destroy();
	return data;

}

export async function renderMeshWebGPU( job ) {

	const gpu = await device();
	gpu.pushErrorScope( 'validation' );
	const module = await shaderModule( gpu, job.wgsl );
	const layout = gpuBindGroupLayout( gpu, job.bindings, job.bindingLayout );
	const pipeline = gpu.createRenderPipeline( {
		layout: gpu.createPipelineLayout( { bindGroupLayouts: [ layout ] } ),
		vertex: { module, entryPoint: 'wg_vertex', buffers: job.buffers },
		fragment: { module, entryPoint: 'wg_fragment', targets: [ { format: 'rgba32float' } ] },
		primitive: { topology: 'triangle-list' },
		depthStencil: { format: 'depth32float', depthWriteEnabled: true, depthCompare: 'less' },
	} );
	const { bindGroup, disposables } = gpuBindGroup( gpu, layout, job );
	const vertices = gpuBuffer( gpu, floats( job.vertices ), GPUBufferUsage.VERTEX );
	const indexData = new Uint32Array( decode( job.indices ) );
	const indices = gpuBuffer( gpu, indexData, GPUBufferUsage.INDEX );
	const target = gpu.createTexture( { size: [ job.width, job.height ], format: 'rgba32float', usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC } );
	const depth = gpu.createTexture( { size: [ job.width, job.height ], format: 'depth32float', usage: GPUTextureUsage.RENDER_ATTACHMENT } );
	const bytesPerRow = Math.ceil( job.width * 16 / 256 ) * 256;
	const readback = gpu.createBuffer( { size: bytesPerRow * job.height, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ } );
	const encoder = gpu.createCommandEncoder();
	const pass = encoder.beginRenderPass( {
		colorAttachments: [ { view: target.createView(), loadOp: 'clear', storeOp: 'store', clearValue: [ 0, 0, 0, 0 ] } ],
		depthStencilAttachment: { view: depth.createView(), depthLoadOp: 'clear', depthStoreOp: 'store', depthClearValue: 1 },
	} );
	pass.setPipeline( pipeline );
	pass.setBindGroup( 0, bindGroup );
	pass.setVertexBuffer( 0, vertices );
	pass.setIndexBuffer( indices, 'uint32' );
	pass.drawIndexed( indexData.length );
	pass.end();
	encoder.copyTextureToBuffer( { texture: target }, { buffer: readback, bytesPerRow }, [ job.width, job.height ] );
	gpu.queue.submit( [ encoder.finish() ] );
	const validation = await gpu.popErrorScope();
	if ( validation ) throw new Error( 'WebGPU validation error: ' + validation.message );
	await readback.mapAsync( GPUMapMode.READ );
	const padded = new Uint8Array( readback.getMappedRange() );
	const pixels = new Uint8Array( job.width * job.height * 16 );
	for ( let y = 0; y < job.height; y ++ ) pixels.set( padded.subarray( y * bytesPerRow, y * bytesPerRow + job.width * 16 ), y * job.width * 16 );
	readback.unmap();
	[ target, depth, readback, vertices, indices, ...disposables ].forEach( ( r ) => r.destroy() );
	return { pixels: encode( pixels ), rowOrder: 'top-first' };

}

export async function probeMeshWebGPU( job ) {

	const gpu = await device();
	gpu.pushErrorScope( 'validation' );
	const module = await shaderModule( gpu, job.wgsl );
	const pipeline = gpu.createComputePipeline( { layout: 'auto', compute: { module, entryPoint: 'wg_probe' } } );
	const uniforms = gpuBuffer( gpu, decode( job.uniforms ), GPUBufferUsage.UNIFORM );
	const source = gpuBuffer( gpu, floats( job.probeVertices ), GPUBufferUsage.STORAGE );
	const size = job.count * 48;
	const output = gpu.createBuffer( { size, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC } );
	const encoder = gpu.createCommandEncoder();
	const pass = encoder.beginComputePass();
	pass.setPipeline( pipeline );
	pass.setBindGroup( 0, gpu.createBindGroup( { layout: pipeline.getBindGroupLayout( 0 ), entries: [ { binding: 0, resource: { buffer: uniforms } } ] } ) );
	pass.setBindGroup( 1, gpu.createBindGroup( { layout: pipeline.getBindGroupLayout( 1 ), entries: [
		{ binding: 0, resource: { buffer: source } }, { binding: 1, resource: { buffer: output } } ] } ) );
	pass.dispatchWorkgroups( Math.ceil( job.count / 64 ) );
	pass.end();
	const data = await readBuffer( gpu, encoder, output, size );
	const validation = await gpu.popErrorScope();
	if ( validation ) throw new Error( 'WebGPU validation error: ' + validation.message );
	[ uniforms, source, output ].forEach( ( r ) => r.destroy() );
	return { values: encode( data ) };

}

// --- three.js ----------------------------------------------------------------------------------------

export async function renderMeshThree( job ) {

	const THREE = await import( 'three/webgpu' );
	const TSL = await import( 'three/tsl' );
	const renderer = await threeRenderer( THREE, job.backend );
	const module = await import( job.module );
	// time is a factory parameter (default: three's clock): the job's frozen time instead
	const textures = threeTextures( THREE, job.textures );
	const args = threeParameters( THREE, TSL, job.parameters, textures );
	if ( job.usesTime && ! args.time ) args.time = TSL.uniform( job.time );
	const camera = new THREE.PerspectiveCamera();
	camera.matrixAutoUpdate = false;
	camera.matrixWorld.fromArray( job.inverseView );
	camera.matrixWorldInverse.fromArray( job.view );
	camera.projectionMatrix.fromArray( job.projection );
	camera.projectionMatrixInverse.copy( camera.projectionMatrix ).invert();
	camera.updateProjectionMatrix = () => {};
	const scene = new THREE.Scene();
	// hull masks: each volume drawn in this page by the users' helper (nodes/hull_mask.js), from this camera
	const masks = [];
	for ( const [ parameter, volume ] of Object.entries( job.hullMasks ?? {} ) ) {

		const hullGeometry = new THREE.BufferGeometry();
		hullGeometry.setAttribute( 'position', new THREE.InterleavedBufferAttribute( new THREE.InterleavedBuffer( floats( volume.vertices ), 8 ), 3, 0 ) );
		hullGeometry.setIndex( new THREE.BufferAttribute( new Uint32Array( decode( volume.indices ) ), 1 ) );
		const hull = new THREE.Mesh( hullGeometry );
		hull.layers.set( HULL_MASK_LAYER );
		hull.frustumCulled = false;
		scene.add( hull );
		const mask = createHullMask( job.width, job.height );
		renderHullMask( renderer, scene, camera, mask );
		args[ parameter ] = TSL.texture( mask.depthTexture );
		masks.push( mask, hullGeometry );

	}

	const { positionNode, colorNode, uniforms } = module[ job.factory ]( args );
	setThreeUniforms( THREE, uniforms, job.uniforms );

	const interleaved = new THREE.InterleavedBuffer( floats( job.vertices ), 8 );
	const geometry = new THREE.BufferGeometry();
	geometry.setAttribute( 'position', new THREE.InterleavedBufferAttribute( interleaved, 3, 0 ) );
	geometry.setAttribute( 'normal', new THREE.InterleavedBufferAttribute( interleaved, 3, 3 ) );
	geometry.setAttribute( 'uv', new THREE.InterleavedBufferAttribute( interleaved, 2, 6 ) );
	geometry.setIndex( new THREE.BufferAttribute( new Uint32Array( decode( job.indices ) ), 1 ) );
	const material = new THREE.MeshBasicNodeMaterial();
	material.positionNode = positionNode;
	material.colorNode = colorNode;
	material.outputNode = TSL.vec4( colorNode );  // raw colour: no tone mapping, no colour-space conversion
	material.side = THREE.DoubleSide;  // no culling, as the raw backends and the NumPy reference draw
	const mesh = new THREE.Mesh( geometry, material );
	mesh.frustumCulled = false;
	mesh.matrixAutoUpdate = false;
	mesh.matrixWorld.fromArray( job.model );
	scene.add( mesh );
	const target = new THREE.RenderTarget( job.width, job.height, { type: THREE.FloatType, format: THREE.RGBAFormat, depthBuffer: true } );
	target.texture.minFilter = target.texture.magFilter = THREE.NearestFilter;
	renderer.setRenderTarget( target );
	renderer.setClearColor( 0x000000, 0 );
	renderer.clear();
	const pixels = await threeChecked( renderer, () => {

		renderer.render( scene, camera );
		return renderer.readRenderTargetPixelsAsync( target, 0, 0, job.width, job.height );

	} );
	renderer.setRenderTarget( null );
	target.dispose();
	material.dispose();
	geometry.dispose();
	Object.values( textures ).forEach( ( t ) => t.dispose() );
	masks.forEach( ( m ) => m.dispose() );
	return { pixels: encode( new Float32Array( pixels ) ), rowOrder: job.backend === 'webgpu' ? 'top-first' : 'bottom-first' };

}

// The vertex probe for three.js: the factory's positionNode, fed storage-buffer vertices instead of the
// mesh attributes (they are factory parameters), evaluated by a compute kernel; three.js runs it as a
// compute shader on WebGPU and through transform feedback on WebGL2.
export async function probeMeshThree( job ) {

	const THREE = await import( 'three/webgpu' );
	const TSL = await import( 'three/tsl' );
	const renderer = await threeRenderer( THREE, job.backend );
	const module = await import( job.module );
	const count = job.count;
	// One storage attribute per vertex input, read at the invocation's own index (WebGL2 emulates
	// storage reads as vertex attributes, so an element may only be read at instanceIndex).
	const packed = floats( job.probeVertices );
	const column = ( k ) => {

		const data = new Float32Array( count * 4 );
		for ( let v = 0; v < count; v ++ ) data.set( packed.subarray( v * 12 + k * 4, v * 12 + k * 4 + 4 ), v * 4 );
		return TSL.storage( new THREE.StorageBufferAttribute( data, 4 ), 'vec4', count ).toReadOnly();

	};

	const output = new THREE.StorageBufferAttribute( new Float32Array( count * 4 ), 4 );
	const results = TSL.storage( output, 'vec4', count );
	const i = TSL.instanceIndex;
	const textures = threeTextures( THREE, job.textures );
	const args = {
		modelMatrix: TSL.uniform( new THREE.Matrix4() ),
		...threeParameters( THREE, TSL, job.parameters, textures ),
		vertexPosition: column( 0 ).element( i ).xyz,
		vertexNormal: column( 1 ).element( i ).xyz,
		vertexUv: column( 2 ).element( i ).xy,
	};
	if ( job.usesTime && ! args.time ) args.time = TSL.uniform( job.time );
	const { positionNode, uniforms } = module[ job.factory ]( args );
	setThreeUniforms( THREE, uniforms, job.uniforms );

	const kernel = TSL.Fn( () => {

		results.element( i ).assign( TSL.vec4( positionNode, 1.0 ) );

	} )().compute( count );
	const data = await threeChecked( renderer, async () => {

		await renderer.computeAsync( kernel );
		return renderer.getArrayBufferAsync( output );

	} );
	Object.values( textures ).forEach( ( t ) => t.dispose() );
	return { values: encode( new Float32Array( data ) ) };

}

window.wgProbeMeshThree = probeMeshThree;
window.wgRenderMeshWebGL2 = renderMeshWebGL2;
window.wgProbeMeshWebGL2 = probeMeshWebGL2;
window.wgRenderMeshWebGPU = renderMeshWebGPU;
window.wgProbeMeshWebGPU = probeMeshWebGPU;
window.wgRenderMeshThree = renderMeshThree;
window.wgMeshReady = true;
