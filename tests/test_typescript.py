"""The ``.tsl.d.ts`` declarations: snapshots, and a strict TypeScript consumer checked by ``tsc``.

The consumer uses the modules as an app would (``reflector()`` for the mirror input, ``.value`` of
typed uniforms) and marks with ``@ts-expect-error`` what must not compile (a missing required
texture, a vector given to a float uniform, an unknown option): if the declarations decayed to
``any`` those lines would compile and ``tsc`` would fail on the unused expectations.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import watergraph as wg
from watergraph.backends.registry import emit_all, types_path
from watergraph.backends.tsl_types import emit_tsl_types
from watergraph.emit import compile_to_files
from watergraph.errors import BackendUnavailable

from .conftest import ROOT, need
from .stage_graphs import STAGE_MATERIALS
from .test_backends import SNAPSHOT_GRAPHS, SNAPSHOTS, mirror_lake, ssr_pond

TSC = ROOT / "node_modules" / ".bin" / "tsc"
TSCONFIG = """{ "compilerOptions": { "strict": true, "noEmit": true, "module": "ESNext", "moduleResolution": "bundler",
  "target": "ES2022", "lib": ["ES2022", "DOM"], "skipLibCheck": true, "types": [] }, "include": ["*.ts"] }
"""
CONSUMER = """
import { reflector, texture, vec2 } from 'three/tsl';
import { DataTexture, MeshBasicNodeMaterial, Vector3, type Node } from 'three/webgpu';
import { createMirrorLake, THREE_VERSION, type Options, type Uniforms } from './mirror_lake.tsl.js';
import { createSsrPond } from './ssr_pond.tsl.js';

const lake = createMirrorLake( { reflection: reflector() } );
lake.uniforms.waveAmplitude.value = 2;
lake.uniforms.extinction.value.set( 0.1, 0.2, 0.3 );
const color: Node<'vec4'> = lake.colorNode;
const material = new MeshBasicNodeMaterial();
material.colorNode = color;
const pond = createSsrPond( { sceneColor: texture( new DataTexture() ), screenUv: vec2( 0.5, 0.5 ) } );
const fog: Vector3 = pond.uniforms.fogColor.value;
const version: '0.187.0' = THREE_VERSION;
const typed: Uniforms = lake.uniforms;
const options: Options = { reflection: reflector() };

// @ts-expect-error the reflection texture has no three.js default: it is required
createMirrorLake( {} );
// @ts-expect-error a float uniform holds a number
lake.uniforms.ior.value = new Vector3();
// @ts-expect-error screenUv is a vec2 node
createSsrPond( { screenUv: lake.colorNode } );
// @ts-expect-error no such option
createSsrPond( { sceneColour: reflector() } );

