"""Frames: the chain description as data, its errors, the chain emitter and its three.js module."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

import watergraph as wg
from watergraph.backends.frame_emit import emit_frame
from watergraph.nodes.antialias import fxaa
from watergraph.nodes.fog import depth_fog

from .three_in_node import run_with_three

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "examples"))
import ssr_pond

FOG = wg.graph(depth_fog)
FXAA = wg.graph(fxaa)


def test_a_chain_wires_each_pass_to_the_previous_one_and_names_every_target():
    description = wg.frame("lake", ssr_pond.ssr_pond, FOG, FXAA).description()
    assert [p["name"] for p in description["passes"]] == ["ssr_pond", "depth_fog", "fxaa"]
    assert [p["reads"].get("frame_color") for p in description["passes"]] == [None, "ssr_pond_color",
                                                                             "depth_fog_color"]
    assert description["passes"][1]["reads"]["scene_depth"] == "scene_depth"
    assert description["passes"][-1]["writes"] == "output"
    formats = {t["name"]: (t["format"], t.get("provided_by"), t.get("written_by")) for t in description["targets"]}
    assert formats["scene_depth"] == ("depth32float", "application", None)
    assert formats["scene_color"] == ("rgba8unorm", "application", None)
    assert formats["depth_fog_color"] == ("rgba8unorm", None, "depth_fog")
    assert len(formats) == 5


def test_frame_errors():
    with pytest.raises(wg.WatergraphError, match="no pass comes before it"):
        wg.frame("f", FOG)
    with pytest.raises(wg.WatergraphError, match="share a name"):
        wg.frame("f", ssr_pond.ssr_pond, FXAA, FXAA)
    with pytest.raises(wg.WatergraphError, match="at least one pass"):
        wg.frame("f")


def test_the_chain_emitter_writes_one_shader_per_pass_and_target_and_the_description(tmp_path):
    files = emit_frame(wg.frame("lake", ssr_pond.ssr_pond, FOG, FXAA))
    assert sorted(files) == sorted([f"lake.{i}.{name}{suffix}" for i, name in enumerate(["ssr_pond", "depth_fog",
                                                                                         "fxaa"])
                                    for suffix in (".frag", ".es.frag", ".wgsl", ".tsl.js", ".tsl.d.ts")]
                                   + ["lake.frame.json", "lake.frame.tsl.js"])
    description = json.loads(files["lake.frame.json"])
    assert description["passes"][2]["shaders"]["wgsl"] == "lake.2.fxaa.wgsl"
    assert files["lake.1.depth_fog.frag"] == wg.backends.glsl.emit_glsl(wg.compile_graph(FOG))  # the ordinary emitter


LAKE_PRELUDE = """
const THREE = await import( 'three/webgpu' );
const { texture } = await import( 'three/tsl' );
const m = await import( new URL( './lake.frame.tsl.js', import.meta.url ).href );
const data = new THREE.DataTexture( new Float32Array( 16 ), 2, 2, THREE.RGBAFormat, THREE.FloatType );
const camera = new THREE.PerspectiveCamera();
"""
"""What the Node checks of the lake module start with: three, the module, a texture and a camera."""


def _lake_module(folder: Path) -> Path:
    """The lake frame's files (water, fog, FXAA) written into ``folder``."""
    for name, text in emit_frame(wg.frame("lake", ssr_pond.ssr_pond, FOG, FXAA)).items():
        (folder / name).write_text(text)
    return folder


def test_the_three_module_builds_the_chain_with_the_pinned_three(tmp_path):
    result = run_with_three(_lake_module(tmp_path), LAKE_PRELUDE + """
const post = m.createLakeFrame( { camera, start: 'depth_fog', input: texture( data ),
	targets: { scene_depth: texture( data ) } } );
const all = m.createLakeFrame( { camera, targets: { scene_color: texture( data ), scene_depth: texture( data ),
	reflection: texture( data ) } } );
let missing = '';
try { m.createLakeFrame( { start: 'depth_fog', input: texture( data ) } ); } catch ( e ) { missing = e.message; }
console.log( JSON.stringify( { post: Object.keys( post.passes ), all: Object.keys( all.passes ),
	node: post.outputNode.isNode, missing, passes: m.FRAME.passes.length } ) );
""")
    assert result == {"post": ["depth_fog", "fxaa"], "all": ["ssr_pond", "depth_fog", "fxaa"], "node": True,
                      "missing": "frame: the target 'scene_depth' is required", "passes": 3}


