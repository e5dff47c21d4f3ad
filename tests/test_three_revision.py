"""The emitted module warns once, on the console, when the running three.js is not the tested revision.

Run in Node with the pinned three (0.187.0: silent) and with a real older release installed from
the npm registry (0.186.0, exact version: the warning names both revisions, once for two calls).
"""

from __future__ import annotations

import shutil
import subprocess

import watergraph as wg
from watergraph.backends.registry import emit_all
from watergraph.errors import BackendUnavailable

from .conftest import ROOT, need
from .test_backends import mirror_lake

SCRIPT = """
import { texture } from 'three/tsl';
import { DataTexture } from 'three';
import { createMirrorLake } from './mirror_lake.tsl.js';
const reflection = texture( new DataTexture() );
createMirrorLake( { reflection } );
createMirrorLake( { reflection } );
console.log( 'built twice' );
"""


def node_project(folder, three_install) -> None:
    folder.mkdir()
    (folder / "package.json").write_text('{ "type": "module" }\n')
    (folder / "mirror_lake.tsl.js").write_text(emit_all(wg.compile_graph(mirror_lake.mirror_lake), ["tsl"])["tsl"])
    (folder / "main.js").write_text(SCRIPT)
    three_install(folder)


def run_node(folder) -> subprocess.CompletedProcess:
    return subprocess.run([shutil.which("node") or "node", "main.js"], cwd=folder, capture_output=True, text=True,
                          timeout=120)


def tools() -> tuple[str, str]:
    node, npm = shutil.which("node"), shutil.which("npm")
    if not node or not npm:
        raise BackendUnavailable("node and npm are needed", hint="apt-get install nodejs npm")
    return node, npm


def test_silent_with_the_tested_three_and_one_warning_with_another(tmp_path):
    _, npm = need(tools, "node and npm")
    pinned = tmp_path / "pinned"
    node_project(pinned, lambda folder: (folder / "node_modules").symlink_to(ROOT / "node_modules"))
    result = run_node(pinned)
    assert result.returncode == 0 and result.stdout.strip() == "built twice", result.stderr
    assert "generated for three" not in result.stderr

    older = tmp_path / "older"
    node_project(older, lambda folder: subprocess.run(
        [npm, "install", "--no-save", "--no-audit", "--no-fund", "three@0.186.0"], cwd=folder, check=True,
        capture_output=True, timeout=300))
    result = run_node(older)
    assert result.returncode == 0 and result.stdout.strip() == "built twice", result.stderr
    warnings = [line for line in result.stderr.splitlines() if "generated for three" in line]
    assert warnings == ["createMirrorLake: generated for three r187 (0.187.0), running r186"]
