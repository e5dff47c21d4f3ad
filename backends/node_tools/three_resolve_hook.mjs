// Resolve `three` and `three/*` from the three.js watergraph found (a project's node_modules, or
// $WATERGRAPH_NODE_ROOT_DIR), wherever the importing module lives; load emitted `.tsl.js` files as
// ES modules even under a package.json with "type": "commonjs" (what `npm init -y` writes).
const root = process.env.WATERGRAPH_NODE_ROOT;

export async function resolve( specifier, context, nextResolve ) {

	if ( root && ( specifier === 'three' || specifier.startsWith( 'three/' ) ) ) {

		return nextResolve( specifier, { ...context, parentURL: new URL( 'package.json', root ).href } );

	}

	const resolved = await nextResolve( specifier, context );
	if ( resolved.url.startsWith( 'file:' ) && resolved.url.endsWith( '.tsl.js' ) ) return { ...resolved, format: 'module' };
	return resolved;

}
