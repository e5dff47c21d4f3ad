"""The command line explains itself: --version, --help naming every command in plain text, help on
every option, the backend names under --backends, and `list` naming each input's JavaScript key."""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tomllib

from .conftest import ROOT

COMMANDS = ("list", "eval", "compile", "watch", "package", "validate", "doctor", "conformance", "transpile",
            "serve", "demo")
"""Every command: one ``cmd_*`` function each in watergraph/cli.py (counted by the test below)."""


def run(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, COLUMNS="200")  # one line per help text: a name is never split at its hyphen
    return subprocess.run([sys.executable, "-m", "watergraph", *args], capture_output=True, text=True, cwd=ROOT,
                          env=env)


def test_version_is_the_package_version():
    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    result = run("--version")
    assert result.returncode == 0, result.stderr
    assert result.stdout == f"watergraph {version}\n"


def test_help_names_every_command_in_plain_text():
    defined = re.findall(r"^def cmd_(\w+)\(", (ROOT / "watergraph" / "cli.py").read_text(), re.MULTILINE)
    assert sorted(defined) == sorted(COMMANDS)
    result = run("--help")
    assert result.returncode == 0, result.stderr
    assert "``" not in result.stdout and "`" not in result.stdout, result.stdout
    (listed,) = re.findall(r"^commands: (.*)\. Run", result.stdout, re.MULTILINE)
    assert listed.split(", ") == list(COMMANDS)
    for command in COMMANDS:
        assert re.search(rf"^    {command}\s", result.stdout, re.MULTILINE), command


def test_every_option_of_every_command_has_help():
    from watergraph.cli import build_parser

    (commands,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    missing = [f"{name} {action.option_strings or action.dest}" for name, parser in commands.choices.items()
               for action in parser._actions if not action.help or action.help == argparse.SUPPRESS]
    assert missing == []
    assert sorted(commands.choices) == sorted(COMMANDS)


def test_backends_help_lists_each_backend():
    result = run("conformance", "--help")
    assert result.returncode == 0, result.stderr
    (line,) = [line for line in result.stdout.splitlines() if line.strip().startswith("--backends")]
    for backend in ("numpy", "moderngl", "wgpu", "chromium-webgl2", "chromium-webgpu", "three-webgl2",
                    "three-webgpu"):
        assert re.search(rf"[ ,]{backend}[ ,]", line), (backend, line)
    assert "--set NAME=VALUE" in run("eval", "--help").stdout


def test_list_shows_each_inputs_javascript_key():
    result = run("list", "examples/mirror_lake.py")
    assert result.returncode == 0, result.stderr
    # camelCase of each underscored name, as a JavaScript API spells a key
    assert "uniform  wave_amplitude: float = 1  (JS uniforms.waveAmplitude)" in result.stdout, result.stdout
    assert "uniform  distortion_strength: float = 0.35  (JS uniforms.distortionStrength)" in result.stdout
    assert "uniform  ior: float = 1.333  (JS uniforms.ior)" in result.stdout
    assert "texture  scene_depth: depth  (JS option sceneDepth)" in result.stdout


def test_list_keeps_both_names_where_camel_case_collides(tmp_path):
    source = tmp_path / "fog.py"
    source.write_text("import watergraph as wg\n\n\n@wg.graph\ndef fog():\n"
                      "    a = wg.uniform('fog_color', wg.vec3, (0.1, 0.2, 0.3))\n"
                      "    b = wg.uniform('fogColor', wg.vec3, (0.3, 0.2, 0.1))\n"
                      "    return wg.vec4(a + b, 1.0)\n")
    result = run("list", str(source))
    assert result.returncode == 0, result.stderr
    # fog_color and fogColor would share the key fogColor: each keeps its own name (tsl_helpers.uniform_keys)
    assert "uniform  fog_color: vec3 = (0.1, 0.2, 0.3)  (JS uniforms.fog_color)" in result.stdout, result.stdout
    assert "uniform  fogColor: vec3 = (0.3, 0.2, 0.1)  (JS uniforms.fogColor)" in result.stdout, result.stdout


def test_the_conformance_report_names_each_input_both_ways(tmp_path):
    from watergraph.conformance.run import run_conformance
    from watergraph.examples import mirror_lake

    report = run_conformance([mirror_lake.mirror_lake], ["numpy"], (16, 8), str(tmp_path), show_progress=False)
    inputs = {entry["python"]: entry["javascript"] for entry in report["graphs"][0]["inputs"]}
    assert inputs["wave_amplitude"] == "uniforms.waveAmplitude" and inputs["ior"] == "uniforms.ior"
    assert inputs["scene_depth"] == "sceneDepth"  # a texture is an option of the factory
    page = (tmp_path / "index.html").read_text()
    assert "<code>wave_amplitude</code> &rarr; <code>uniforms.waveAmplitude</code>" in page
