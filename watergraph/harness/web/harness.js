// The browser side of watergraph's render harness. Python (playwright) calls the window.wg*
// functions with a job: shader source, uniforms and textures (base64). Each returns the rendered
// RGBA float pixels as base64, in the API's own row order; Python normalises the orientation.

// Typed-array helpers: jobs carry binary data as base64 (what playwright passes through JSON).
const decode = ( base64 ) => Uint8Array.from( atob( base64 ), ( c ) => c.charCodeAt( 0 ) ).buffer;

const encode = ( buffer ) => {

	const bytes = new Uint8Array( buffer.buffer ? buffer.buffer.slice( buffer.byteOffset, buffer.byteOffset + buffer.byteLength ) : buffer );
	let text = '';
	for ( let i = 0; i < bytes.length; i += 0x8000 ) text += String.fromCharCode.apply( null, bytes.subarray( i, i + 0x8000 ) );
	return btoa( text );

};

// --- raw WebGL2 ----------------------------------------------------------------------------------

export async function renderWebGL2( job ) {

	const canvas = document.createElement( 'canvas' );
	canvas.width = job.width;
	canvas.height = job.height;
	const gl = canvas.getContext( 'webgl2', { antialias: false, premultipliedAlpha: false } );
	if ( ! gl ) throw new Error( 'WebGL2 is not available' );
	const floatTarget = !! gl.getExtension( 'EXT_color_buffer_float' );

	const compile = ( type, source ) => {

		const shader = gl.createShader( type );
		gl.shaderSource( shader, source );
		gl.compileShader( shader );
		if ( ! gl.getShaderParameter( shader, gl.COMPILE_STATUS ) ) throw new Error( 'GLSL ES compile error: ' + gl.getShaderInfoLog( shader ) );
		return shader;

	};

	const program = gl.createProgram();
	gl.attachShader( program, compile( gl.VERTEX_SHADER, job.vertex ) );
	gl.attachShader( program, compile( gl.FRAGMENT_SHADER, job.fragment ) );
	gl.linkProgram( program );
	if ( ! gl.getProgramParameter( program, gl.LINK_STATUS ) ) throw new Error( 'GLSL ES link error: ' + gl.getProgramInfoLog( program ) );
	gl.useProgram( program );

	for ( const u of job.uniforms ) {

		const location = gl.getUniformLocation( program, u.name );
		if ( location === null ) continue;
		const v = u.value;
		switch ( u.type ) {

			case 'float': gl.uniform1f( location, v[ 0 ] ); break;
			case 'int': gl.uniform1i( location, v[ 0 ] ); break;
			case 'vec2': gl.uniform2fv( location, v ); break;
			case 'vec3': gl.uniform3fv( location, v ); break;
			case 'vec4': gl.uniform4fv( location, v ); break;
			case 'ivec2': gl.uniform2iv( location, v ); break;
			case 'ivec3': gl.uniform3iv( location, v ); break;
			case 'ivec4': gl.uniform4iv( location, v ); break;
			case 'uint': gl.uniform1ui( location, v[ 0 ] ); break;
			case 'uvec2': gl.uniform2uiv( location, v ); break;
			case 'uvec3': gl.uniform3uiv( location, v ); break;
			case 'uvec4': gl.uniform4uiv( location, v ); break;
			case 'mat2': gl.uniformMatrix2fv( location, false, v ); break;
			case 'mat3': gl.uniformMatrix3fv( location, false, v ); break;
			case 'mat4': gl.uniformMatrix4fv( location, false, v ); break;
			default: throw new Error( 'unknown uniform type ' + u.type );

		}

	}

	let unit = 0;
	gl.pixelStorei( gl.UNPACK_ALIGNMENT, 1 );
	for ( const t of job.textures ) {

		const texture = gl.createTexture();
		gl.activeTexture( gl.TEXTURE0 + unit );
		gl.bindTexture( gl.TEXTURE_2D, texture );
		const data = decode( t.data );
		if ( t.kind === 'color' ) {

			gl.texImage2D( gl.TEXTURE_2D, 0, gl.RGBA8, t.width, t.height, 0, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array( data ) );

		} else if ( t.kind === 'depth' ) {

			gl.texImage2D( gl.TEXTURE_2D, 0, gl.R32F, t.width, t.height, 0, gl.RED, gl.FLOAT, new Float32Array( data ) );

		} else {

			gl.texImage2D( gl.TEXTURE_2D, 0, gl.RGBA32F, t.width, t.height, 0, gl.RGBA, gl.FLOAT, new Float32Array( data ) );

		}

		const filter = t.kind === 'color' ? gl.LINEAR : gl.NEAREST;
		gl.texParameteri( gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, filter );
		gl.texParameteri( gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, filter );
		const wrap = t.wrap === 'repeat' ? gl.REPEAT : gl.CLAMP_TO_EDGE;
		gl.texParameteri( gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, wrap );
		gl.texParameteri( gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, wrap );
		const location = gl.getUniformLocation( program, t.name );
		if ( location !== null ) gl.uniform1i( location, unit );
		unit ++;

	}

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

	const error = gl.getError();
	if ( error !== gl.NO_ERROR ) throw new Error( 'WebGL error ' + error );
	gl.getExtension( 'WEBGL_lose_context' )?.loseContext();
	return { pixels: encode( pixels ), floatTarget, rowOrder: 'bottom-first' };

}

