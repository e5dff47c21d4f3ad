// Imports emitted TSL modules with the pinned three.js, calls each factory with no arguments and with
// explicit texture nodes, and puts colorNode into a MeshBasicNodeMaterial. Prints one JSON line per file.
import { register } from 'node:module';

register( './three_resolve_hook.mjs', import.meta.url );

const { MeshBasicNodeMaterial, DataTexture, FloatType, RGBAFormat, REVISION } = await import( 'three/webgpu' );
const { texture } = await import( 'three/tsl' );

let failed = 0;

for ( const file of process.argv.slice( 2 ) ) {

	try {

		const module = await import( new URL( file, 'file://' + process.cwd() + '/' ).href );
		const factories = Object.keys( module ).filter( ( name ) => name.startsWith( 'create' ) );
		if ( factories.length !== 1 ) throw new Error( `expected one create* export, found ${ factories.join( ', ' ) || 'none' }` );
		const factory = module[ factories[ 0 ] ];

		const data = new DataTexture( new Float32Array( 4 * 4 ), 2, 2, RGBAFormat, FloatType );
		const explicit = {};
		// every texture option (the factory's `key,  // color texture node ...` lines), required or not
		for ( const name of ( factory.toString().match( /^\s*(\w+)(?:: \w+)?(?: = \w+\(\))?,\s*\/\/ \w+ texture node/gm ) || [] ) ) {

			explicit[ name.trim().split( /[:, ]/ )[ 0 ] ] = texture( data );

		}

		for ( const args of [ undefined, explicit ] ) {

			let result;
			try {

				result = factory( args );

			} catch ( error ) {

				if ( args === undefined && /is required/.test( error.message ) ) continue;
				throw error;

			}

			if ( ! result.colorNode || ! result.colorNode.isNode ) throw new Error( 'colorNode is not a node' );
			if ( typeof result.uniforms !== 'object' ) throw new Error( 'uniforms missing' );
			for ( const [ name, node ] of Object.entries( result.uniforms ) ) {

				if ( ! node.isUniformNode ) throw new Error( `uniforms.${ name } is not a uniform node` );

			}

			const material = new MeshBasicNodeMaterial();
			material.colorNode = result.colorNode;
			for ( const stage of [ 'positionNode', 'normalNode' ] ) {  // a material's vertex-stage outputs

				if ( stage in result && ! result[ stage ].isNode ) throw new Error( `${ stage } is not a node` );
				if ( stage in result ) material[ stage ] = result[ stage ];

			}

		}

		if ( module.THREE_VERSION !== `0.${ REVISION }.0` ) throw new Error( `module targets three ${ module.THREE_VERSION }, installed r${ REVISION }` );
		console.log( JSON.stringify( { file, ok: true, factory: factories[ 0 ], inputs: Object.keys( explicit ) } ) );

	} catch ( error ) {

		failed ++;
		console.log( JSON.stringify( { file, ok: false, message: String( error && error.stack || error ) } ) );

	}

}

process.exit( failed ? 1 : 0 );
