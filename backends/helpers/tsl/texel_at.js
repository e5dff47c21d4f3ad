// Texel fetch at bottom-left-origin coordinates, clamped to the edge.
/** @type {( map: TextureNode, texel: Node<'ivec2'> ) => TextureNode} */
const wgTexelAt = ( map, texel ) => {
	const size = ivec2( wgTextureSize( map ) );
	const clamped = wgClampIvec2( texel, ivec2( 0 ), sub( size, 1 ) );
	return map.load( ivec2( clamped.x, sub( sub( size.y, 1 ), clamped.y ) ) );
};
