"""Finding three.js and Chromium as an installed user keeps them, and reporting each missing piece alone."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from watergraph.errors import BackendUnavailable
from watergraph.tools import find_chromium, find_three

from .conftest import ROOT, need


def fake_three_install(project: Path, version: str = "0.187.0") -> Path:
    """A node_modules/three as npm lays it out (only the manifest: the finder reads nothing else)."""
    three = project / "node_modules" / "three"
    three.mkdir(parents=True)
    (three / "package.json").write_text(json.dumps({"name": "three", "version": version}))
    return three


def test_three_is_found_in_a_project_above_the_working_directory(tmp_path, monkeypatch):
    monkeypatch.delenv("WATERGRAPH_NODE_ROOT_DIR", raising=False)
    three = fake_three_install(tmp_path / "app")
    deep = tmp_path / "app" / "src" / "water"
    deep.mkdir(parents=True)
    monkeypatch.chdir(deep)
    assert find_three() == three


def test_the_environment_variable_wins_and_a_wrong_one_says_so(tmp_path, monkeypatch):
    fake_three_install(tmp_path / "app")
    chosen = fake_three_install(tmp_path / "elsewhere")
    monkeypatch.chdir(tmp_path / "app")
    monkeypatch.setenv("WATERGRAPH_NODE_ROOT_DIR", str(tmp_path / "elsewhere"))
    assert find_three() == chosen
    monkeypatch.setenv("WATERGRAPH_NODE_ROOT_DIR", str(tmp_path / "empty"))
    with pytest.raises(BackendUnavailable) as error:
        find_three()
    message = str(error.value)
    assert "WATERGRAPH_NODE_ROOT_DIR" in message and "npm install --save-exact three@0.187.0" in message


def test_chromium_from_the_environment_variable(tmp_path, monkeypatch):
    monkeypatch.setenv("WATERGRAPH_CHROMIUM", str(tmp_path / "no-chromium"))
    with pytest.raises(BackendUnavailable, match="WATERGRAPH_CHROMIUM"):
        find_chromium()


def path_without(*commands: str, tmp: Path) -> str:
    """A PATH holding links to everything on the current PATH except ``commands``."""
    bin_dir = tmp / "bin"
    bin_dir.mkdir()
    for folder in os.environ["PATH"].split(os.pathsep):
        if not os.path.isdir(folder):
            continue
        for name in os.listdir(folder):
            target = bin_dir / name
            if name not in commands and not target.exists():
                target.symlink_to(os.path.join(folder, name))
    return str(bin_dir)


def test_validate_reports_each_missing_tool_and_runs_the_others(tmp_path):
    need(lambda: shutil.which("glslangValidator") or (_ for _ in ()).throw(BackendUnavailable("no glslang")),
         "glslang")
    out = tmp_path / "out"
    compiled = subprocess.run([sys.executable, "-m", "watergraph", "compile", str(ROOT / "examples" / "ssr_pond.py"),
                               "--out", str(out)], capture_output=True, text=True, cwd=tmp_path)
    assert compiled.returncode == 0, compiled.stderr
    env = dict(os.environ, PATH=path_without("glslangValidator", tmp=tmp_path),
               WATERGRAPH_NODE_ROOT_DIR=str(tmp_path / "no-node-project"))
    result = subprocess.run([sys.executable, "-m", "watergraph", "validate", str(out)], capture_output=True,
                            text=True, cwd=tmp_path, env=env)
    lines = result.stdout.splitlines()
    assert result.returncode == 1
    assert sum(line.startswith("n/a  glslang") for line in lines) == 2  # .frag and .es.frag
    assert "apt-get install glslang-tools" in result.stdout
    assert any(line.startswith("n/a  node-three") for line in lines)
    assert "npm install --save-exact three@0.187.0" in result.stdout
    ran = {line.split()[1] for line in lines if line.startswith(("ok", "FAIL"))}
    assert ran == {"moderngl", "naga"}, result.stdout  # the validators whose tools are here still ran
    assert lines[-1] == "2 passed, 0 failed, 3 unavailable"  # glslang twice, node-three once
