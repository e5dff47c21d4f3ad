"""The pytest plugin (entry point ``pytest11``): cross-backend conformance checks in your own CI.

Use the ``assert_backends_agree`` fixture in a test::

    def test_my_water(assert_backends_agree):
        assert_backends_agree(my_graph)                       # all seven backends, default tolerance
        assert_backends_agree(my_graph, backends=["moderngl", "wgpu"], tol={"max_abs": 0.05})

On a failure it writes the full report (JSON, PNGs, difference maps, index.html) and the assertion
message gives its path. A backend that cannot start on the machine fails the test when the ``CI``
environment variable is true, and skips with the reason otherwise. ``--watergraph-backends=a,b``
restricts every check to some backends.

``--shard I/N`` runs one part of the collected tests, so that a CI matrix of N machines runs each
test exactly once (the sorted test ids dealt round-robin; an ``xdist_group`` goes whole to one
shard); within a machine, pytest-xdist's ``-n`` spreads that part over its cores.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest


def pytest_addoption(parser: Any) -> None:
    group = parser.getgroup("watergraph")
    group.addoption("--watergraph-backends", default=None, help="comma-separated backends for assert_backends_agree")
    group.addoption("--shard", default=None, metavar="I/N",
                    help="run only shard I of N of the collected tests (N CI machines running 1/N .. N/N run each "
                    "test once; tests of one xdist_group stay together)")


def pytest_configure(config: Any) -> None:
    text = config.getoption("--shard")
    if text is not None:
        from ..errors import WatergraphError
        from .shard import parse_shard

        try:
            parse_shard(text)
        except WatergraphError as error:
            raise pytest.UsageError(f"--shard: {error}") from None


def shard_key(item: Any) -> str:
    """What a shard takes whole: an ``xdist_group`` (tests that share a browser or a fixture; named
    as pytest-xdist names it, its marks' names joined), else the test."""
    names = {str(mark.args[0] if mark.args else mark.kwargs.get("name", "default"))
             for mark in item.iter_markers("xdist_group")}
    return "group:" + "_".join(sorted(names)) if names else item.nodeid


@pytest.hookimpl(trylast=True)  # after the suite's own hooks have marked and grouped the tests
def pytest_collection_modifyitems(config: Any, items: list[Any]) -> None:
    """``--shard I/N``: keep the tests of shard I (:func:`~watergraph.conformance.shard.shard_names`
    over :func:`shard_key`), deselect the others; the same on every machine and every xdist worker."""
    text = config.getoption("--shard")
    if text is None:
        return
    from .shard import parse_shard, shard_names

    chosen = shard_names([shard_key(item) for item in items], *parse_shard(text))
    kept = [item for item in items if shard_key(item) in chosen]
    if len(kept) < len(items):
        config.hook.pytest_deselected(items=[item for item in items if shard_key(item) not in chosen])
        items[:] = kept


def pytest_sessionfinish(session: Any, exitstatus: int) -> None:
    from ..harness import browser

    browser.shutdown_browser()


def _in_ci() -> bool:
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")


@pytest.fixture
def assert_backends_agree(request: Any, tmp_path_factory: Any) -> Callable[..., dict[str, Any]]:
    """A callable(graph, inputs=None, tol=None, backends=None, size=(128, 128)) -> the report dict."""
    from ..harness.render import BACKENDS
    from .run import run_conformance, summary_lines

    option = request.config.getoption("--watergraph-backends")

    def check(graph: Any, inputs: Any = None, tol: dict[str, float] | None = None, backends: list[str] | None = None,
              size: tuple[int, int] = (128, 128)) -> dict[str, Any]:
        chosen = list(backends or (option.split(",") if option else BACKENDS))
        if "numpy" not in chosen:
            chosen.insert(0, "numpy")
        out = Path(tmp_path_factory.mktemp(f"conformance-{graph.name}"))
        report = run_conformance([graph], chosen, size, str(out), tolerance=tol, show_progress=False, inputs=inputs)
        results = report["graphs"][0]["backends"]
        unavailable = [b for b in results if b["status"] == "unavailable"]
        failed = [b for b in results if b["status"] in ("fail", "error")]
        where = out / "index.html"
        if failed or (unavailable and _in_ci()):
            lines = "\n".join(summary_lines(report))
            raise AssertionError(f"backends disagree with the NumPy reference for '{graph.name}':\n{lines}\n"
                                 f"report: {where}")
        if unavailable:
            names = ", ".join(f"{b['backend']} ({b['note'].splitlines()[0]})" for b in unavailable)
            pytest.skip(f"backends unavailable outside CI: {names}")
        return report

    return check
