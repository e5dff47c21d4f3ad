"""Shared test helpers: backend availability (fails under CI=true, skips with the reason outside)."""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

import pytest

from watergraph.errors import BackendUnavailable

IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")
# tests.markers: the browser and gpu marks, their check and the xdist groups; pytester: test_markers.py and
# test_shard.py run small suites of their own through those plugins
pytest_plugins = ["tests.markers", "pytester"]


def need(probe: Callable[[], Any], what: str) -> Any:
    """Run ``probe``; if the backend is missing, fail in CI (it must be installed) or skip locally."""
    try:
        return probe()
    except BackendUnavailable as error:
        if IN_CI:
            pytest.fail(f"{what} is required under CI=true: {error}")
        pytest.skip(f"{what} unavailable (outside CI): {error}")  # CI never reaches this line


@pytest.fixture(scope="session")
def gl_context() -> Any:
    from watergraph.backends.validate import gl_context as make

    return need(make, "OpenGL through EGL")


@pytest.fixture(scope="session")
def wgpu_device() -> Any:
    from watergraph.backends.validate import wgpu_device as make

    return need(make, "wgpu (Vulkan)")


ROOT = __import__("pathlib").Path(__file__).resolve().parent.parent
os.chdir(ROOT)  # source locations in emitted headers are relative to the repository root


def pytest_addoption(parser: Any) -> None:
    parser.addoption("--update-snapshots", action="store_true", default=False,
                     help="rewrite tests/snapshots from the current emitters (review the git diff!)")


def build_wheel(out_dir: Any) -> Any:
    """The wheel of this checkout's source files as they are in the working tree, built in ``out_dir``.

    pip builds a source folder in place, through setuptools' ``build/lib``: whatever an earlier build
    left there (a module since deleted or renamed) is packed too. So the files git would commit (the
    tracked ones, and new ones it does not ignore, so a file not yet added is tested too) are copied
    into a fresh folder and the wheel is built from that copy: ignored build output never enters it."""
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    out_dir = Path(out_dir)
    source = out_dir / "source"
    listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                            check=True, capture_output=True).stdout
    for name in filter(None, listed.decode().split("\0")):
        path = ROOT / name
        if path.is_file():  # a tracked file deleted in the working tree is left out, as a commit would
            (source / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(path, source / name)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(out_dir), str(source)],
                   check=True, capture_output=True, text=True)
    (wheel,) = out_dir.glob("watergraph-*.whl")
    return wheel


@pytest.fixture(scope="session")
def watergraph_wheel(tmp_path_factory: Any) -> Any:
    """The wheel of this checkout (its source files, no build output: :func:`build_wheel`), built once per
    test run: under xdist the first worker to ask builds it in the run's shared temporary folder, under a
    file lock, and the others wait and take that wheel (a build is 4-5 s of two cores)."""
    import fcntl

    shared = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        shared = shared.parent  # the run's folder, above each worker's own (popen-gw0, ...)
    folder = shared / "watergraph-wheel"
    with open(shared / "watergraph-wheel.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes, also if the build fails
        built = sorted(folder.glob("watergraph-*.whl"))
        if built:
            return built[0]
        folder.mkdir(exist_ok=True)
        return build_wheel(folder)

