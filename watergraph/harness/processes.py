"""Which processes a launch started: the tree below the processes that carry an environment marker.

The harness launches each browser with a variable of its own in the environment
(:data:`watergraph.harness.browser.SESSION_MARKER`). Chromium keeps it, and so does its crash
handler, but the zygotes, renderers and GPU process it starts get a cleaned environment: they are
found as descendants of a marked process instead. Nothing here matches command lines, so another
browser on the machine (another user's, another test run's) is never counted.

A process is identified by its pid and its start time (``/proc/PID/stat``), so that a pid the
system hands to a new process later is not mistaken for the one that exited. Linux only (``/proc``).
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

Process = tuple[int, int]
"""(pid, start time in clock ticks after boot): one process, never a later one with the same pid."""


def _stat(pid: int) -> tuple[str, int, int] | None:
    """(state, parent pid, start time) of a process, or None when it is gone or unreadable."""
    with contextlib.suppress(OSError, ValueError, IndexError):
        text = Path(f"/proc/{pid}/stat").read_text()
        fields = text[text.rindex(")") + 2:].split()  # the name, in parentheses, may hold spaces
        return fields[0], int(fields[1]), int(fields[19])
    return None


def _has_variable(pid: int, assignment: bytes) -> bool:
    with contextlib.suppress(OSError):  # exited meanwhile, or not ours to read
        return assignment in Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
    return False


def marked_process_tree(variable: str, value: str) -> set[Process]:
    """The live processes started with ``variable=value`` in their environment, and all their
    descendants (zombies, which have exited, are left out)."""
    assignment = f"{variable}={value}".encode()
    table = {}
    for entry in os.scandir("/proc"):
        if entry.name.isdigit() and (stat := _stat(int(entry.name))) is not None and stat[0] != "Z":
            table[int(entry.name)] = stat
    children: dict[int, list[int]] = {}
    for pid, (_, parent, _) in table.items():
        children.setdefault(parent, []).append(pid)
    found: set[int] = set()
    pending = [pid for pid in table if _has_variable(pid, assignment)]
    while pending:
        pid = pending.pop()
        if pid not in found:
            found.add(pid)
            pending.extend(children.get(pid, []))
    return {(pid, table[pid][2]) for pid in found}


def still_running(processes: set[Process]) -> set[Process]:
    """Those of ``processes`` that have not exited (a zombie has)."""
    running = set()
    for pid, start in processes:
        stat = _stat(pid)
        if stat is not None and stat[0] != "Z" and stat[2] == start:
            running.add((pid, start))
    return running
