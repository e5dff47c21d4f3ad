"""The TSL factory's ``uniforms`` (and a frame's) refuse a key spelled the Python way with an Error naming
the key to use: ``uniforms.wave_amplitude`` (as ``watergraph list`` prints it) names ``waveAmplitude``,
where plain JavaScript failed with "Cannot set properties of undefined". Run in Node against the
pinned three.js; the right key reads and writes ``.value`` as before, and an absent key still reads
undefined (``uniforms.ssrQuality?.value``)."""

from __future__ import annotations

from pathlib import Path

import watergraph as wg
from watergraph.backends.frame_emit import emit_frame
from watergraph.backends.tsl import emit_tsl
from watergraph.backends.tsl_types import emit_tsl_types
from watergraph.examples import mirror_lake
from watergraph.nodes.fog import depth_fog

from .three_in_node import run_with_three

PRELUDE = """
const THREE = await import( 'three/webgpu' );
const { texture } = await import( 'three/tsl' );
const data = new THREE.DataTexture( new Float32Array( 16 ), 2, 2, THREE.RGBAFormat, THREE.FloatType );
/** the message of what `run` throws, or 'no error' */
const thrown = ( run ) => {
	try { run(); return 'no error'; } catch ( e ) { return `${ e.constructor.name }: ${ e.message }`; }
};
"""


def write_lake(folder: Path) -> Path:
    program = wg.compile_graph(mirror_lake.mirror_lake)
    (folder / "mirror_lake.tsl.js").write_text(emit_tsl(program, "mirror_lake"))
    (folder / "mirror_lake.tsl.d.ts").write_text(emit_tsl_types(program))
    return folder


def test_a_python_name_on_the_factorys_uniforms_throws_naming_the_javascript_key(tmp_path):
    result = run_with_three(write_lake(tmp_path), PRELUDE + """
const m = await import( new URL( './mirror_lake.tsl.js', import.meta.url ).href );
const { uniforms } = m.createMirrorLake( { reflection: texture( data ), sceneColor: texture( data ),
	sceneDepth: texture( data ) } );
const python = thrown( () => { uniforms.wave_amplitude.value = 2; } );
const assigned = thrown( () => { uniforms.wave_amplitude = 2; } );
const replaced = thrown( () => { uniforms.waveAmplitude = 2; } );
const typo = thrown( () => uniforms.amplitude );
const absent = uniforms.ssrQuality?.value ?? null;
const added = thrown( () => { uniforms.amplitude = 2; } );
uniforms.waveAmplitude.value = 2.5;
const awaited = ( await Promise.resolve( uniforms ) ) === uniforms;
console.log( JSON.stringify( { python, assigned, replaced, typo, absent, added,
	value: uniforms.waveAmplitude.value, awaited, keys: Object.keys( uniforms ),
	json: JSON.stringify( uniforms ).length > 2 } ) );
""")
    hint = ("createMirrorLake(): uniforms has no key 'wave_amplitude': use uniforms.waveAmplitude "
            "(JavaScript keys are camelCase; wave_amplitude is the graph's Python name)")
    assert result["python"] == f"Error: {hint}"
    assert result["assigned"] == f"Error: {hint}"
    assert result["replaced"] == ("Error: createMirrorLake(): uniforms.waveAmplitude is a uniform node: "
                                  "set uniforms.waveAmplitude.value instead")
    keys = ["distortionStrength", "extinction", "fogColor", "ior", "refractionOffset", "waveAmplitude"]
    # a key no uniform has but for underscores and case reads undefined: `uniforms.ssrQuality?.value` asks
    # whether the graph has one (the web demo does); setting it throws, listing the keys
    assert result["typo"] == "no error" and result["absent"] is None
    assert result["added"] == ("Error: createMirrorLake(): uniforms has no key 'amplitude'; its keys are "
                               + ", ".join(keys))
    assert result["value"] == 2.5 and result["awaited"] and result["json"]
    assert result["keys"] == keys  # mirror_lake's uniforms, camelCase (watergraph list prints the same)


def test_a_frames_uniforms_refuse_a_python_name_too(tmp_path):
    for name, text in emit_frame(wg.frame("lake", mirror_lake.mirror_lake, wg.graph(depth_fog))).items():
        (tmp_path / name).write_text(text)
    result = run_with_three(tmp_path, PRELUDE + """
const m = await import( new URL( './lake.frame.tsl.js', import.meta.url ).href );
const camera = new THREE.PerspectiveCamera();
const frame = m.createLakeFrame( { camera, targets: { scene_color: texture( data ), scene_depth: texture( data ),
	reflection: texture( data ) } } );
frame.uniforms.fogColor.value = new THREE.Vector3( 0.9, 0.1, 0.5 );
console.log( JSON.stringify( { python: thrown( () => { frame.uniforms.fog_color.value = 1; } ),
	value: frame.uniforms.fogColor.value.toArray() } ) );
""")
    assert result["python"] == ("Error: createLakeFrame(): uniforms has no key 'fog_color': use uniforms.fogColor "
                                "(JavaScript keys are camelCase; fog_color is the graph's Python name)")
    assert result["value"] == [0.9, 0.1, 0.5]