// --- raw WebGPU ----------------------------------------------------------------------------------

let gpuDevice = null;

async function device() {

	if ( gpuDevice ) return gpuDevice;
	if ( ! navigator.gpu ) throw new Error( 'WebGPU is not available (navigator.gpu is missing)' );
	const adapter = await navigator.gpu.requestAdapter();
	if ( ! adapter ) throw new Error( 'WebGPU: no adapter' );
	gpuDevice = await adapter.requestDevice();
	return gpuDevice;

}

export async function renderWebGPU( job, useDevice = null ) {

	// A page that already has a device (three.js's, in the demo) passes it: one device per page.
	const gpu = useDevice ?? await device();
	gpu.pushErrorScope( 'validation' );
	const module = gpu.createShaderModule( { code: job.wgsl } );
	const info = await module.getCompilationInfo();
	const errors = info.messages.filter( ( m ) => m.type === 'error' );
	if ( errors.length ) throw new Error( 'WGSL (Tint) error: ' + errors.map( ( m ) => `${ m.lineNum }:${ m.linePos } ${ m.message }` ).join( '\n' ) );
	// An explicit layout from the binding table: 'auto' would drop every binding the shader does not read.
	const layoutEntries = job.bindings.map( ( b ) => {

		const [ resource, type ] = job.bindingLayout[ b.kind ];
		const visibility = GPUShaderStage.FRAGMENT | ( resource === 'buffer' ? GPUShaderStage.VERTEX : 0 );
		const detail = resource === 'texture' ? { sampleType: type, viewDimension: '2d' } : { type };
		return { binding: b.binding, visibility, [ resource ]: detail };

	} );
	const bindGroupLayout = gpu.createBindGroupLayout( { entries: layoutEntries } );
	const pipeline = gpu.createRenderPipeline( {
		layout: gpu.createPipelineLayout( { bindGroupLayouts: [ bindGroupLayout ] } ),
		vertex: { module, entryPoint: 'wg_vertex' },
		fragment: { module, entryPoint: 'wg_fragment', targets: [ { format: 'rgba32float' } ] },
		primitive: { topology: 'triangle-list' },
	} );
	const uniformData = decode( job.uniforms );
	const uniformBuffer = gpu.createBuffer( { size: uniformData.byteLength, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST } );
	gpu.queue.writeBuffer( uniformBuffer, 0, uniformData );
	const samplers = {};
	for ( const [ mode, address ] of [ [ 'clamp', 'clamp-to-edge' ], [ 'repeat', 'repeat' ] ] ) {

		samplers[ mode ] = gpu.createSampler( { magFilter: 'linear', minFilter: 'linear', addressModeU: address, addressModeV: address } );

	}

	const entries = [];
	for ( const b of job.bindings ) {

		if ( b.kind === 'uniforms' ) { entries.push( { binding: b.binding, resource: { buffer: uniformBuffer } } ); continue; }
		if ( b.kind === 'sampler' ) { entries.push( { binding: b.binding, resource: samplers[ b.wrap ?? 'clamp' ] } ); continue; }
		const t = job.textures[ b.name ];
		const format = { color: 'rgba8unorm', depth: 'r32float', gbuffer: 'rgba32float' }[ t.kind ];
		const bytesPerTexel = { color: 4, depth: 4, gbuffer: 16 }[ t.kind ];
		const texture = gpu.createTexture( { size: [ t.width, t.height ], format, usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST } );
		gpu.queue.writeTexture( { texture }, decode( t.data ), { bytesPerRow: t.width * bytesPerTexel, rowsPerImage: t.height }, [ t.width, t.height ] );
		entries.push( { binding: b.binding, resource: texture.createView() } );

	}

	const bindGroup = gpu.createBindGroup( { layout: bindGroupLayout, entries } );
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
	[ target, readback, uniformBuffer ].forEach( ( r ) => r.destroy() );
	return { pixels: encode( pixels ), floatTarget: true, rowOrder: 'top-first' };

}

// --- three.js --------------------------------------------------------------------------------------

