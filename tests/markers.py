"""The suite's ``browser`` and ``gpu`` marks, the check that keeps ``browser`` true, and the xdist groups.

pyproject.toml registers the marks; ``make check`` runs ``-m "not browser"``. Collection marks what it
can see (a browser or GPU backend as a parameter, the ``gl_context`` / ``wgpu_device`` fixtures); a
test that uses Chromium some other way carries the mark in its file, and an unmarked one that uses
it fails, saying what it used, so ``-m "not browser"`` never lets one through:

- Chromium in this process: every use goes through ``watergraph.harness.browser.session()``,
  which is wrapped here to count its calls (the real function runs);
- Chromium in a subprocess (``watergraph conformance`` on every backend): the Chromium processes
  that appear below this process while the test runs, looked for on a thread.

``gpu`` is not checked that way: the harness renders and validates on moderngl and wgpu from so
many helpers (44 rows of the bad-input table render) that a check would ask for
marks on tests that are about something else; ``gpu`` marks the tests that name a GPU backend
or fixture, so ``-m gpu`` selects what is about the GPU backends.

Loaded by ``tests/conftest.py`` (``pytest_plugins``).
"""

from __future__ import annotations

import os
import sys
import threading
from typing import Any

import pytest

BROWSER_BACKENDS = frozenset({"chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu"})
GPU_BACKENDS = frozenset({"moderngl", "wgpu"})
GPU_FIXTURES = frozenset({"gl_context", "wgpu_device"})
CHROMIUM_NAMES = frozenset({"chromium", "chrome", "headless_shell", "chrome-headless-shell"})


# --- marking at collection, and the xdist groups ---------------------------------------------------


def _parameters(item: Any) -> set[str]:
    """The string values a parametrized test runs with (a backend's name, say), also inside tuples."""
    values: set[str] = set()
    for value in getattr(getattr(item, "callspec", None), "params", {}).values():
        for part in value if isinstance(value, tuple | list) else (value,):
            if isinstance(part, str):
                values.add(part)
    return values


def _shared_fixtures(item: Any) -> set[str]:
    """The module-, class- or package-scoped fixtures a test uses (directly or through others)."""
    definitions = getattr(getattr(item, "_fixtureinfo", None), "name2fixturedefs", {})
    return {name for name, defs in definitions.items() if defs and defs[-1].scope in ("module", "class", "package")}


def _group_by_shared_fixtures(items: list[Any]) -> None:
    """Tests of one file that share a module-scoped fixture (an ``npm ci``d app, a built site, a
    frame compiled for three.js) go to one xdist worker as one ``xdist_group``, so the fixture is
    built once per run, not once per worker; the other tests spread one by one (``--dist loadgroup``).
    Tests linked through any chain of shared fixtures form one group."""
    parent: dict[str, str] = {}

    def root(key: str) -> str:
        while parent.setdefault(key, key) != key:
            key = parent[key]
        return key

    uses = {}
    for item in items:
        keys = [f"{item.path.name}::{name}" for name in sorted(_shared_fixtures(item))]
        uses[item] = keys
        for key in keys[1:]:
            parent[root(key)] = root(keys[0])
    members: dict[str, set[str]] = {}
    for keys in uses.values():
        for key in keys:
            members.setdefault(root(key), set()).add(key)
    for item, keys in uses.items():
        if keys and item.get_closest_marker("xdist_group") is None:
            item.add_marker(pytest.mark.xdist_group("+".join(sorted(members[root(keys[0])]))))


def pytest_collection_modifyitems(config: Any, items: list[Any]) -> None:
    """Mark what collection can see: a test run with a browser backend is ``browser``, one that takes
    ``gl_context`` or ``wgpu_device`` (also through another fixture) or runs with moderngl or wgpu is
    ``gpu``; then the xdist groups."""
    for item in items:
        parameters = _parameters(item)
        if parameters & BROWSER_BACKENDS:
            item.add_marker(pytest.mark.browser)
        if parameters & GPU_BACKENDS or GPU_FIXTURES.intersection(item.fixturenames):
            item.add_marker(pytest.mark.gpu)
    _group_by_shared_fixtures(items)


