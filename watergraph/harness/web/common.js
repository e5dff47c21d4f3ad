// What the full-screen harness (harness.js) and the material harness (mesh.js) share: the job's
// binary encoding, building a WebGL2 program with its uniforms and textures, the WebGPU device, shader
// module and bind group, and three.js's renderer, textures, factory parameters and uniforms.

// Typed-array helpers: jobs carry binary data as base64 (what playwright passes through JSON).
export const decode = ( base64 ) => Uint8Array.from( atob( base64 ), ( c ) => c.charCodeAt( 0 ) ).buffer;

export const encode = ( buffer ) => {

	const bytes = new Uint8Array( buffer.buffer ? buffer.buffer.slice( buffer.byteOffset, buffer.byteOffset + buffer.byteLength ) : buffer );
	let text = '';
	for ( let i = 0; i < bytes.length; i += 0x8000 ) text += String.fromCharCode.apply( null, bytes.subarray( i, i + 0x8000 ) );
	return btoa( text );

};

// --- raw WebGL2 ----------------------------------------------------------------------------------

// Compile, link (capturing `captured` by transform feedback when given) and use a program.
export function glProgram( gl, vertex, fragment, captured = null ) {

	const compile = ( type, source ) => {

		const shader = gl.createShader( type );
		gl.shaderSource( shader, source );
		gl.compileShader( shader );
		if ( ! gl.getShaderParameter( shader, gl.COMPILE_STATUS ) ) throw new Error( 'GLSL ES compile error: ' + gl.getShaderInfoLog( shader ) );
		return shader;

	};

	const program = gl.createProgram();
	gl.attachShader( program, compile( gl.VERTEX_SHADER, vertex ) );
	gl.attachShader( program, compile( gl.FRAGMENT_SHADER, fragment ) );
	if ( captured ) gl.transformFeedbackVaryings( program, captured, gl.INTERLEAVED_ATTRIBS );
	gl.linkProgram( program );
	if ( ! gl.getProgramParameter( program, gl.LINK_STATUS ) ) throw new Error( 'GLSL ES link error: ' + gl.getProgramInfoLog( program ) );
	gl.useProgram( program );
	return program;

}

