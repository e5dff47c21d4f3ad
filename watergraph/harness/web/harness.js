// The browser side of watergraph's render harness. Python (playwright) calls the window.wg*
// functions with a job: shader source, uniforms and textures (base64). Each returns the rendered
// RGBA float pixels as base64, in the API's own row order; Python normalises the orientation.

import { decode, device, encode, glCheck, glProgram, glTextures, glUniforms, gpuBindGroup, gpuBindGroupLayout, setThreeUniforms, shaderModule, threeChecked, threeParameters, threeRenderer, threeTextures } from './common.js';

// --- raw WebGL2 ----------------------------------------------------------------------------------

export async function renderWebGL2( job ) {

	const canvas = document.createElement( 'canvas' );
	canvas.width = job.width;
	canvas.height = job.height;
	const gl = canvas.getContext( 'webgl2', { antialias: false, premultipliedAlpha: false } );
	if ( ! gl ) throw new Error( 'WebGL2 is not available' );
	const floatTarget = !! gl.getExtension( 'EXT_color_buffer_float' );

	const program = glProgram( gl, job.vertex, job.fragment );
	glUniforms( gl, program, job.uniforms );
	const unit = glTextures( gl, program, job.textures );

	const target = gl.createTexture();
	gl.activeTexture( gl.TEXTURE0 + unit );  // a unit of its own: binding it must not replace an input
	gl.bindTexture( gl.TEXTURE_2D, target );
	if ( floatTarget ) gl.texImage2D( gl.TEXTURE_2D, 0, gl.RGBA32F, job.width, job.height, 0, gl.RGBA, gl.FLOAT, null );
	else gl.texImage2D( gl.TEXTURE_2D, 0, gl.RGBA8, job.width, job.height, 0, gl.RGBA, gl.UNSIGNED_BYTE, null );
	const framebuffer = gl.createFramebuffer();
	gl.bindFramebuffer( gl.FRAMEBUFFER, framebuffer );
	gl.framebufferTexture2D( gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0 );
	if ( gl.checkFramebufferStatus( gl.FRAMEBUFFER ) !== gl.FRAMEBUFFER_COMPLETE ) throw new Error( 'incomplete framebuffer' );
	gl.viewport( 0, 0, job.width, job.height );
	gl.bindVertexArray( gl.createVertexArray() );
	gl.drawArrays( gl.TRIANGLES, 0, 3 );

	let pixels;
	if ( floatTarget ) {

		pixels = new Float32Array( job.width * job.height * 4 );
		gl.readPixels( 0, 0, job.width, job.height, gl.RGBA, gl.FLOAT, pixels );

	} else {

		const bytes = new Uint8Array( job.width * job.height * 4 );
		gl.readPixels( 0, 0, job.width, job.height, gl.RGBA, gl.UNSIGNED_BYTE, bytes );
		pixels = Float32Array.from( bytes, ( b ) => b / 255 );

	}

	glCheck( gl );
	gl.getExtension( 'WEBGL_lose_context' )?.loseContext();
	return { pixels: encode( pixels ), floatTarget, rowOrder: 'bottom-first' };

}

// --- raw WebGPU ----------------------------------------------------------------------------------

export async function renderWebGPU( job, useDevice = null ) {

	// A page that already has a device (three.js's, in the demo) passes it: one device per page.
	const gpu = useDevice ?? await device();
	gpu.pushErrorScope( 'validation' );
	const module = await shaderModule( gpu, job.wgsl );
	const bindGroupLayout = gpuBindGroupLayout( gpu, job.bindings, job.bindingLayout );
	const pipeline = gpu.createRenderPipeline( {
		layout: gpu.createPipelineLayout( { bindGroupLayouts: [ bindGroupLayout ] } ),
		vertex: { module, entryPoint: 'wg_vertex' },
		fragment: { module, entryPoint: 'wg_fragment', targets: [ { format: 'rgba32float' } ] },
		primitive: { topology: 'triangle-list' },
	} );
	const { bindGroup, disposables } = gpuBindGroup( gpu, bindGroupLayout, job );
	const target = gpu.createTexture( { size: [ job.width, job.height ], format: 'rgba32float', usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC } );
	const bytesPerRow = Math.ceil( job.width * 16 / 256 ) * 256;
	const readback = gpu.createBuffer( { size: bytesPerRow * job.height, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ } );
	const encoder = gpu.createCommandEncoder();
	const pass = encoder.beginRenderPass( { colorAttachments: [ { view: target.createView(), loadOp: 'clear', storeOp: 'store', clearValue: [ 0, 0, 0, 0 ] } ] } );
	pass.setPipeline( pipeline );
	pass.setBindGroup( 0, bindGroup );
	pass.draw( 3 );
	pass.end();
	encoder.copyTextureToBuffer( { texture: target }, { buffer: readback, bytesPerRow }, [ job.width, job.height ] );
	gpu.queue.submit( [ encoder.finish() ] );
	const validation = await gpu.popErrorScope();
	if ( validation ) throw new Error( 'WebGPU validation error: ' + validation.message );
	await readback.mapAsync( GPUMapMode.READ );
	const padded = new Uint8Array( readback.getMappedRange() );
	const pixels = new Float32Array( job.width * job.height * 4 );
	const rows = new Uint8Array( pixels.buffer );
	for ( let y = 0; y < job.height; y ++ ) rows.set( padded.subarray( y * bytesPerRow, y * bytesPerRow + job.width * 16 ), y * job.width * 16 );
	readback.unmap();
	[ target, readback, ...disposables ].forEach( ( r ) => r.destroy() );
	return { pixels: encode( pixels ), floatTarget: true, rowOrder: 'top-first' };

}