# --- what a test used ------------------------------------------------------------------------------

_browser_calls = [0]
"""How often this process asked the harness for its browser (watergraph.harness.browser.session)."""


def _count_browser_calls() -> None:
    """Count the harness's ``session()`` calls: the real function still runs, wrapped where it is
    looked up (the module, and the harness modules that imported it by name before this ran)."""
    from watergraph.harness import browser

    real = browser.session
    if getattr(real, "counted", False):
        return

    def session() -> Any:
        _browser_calls[0] += 1
        return real()

    session.counted = True  # type: ignore[attr-defined]
    session.__doc__ = real.__doc__
    for module in list(sys.modules.values()):
        if getattr(module, "__name__", "").startswith("watergraph") and getattr(module, "session", None) is real:
            module.session = session  # type: ignore[attr-defined]


_count_browser_calls()


def _children(pid: int) -> list[int]:
    """The direct children of ``pid`` (``/proc/PID/task/*/children``; none once it has exited)."""
    found: list[int] = []
    try:
        for task in os.scandir(f"/proc/{pid}/task"):
            with open(f"{task.path}/children") as handle:
                found.extend(int(child) for child in handle.read().split())
    except OSError:
        pass
    return found


def chromium_below(pid: int) -> set[tuple[int, str]]:
    """The Chromium processes started, directly or not, by process ``pid`` (their own children left
    out: renderers and GPU processes are the browser's), as (pid, command line)."""
    found: set[tuple[int, str]] = set()
    pending = _children(pid)
    while pending:
        child = pending.pop()
        try:
            name = os.path.basename(os.readlink(f"/proc/{child}/exe"))
            if name in CHROMIUM_NAMES:
                with open(f"/proc/{child}/cmdline", "rb") as handle:
                    found.add((child, handle.read().replace(b"\0", b" ").decode(errors="replace")[:160]))
                continue
        except OSError:  # exited meanwhile, or a zombie
            continue
        pending.extend(_children(child))
    return found


class ChromiumWatch:
    """The Chromium a test not marked ``browser`` uses: its calls of the harness's ``session()``, and
    the Chromium processes that appear below this process while it runs and were not there when it
    began (the harness browser an earlier browser test left open was), looked for every 0.2 s on a
    thread: a subprocess's browser lives for seconds, far longer."""

    PERIOD_S = 0.2

    def __init__(self) -> None:
        self.calls = _browser_calls[0]
        self.before = chromium_below(os.getpid())
        self.started: set[tuple[int, str]] = set()
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._watch, daemon=True)
        self.thread.start()

    def _look(self) -> None:
        self.started |= chromium_below(os.getpid()) - self.before

    def _watch(self) -> None:
        while not self.done.wait(self.PERIOD_S):
            self._look()

    def finish(self) -> str | None:
        """Stop watching; what the test used of Chromium, or None."""
        if not self.done.is_set():
            self.done.set()
            self.thread.join()
            self._look()
        why = [f"Chromium started below it: pid {pid}: {command}" for pid, command in sorted(self.started)]
        if _browser_calls[0] > self.calls:
            why.insert(0, f"{_browser_calls[0] - self.calls} call(s) of watergraph.harness.browser.session()")
        return "; ".join(why) or None


_watch_key = pytest.StashKey[ChromiumWatch]()


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item: Any) -> None:
    if item.get_closest_marker("browser") is None:
        item.stash[_watch_key] = ChromiumWatch()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: Any, call: Any) -> Any:
    """A test not marked ``browser`` that used Chromium (in its setup or body) fails, saying how to
    mark it, so that ``-m "not browser"`` (``make check``) never starts a browser."""
    outcome = yield
    report = outcome.get_result()
    watch = item.stash.get(_watch_key, None)
    if watch is None or (call.when == "setup" and report.passed):
        return
    del item.stash[_watch_key]
    why = watch.finish()
    if why and call.when == "call" and report.passed:
        report.outcome = "failed"
        report.longrepr = (f"{item.nodeid} uses Chromium but is not marked `browser` ({why}): mark it "
                           "@pytest.mark.browser, or its module (pytestmark = pytest.mark.browser)")
