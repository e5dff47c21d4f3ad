"""harness/processes.py without a browser: a marked process, the child it starts with a cleaned
environment (as Chromium starts its zygotes and GPU process), and an unmarked stranger."""

from __future__ import annotations

import contextlib
import os
import secrets
import signal
import subprocess
import sys

from watergraph.harness.processes import marked_process_tree, still_running

SLEEPER = [sys.executable, "-c", "import time; time.sleep(120)"]
PARENT = ("import subprocess, sys\n"
          f"child = subprocess.Popen({SLEEPER!r}, env={{}})\n"
          "print(child.pid, flush=True)\n"
          "child.wait()\n")


def test_the_marked_tree_is_the_marked_processes_and_their_descendants_and_nothing_else():
    token = secrets.token_hex(8)
    parent = subprocess.Popen([sys.executable, "-c", PARENT], env={**os.environ, "WG_TEST_MARK": token},
                              stdout=subprocess.PIPE, text=True, start_new_session=True)
    stranger = subprocess.Popen(SLEEPER, env={**os.environ, "WG_TEST_MARK": "another token"})
    try:
        child = int(parent.stdout.readline())
        found = marked_process_tree("WG_TEST_MARK", token)
        assert {pid for pid, _ in found} == {parent.pid, child}
        assert still_running(found) == found
        started = dict(found)[parent.pid]
        assert still_running({(parent.pid, started + 1)}) == set()  # the same pid, a later process: not it
        os.kill(child, signal.SIGKILL)
        parent.wait(timeout=60)
        assert still_running(found) == set()
        assert marked_process_tree("WG_TEST_MARK", token) == set()
    finally:  # the parent and its child are one process group of their own; unreaped, its id is still ours
        if parent.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(parent.pid, signal.SIGKILL)
        stranger.kill()
        parent.wait(timeout=60)
        stranger.wait(timeout=60)
        parent.stdout.close()
