"""What the in-page benchmarks share: serve folders on 127.0.0.1, open one 1024x768 Chromium page
per three.js backend, run the page's job, hand each result back (a failed backend is printed, not
raised: the other backend still runs). Figures are the callers'; nothing here is asserted."""

from __future__ import annotations

import functools
import http.server
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from watergraph.harness.browser import CHROMIUM, CHROMIUM_FLAGS, _Handler

VIEWPORT = {"width": 1024, "height": 768}


@contextmanager
def served(roots: dict[str, Path]) -> Iterator[str]:
    """An HTTP server on 127.0.0.1 mapping each URL prefix to a folder; yields its origin."""
    handler = type("Handler", (_Handler,), {"roots": roots})
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(handler))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        yield f"http://127.0.0.1:{server.server_port}"
    finally:
        server.shutdown()
        server.server_close()


def run_pages(url: str, ready: str, job: Callable[[Any, str], dict[str, Any]], backends: tuple[str, ...],
              each: Callable[[dict[str, Any], Any], None], timeout_ms: int = 60_000) -> None:
    """For each backend: open ``url``, wait for ``window.<ready> === true``, ``result = job(page, backend)``,
    then ``each(result, page)`` while the page is still open."""
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        raise SystemExit(f"Chromium is not installed ({CHROMIUM})")
    playwright = sync_playwright().start()
    try:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS, headless=True)
        for backend in backends:
            page = browser.new_page(viewport=VIEWPORT)
            errors: list[str] = []
            page.on("pageerror", lambda e, errors=errors: errors.append(str(e)))
            page.goto(url)
            page.wait_for_function(f"window.{ready} === true", timeout=timeout_ms)
            try:
                result = job(page, backend)
            except Exception as error:
                print(f"{backend}: failed: {str(error).splitlines()[0]} {errors[-3:]}")
            else:
                each(result, page)
            page.close()
        browser.close()
    finally:
        playwright.stop()
