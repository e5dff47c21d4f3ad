"""``watergraph watch``: a save re-emits, a broken save prints its error and keeps the last good files."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

GRAPH = '''
import watergraph as wg


@wg.graph
def glow() -> wg.Value:
    level = wg.uniform("level", wg.float, {level}, doc="brightness")
    return wg.vec3(level * wg.screen_uv().x)
'''
BROKEN = GRAPH.replace("wg.vec3(level * wg.screen_uv().x)", "wg.vec3(level) + wg.vec2(1.0, 2.0)")


class Output:
    """The watcher's output, read on a thread so the test can wait for a line without blocking."""

    def __init__(self, process: subprocess.Popen) -> None:
        self.lines: list[str] = []
        self.thread = threading.Thread(target=self._read, args=(process,), daemon=True)
        self.thread.start()

    def _read(self, process: subprocess.Popen) -> None:
        for line in process.stdout:
            self.lines.append(line.rstrip("\n"))

    def wait_for(self, text: str, count: int, timeout: float = 60.0) -> None:
        deadline = time.monotonic() + timeout
        while sum(text in line for line in self.lines) < count:
            assert time.monotonic() < deadline, f"no {count}x {text!r} in:\n" + "\n".join(self.lines)
            time.sleep(0.05)


def edit(path: Path, text: str) -> None:
    """Save as an editor does: the new content, a fresh modification time."""
    path.write_text(text)
    os.utime(path, None)


def test_watch_reemits_on_save_and_survives_a_broken_save(tmp_path):
    graph_file = tmp_path / "glow.py"
    graph_file.write_text(GRAPH.format(level="0.25"))
    out = tmp_path / "generated"
    module = out / "glow.tsl.js"
    # Ctrl-C must reach the watcher even when the suite runs as a background job: a non-interactive
    # shell starts those with SIGINT ignored, which the child would inherit (and never stop on Ctrl-C)
    process = subprocess.Popen([sys.executable, "-m", "watergraph", "watch", str(graph_file), "--target", "tsl",
                                "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               cwd=tmp_path, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        output = Output(process)
        output.wait_for(": ok", 1)
        assert "uniform( float( 0.25 ) )" in module.read_text()
        assert (out / "glow.tsl.d.ts").exists()

        edit(graph_file, GRAPH.format(level="0.75"))
        output.wait_for(": ok", 2)
        assert "uniform( float( 0.75 ) )" in module.read_text()

        edit(graph_file, BROKEN.format(level="0.5"))
        output.wait_for("error (the last good output is kept)", 1)
        output.wait_for("type mismatch in add", 1)
        assert process.poll() is None  # still watching
        assert "uniform( float( 0.75 ) )" in module.read_text()  # the last good module, whole

        edit(graph_file, GRAPH.format(level="0.5"))
        output.wait_for(": ok", 3)
        assert "uniform( float( 0.5 ) )" in module.read_text()
        assert not [p for p in out.iterdir() if p.name.startswith(".wg-")]  # no temporary file left
        assert sum("changed" in line for line in output.lines) == 3  # its own writes never triggered it
    finally:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    assert process.returncode == 0
