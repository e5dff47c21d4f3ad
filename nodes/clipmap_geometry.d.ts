// Types of clipmap_geometry.js: the clipmap ocean mesh for three.js (see the top of that file).
import type { BufferGeometry } from 'three';

export interface ClipmapOptions {
	/** Grid levels, 1 to 16; level L is spaced spacing * 2^L (default 7). */
	levels?: number;
	/** Half the side of the square each level shows, in its own cells: even, at least 10 (default 32). */
	halfCells?: number;
	/** The finest level's spacing (m), a power of two (default 0.5). */
	spacing?: number;
}

export interface ClipmapArrays {
	positions: Float32Array;
	normals: Float32Array;
	uvs: Float32Array;
	indices: Uint32Array;
	/** The first vertex of each level, then the vertex count. */
	levelStarts: number[];
}

/** The mesh's arrays alone; throws a RangeError for options out of range. */
export function clipmapArrays( options?: ClipmapOptions ): ClipmapArrays;

/** The mesh as a BufferGeometry with position, normal and uv attributes and an infinite bounding sphere. */
export function clipmapGeometry( options?: ClipmapOptions ): BufferGeometry;
