"""Emitted files are the same bytes from any checkout or install location, and name no machine's folders.

The package is copied (in its installed layout: ``watergraph/nodes``, ``watergraph/backends``) to two
temporary folders at different depths, a user project holding the graph file is copied to two other
places, and ``watergraph compile`` runs from a different working directory each time. The checkout
itself (editable install, ``nodes/`` beside ``watergraph/``) is a third location.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from .conftest import ROOT

GRAPH_FILES = ("ssr_pond.py", "mirror_lake.py")


def install_copy(site: Path) -> None:
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ROOT / "watergraph", site / "watergraph", ignore=ignore)
    shutil.copytree(ROOT / "nodes", site / "watergraph" / "nodes", ignore=ignore)
    shutil.copytree(ROOT / "backends", site / "watergraph" / "backends", ignore=ignore)


def user_project(folder: Path) -> Path:
    (folder / "shaders").mkdir(parents=True)
    (folder / "pyproject.toml").write_text("[project]\nname = 'my-water'\nversion = '1.0'\n")
    for name in GRAPH_FILES:
        shutil.copy(ROOT / "examples" / name, folder / "shaders" / name)
    return folder


def compile_all(python_path: str | None, project: Path, cwd: Path, out: Path) -> dict[str, bytes]:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if python_path:
        env["PYTHONPATH"] = python_path
    for name in GRAPH_FILES:
        graph_file = os.path.relpath(project / "shaders" / name, cwd)
        run = subprocess.run([sys.executable, "-m", "watergraph", "compile", graph_file, "--target", "all",
                              "--out", str(out)], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
    return {p.name: p.read_bytes() for p in sorted(out.iterdir())}


def test_same_bytes_from_two_install_locations_and_the_checkout(tmp_path):
    first_site, second_site = tmp_path / "a" / "site-packages", tmp_path / "b" / "lib" / "py" / "site-packages"
    install_copy(first_site)
    install_copy(second_site)
    first_project = user_project(tmp_path / "home" / "ann" / "water")
    second_project = user_project(tmp_path / "srv" / "ci" / "build" / "water")
    first = compile_all(str(first_site), first_project, first_project, tmp_path / "out1")
    second = compile_all(str(second_site), second_project, tmp_path, tmp_path / "out2")
    checkout = compile_all(None, second_project, second_project / "shaders", tmp_path / "out3")
    assert len(first) == 5 * len(GRAPH_FILES)  # four targets and the .tsl.d.ts
    assert first == second == checkout
    for name, data in first.items():
        text = data.decode()
        assert str(tmp_path) not in text and str(ROOT) not in text and "site-packages" not in text, name
    header = first["ssr_pond.tsl.js"].decode()
    assert "from shaders/ssr_pond.py:" in header and "defined at watergraph/nodes/projection.py:" in header


def test_the_header_is_the_same_however_the_path_is_spelled(tmp_path):
    """The same file, spelled from the checkout, from its folder, from above the checkout and through a
    symbolic link to it, gives the same bytes: the name is of the resolved file, inside the package."""
    link = tmp_path / "linked-checkout"
    link.symlink_to(ROOT, target_is_directory=True)
    spellings = [(ROOT, "examples/mirror_lake.py"), (ROOT / "examples", "mirror_lake.py"),
                 (ROOT.parent, f"{ROOT.name}/examples/mirror_lake.py"), (link, "examples/mirror_lake.py"),
                 (tmp_path, str(link / "examples" / "mirror_lake.py"))]
    outputs = []
    for index, (cwd, spelled) in enumerate(spellings):
        out = tmp_path / f"out{index}"
        run = subprocess.run([sys.executable, "-m", "watergraph", "compile", spelled, "--out", str(out)], cwd=cwd,
                             capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
        outputs.append({p.name: p.read_bytes() for p in sorted(out.iterdir())})
    assert all(output == outputs[0] for output in outputs), [sorted(o) for o in outputs]
    assert b"graph 'mirror_lake' from watergraph/examples/mirror_lake.py:" in outputs[0]["mirror_lake.frag"]
