"""``watergraph package``: the package.json an app's bundler and TypeScript read, and bad input."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

import watergraph as wg
from watergraph.errors import InputError
from watergraph.npm_package import package_files

from .conftest import ROOT
from .test_backends import mirror_lake, ssr_pond


def test_package_json_declares_module_exports_types_peer_three_and_no_side_effects(tmp_path):
    run = subprocess.run([sys.executable, "-m", "watergraph", "package", "examples/mirror_lake.py",
                          "examples/ssr_pond.py", "--out", str(tmp_path / "Water Shaders")], cwd=ROOT,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    folder = tmp_path / "Water Shaders"
    manifest = json.loads((folder / "package.json").read_text())
    assert manifest["name"] == "water-shaders" and manifest["type"] == "module" and manifest["sideEffects"] is False
    assert manifest["peerDependencies"] == {"three": "0.187.0"} and manifest["types"] == "./index.d.ts"
    assert manifest["exports"] == {
        ".": {"types": "./index.d.ts", "default": "./index.js"},
        "./mirror_lake": {"types": "./mirror_lake.tsl.d.ts", "default": "./mirror_lake.tsl.js"},
        "./ssr_pond": {"types": "./ssr_pond.tsl.d.ts", "default": "./ssr_pond.tsl.js"},
        **{f"./nodes/{helper}": {"types": f"./nodes/{helper}.d.ts", "default": f"./nodes/{helper}.js"}
           for helper in ("clipmap_geometry", "hull_mask")},
    }
    written = sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())
    assert sorted(manifest["files"]) == [p for p in written if p != "package.json"]
    assert (folder / "nodes" / "hull_mask.js").read_text() == (ROOT / "nodes" / "hull_mask.js").read_text()
    index = (folder / "index.js").read_text()
    assert "export { createMirrorLake } from './mirror_lake.tsl.js';" in index
    assert "export { createSsrPond } from './ssr_pond.tsl.js';" in index


def test_bad_names_and_clashing_graphs_are_errors():
    graphs = [mirror_lake.mirror_lake]
    with pytest.raises(InputError, match="not a valid npm package name"):
        package_files(graphs, "Bad Name", "1.0.0")

    @wg.graph
    def mirror_lake_() -> wg.Value:  # the same file stem and factory as mirror_lake
        return wg.vec3(1.0)

    with pytest.raises(InputError, match="would share the name"):
        package_files([*graphs, mirror_lake_], "water", "1.0.0")
    assert "ssr_pond.tsl.js" in package_files([ssr_pond.ssr_pond], "@me/water", "1.0.0")
