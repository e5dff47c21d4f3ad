// Bundles an entry with three.js left external and prints the output code (the tree-shaking test).
import { build } from 'vite';

const [ entry ] = process.argv.slice( 2 );
const output = await build( {
	logLevel: 'silent',
	configFile: false,
	build: {
		write: false,
		minify: true,
		lib: { entry, formats: [ 'es' ], fileName: 'shaken' },
		rollupOptions: { external: [ /^three(\/.*)?$/ ] },
	},
} );
const results = Array.isArray( output ) ? output : [ output ];
for ( const result of results ) for ( const chunk of result.output ) if ( chunk.type === 'chunk' ) process.stdout.write( chunk.code );
