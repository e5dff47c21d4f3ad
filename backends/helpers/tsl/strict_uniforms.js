// The factory's `uniforms`, refusing a key spelled the Python way: `uniforms.wave_amplitude` (the
// graph's name, as `watergraph list` prints it) would read undefined, and `.value = ...` on it fail with
// a TypeError that names neither key. Reading a key that is one of the keys but for underscores and
// case throws an Error naming that key; any other absent key reads undefined, so `uniforms.ssrQuality?.value`
// still asks whether the graph has the uniform. Setting an absent key, or a key itself rather than its
// `.value`, throws (naming the key to use, or listing them).
/** @type {( factory: string, uniforms: object, key: string ) => string | undefined} */
const wgRightUniformKey = ( factory, uniforms, key ) => {

	const plain = ( /** @type {string} */ k ) => k.replace( /_/g, '' ).toLowerCase();
	const right = Object.keys( uniforms ).find( ( k ) => plain( k ) === plain( key ) );
	return right === undefined ? undefined : factory + '(): uniforms has no key \'' + key + '\': use uniforms.' +
		right + ' (JavaScript keys are camelCase; ' + key + ' is the graph\'s Python name)';

};
/**
 * @template {object} T
 * @param {T} uniforms
 * @param {string} factory
 * @returns {T}
 */
const wgStrictUniforms = ( uniforms, factory ) => new Proxy( uniforms, {
	get( target, key, receiver ) {

		const wrong = typeof key === 'string' && ! ( key in target ) ?
			wgRightUniformKey( factory, target, key ) : undefined;
		if ( wrong !== undefined ) throw new Error( wrong );
		return Reflect.get( target, key, receiver );

	},
	set( target, key ) {

		const name = String( key );
		throw new Error( name in target ? factory + '(): uniforms.' + name + ' is a uniform node: set uniforms.' +
			name + '.value instead' : wgRightUniformKey( factory, target, name ) ??
			factory + '(): uniforms has no key \'' + name + '\'; its keys are ' + Object.keys( target ).join( ', ' ) );

	},
} );
