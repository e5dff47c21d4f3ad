// The ?water=harbour view: the emitted harbour_water material (a clipmap Gerstner ocean, planar
// reflection over the analytic sky, refraction, Fresnel, crest and shore foam, the boat's Kelvin wake
// and foam trail, hull mask) inside a bowl
// of ground: an island in the bay and a shore all round that rises above the water well before the
// clipmap ends, so the sea's outer edge lies under the ground (as production ocean libraries
// recommend). An open boat floats on it with the emitted js module (generated/harbour.js); its hull
// mask (the helper watergraph/nodes/hull_mask.js, copied to generated/) keeps the water out of the
// boat, whose deck lies below the waterline.

import * as THREE from 'three/webgpu';
import { reflector, texture, uniform } from 'three/tsl';
import * as cpu from './generated/harbour.js';
import { SkyMesh } from 'three/addons/objects/SkyMesh.js';
import { floatBoat } from './boat.js';
import { loadFoamTexture } from './foam.js';
import { clipmapGeometry } from './generated/clipmap_geometry.js';
import { addHullVolume, createHullMask, hullVolumeGeometry, renderHullMask } from './generated/hull_mask.js';

// The boat's course: counter-clockwise round a circle in the bay, a function of time only (a frozen
// time is one picture). At the demo's t = 1.25 s it is in front of the camera, heading left.
const COURSE = { center: [ 0, 2 ], radius: 9, speed: 2.5, startAngle: 1.1 };  // m, m, m/s, rad

/** Where the boat is at `seconds`: { center: [ x, z ] m, yaw rad about +y (forward = (cos, sin) in x, z) }. */
export function boatCourse( seconds ) {

	const angle = COURSE.startAngle + COURSE.speed * seconds / COURSE.radius;
	const center = [ COURSE.center[ 0 ] + COURSE.radius * Math.cos( angle ), COURSE.center[ 1 ] + COURSE.radius * Math.sin( angle ) ];
	return { center, yaw: angle + Math.PI / 2 };

}

const HULL = { length: 4.2, beam: 1.6, keel: - 0.35, deck: - 0.15, gunwale: 0.45 };  // m, boat frame
export const ISLAND = [ - 10, - 16 ];  // world (x, z) of the island's summit, m
const SEABED = - 7;  // m
const CLIPMAP = { levels: 5, halfCells: 32, spacing: 0.25 };  // reaches 32 * 0.25 * 2^4 = 128 m around the camera
const GROUND_HALF_SIZE = 200;  // m: the land beyond the shore (above water from r = 48 m on) covers the clipmap's edge
const SKY_LAYER = 30;
const PATH_STEP = 0.5;  // s between the wake's path samples (16 of them: 8 s, 20 m of wake)  // the sky dome's layer: the main camera sees it, the reflector's camera does not

/** Ground height (m) at world (x, z): the seabed, the island and the shore ring, whichever is highest. */
export function groundHeight( x, z ) {

	const island = 4 - 0.0561 * ( ( x - ISLAND[ 0 ] ) ** 2 + ( z - ISLAND[ 1 ] ) ** 2 );  // 0 at 8.4 m, -7 at 14 m
	const r = Math.hypot( x, z );
	const t = Math.min( Math.max( ( r - 38 ) / 12, 0 ), 1 );
	const shore = SEABED + ( 3 - SEABED ) * t * t * ( 3 - 2 * t );  // smoothstep from -7 m at 38 m to 3 m at 50 m
	return Math.max( SEABED, island, shore );

}

function ground() {

	// the shaped part (the bay, the island) on a 1 m grid; flat land at the shore's height all round it
	const group = new THREE.Group();
	const flat = new THREE.MeshLambertMaterial( { color: new THREE.Color( 0.30, 0.50, 0.22 ) } );
	const outer = GROUND_HALF_SIZE, inner = 116, width = outer - inner;  // overlaps the shaped part by 4 m: no seam
	for ( const [ x, z, w, d ] of [ [ 0, - ( inner + width / 2 ), 2 * outer, width ], [ 0, inner + width / 2, 2 * outer, width ],
		[ - ( inner + width / 2 ), 0, width, 2 * inner ], [ inner + width / 2, 0, width, 2 * inner ] ] ) {

		const land = new THREE.Mesh( new THREE.PlaneGeometry( w, d ), flat );
		land.rotation.x = - Math.PI / 2;
		land.position.set( x, groundHeight( inner, inner ), z );
		group.add( land );

	}

	const geometry = new THREE.PlaneGeometry( 240, 240, 240, 240 );
	geometry.rotateX( - Math.PI / 2 );
	const position = geometry.attributes.position;
	const colors = [];
	const grass = new THREE.Color( 0.30, 0.50, 0.22 ), sand = new THREE.Color( 0.86, 0.78, 0.58 ), bed = new THREE.Color( 0.55, 0.50, 0.38 );
	for ( let i = 0; i < position.count; i ++ ) {

		const h = groundHeight( position.getX( i ), position.getZ( i ) );
		position.setY( i, h );
		const c = h > 1.2 ? grass : h > - 0.8 ? sand : bed;
		colors.push( c.r, c.g, c.b );

	}

	geometry.setAttribute( 'color', new THREE.Float32BufferAttribute( colors, 3 ) );
	geometry.computeVertexNormals();
	group.add( new THREE.Mesh( geometry, new THREE.MeshLambertMaterial( { vertexColors: true } ) ) );
	return group;

}