export { fog, options, typed, version };
"""


def tsc_available() -> Path:
    if not TSC.exists():
        raise BackendUnavailable("typescript is not installed", expected=str(TSC), hint="npm ci")
    return TSC


@pytest.mark.parametrize("graph", [*SNAPSHOT_GRAPHS, *STAGE_MATERIALS], ids=lambda g: g.name)
def test_declarations_match_the_snapshots(graph, request):
    text = emit_tsl_types(wg.compile_graph(graph))
    folder = SNAPSHOTS / "materials" if graph in STAGE_MATERIALS else SNAPSHOTS
    path = Path(types_path(str(folder), graph.name))
    if request.config.getoption("--update-snapshots") or os.environ.get("WATERGRAPH_UPDATE_SNAPSHOTS") == "1":
        path.write_text(text)
    assert path.exists() and path.read_text() == text, f"{path} differs: run pytest --update-snapshots"


def test_a_strict_typescript_consumer_compiles(tmp_path):
    tsc = need(tsc_available, "TypeScript (npm ci)")
    for graph in (mirror_lake.mirror_lake, ssr_pond.ssr_pond):
        compile_to_files(graph, "tsl", str(tmp_path))
    (tmp_path / "node_modules").symlink_to(ROOT / "node_modules")
    (tmp_path / "tsconfig.json").write_text(TSCONFIG)
    (tmp_path / "app.ts").write_text(CONSUMER)
    run = subprocess.run([str(tsc), "-p", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    (tmp_path / "app.ts").write_text(CONSUMER.replace("// @ts-expect-error no such option\n", ""))
    run = subprocess.run([str(tsc), "-p", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert run.returncode != 0 and "sceneColour" in run.stdout  # the check does see errors


def test_uniform_keys_are_camel_case_and_named_in_three():
    text = emit_all(wg.compile_graph(mirror_lake.mirror_lake), ["tsl"])["tsl"]
    assert "waveAmplitude: uniform( float( 1.0 ) ).setName( 'wg_wave_amplitude' )," in text
    assert "const wave_amplitude = uniforms.waveAmplitude;" in text


def test_two_uniforms_with_one_javascript_key_keep_their_graph_names():
    @wg.graph
    def clash() -> wg.Value:
        return wg.vec3(wg.uniform("fog_color", wg.float, 0.5) + wg.uniform("fogColor", wg.float, 0.25)
                       + wg.uniform("wave_height", wg.float, 0.125))

    program = wg.compile_graph(clash)
    text = emit_all(program, ["tsl"])["tsl"]
    assert "fog_color: uniform( float( 0.5 ) ).setName( 'wg_fog_color' )," in text
    assert "fogColor: uniform( float( 0.25 ) ).setName( 'wg_fogColor' )," in text
    assert "waveHeight: uniform( float( 0.125 ) ).setName( 'wg_wave_height' )," in text
    declarations = emit_tsl_types(program)
    assert all(f"\t{key}: UniformNode<'float', number>;" in declarations
               for key in ("fog_color", "fogColor", "waveHeight"))


PACKAGE_CONSUMER = """
import { reflector } from 'three/tsl';
import { MeshStandardNodeMaterial, type Node } from 'three/webgpu';
import { createBoatWater, type Result } from 'water/boat_water';
import { damped_pose_velocity, gerstner_height, gerstner_offset, type Vec3 } from 'water/boat.cpu';
import { clipmapGeometry } from 'water/nodes/clipmap_geometry';
import { HULL_MASK_LAYER } from 'water/nodes/hull_mask';

const water: Result = createBoatWater( { reflection: reflector() } );
const material = new MeshStandardNodeMaterial();
material.positionNode = water.positionNode;
material.normalNode = water.normalNode;
material.colorNode = water.colorNode;
water.uniforms.waveAmplitude.value = 0.5;
const height: number = gerstner_height( [ 1, 2 ], 0.5, 1 );
const offset: Vec3 = gerstner_offset( [ 1, 2 ], 0.5, 1 );
const velocity: Vec3 = damped_pose_velocity( offset, [ 0, 0, 0 ], [ 0, height, 0 ], 4, 1 / 60 );
const ocean = clipmapGeometry( { levels: 2 } );  // the node library's helpers ship in the package too
const layer: 31 = HULL_MASK_LAYER;

// @ts-expect-error the reflection texture has no three.js default: it is required
createBoatWater( {} );
// @ts-expect-error positionNode is a vec3 node
const position: Node<'vec4'> = water.positionNode;
// @ts-expect-error world_xz is a pair of numbers
gerstner_height( [ 1, 2, 3 ], 0.5, 1 );
// @ts-expect-error a height is a number, not a vector
const notVector: Vec3 = gerstner_height( [ 1, 2 ], 0, 1 );
// @ts-expect-error damped_pose_velocity takes five arguments
damped_pose_velocity( offset, offset, offset, 4 );
// @ts-expect-error levels is a number
clipmapGeometry( { levels: 'two' } );

export { position, notVector, velocity, ocean, layer };
"""


def test_a_strict_typescript_consumer_of_a_packaged_material_and_cpu_module_compiles(tmp_path):
    """``watergraph package examples/boat.py``: the material's ``.tsl.d.ts`` (positionNode, normalNode,
    colorNode, its required reflection) and the ``js`` target's ``boat.cpu.d.ts`` (tuples in, a
    number or a tuple out), imported through the package's ``exports`` map as an app would."""
    tsc = need(tsc_available, "TypeScript (npm ci)")
    run = subprocess.run([sys.executable, "-m", "watergraph", "package", "examples/boat.py", "--out",
                          str(tmp_path / "node_modules" / "water")], cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    for shared in ("three", "@types"):
        (tmp_path / "node_modules" / shared).symlink_to(ROOT / "node_modules" / shared)
    (tmp_path / "tsconfig.json").write_text(TSCONFIG)
    (tmp_path / "app.ts").write_text(PACKAGE_CONSUMER)
    run = subprocess.run([str(tsc), "-p", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
