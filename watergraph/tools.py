"""The outside tools watergraph drives, found where an installed user keeps them.

Each finder returns what it found or raises :class:`~watergraph.errors.BackendUnavailable` that
names the missing piece and the one command that provides it, so every validator and backend can
report its own gap and the others still run. ``watergraph doctor`` lists them all.

three.js (the pinned release, used by the Node check of ``.tsl.js`` files and the two three.js
backends) is looked up, in order:

1. ``$WATERGRAPH_NODE_ROOT_DIR``: a folder whose ``node_modules/three`` it must hold;
2. the working directory and each folder above it (a web project's own ``node_modules``);
3. the watergraph checkout itself (for work on watergraph).

Chromium (the four browser backends) is ``$WATERGRAPH_CHROMIUM``, else ``/usr/bin/chromium``, else
``chromium`` on ``PATH``; the raw WebGL2 / WebGPU pages do not need three.js.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from .errors import BackendUnavailable

THREE_VERSION = "0.187.0"
NODE_ROOT_ENV = "WATERGRAPH_NODE_ROOT_DIR"
CHROMIUM_ENV = "WATERGRAPH_CHROMIUM"
CHECKOUT = Path(__file__).resolve().parent.parent
INSTALL_THREE = f"npm install --save-exact three@{THREE_VERSION}"
DEBIAN_PACKAGES = {"glslangValidator": "glslang-tools", "node": "nodejs", "npm": "npm", "chromium": "chromium"}


def _three_at(folder: Path) -> Path | None:
    package = folder / "node_modules" / "three" / "package.json"
    return package.parent if package.is_file() else None


def three_candidates() -> list[Path]:
    """The folders searched for ``node_modules/three`` (when the variable is not set), nearest first."""
    cwd = Path.cwd().resolve()
    return [cwd, *cwd.parents, CHECKOUT]


def find_three() -> Path:
    """The ``node_modules/three`` folder to use (see the module docstring for the search order)."""
    if NODE_ROOT_ENV in os.environ:
        root = Path(os.environ[NODE_ROOT_ENV])
        found = _three_at(root)
        if found is None:
            raise BackendUnavailable("three.js is not installed where $WATERGRAPH_NODE_ROOT_DIR points",
                                     expected=f"{root}/node_modules/three", found="nothing",
                                     hint=f"cd {root} && {INSTALL_THREE}")
        return found
    for folder in three_candidates():
        found = _three_at(folder)
        if found is not None:
            return found
    raise BackendUnavailable("three.js is not installed", expected="node_modules/three in the working directory, "
                             f"a folder above it, or ${NODE_ROOT_ENV}", found="nothing",
                             hint=f"in your project folder: {INSTALL_THREE}")


def three_version(three: Path) -> str:
    return str(json.loads((three / "package.json").read_text(encoding="utf-8")).get("version", "unknown"))


def node_root() -> Path:
    """The folder whose ``node_modules`` holds three (what Node resolves ``three`` from)."""
    return find_three().parent.parent


def find_chromium() -> str:
    """The Chromium executable (Debian's; playwright never downloads a browser here)."""
    configured = os.environ.get(CHROMIUM_ENV)
    if configured:
        if not Path(configured).exists():
            raise BackendUnavailable("Chromium is not where $WATERGRAPH_CHROMIUM points", expected=configured,
                                     found="nothing", hint=f"unset {CHROMIUM_ENV} or point it at chromium")
        return configured
    for candidate in ("/usr/bin/chromium", shutil.which("chromium"), shutil.which("chromium-browser")):
        if candidate and Path(candidate).exists():
            return candidate
    raise BackendUnavailable("Chromium is not installed", expected=f"/usr/bin/chromium, chromium on PATH or "
                             f"${CHROMIUM_ENV}", found="nothing", hint="apt-get install chromium")


def find_command(name: str) -> str:
    """A command on PATH, or the Debian package that provides it."""
    found = shutil.which(name)
    if found is None:
        package = DEBIAN_PACKAGES.get(name, name)
        raise BackendUnavailable(f"{name} is not installed", expected=f"{name} on PATH", found="nothing",
                                 hint=f"apt-get install {package}")
    return found


@dataclass(frozen=True)
class Check:
    """One line of ``watergraph doctor``: what is needed, for what, and what was found or how to get it."""

    name: str
    used_by: str
    found: str | None
    problem: str = ""
    fix: str = ""


def private_runtime_dir() -> None:
    """Give a headless session an empty, private ``XDG_RUNTIME_DIR`` when it has none.

    wgpu probes its OpenGL backend through EGL, which asks libwayland for a display; without the
    variable libwayland prints "error: XDG_RUNTIME_DIR is invalid or not set" on every run. An empty
    folder of our own answers "no display" quietly. A desktop session (the variable set) is left as
    it is, and so is a folder of that name we do not own.
    """
    if os.environ.get("XDG_RUNTIME_DIR") or not sys.platform.startswith("linux"):
        return
    folder = Path(tempfile.gettempdir()) / f"watergraph-runtime-{os.getuid()}"
    try:
        folder.mkdir(mode=0o700, exist_ok=True)
        status = folder.lstat()
    except OSError:
        return
    if folder.is_symlink() or status.st_uid != os.getuid() or status.st_mode & 0o077:
        return
    os.environ["XDG_RUNTIME_DIR"] = str(folder)