// An open boat: a floor (the deck, below the waterline) and four walls up to the gunwale.
function openBoat() {

	const boat = new THREE.Group();
	const paint = new THREE.MeshLambertMaterial( { color: 0xf2efe6 } );
	const wood = new THREE.MeshLambertMaterial( { color: 0x9a6a3a } );
	const { length, beam, keel, deck, gunwale } = HULL;
	const wall = 0.08;
	const part = ( size, position, material ) => {

		const mesh = new THREE.Mesh( new THREE.BoxGeometry( ...size ), material );
		mesh.position.set( ...position );
		boat.add( mesh );

	};

	part( [ length, deck - keel, beam ], [ 0, ( keel + deck ) / 2, 0 ], paint );  // the bottom, up to the deck
	part( [ length - 2 * wall, 0.02, beam - 2 * wall ], [ 0, deck + 0.01, 0 ], wood );  // deck boards
	const height = gunwale - deck;
	part( [ length, height, wall ], [ 0, deck + height / 2, ( beam - wall ) / 2 ], paint );
	part( [ length, height, wall ], [ 0, deck + height / 2, - ( beam - wall ) / 2 ], paint );
	part( [ wall, height, beam ], [ ( length - wall ) / 2, deck + height / 2, 0 ], paint );
	part( [ wall, height, beam ], [ - ( length - wall ) / 2, deck + height / 2, 0 ], paint );
	const outline = [ [ length / 2, beam / 2 ], [ length / 2, - beam / 2 ], [ - length / 2, - beam / 2 ], [ - length / 2, beam / 2 ] ];
	const volume = addHullVolume( boat, hullVolumeGeometry( outline, keel, gunwale ) );
	return { boat, volume };

}

export async function addHarbour( { renderer, scene, camera, frozenTime, demo } ) {

	// The sky: three.js's SkyMesh, on a layer of its own that the main camera sees and the reflector's
	// camera (layer 0 only) does not, so the mirror image is transparent where it saw only sky and the
	// material's analytic sky (the same model) shows there. No scene background; clear to alpha 0.
	const module = await import( './generated/harbour_water.tsl.js' );
	const sunDirection = new THREE.Vector3( - 0.35, 0.42, - 0.84 ).normalize();
	const sky = new SkyMesh();
	sky.scale.setScalar( 1000 );
	sky.cloudCoverage.value = 0;  // the analytic sky has no clouds
	sky.sunPosition.value.copy( sunDirection );
	sky.layers.set( SKY_LAYER );
	camera.layers.enable( SKY_LAYER );
	scene.add( sky );
	scene.background = null;
	renderer.setClearColor( 0x000000, 0 );
	renderer.toneMapping = THREE.ACESFilmicToneMapping;  // the sky and its reflection are HDR (SkyMesh's units)
	renderer.toneMappingExposure = 0.6;
	scene.add( new THREE.AmbientLight( 0xffffff, 0.9 ) );
	const sun = new THREE.DirectionalLight( 0xffffff, 1.6 );
	sun.position.copy( sunDirection ).multiplyScalar( 20 );
	scene.add( sun );
	scene.add( ground() );
	camera.position.set( 7, 9, 26 );
	camera.lookAt( - 2, 0, 2 );
	camera.far = 400;
	camera.updateProjectionMatrix();

	const size = renderer.getDrawingBufferSize( new THREE.Vector2() );
	const mask = createHullMask( size.x, size.y );
	const time = uniform( frozenTime ?? 0 );
	const mirror = reflector( { resolutionScale: 1 } );
	mirror.target.rotateX( - Math.PI / 2 );
	scene.add( mirror.target );
	const foamTexture = await loadFoamTexture();
	const built = module.createHarbourWater( { time, reflection: mirror, foamTexture, hullDepth: texture( mask.depthTexture ) } );
	built.uniforms.sunDirection.value.copy( sunDirection );
	built.uniforms.shoreFoamWidth.value = 1.2;  // m of depth: a band about a metre wide on these slopes
	const geometry = clipmapGeometry( CLIPMAP );  // identity transform: the clipmap node places every vertex
	const material = new THREE.MeshBasicNodeMaterial();
	material.positionNode = built.positionNode;
	material.normalNode = built.normalNode;
	material.colorNode = built.colorNode;
	material.transparent = true;  // after the opaque scene (the viewport textures); alpha 0 inside the hull
	const water = new THREE.Mesh( geometry, material );
	water.frustumCulled = false;
	scene.add( water );

	const { boat, volume } = openBoat();
	scene.add( boat );
	const float = floatBoat( { boat, cpu, course: boatCourse, frozenTime, demo, amplitude: () => built.uniforms.waveAmplitude.value } );
	// The wake: the boat's last PATH_SAMPLES positions, one every PATH_STEP seconds, newest first, from
	// its course (a function of time: a frozen time gives one picture). Strength 1: a full-size wake.
	const path = built.uniforms.boatPath.array;
	const writePath = ( seconds ) => {

		for ( let k = 0; k < path.length; k ++ ) {

			const emitted = seconds - k * PATH_STEP;
			const { center } = boatCourse( emitted );
			path[ k ].set( center[ 0 ], center[ 1 ], emitted, 1 );

		}

	};

	writePath( frozenTime ?? 0 );
	const update = ( seconds ) => {

		time.value = seconds;
		float( seconds );
		writePath( seconds );

	};

	const draw = () => {

		renderHullMask( renderer, scene, camera, mask );  // the boat has moved: its mask first
		renderer.render( scene, camera );

	};

	return { water, boat, volume, mask, uniforms: built.uniforms, update, draw };

}
