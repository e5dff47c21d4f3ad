"""Quiet, honest output: no driver noise, no progress bar off a terminal, --quiet and --json for tools."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from .conftest import ROOT


def run(*args: str, cwd=ROOT) -> subprocess.CompletedProcess:
    # A headless session as CI has it: no XDG_RUNTIME_DIR; stdout and stderr are pipes, not terminals.
    env = {k: v for k, v in os.environ.items() if k != "XDG_RUNTIME_DIR"}
    return subprocess.run([sys.executable, "-m", "watergraph", *args], capture_output=True, text=True, cwd=cwd,
                          env=env, timeout=600)


def test_validate_json_and_quiet_and_no_driver_noise(tmp_path, gl_context, wgpu_device):
    assert run("compile", "examples/mirror_lake.py", "--target", "glsl", "--out", str(tmp_path)).returncode == 0
    assert run("compile", "examples/mirror_lake.py", "--target", "wgsl", "--out", str(tmp_path)).returncode == 0
    result = run("validate", str(tmp_path), "--json")
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stderr == ""  # no "error: XDG_RUNTIME_DIR is invalid" from wgpu's EGL probe
    report = json.loads(result.stdout)
    assert report["ok"] and report["failed"] == report["unavailable"] == 0
    assert sorted(r["validator"] for r in report["results"]) == ["glslang", "moderngl", "naga"]

    quiet = run("validate", str(tmp_path), "--quiet")
    assert (quiet.returncode, quiet.stdout, quiet.stderr) == (0, "", "")

    (tmp_path / "broken.wgsl").write_text("fn wg_fragment( -> {")
    quiet = run("validate", str(tmp_path), "-q")
    assert quiet.returncode == 1 and quiet.stdout.startswith("FAIL naga") and "passed" not in quiet.stdout
    report = json.loads(run("validate", str(tmp_path), "--json").stdout)
    assert not report["ok"] and report["failed"] == 1


def test_conformance_without_a_terminal_prints_results_only(tmp_path, gl_context, wgpu_device):
    plain = run("conformance", "examples/mirror_lake.py", "--backends", "numpy,moderngl,wgpu", "--size", "16x16",
                "--out", str(tmp_path / "plain"))
    assert plain.returncode == 0, plain.stdout + plain.stderr
    assert plain.stderr == ""  # no progress bar (stderr is not a terminal), no driver noise
    assert [line.split()[0] for line in plain.stdout.splitlines()] == ["pass", "pass", "report:"]

    as_json = run("conformance", "examples/mirror_lake.py", "--backends", "numpy,moderngl,wgpu", "--size", "16x16",
                  "--out", str(tmp_path / "json"), "--json")
    report = json.loads(as_json.stdout)
    assert as_json.returncode == 0 and as_json.stderr == "" and report["ok"]
    assert [b["status"] for b in report["graphs"][0]["backends"]] == ["pass", "pass"]
    assert json.loads((tmp_path / "json" / "report.json").read_text())["graphs"] == report["graphs"]

    quiet = run("conformance", "examples/mirror_lake.py", "--backends", "numpy", "--size", "16x16",
                "--out", str(tmp_path / "quiet"), "--quiet")
    assert (quiet.returncode, quiet.stdout, quiet.stderr) == (0, "", "")
