// The factory's `uniforms`, refusing a key it does not have: a Python name (`wave_amplitude` for
// `waveAmplitude`) or a typo would read undefined, and `.value = ...` on it fail with a TypeError
// that names neither key. Reading or setting such a key throws an Error naming the key to use (the one
// equal to it but for underscores and case); assigning a key itself, not its `.value`, throws too.
// Keys that tools probe on any object (`then`, `toJSON`, names starting with `_`, `$` or `@`) and
// symbols read as usual, so awaiting, printing or wrapping the object still works.
/** @type {( factory: string, uniforms: object, key: string ) => string} */
const wgUnknownUniform = ( factory, uniforms, key ) => {

	const keys = Object.keys( uniforms );
	const plain = ( /** @type {string} */ k ) => k.replace( /_/g, '' ).toLowerCase();
	const right = keys.find( ( k ) => plain( k ) === plain( key ) );
	return factory + '(): uniforms has no key \'' + key + '\'' + ( right === undefined
		? '; its keys are ' + ( keys.join( ', ' ) || '(none)' )
		: ': use uniforms.' + right + ' (JavaScript keys are camelCase; ' + key + ' is the graph\'s Python name)' );

};
/**
 * @template {object} T
 * @param {T} uniforms
 * @param {string} factory
 * @returns {T}
 */
const wgStrictUniforms = ( uniforms, factory ) => new Proxy( uniforms, {
	get( target, key, receiver ) {

		if ( typeof key === 'string' && ! ( key in target ) && ! /^[_$@]|^(then|toJSON)$/.test( key ) ) {

			throw new Error( wgUnknownUniform( factory, target, key ) );

		}
		return Reflect.get( target, key, receiver );

	},
	set( target, key ) {

		const name = String( key );
		throw new Error( name in target ? factory + '(): uniforms.' + name + ' is a uniform node: set uniforms.' +
			name + '.value instead' : wgUnknownUniform( factory, target, name ) );

	},
} );