// --- three.js --------------------------------------------------------------------------------------

export async function renderThree( job ) {

	const THREE = await import( 'three/webgpu' );
	const TSL = await import( 'three/tsl' );
	const renderer = await threeRenderer( THREE, job.backend );
	const module = await import( job.module );
	const factory = module[ job.factory ];

	const textures = threeTextures( THREE, job.textures );
	const { colorNode, uniforms } = factory( threeParameters( THREE, TSL, job.parameters, textures ) );
	setThreeUniforms( THREE, uniforms, job.uniforms );

	const started = performance.now();
	try {

		const pixels = await renderFullScreen( THREE, TSL, renderer, colorNode, job );
		return { ...pixels, milliseconds: performance.now() - started };

	} finally {

		Object.values( textures ).forEach( ( d ) => d.dispose() );

	}

}

// ``colorNode`` drawn over a float target of the job's size and read back (raw colour: no tone
// mapping, no colour-space conversion), as the job's result.
async function renderFullScreen( THREE, TSL, renderer, colorNode, job ) {

	const material = new THREE.MeshBasicNodeMaterial();
	material.colorNode = colorNode;
	material.outputNode = TSL.vec4( colorNode );
	const quad = new THREE.QuadMesh( material );
	const target = new THREE.RenderTarget( job.width, job.height, { type: THREE.FloatType, format: THREE.RGBAFormat, depthBuffer: false } );
	target.texture.minFilter = target.texture.magFilter = THREE.NearestFilter;
	renderer.setRenderTarget( target );
	try {

		const pixels = await threeChecked( renderer, () => {

			quad.render( renderer );
			return renderer.readRenderTargetPixelsAsync( target, 0, 0, job.width, job.height );

		} );
		return { pixels: encode( new Float32Array( pixels ) ), floatTarget: true, rowOrder: job.backend === 'webgpu' ? 'top-first' : 'bottom-first' };

	} finally {

		renderer.setRenderTarget( null );
		target.dispose();
		material.dispose();

	}

}

// --- three.js, a frame's chain module ------------------------------------------------------------

// Renders a frame through its generated .frame.tsl.js, as an application does: the module wires the
// passes (convertToTexture between them) and three.js renders the intermediate targets itself. The
// canvas is sized to the job for the render (those targets follow the drawing buffer's size), and
// the camera's matrices are the job's, fixed (not recomputed from a position and a rotation).
export async function renderThreeFrame( job ) {

	const THREE = await import( 'three/webgpu' );
	const TSL = await import( 'three/tsl' );
	const renderer = await threeRenderer( THREE, job.backend );
	const module = await import( job.module );
	const textures = threeTextures( THREE, job.textures );
	const targets = Object.fromEntries( Object.entries( job.targets ).map( ( [ target, name ] ) => [ target, TSL.texture( textures[ name ] ) ] ) );
	const camera = new THREE.PerspectiveCamera();
	camera.matrixAutoUpdate = camera.matrixWorldAutoUpdate = false;
	camera.projectionMatrix.fromArray( job.camera.projection );
	camera.projectionMatrixInverse.fromArray( job.camera.inverseProjection );
	camera.matrixWorldInverse.fromArray( job.camera.view );
	camera.matrixWorld.fromArray( job.camera.inverseView );
	camera.position.fromArray( job.camera.position );
	camera.near = job.camera.near;
	camera.far = job.camera.far;
	const input = job.input === null ? null : TSL.texture( textures[ job.input ] );
	const frame = module[ job.factory ]( { targets, camera, start: job.start, input } );
	setThreeUniforms( THREE, frame.uniforms, job.uniforms );  // once for the frame: every pass's node follows

	const ratio = renderer.getPixelRatio();
	const size = renderer.getSize( new THREE.Vector2() );
	renderer.setPixelRatio( 1 );
	renderer.setSize( job.width, job.height, false );
	try {

		return await renderFullScreen( THREE, TSL, renderer, frame.outputNode, job );

	} finally {

		renderer.setPixelRatio( ratio );
		renderer.setSize( size.x, size.y, false );
		Object.values( textures ).forEach( ( d ) => d.dispose() );
		// The module's intermediate targets stay: its RTT nodes are built inside its passes' Fn calls,
		// out of reach of a traversal of outputNode (small: the jobs' sizes).

	}

}

export { decode, encode };

window.wgRenderWebGL2 = renderWebGL2;
window.wgRenderWebGPU = renderWebGPU;
window.wgRenderThree = renderThree;
window.wgRenderThreeFrame = renderThreeFrame;
window.wgReady = true;
