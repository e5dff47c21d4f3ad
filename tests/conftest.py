"""Shared test helpers: backend availability (fails under CI=true, skips with the reason outside)."""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

import pytest

from watergraph.errors import BackendUnavailable

IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")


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


@pytest.fixture(scope="session")
def watergraph_wheel(tmp_path_factory: Any) -> Any:
    """The wheel of this checkout, built once per test session (pip wheel, no dependencies)."""
    import subprocess
    import sys

    folder = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(folder), str(ROOT)],
                   check=True, capture_output=True, text=True)
    (wheel,) = folder.glob("watergraph-*.whl")
    return wheel