def test_the_three_module_renders_intermediate_targets_in_the_described_format(tmp_path):
    """The description says intermediate targets are rgba8unorm; three's convertToTexture makes a
    half-float target unless told otherwise, which keeps what RGBA8 clamps (a pass writing 1.5 or -0.5)
    and rounds to 11 bits instead of 8: the next pass would read another image than on every other
    backend. The module asks for RGBA8, and with the pinned three.js that call makes an RGBA8 target."""
    files = emit_frame(wg.frame("lake", ssr_pond.ssr_pond, FOG, FXAA))
    assert {t["format"] for t in json.loads(files["lake.frame.json"])["targets"] if "written_by" in t} == {
        "rgba8unorm"}
    call = "convertToTexture( result.colorNode, null, null, { type: UnsignedByteType } )"
    assert files["lake.frame.tsl.js"].count(call) == 2  # after each pass but the last
    result = run_with_three(tmp_path, """
const { UnsignedByteType, RGBAFormat } = await import( 'three/webgpu' );
const { convertToTexture, vec4 } = await import( 'three/tsl' );
const made = convertToTexture( vec4( 1 ), null, null, { type: UnsignedByteType } ).renderTarget.texture;
const plain = convertToTexture( vec4( 1 ) ).renderTarget.texture;
console.log( JSON.stringify( { rgba8: made.type === UnsignedByteType && made.format === RGBAFormat,
	plain: plain.type === UnsignedByteType } ) );
""")
    assert result == {"rgba8": True, "plain": False}


def test_validate_builds_a_frame_module_as_a_frame(tmp_path):
    """``watergraph validate`` on a frame's folder called the frame module like a pass's factory, with
    no targets, and failed it ("frame: the target 'scene_color' is required"); it is now built as a
    frame (``node_tools/check_frame.mjs``). A pass named "frame" keeps its pass module's check."""
    from watergraph.backends.validate import validate_directory

    from .conftest import need

    passes = (ssr_pond.ssr_pond, wg.graph(depth_fog, name="frame"), FXAA)
    for name, text in emit_frame(wg.frame("lake", *passes)).items():
        (tmp_path / name).write_text(text)
    results = need(lambda: validate_directory(str(tmp_path)), "the validators")
    assert [(Path(r.path).name, r.message) for r in results if not r.ok] == []
    by_file = {Path(r.path).name: r.validator for r in results if r.path.endswith(".tsl.js")}
    assert by_file["lake.frame.tsl.js"] == "node-three-frame"
    assert by_file["lake.1.frame.tsl.js"] == "node-three"


def test_a_uniform_two_passes_declare_is_one_value_of_the_frame(tmp_path):
    """fog_color is declared by the water pass and the fog pass: the module's ``uniforms.fogColor`` is
    the first running pass's node, and the fog pass's node takes its value at every render; started
    at the fog pass, it is the fog pass's own. A uniform only one pass declares is that pass's node."""
    result = run_with_three(_lake_module(tmp_path), LAKE_PRELUDE + """
const all = m.createLakeFrame( { camera, targets: { scene_color: texture( data ), scene_depth: texture( data ),
	reflection: texture( data ) } } );
const water = all.passes.ssr_pond.uniforms, fog = all.passes.depth_fog.uniforms;
all.uniforms.fogColor.value = new THREE.Vector3( 0.9, 0.1, 0.5 );
const before = fog.fogColor.value.toArray();
fog.fogColor.update( {} );  // what three does before each render of the fog pass
const post = m.createLakeFrame( { camera, start: 'depth_fog', input: texture( data ),
	targets: { scene_depth: texture( data ) } } );
console.log( JSON.stringify( { first: all.uniforms.fogColor === water.fogColor, after: fog.fogColor.value.toArray(),
	moved: before[ 0 ] !== 0.9, own: all.uniforms.fogDensity === fog.fogDensity,
	started: post.uniforms.fogColor === post.passes.depth_fog.uniforms.fogColor,
	skipped: post.uniforms.ior === undefined } ) );
""")
    assert result == {"first": True, "after": [0.9, 0.1, 0.5], "moved": True, "own": True, "started": True,
                      "skipped": True}
