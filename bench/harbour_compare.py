"""The harbour's frame time against three.js's own WaterMesh plus SkyMesh, in one Chromium page.

The page (``bench/harbour/``) builds the browser demo's harbour (``examples/web/harbour.js``: the
ground, the island, the floating open boat, three.js's SkyMesh as the sky) at 1024x768 and puts two
waters on the same sea: the emitted ``harbour_water`` material (Gerstner displacement on a 5-level
clipmap reaching 128 m around the camera, 20k vertices, planar reflection over the analytic sky,
refraction, Fresnel, crest and shore foam, the hull mask and its depth pass) and three.js's
``WaterMesh`` (one 256 m quad, normal-map ripples, its own reflector at the same resolution). Each
frame draws the whole scene with one of the two, then reads one pixel back, so the GPU's work is
inside the time; frames alternate, one of each per round, and the ratio is the median over rounds of
a round's harbour / WaterMesh, which a neighbour's load on a shared machine affects alike. Printed
for both of three.js's backends (WebGPU and WebGL2; on this machine SwiftShader in headless
Chromium), never asserted.
"""

from __future__ import annotations

import argparse
import functools
import http.server
import statistics
import sys
import threading
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from watergraph.backends.validate import node_root  # noqa: E402
from watergraph.harness.browser import CHROMIUM, CHROMIUM_FLAGS, _Handler  # noqa: E402
from watergraph.webdemo import HARNESS_WEB, build_site  # noqa: E402

PAGE = Path(__file__).resolve().parent / "harbour"
BACKENDS = ("webgpu", "webgl2")


def compare(backends: tuple[str, ...], rounds: int) -> None:
    from playwright.sync_api import sync_playwright

    site = build_site(ROOT / "examples")
    three = node_root() / "node_modules" / "three"
    roots = {"/three": three, "/bench": PAGE, "/site": site, "/harness": HARNESS_WEB}
    handler = type("Handler", (_Handler,), {"roots": roots})
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(handler))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    origin = f"http://127.0.0.1:{server.server_port}"
    playwright = sync_playwright().start()
    try:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS, headless=True)
        for backend in backends:
            page = browser.new_page(viewport={"width": 1024, "height": 768})
            errors: list[str] = []
            page.on("pageerror", lambda e, errors=errors: errors.append(str(e)))
            page.goto(f"{origin}/bench/index.html")
            page.wait_for_function("window.wgCompareReady === true", timeout=60_000)
            try:
                result = page.evaluate("(job) => window.wgCompareHarbour(job)", {"backend": backend, "rounds": rounds})
            except Exception as error:
                print(f"{backend}: failed: {str(error).splitlines()[0]} {errors[-3:]}")
                page.close()
                continue
            times = result["times"]
            ratio = statistics.median(h / w for h, w in zip(times["harbour"], times["watermesh"], strict=True))
            print(f"three.js r{result['revision']} on {result['backend']}, 1024x768, {rounds} rounds: median frame "
                  f"harbour {statistics.median(times['harbour']):.1f} ms, WaterMesh + SkyMesh "
                  f"{statistics.median(times['watermesh']):.1f} ms; median ratio within a round {ratio:.2f}x")
            page.close()
        browser.close()
    finally:
        playwright.stop()
        server.shutdown()
        server.server_close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--backend", choices=[*BACKENDS, "both"], default="both")
    parser.add_argument("--rounds", type=int, default=20)
    args = parser.parse_args()
    if not Path(CHROMIUM).exists():
        raise SystemExit(f"Chromium is not installed ({CHROMIUM})")
    compare(BACKENDS if args.backend == "both" else (args.backend,), args.rounds)


if __name__ == "__main__":
    main()
