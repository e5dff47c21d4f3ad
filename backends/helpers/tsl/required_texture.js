// A required texture input (wg.texture(..., required=True)) has no stand-in: anything but
// a texture node holding a texture is refused, and the error says what was given (never its value).
// Typed for what a JavaScript caller may pass instead; a texture node passes the check as itself.
/** @typedef {{ isTextureNode?: boolean, isTexture?: boolean, value?: { isTexture?: boolean } | null }} WgGiven */
/** @type {( node: WgGiven | string | null | undefined ) => node is TextureNode} */
const wgHoldsTexture = ( node ) => node != null && typeof node === 'object' && node.isTextureNode === true &&
	node.value != null && node.value.isTexture === true;
/** @type {( node: WgGiven | string | null | undefined ) => string} */
const wgGivenInstead = ( node ) => node == null ? 'nothing'
	: typeof node === 'string' ? 'a string (a file name? load the texture first)'
	: node.isTexture === true ? 'a THREE.Texture, not a node: wrap it in texture( ... )'
	: node.isTextureNode === true ? 'a texture node without a texture' : typeof node;