const renderers = {};

export async function renderThree( job ) {

	const THREE = await import( 'three/webgpu' );
	const TSL = await import( 'three/tsl' );
	const key = job.backend;
	if ( ! renderers[ key ] ) {

		const renderer = new THREE.WebGPURenderer( { forceWebGL: job.backend === 'webgl2', antialias: false } );
		await renderer.init();
		renderers[ key ] = renderer;

	}

	const renderer = renderers[ key ];
	const actual = renderer.backend.isWebGPUBackend ? 'webgpu' : 'webgl2';
	if ( actual !== job.backend ) throw new Error( `three.js started its ${ actual } backend, not ${ job.backend }` );
	const module = await import( job.module );
	const factory = module[ job.factory ];

	const textures = {};
	const disposables = [];
	for ( const [ name, t ] of Object.entries( job.textures ) ) {

		let texture;
		if ( t.kind === 'color' ) {

			texture = new THREE.DataTexture( new Uint8Array( decode( t.data ) ), t.width, t.height, THREE.RGBAFormat, THREE.UnsignedByteType );
			texture.magFilter = texture.minFilter = THREE.LinearFilter;

		} else if ( t.kind === 'depth' ) {

			texture = new THREE.DataTexture( new Float32Array( decode( t.data ) ), t.width, t.height, THREE.RedFormat, THREE.FloatType );
			texture.magFilter = texture.minFilter = THREE.NearestFilter;

		} else {

			texture = new THREE.DataTexture( new Float32Array( decode( t.data ) ), t.width, t.height, THREE.RGBAFormat, THREE.FloatType );
			texture.magFilter = texture.minFilter = THREE.NearestFilter;

		}

		texture.wrapS = texture.wrapT = t.wrap === 'repeat' ? THREE.RepeatWrapping : THREE.ClampToEdgeWrapping;
		texture.generateMipmaps = false;
		texture.flipY = false;
		texture.needsUpdate = true;
		textures[ name ] = texture;
		disposables.push( texture );

	}

	const args = {};
	for ( const [ parameter, source ] of Object.entries( job.parameters ) ) {

		if ( source.texture ) args[ parameter ] = TSL.texture( textures[ source.texture ] );
		else if ( source.gbuffer ) args[ parameter ] = TSL.textureLoad( textures[ source.gbuffer ], TSL.ivec2( TSL.screenCoordinate.xy ) ).xyz;
		else if ( source.matrix ) args[ parameter ] = TSL.uniform( new THREE.Matrix4().fromArray( source.matrix ) );
		else if ( source.vector ) args[ parameter ] = TSL.uniform( new THREE.Vector3( ...source.vector ) );
		else if ( 'float' in source ) args[ parameter ] = TSL.uniform( source.float );

	}

	const { colorNode, uniforms } = factory( args );
	for ( const [ name, value ] of Object.entries( job.uniforms ) ) {

		const node = uniforms[ name ];
		if ( ! node ) throw new Error( `the module has no uniform ${ name }` );
		if ( value.length === 1 ) node.value = value[ 0 ];
		else if ( value.length === 16 ) node.value = new THREE.Matrix4().fromArray( value );
		else if ( value.length === 9 ) node.value = new THREE.Matrix3().fromArray( value );  // column-major, like 16
		else node.value = new ( [ null, null, THREE.Vector2, THREE.Vector3, THREE.Vector4 ][ value.length ] )( ...value );

	}

	const material = new THREE.MeshBasicNodeMaterial();
	material.colorNode = colorNode;
	material.outputNode = TSL.vec4( colorNode );  // raw colour: no tone mapping, no colour-space conversion
	const quad = new THREE.QuadMesh( material );
	const target = new THREE.RenderTarget( job.width, job.height, { type: THREE.FloatType, format: THREE.RGBAFormat, depthBuffer: false } );
	target.texture.minFilter = target.texture.magFilter = THREE.NearestFilter;
	renderer.setRenderTarget( target );
	const started = performance.now();
	quad.render( renderer );
	const pixels = await renderer.readRenderTargetPixelsAsync( target, 0, 0, job.width, job.height );
	const milliseconds = performance.now() - started;
	renderer.setRenderTarget( null );
	target.dispose();
	material.dispose();
	disposables.forEach( ( d ) => d.dispose() );
	return { pixels: encode( new Float32Array( pixels ) ), floatTarget: true, rowOrder: job.backend === 'webgpu' ? 'top-first' : 'bottom-first', milliseconds };

}

export { decode, encode };

window.wgRenderWebGL2 = renderWebGL2;
window.wgRenderWebGPU = renderWebGPU;
window.wgRenderThree = renderThree;
window.wgReady = true;
