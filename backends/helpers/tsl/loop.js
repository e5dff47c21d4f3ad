// Loop from 0 to count - 1, its index named `name` in the shader and in the body's argument (three's
// LoopNode.js reads `name`; @types/three 0.187 does not declare it, so the range is passed as the
// type it declares: an upcast, not a cast to something it is not).
/** @type {( count: number, name: string, body: ( index: Record<string, Node<'int'>> ) => void ) => void} */
const wgLoop = ( count, name, body ) => {
	const range = { start: int( 0 ), end: int( count ), type: 'int', condition: '<', name };
	Loop( /** @type {{ start: Node<'int'>, end: Node<'int'> }} */ ( range ), body );
};
