"""``watergraph watch FILE.py --target tsl --out DIR``: re-emit on every save, so a dev server reloads.

Each emit runs ``watergraph compile`` in a fresh interpreter: the user's file and everything it
imports (helper modules, GLSL files read by ``wg.glsl``) are read anew, and a broken save cannot
leave stale modules or state behind in the watcher. Files are written atomically (every text is
made before the first write, each file is renamed into place), so the dev server never reads half a
module, and a save with an error leaves the last good output where it is. Errors are printed and
the watch goes on.

The watcher is watchfiles (inotify / FSEvents / ReadDirectoryChangesW through Rust's notify, with
debouncing): it watches the graph file's folder for ``.py``, ``.json`` and ``.glsl`` changes and
ignores the output folder, so its own writes never trigger it.
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
from collections.abc import Callable
from pathlib import Path

from .errors import BackendUnavailable, InputError

WATCHED_SUFFIXES = (".py", ".json", ".glsl", ".vert", ".frag")


def compile_once(path: str, target: str, out: str, graph: str | None) -> tuple[bool, str]:
    """One ``watergraph compile`` in a fresh interpreter: (succeeded, what it printed)."""
    command = [sys.executable, "-m", "watergraph", "compile", path, "--target", target, "--out", out]
    if graph:
        command += ["--graph", graph]
    run = subprocess.run(command, capture_output=True, text=True, timeout=600)
    return run.returncode == 0, (run.stdout + run.stderr).strip()


def watch(path: str, target: str, out: str, graph: str | None = None, stop: threading.Event | None = None,
          say: Callable[[str], None] = print) -> int:
    """Emit now and after every relevant change until ``stop`` is set (or Ctrl-C)."""
    try:
        import watchfiles
    except ImportError:
        raise BackendUnavailable("watchfiles is not installed", expected="the watchfiles Python package",
                                 found="no module", hint="pip install 'watergraph[watch]'") from None
    source = Path(path).resolve()
    if not source.is_file():
        raise InputError(f"no such file: {path}", expected="a graph file to watch", found="nothing")
    folder, output = source.parent, Path(out).resolve()

    def relevant(change: watchfiles.Change, changed: str) -> bool:
        changed_path = Path(changed)
        return changed_path.suffix in WATCHED_SUFFIXES and output not in changed_path.parents \
            and not changed_path.name.startswith(".")

    def emit(reason: str) -> None:
        ok, printed = compile_once(str(source), target, out, graph)
        say(f"{reason}: " + ("ok" if ok else "error (the last good output is kept)"))
        if printed:
            say(printed)
        sys.stdout.flush()

    emit(f"watching {os.path.relpath(source)}")
    try:
        for changes in watchfiles.watch(folder, watch_filter=relevant, stop_event=stop, raise_interrupt=False,
                                        debounce=200, step=50):
            names = sorted({os.path.relpath(changed) for _, changed in changes})
            emit("changed " + ", ".join(names))
    except KeyboardInterrupt:
        pass
    return 0
