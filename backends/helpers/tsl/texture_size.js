// A texture's size in texels: three.js's textureSize() node is a uvec2 (TextureSizeNode.js), which
// @types/three 0.187 declares without a node type, so this one cast (through unknown, as TypeScript
// asks for unrelated types) states the type three.js gives it.
/** @type {( map: TextureNode ) => Node<'uvec2'>} */
const wgTextureSize = ( map ) => /** @type {Node<'uvec2'>} */ ( /** @type {unknown} */ ( textureSize( map ) ) );
