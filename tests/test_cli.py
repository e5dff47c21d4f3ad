"""The command line: list, eval (checked against the closed-form Schlick ramp), compile, errors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

from .conftest import ROOT

RAMP = '''
import watergraph as wg


@wg.graph
def schlick_ramp():
    """Schlick reflectance over screen_uv.x taken as cos(theta)."""
    f0 = wg.uniform("f0", wg.float, 0.02, doc="normal-incidence reflectance")
    cos_theta = wg.screen_uv().x
    return wg.vec3(f0 + (1.0 - f0) * wg.pow(1.0 - cos_theta, 5.0))
'''


def run(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "watergraph", *args], capture_output=True, text=True, cwd=cwd)


def test_list_shows_graphs_and_inputs():
    result = run("list", "examples/mirror_lake.py")
    assert result.returncode == 0, result.stderr
    assert "mirror_lake  (watergraph/examples/mirror_lake.py:" in result.stdout
    assert "uniform  extinction: vec3 = (0.34, 0.0565, 0.00922)" in result.stdout
    assert "texture  scene_depth: depth" in result.stdout


def test_eval_writes_the_closed_form_schlick_ramp(tmp_path):
    source = tmp_path / "ramp.py"
    source.write_text(RAMP)
    out = tmp_path / "ramp.png"
    result = run("eval", str(source), "--graph", "schlick_ramp", "--out", str(out), "--size", "64x4")
    assert result.returncode == 0, result.stderr
    image = np.asarray(Image.open(out)).astype(float) / 255.0
    cos_theta = (np.arange(64) + 0.5) / 64
    expected = 0.02 + 0.98 * (1.0 - cos_theta) ** 5
    assert image.shape == (4, 64, 4)
    assert np.max(np.abs(image[2, :, 0] - expected)) <= 0.5 / 255 + 1e-6  # 8-bit rounding only


def test_eval_set_overrides_a_uniform(tmp_path):
    source = tmp_path / "ramp.py"
    source.write_text(RAMP)
    out = tmp_path / "ramp.png"
    assert run("eval", str(source), "--out", str(out), "--size", "8x1", "--set", "f0=1").returncode == 0
    assert np.all(np.asarray(Image.open(out))[..., 0] == 255)


def test_errors_exit_2_with_a_message_and_no_traceback(tmp_path):
    source = tmp_path / "bad.py"
    source.write_text("import watergraph as wg\n\n@wg.graph\ndef bad():\n"
                      "    return wg.vec3(1.0, 2.0, 3.0) + wg.vec2(0.0, 0.0)\n")
    out = tmp_path / "out.png"
    result = run("eval", str(source), "--out", str(out))
    assert result.returncode == 2
    assert "watergraph: type mismatch in add" in result.stderr and "bad.py:5" in result.stderr
    assert "Traceback" not in result.stderr
    assert not out.exists()


def test_user_code_errors_are_reported_at_their_line(tmp_path):
    source = tmp_path / "typo.py"
    source.write_text("import watergraph as wg\n\nx = undefined_name\n")
    result = run("list", str(source))
    assert result.returncode == 2
    assert "typo.py:3" in result.stderr and "NameError" in result.stderr and "Traceback" not in result.stderr


def test_compile_unknown_graph_and_no_half_written_output(tmp_path):
    result = run("compile", "examples/mirror_lake.py", "--graph", "nope", "--out", str(tmp_path / "o"))
    assert result.returncode == 2 and "has no graph named 'nope'" in result.stderr
    assert not (tmp_path / "o").exists()


def test_compile_then_validate(tmp_path):
    assert run("compile", "examples/ssr_pond.py", "--target", "all", "--out", str(tmp_path)).returncode == 0
    result = run("validate", str(tmp_path))
    assert result.returncode == 0, result.stdout + result.stderr
    assert "5 passed, 0 failed" in result.stdout


def test_python_dash_m_and_console_script_agree():
    module = run("list", "examples/ssr_pond.py")
    script = subprocess.run([str(Path(sys.executable).parent / "watergraph"), "list", "examples/ssr_pond.py"],
                            capture_output=True, text=True, cwd=ROOT)
    assert module.stdout == script.stdout and module.returncode == script.returncode == 0


def test_target_choices_are_the_backend_registry():
    """Every command that takes --target offers exactly the registry's targets (plus "js", a file's
    CPU_FUNCTIONS, and "all" where it emits several), so a target added to ``backends/registry.py``
    cannot be missing from the command line."""
    import argparse

    from watergraph.backends.registry import TARGETS
    from watergraph.cli import build_parser

    commands = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    choices = {name: next(a.choices for a in sub._actions if "--target" in a.option_strings)
               for name, sub in commands.choices.items()
               if any("--target" in a.option_strings for a in sub._actions)}
    assert choices == {"compile": [*TARGETS, "js", "all"], "watch": [*TARGETS, "js", "all"],
                       "transpile": list(TARGETS)}


def test_written_files_get_the_umasks_mode(tmp_path):
    """Emitted files (and an eval PNG) are 0666 less the umask, as any tool's, not mkstemp's 0600: an
    ``npm pack`` of them or a web server running as another user can read them."""
    for umask in (0o022, 0o027, 0o002):
        out = tmp_path / f"u{umask:o}"
        compiled = subprocess.run([sys.executable, "-m", "watergraph", "compile", "examples/boat.py", "--out",
                                   str(out)], capture_output=True, text=True, cwd=ROOT, umask=umask)
        assert compiled.returncode == 0, compiled.stderr
        image = subprocess.run([sys.executable, "-m", "watergraph", "eval", "examples/mirror_lake.py", "--size", "8x8",
                                "--out", str(out / "lake.png")], capture_output=True, text=True, cwd=ROOT, umask=umask)
        assert image.returncode == 0, image.stderr
        modes = {p.name: p.stat().st_mode & 0o777 for p in out.iterdir()}
        assert len(modes) == 10 and set(modes.values()) == {0o666 & ~umask}, modes  # 7 shader files, js, d.ts, png


def test_an_unwritable_out_is_an_error_not_a_traceback(tmp_path):
    """/proc refuses new files even to root (who passes every permission check before the write)."""
    from watergraph.errors import InputError
    from watergraph.files import write_bytes_atomically

    for command in (["compile", "examples/mirror_lake.py", "--out", "/proc/watergraph-out"],
                    ["eval", "examples/mirror_lake.py", "--size", "8x8", "--out", "/proc/lake.png"]):
        result = run(*command)
        assert result.returncode == 2 and "Traceback" not in result.stderr, result.stderr
        assert "watergraph: cannot write /proc/" in result.stderr and "found:    " in result.stderr, result.stderr
    try:
        write_bytes_atomically("/proc/watergraph-out/a.frag", b"x")
    except InputError as error:
        assert "No such file or directory: /proc/watergraph-out" in str(error)
    else:
        raise AssertionError("a write under /proc succeeded")


def test_validate_only_and_skip_choose_the_validators(tmp_path):
    """A GLSL-only job passes with the three.js check skipped where three.js is not installed; without
    the choice that missing check fails the run."""
    import os

    from watergraph.tools import NODE_ROOT_ENV, find_command

    from .conftest import need

    need(lambda: find_command("glslangValidator"), "glslang")
    assert run("compile", "examples/mirror_lake.py", "--out", str(tmp_path / "o")).returncode == 0
    empty = tmp_path / "no-three"
    empty.mkdir()

    def validate(*extra: str) -> subprocess.CompletedProcess:
        env = dict(os.environ, **{NODE_ROOT_ENV: str(empty)})
        return subprocess.run([sys.executable, "-m", "watergraph", "validate", str(tmp_path / "o"), *extra],
                              capture_output=True, text=True, cwd=ROOT, env=env)

    everything = validate()
    assert everything.returncode == 1 and "n/a  node-three" in everything.stdout, everything.stdout
    only = validate("--only", "glslang")
    assert only.returncode == 0, only.stdout + only.stderr
    assert only.stdout.splitlines()[-1] == "2 passed, 0 failed"  # the .frag and the .es.frag, nothing else
    assert {line.split()[1] for line in only.stdout.splitlines()[:-1]} == {"glslang"}
    skipped = validate("--skip", "node-three,node-three-frame", "--json")
    report = __import__("json").loads(skipped.stdout)
    assert skipped.returncode == 0 and report["unavailable"] == 0 and report["ok"], skipped.stdout
    assert "node-three" not in {r["validator"] for r in report["results"]}
    unknown = validate("--only", "glslang,tsc")
    assert unknown.returncode == 2 and "unknown validator tsc" in unknown.stderr
    nothing = validate("--only", "node-three-frame")  # no frame module here: checking nothing is no pass
    assert nothing.returncode == 2 and "is checked by node-three-frame" in nothing.stderr, nothing.stderr
