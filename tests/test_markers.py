"""The ``browser`` mark is checked (tests/markers.py): a test that uses Chromium without it fails
and says what it used, so ``make check`` (``-m "not browser"``) never starts a browser; the marks
from collection select what they say. Run on small suites of their own, with the suite's plugin,
in this process."""

from __future__ import annotations

import pytest

from watergraph.harness import browser

from . import markers
from .conftest import need

INNER = '''
import subprocess
import sys

import pytest

START_IN_A_SUBPROCESS = ("from watergraph.harness.browser import session, shutdown_browser; "
                         "session(); shutdown_browser()")


def test_asks_for_the_browser():
    from watergraph.harness.browser import session

    session()


def test_starts_chromium_in_a_subprocess():
    subprocess.run([sys.executable, "-c", START_IN_A_SUBPROCESS], check=True, timeout=300)


@pytest.mark.browser
def test_marked_browser():
    from watergraph.harness.browser import session

    session()


def test_pure_python():
    assert sum(range(4)) == 6
'''


def outcomes(pytester, *options: str) -> dict[str, tuple[str, str]]:
    recorder = pytester.inline_run("-p", "no:cacheprovider", *options, plugins=[markers])
    return {report.nodeid.split("::")[1]: (report.outcome, str(report.longrepr))
            for report in recorder.getreports("pytest_runtest_logreport") if report.when == "call"}


@pytest.mark.browser
def test_an_unmarked_test_that_uses_chromium_fails(pytester):
    need(browser.session, "headless Chromium")  # already open: the first inner test reuses it
    pytester.makepyfile(test_inner=INNER)
    found = outcomes(pytester)
    outcome, why = found["test_asks_for_the_browser"]
    assert outcome == "failed" and "uses Chromium but is not marked `browser`" in why
    assert "1 call(s) of watergraph.harness.browser.session()" in why
    outcome, why = found["test_starts_chromium_in_a_subprocess"]
    assert outcome == "failed" and "Chromium started below it" in why and "session()" not in why
    assert (found["test_marked_browser"][0], found["test_pure_python"][0]) == ("passed", "passed")


def test_the_marks_from_collection_deselect_what_they_say(pytester):
    """A browser or GPU backend as a parameter, or the GPU fixtures, mark a test without a line in its file."""
    pytester.makepyfile(test_inner='''
import pytest


@pytest.fixture
def gl_context():
    return None


@pytest.mark.parametrize("backend", ["numpy", "moderngl", "three-webgpu", "chromium-webgl2"])
def test_backend(backend):
    pass


def test_takes_the_context(gl_context):
    pass
''')
    recorder = pytester.inline_run("-p", "no:cacheprovider", "-m", "not browser", plugins=[markers])
    kept = {report.nodeid.split("::")[1] for report in recorder.getreports("pytest_runtest_logreport")
            if report.when == "call"}
    assert kept == {"test_backend[numpy]", "test_backend[moderngl]", "test_takes_the_context"}
    recorder = pytester.inline_run("-p", "no:cacheprovider", "-m", "gpu", plugins=[markers])
    kept = {report.nodeid.split("::")[1] for report in recorder.getreports("pytest_runtest_logreport")
            if report.when == "call"}
    assert kept == {"test_backend[moderngl]", "test_takes_the_context"}
