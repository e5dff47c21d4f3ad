// Renders the packaged graph on the three.js backend named by ?backend=webgpu|webgl2 into a float
// render target and publishes one row of pixels as window.appResult for the test to check.
import { FloatType, MeshBasicNodeMaterial, NearestFilter, QuadMesh, RenderTarget, RGBAFormat, WebGPURenderer } from 'three/webgpu';
import { vec4 } from 'three/tsl';
import { createTintRamp, THREE_VERSION } from 'water-shaders';

interface AppResult {
	backend?: string;
	version?: string;
	pixels?: number[];
	error?: string;
}

declare global {
	interface Window { appResult?: AppResult }
}

export const WIDTH = 64;
export const HEIGHT = 4;

async function main(): Promise<AppResult> {
	const wanted = new URLSearchParams( location.search ).get( 'backend' ) ?? 'webgpu';
	const renderer = new WebGPURenderer( { forceWebGL: wanted === 'webgl2', antialias: false } );
	await renderer.init();
	const { colorNode, uniforms } = createTintRamp();
	uniforms.tintColor.value.set( 0.2, 0.6, 0.9 );
	uniforms.gain.value = 0.5;
	const material = new MeshBasicNodeMaterial();
	material.colorNode = colorNode;
	material.outputNode = vec4( colorNode );  // raw colour: no tone mapping or colour-space conversion
	const quad = new QuadMesh( material );
	const target = new RenderTarget( WIDTH, HEIGHT, { type: FloatType, format: RGBAFormat, depthBuffer: false } );
	target.texture.minFilter = target.texture.magFilter = NearestFilter;
	renderer.setRenderTarget( target );
	quad.render( renderer );
	const pixels = await renderer.readRenderTargetPixelsAsync( target, 0, 0, WIDTH, 1 );
	const backend = ( renderer.backend as { isWebGPUBackend?: boolean } ).isWebGPUBackend ? 'webgpu' : 'webgl2';
	return { backend, version: THREE_VERSION, pixels: Array.from( pixels as Float32Array ) };
}

main().then( ( result ) => { window.appResult = result; },
	( error: unknown ) => { window.appResult = { error: String( error ) }; } );
