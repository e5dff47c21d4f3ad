// The ?water=boat view: the emitted boat_water material (Gerstner waves displaced per vertex) on a
// tessellated plane, and a boat floated every frame by the emitted js module (generated/boat.js):
// a least-squares plane through the wave heights under its hull points, then a damped step.

import * as THREE from 'three/webgpu';
import { reflector, uniform } from 'three/tsl';
import * as cpu from './generated/boat.js';

const CENTER = [ 0.6, 1.2 ];  // the boat's world (x, z), m
const YAW = 0.45;  // rad about +y: body forward is (cos yaw, sin yaw) in (x, z)
const STIFFNESS = 2.5;  // 1/s, of the critically damped spring towards the water plane

function hullMesh() {

	const hull = new THREE.Group();
	const paint = new THREE.MeshLambertMaterial( { color: 0xf2efe6 } );
	const deck = new THREE.Mesh( new THREE.BoxGeometry( 4.2, 0.5, 1.6 ), paint );
	deck.position.y = 0.1;
	const cabin = new THREE.Mesh( new THREE.BoxGeometry( 1.4, 0.6, 1.1 ), new THREE.MeshLambertMaterial( { color: 0x2f5d8a } ) );
	cabin.position.set( - 0.4, 0.6, 0 );
	hull.add( deck, cabin );
	hull.rotation.order = 'YZX';
	return hull;

}

export async function addBoat( { scene, frozenTime, demo } ) {

	const module = await import( './generated/boat_water.tsl.js' );
	const inputs = {};
	const time = uniform( frozenTime ?? 0 );
	inputs.time = time;
	const mirror = reflector( { resolutionScale: 1 } );
	mirror.target.rotateX( - Math.PI / 2 );
	scene.add( mirror.target );
	inputs.reflection = mirror;
	const built = module.createBoatWater( inputs );
	const geometry = new THREE.PlaneGeometry( 80, 80, 320, 320 );
	geometry.rotateX( - Math.PI / 2 );  // the mesh lies in xz with normal +y and is placed by translation only
	const material = new THREE.MeshBasicNodeMaterial();
	material.positionNode = built.positionNode;
	material.normalNode = built.normalNode;
	material.colorNode = built.colorNode;
	material.transparent = true;  // drawn after the opaque scene, which the viewport textures capture
	const water = new THREE.Mesh( geometry, material );
	water.frustumCulled = false;
	scene.add( water );

	const boat = hullMesh();
	scene.add( boat );
	const float = floatBoat( { boat, cpu, course: () => ( { center: CENTER, yaw: YAW } ), frozenTime, demo,
		amplitude: () => built.uniforms.waveAmplitude.value } );
	const update = ( seconds ) => {

		time.value = seconds;
		float( seconds );

	};

	return { water, uniforms: built.uniforms, update };

}

// Floats `boat` (an Object3D) on the waves with the emitted js module `cpu`: the least-squares water plane
// under the hull points, then a critically damped step towards it each frame. `course( seconds )` gives
// where the boat is, { center: [ x, z ], yaw } (a function of time only, so a frozen time is one picture).
// Returns update( seconds ).
export function floatBoat( { boat, cpu, course, frozenTime, demo, amplitude } ) {

	boat.rotation.order = 'YZX';
	const start = course( frozenTime ?? 0 );
	let pose = cpu.hull_water_plane( start.center, start.yaw, frozenTime ?? 0, amplitude() );
	let velocity = [ 0, 0, 0 ];
	const place = ( seconds ) => {

		const { center, yaw } = course( seconds );
		boat.position.set( center[ 0 ], pose[ 0 ], center[ 1 ] );
		boat.rotation.set( - pose[ 2 ], - yaw, pose[ 1 ] );
		demo.boat = { center, yaw, time: seconds, pose: [ ...pose ], amplitude: amplitude() };

	};

	place( frozenTime ?? 0 );
	let last = null;
	return ( seconds ) => {

		if ( last !== null ) {

			const dt = Math.min( seconds - last, 0.05 );
			const { center, yaw } = course( seconds );
			const target = cpu.hull_water_plane( center, yaw, seconds, amplitude() );
			velocity = cpu.damped_pose_velocity( pose, velocity, target, STIFFNESS, dt );
			pose = pose.map( ( p, i ) => p + velocity[ i ] * dt );

		}

		last = seconds;
		place( seconds );

	};

}
