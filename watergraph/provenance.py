"""Where a graph came from, as written into emitted code and error messages: a relative name.

Emitted files are a product that ends up in other people's bundles, so the name must be the same
from any checkout or install location and must not leak the building machine's directories. The
rule:

* a file of watergraph itself is named inside the package as it is installed:
  ``watergraph/nodes/projection.py`` (in a checkout ``nodes/``, ``backends/`` and ``examples/`` are
  installed as ``watergraph/nodes``, ``watergraph/backends`` and ``watergraph/examples``, so both
  layouts give the same name);
* any other file is named relative to its project root: the nearest folder above it holding one
  of :data:`PROJECT_MARKERS` (``pyproject.toml``, ``package.json``, ``.git``, ...);
* a file with no project around it is named by its base name alone.

The name is of the file where it really is: symbolic links are resolved first (in the path given,
the working directory and the package's own folder), so ``examples/mirror_lake.py`` from the
checkout, ``mirror_lake.py`` from ``examples/`` and ``watergraph/examples/mirror_lake.py`` from the
checkout's parent, through a linked folder or not, all name ``watergraph/examples/mirror_lake.py``.
How the path was spelled on the command line never shows.

Paths use ``/`` on every system. A name that is not a real file (``<stdin>``, a GLSL source's
own label) is kept as it is.
"""

from __future__ import annotations

import functools
import os

PROJECT_MARKERS = ("pyproject.toml", "setup.py", "setup.cfg", "package.json", ".git", ".hg")
_PACKAGE_DIR = os.path.dirname(os.path.realpath(__file__))


def _package_roots() -> list[tuple[str, str]]:
    """(folder, installed name) for watergraph's own sources, longest folder first."""
    roots = [(_PACKAGE_DIR, "watergraph")]
    for sub in ("nodes", "backends", "examples"):
        for folder in (os.path.join(_PACKAGE_DIR, sub), os.path.join(os.path.dirname(_PACKAGE_DIR), sub)):
            if os.path.isfile(os.path.join(folder, "__init__.py")):
                roots.append((os.path.realpath(folder), f"watergraph/{sub}"))
                break
    return sorted(roots, key=lambda root: len(root[0]), reverse=True)


_PACKAGE_ROOTS = _package_roots()


def project_root(path: str) -> str | None:
    """The nearest folder at or above ``path``'s folder that holds a project marker, if any."""
    folder = os.path.dirname(os.path.abspath(path))
    while True:
        if any(os.path.exists(os.path.join(folder, marker)) for marker in PROJECT_MARKERS):
            return folder
        parent = os.path.dirname(folder)
        if parent == folder:
            return None
        folder = parent


@functools.lru_cache(maxsize=4096)
def _source_name(absolute: str) -> str:
    """The name of a resolved absolute path (no symbolic link in it)."""
    for folder, name in _PACKAGE_ROOTS:
        if absolute.startswith(folder + os.sep):
            return name + "/" + os.path.relpath(absolute, folder).replace(os.sep, "/")
    root = project_root(absolute)
    if root is None:
        return os.path.basename(absolute)
    return os.path.relpath(absolute, root).replace(os.sep, "/")


def source_name(path: str) -> str:
    """The relative, machine-independent name of a source file (see the module docstring)."""
    if not path or path.startswith("<"):
        return path
    return _source_name(os.path.realpath(path))


def internal_code_prefixes() -> tuple[str, ...]:
    """Path prefixes of watergraph's own code, whose frames are skipped when a traced node looks for
    the user's line: the package's entries and the ``backends/`` folder beside it in a checkout.
    The node library (``watergraph/nodes``) is written like user code and keeps its own lines: it
    is installed inside the package folder but lives beside it in a checkout, so it is left out by
    name. Unresolved (``abspath``) paths, as code objects name their files."""
    package = os.path.dirname(os.path.abspath(__file__))
    entries = (os.path.join(package, entry) for entry in sorted(os.listdir(package)) if entry != "nodes")
    return (*entries, os.path.join(os.path.dirname(package), "backends") + os.sep)
