// Depth is read at the nearest texel, clamped to the edge (never filtered). The texel is found from
// the bottom-left-origin uv and its row then flipped, exactly as the GLSL and WGSL output do.
/** @type {( depthMap: TextureNode, uv: Node<'vec2'> ) => Node<'float'>} */
const wgDepthAt = ( depthMap, uv ) => {
	const size = ivec2( wgTextureSize( depthMap ) );
	const texel = wgClampIvec2( ivec2( floor( mul( uv, vec2( size ) ) ) ), ivec2( 0 ), sub( size, 1 ) );
	return depthMap.load( ivec2( texel.x, sub( sub( size.y, 1 ), texel.y ) ) ).x;
};
