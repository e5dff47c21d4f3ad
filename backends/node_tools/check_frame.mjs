// Builds each emitted <frame>.frame.tsl.js (beside its pass modules) with the pinned three.js: the
// frame factory with every application target its FRAME description names, with and without a
// camera, from every `start`; each missing target refused by name; the output node in a
// MeshBasicNodeMaterial. Prints one JSON line per file.
import { register } from 'node:module';
import { pathToFileURL } from 'node:url';

register( './three_resolve_hook.mjs', import.meta.url );

const { MeshBasicNodeMaterial, DataTexture, FloatType, RGBAFormat, PerspectiveCamera } = await import( 'three/webgpu' );
const { texture } = await import( 'three/tsl' );

const data = new DataTexture( new Float32Array( 4 * 4 ), 2, 2, RGBAFormat, FloatType );

function checkBuilt( built, names ) {

	if ( ! built.outputNode || ! built.outputNode.isNode ) throw new Error( 'outputNode is not a node' );
	const found = Object.keys( built.passes );
	if ( JSON.stringify( found ) !== JSON.stringify( names ) ) throw new Error( `passes ${ JSON.stringify( found ) }, expected ${ JSON.stringify( names ) }` );
	for ( const name of names ) {

		const result = built.passes[ name ];
		if ( ! result.colorNode || ! result.colorNode.isNode ) throw new Error( `passes[ ${ name } ].colorNode is not a node` );
		for ( const [ key, node ] of Object.entries( result.uniforms ) ) {

			if ( ! node.isUniformNode ) throw new Error( `passes[ ${ name } ].uniforms.${ key } is not a uniform node` );

		}

	}

	if ( built.outputNode !== built.passes[ names[ names.length - 1 ] ].colorNode ) throw new Error( 'outputNode is not the last pass\'s colour' );
	new MeshBasicNodeMaterial().colorNode = built.outputNode;

}

let failed = 0;
for ( const file of process.argv.slice( 2 ) ) {

	try {

		const module = await import( pathToFileURL( file ).href );
		const factories = Object.keys( module ).filter( ( name ) => name.startsWith( 'create' ) );
		if ( factories.length !== 1 ) throw new Error( `expected one create* export, found ${ factories.join( ', ' ) || 'none' }` );
		const create = module[ factories[ 0 ] ];
		const names = module.FRAME.passes.map( ( entry ) => entry.name );
		const targets = {};
		for ( const target of module.FRAME.targets ) {

			if ( target.provided_by === 'application' ) targets[ target.name ] = texture( data );

		}

		const camera = new PerspectiveCamera();
		checkBuilt( create( { targets, camera } ), names );
		checkBuilt( create( { targets } ), names );
		for ( let k = 1; k < names.length; k ++ ) {

			checkBuilt( create( { targets, camera, start: names[ k ], input: texture( data ) } ), names.slice( k ) );

		}

		for ( const name of Object.keys( targets ) ) {

			const fewer = { ...targets };
			delete fewer[ name ];
			let message = 'no error';
			try {

				create( { targets: fewer, camera } );

			} catch ( error ) {

				message = error.message;

			}

			if ( message !== `frame: the target '${ name }' is required` ) throw new Error( `without target '${ name }': ${ message }` );

		}

		console.log( JSON.stringify( { file, ok: true } ) );

	} catch ( error ) {

		failed ++;
		console.log( JSON.stringify( { file, ok: false, message: String( error && error.stack || error ) } ) );

	}

}

process.exit( failed ? 1 : 0 );
