// Resolve `three` and `three/*` from watergraph's pinned install, wherever the importing module lives.
const root = process.env.WATERGRAPH_NODE_ROOT;

export async function resolve( specifier, context, nextResolve ) {

	if ( root && ( specifier === 'three' || specifier.startsWith( 'three/' ) ) ) {

		return nextResolve( specifier, { ...context, parentURL: new URL( 'package.json', root ).href } );

	}

	return nextResolve( specifier, context );

}