// Every uniform by its declared type (an int, uint or their vectors set through a float call is
// GL_INVALID_OPERATION).
export function glUniforms( gl, program, uniforms ) {

	for ( const u of uniforms ) {

		const location = gl.getUniformLocation( program, u.name );
		if ( location === null ) continue;
		const v = u.value;
		if ( u.length ) { // a uniform array: every element at once, tightly packed

			gl[ `uniform${ v.length / u.length }fv` ]( location, v );
			continue;

		}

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

}

// The input textures on units 0..n-1 (rows bottom-first, as GL reads them); returns the next free unit.
export function glTextures( gl, program, textures ) {

	let unit = 0;
	gl.pixelStorei( gl.UNPACK_ALIGNMENT, 1 );
	for ( const t of textures ) {

		const texture = gl.createTexture();
		gl.activeTexture( gl.TEXTURE0 + unit );
		gl.bindTexture( gl.TEXTURE_2D, texture );
		const data = decode( t.data );
		if ( t.kind === 'color' ) gl.texImage2D( gl.TEXTURE_2D, 0, gl.RGBA8, t.width, t.height, 0, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array( data ) );
		else if ( t.kind === 'depth' ) gl.texImage2D( gl.TEXTURE_2D, 0, gl.R32F, t.width, t.height, 0, gl.RED, gl.FLOAT, new Float32Array( data ) );
		else gl.texImage2D( gl.TEXTURE_2D, 0, gl.RGBA32F, t.width, t.height, 0, gl.RGBA, gl.FLOAT, new Float32Array( data ) );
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

	return unit;

}

export function glCheck( gl ) {

	const error = gl.getError();
	if ( error !== gl.NO_ERROR ) throw new Error( 'WebGL error ' + error );

}

// --- raw WebGPU ----------------------------------------------------------------------------------

let gpuDevice = null;

export async function device() {

	if ( gpuDevice ) return gpuDevice;
	if ( ! navigator.gpu ) throw new Error( 'WebGPU is not available (navigator.gpu is missing)' );
	const adapter = await navigator.gpu.requestAdapter();
	if ( ! adapter ) throw new Error( 'WebGPU: no adapter' );
	gpuDevice = await adapter.requestDevice();
	return gpuDevice;

}

export async function shaderModule( gpu, code ) {

	const module = gpu.createShaderModule( { code } );
	const info = await module.getCompilationInfo();
	const errors = info.messages.filter( ( m ) => m.type === 'error' );
	if ( errors.length ) throw new Error( 'WGSL (Tint) error: ' + errors.map( ( m ) => `${ m.lineNum }:${ m.linePos } ${ m.message }` ).join( '\n' ) );
	return module;

}

// An explicit layout from the binding table: 'auto' would drop every binding the shader does not read
// (and then reject the bind group's entry for it). The uniforms are visible to the vertex stage too.
export function gpuBindGroupLayout( gpu, bindings, bindingLayout ) {

	const entries = bindings.map( ( b ) => {

		const [ resource, type ] = bindingLayout[ b.kind ];
		const visibility = GPUShaderStage.FRAGMENT | ( resource === 'buffer' ? GPUShaderStage.VERTEX : 0 );
		const detail = resource === 'texture' ? { sampleType: type, viewDimension: '2d' } : { type };
		return { binding: b.binding, visibility, [ resource ]: detail };

	} );
	return gpu.createBindGroupLayout( { entries } );

}

// The bind group of a job: its uniform buffer, one sampler per wrap mode, its textures (rows top-first).
// Returns the group and what to destroy afterwards.
export function gpuBindGroup( gpu, layout, job ) {

	const uniformData = decode( job.uniforms );
	const uniformBuffer = gpu.createBuffer( { size: Math.max( 16, Math.ceil( uniformData.byteLength / 16 ) * 16 ), usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST } );
	gpu.queue.writeBuffer( uniformBuffer, 0, uniformData );
	const samplers = {};
	for ( const [ mode, address ] of [ [ 'clamp', 'clamp-to-edge' ], [ 'repeat', 'repeat' ] ] ) {

		samplers[ mode ] = gpu.createSampler( { magFilter: 'linear', minFilter: 'linear', addressModeU: address, addressModeV: address } );

	}

	const disposables = [ uniformBuffer ];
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
		disposables.push( texture );

	}

	return { bindGroup: gpu.createBindGroup( { layout, entries } ), disposables };

}

// --- three.js --------------------------------------------------------------------------------------

const threeRenderers = {};

// One WebGPURenderer per backend ('webgl2' forces its WebGL2 backend), shared by both harness pages.
export async function threeRenderer( THREE, backend ) {

	if ( ! threeRenderers[ backend ] ) {

		const renderer = new THREE.WebGPURenderer( { forceWebGL: backend === 'webgl2', antialias: false } );
		await renderer.init();
		threeRenderers[ backend ] = renderer;

	}

	const renderer = threeRenderers[ backend ];
	const actual = renderer.backend.isWebGPUBackend ? 'webgpu' : 'webgl2';
	if ( actual !== backend ) throw new Error( `three.js started its ${ actual } backend, not ${ backend }` );
	return renderer;

}

// Runs ``work`` (a three.js render or compute, with its read-back) and throws what three.js reported
// meanwhile: a shader or pipeline it could not build is a WebGPU validation error and a console.error,
// and three then draws nothing (a black image) instead of failing. A render that failed is an error.
export async function threeChecked( renderer, work ) {

	const errors = [];
	const original = console.error;
	console.error = ( ...args ) => {

		errors.push( args.map( String ).join( ' ' ) );
		original.apply( console, args );

	};
	const gpu = renderer.backend.device;  // undefined on three's WebGL2 backend
	gpu?.pushErrorScope( 'validation' );
	let result, failure;
	try {

		result = await work();

	} catch ( error ) {

		failure = error;

	}
	const validation = await gpu?.popErrorScope();
	console.error = original;
	if ( validation ) throw new Error( 'three.js: WebGPU validation error: ' + validation.message );
	if ( errors.length ) throw new Error( 'three.js reported an error: ' + errors[ 0 ] );
	if ( failure ) throw failure;
	return result;

}

// DataTextures for a job's textures (rows as the job gives them; three uploads them unflipped).
export function threeTextures( THREE, textures ) {

	const result = {};
	for ( const [ name, t ] of Object.entries( textures ?? {} ) ) {

		let texture;
		if ( t.kind === 'color' ) {

			texture = new THREE.DataTexture( new Uint8Array( decode( t.data ) ), t.width, t.height, THREE.RGBAFormat, THREE.UnsignedByteType );
			texture.magFilter = texture.minFilter = THREE.LinearFilter;

		} else {

			const format = t.kind === 'depth' ? THREE.RedFormat : THREE.RGBAFormat;
			texture = new THREE.DataTexture( new Float32Array( decode( t.data ) ), t.width, t.height, format, THREE.FloatType );
			texture.magFilter = texture.minFilter = THREE.NearestFilter;

		}

		texture.wrapS = texture.wrapT = t.wrap === 'repeat' ? THREE.RepeatWrapping : THREE.ClampToEdgeWrapping;
		texture.generateMipmaps = false;
		texture.flipY = false;
		texture.needsUpdate = true;
		result[ name ] = texture;

	}

	return result;

}

// The factory's arguments: textures, G-buffer maps and per-draw values, by parameter name.
export function threeParameters( THREE, TSL, parameters, textures ) {

	const args = {};
	for ( const [ parameter, source ] of Object.entries( parameters ?? {} ) ) {

		if ( source.texture ) args[ parameter ] = TSL.texture( textures[ source.texture ] );
		else if ( source.gbuffer ) args[ parameter ] = TSL.textureLoad( textures[ source.gbuffer ], TSL.ivec2( TSL.screenCoordinate.xy ) ).xyz;
		else if ( source.matrix ) args[ parameter ] = TSL.uniform( new THREE.Matrix4().fromArray( source.matrix ) );
		else if ( source.vector ) args[ parameter ] = TSL.uniform( new THREE.Vector3( ...source.vector ) );
		else if ( 'float' in source ) args[ parameter ] = TSL.uniform( source.float );

	}

	return args;

}

// The module's own uniform nodes, set from the job (matrices column-major).
export function setThreeUniforms( THREE, uniforms, values ) {

	for ( const [ name, value ] of Object.entries( values ) ) {

		const node = uniforms[ name ];
		if ( ! node ) throw new Error( `the module has no uniform ${ name }` );
		if ( Array.isArray( value[ 0 ] ) ) setUniformArray( node, value );
		else if ( value.length === 1 ) node.value = value[ 0 ];
		else if ( value.length === 16 ) node.value = new THREE.Matrix4().fromArray( value );
		else if ( value.length === 9 ) node.value = new THREE.Matrix3().fromArray( value );
		else node.value = new ( [ null, null, THREE.Vector2, THREE.Vector3, THREE.Vector4 ][ value.length ] )( ...value );

	}

}

// A uniformArray node's elements, one list of components per element (numbers for float elements).
export function setUniformArray( node, elements ) {

	elements.forEach( ( element, k ) => {

		if ( element.length === 1 ) node.array[ k ] = element[ 0 ];
		else node.array[ k ].fromArray( element );

	} );

}
