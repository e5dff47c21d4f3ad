// The clipmap ocean mesh for three.js: the same vertices, in the same order, with the same attributes
// as watergraph.nodes.clipmap_geometry.clipmap_geometry (Python), for a material whose positionNode
// calls the clipmap node (watergraph.nodes.clipmap.clipmap_world_xz).
//
//   import { clipmapGeometry } from './clipmap_geometry.js';
//   const water = new THREE.Mesh( clipmapGeometry( { levels: 7, halfCells: 32, spacing: 0.5 } ), material );
//   scene.add( water );  // leave its transform at identity: the node places every vertex in world space
//
// Level L (0 = finest) is a grid of spacing s = spacing * 2^L over the indices i, j in [-E, E],
// E = halfCells + 2, without the open square |i|, |j| < halfCells / 2 on every level but the finest.
// Attributes: position = (i s, 0, j s) (m), normal = (0, 1, 0), uv = (s, +-halfCells * s): the level's
// spacing and the half-size of the square it shows, negative on the outermost level. Triangles are
// counter-clockwise seen from +y. The bounding sphere is infinite: the vertices move with the camera,
// so three.js must not cull the mesh by where its vertices sit before the shader moves them.
// Types: clipmap_geometry.d.ts beside this file. Both ship in the watergraph wheel (watergraph/nodes/).

import { BufferAttribute, BufferGeometry, Sphere, Vector3 } from 'three';

const SLACK_CELLS = 2;

function check( levels, halfCells, spacing ) {

	if ( ! Number.isInteger( levels ) || levels < 1 || levels > 16 ) throw new RangeError( `clipmap levels must be an integer in [1, 16], not ${ levels }` );
	if ( ! Number.isInteger( halfCells ) || halfCells < 10 || halfCells % 2 ) throw new RangeError( `clipmap halfCells must be an even integer of at least 10, not ${ halfCells }` );
	const exponent = Math.log2( spacing );
	if ( ! ( spacing > 0 ) || ! Number.isInteger( exponent ) ) throw new RangeError( `clipmap spacing must be a power of two (m), not ${ spacing }` );

}

// The arrays alone (no three.js object): positions, normals (3 per vertex), uvs (2), indices (3 per
// triangle) and levelStarts (the first vertex of each level, then the vertex count).
export function clipmapArrays( { levels = 7, halfCells = 32, spacing = 0.5 } = {} ) {

	check( levels, halfCells, spacing );
	const extent = halfCells + SLACK_CELLS;
	const hole = halfCells / 2;
	const side = 2 * extent + 1;
	const inHole = ( i, j ) => Math.abs( i ) < hole && Math.abs( j ) < hole;
	const quadInHole = ( i, j ) => i >= - hole && i + 1 <= hole && j >= - hole && j + 1 <= hole;
	const perLevel = ( level ) => side * side - ( level === 0 ? 0 : ( halfCells - 1 ) * ( halfCells - 1 ) );
	let vertexCount = 0;
	const levelStarts = [ 0 ];
	for ( let level = 0; level < levels; level ++ ) levelStarts.push( vertexCount += perLevel( level ) );
	const positions = new Float32Array( vertexCount * 3 );
	const normals = new Float32Array( vertexCount * 3 );
	const uvs = new Float32Array( vertexCount * 2 );
	const triangles = [];
	const number = new Int32Array( side * side );
	let next = 0;
	for ( let level = 0; level < levels; level ++ ) {

		const step = spacing * 2 ** level;
		const halfSize = halfCells * step * ( level < levels - 1 ? 1 : - 1 );
		for ( let j = - extent; j <= extent; j ++ ) {

			for ( let i = - extent; i <= extent; i ++ ) {

				const slot = ( j + extent ) * side + i + extent;
				if ( level > 0 && inHole( i, j ) ) {

					number[ slot ] = - 1;
					continue;

				}

				number[ slot ] = next;
				positions.set( [ i * step, 0, j * step ], next * 3 );
				normals.set( [ 0, 1, 0 ], next * 3 );
				uvs.set( [ step, halfSize ], next * 2 );
				next ++;

			}

		}

		for ( let j = - extent; j < extent; j ++ ) {

			for ( let i = - extent; i < extent; i ++ ) {

				if ( level > 0 && quadInHole( i, j ) ) continue;
				const a = number[ ( j + extent ) * side + i + extent ];
				const c = number[ ( j + 1 + extent ) * side + i + extent ];
				triangles.push( a, c, a + 1, a + 1, c, c + 1 );

			}

		}

	}

	return { positions, normals, uvs, indices: new Uint32Array( triangles ), levelStarts };

}

// A THREE.BufferGeometry to draw as is with the clipmap material (see the top of this file).
export function clipmapGeometry( options = {} ) {

	const { positions, normals, uvs, indices } = clipmapArrays( options );
	const geometry = new BufferGeometry();
	geometry.setAttribute( 'position', new BufferAttribute( positions, 3 ) );
	geometry.setAttribute( 'normal', new BufferAttribute( normals, 3 ) );
	geometry.setAttribute( 'uv', new BufferAttribute( uvs, 2 ) );
	geometry.setIndex( new BufferAttribute( indices, 1 ) );
	geometry.boundingSphere = new Sphere( new Vector3(), Infinity );
	return geometry;

}
