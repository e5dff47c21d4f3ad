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
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bench.browser_pages import run_pages, served  # noqa: E402
from watergraph.backends.validate import node_root  # noqa: E402
from watergraph.webdemo import HARNESS_WEB, build_site  # noqa: E402

PAGE = Path(__file__).resolve().parent / "harbour"
BACKENDS = ("webgpu", "webgl2")


def compare(backends: tuple[str, ...], rounds: int) -> None:
    site = build_site(ROOT / "examples")
    three = node_root() / "node_modules" / "three"
    with served({"/three": three, "/bench": PAGE, "/site": site, "/harness": HARNESS_WEB}) as origin:
        run_pages(f"{origin}/bench/index.html", "wgCompareReady",
                  lambda page, backend: page.evaluate("(job) => window.wgCompareHarbour(job)",
                                                      {"backend": backend, "rounds": rounds}),
                  backends, lambda result, page: report(result, rounds))


def report(result: dict, rounds: int) -> None:
    times = result["times"]
    ratio = statistics.median(h / w for h, w in zip(times["harbour"], times["watermesh"], strict=True))
    print(f"three.js r{result['revision']} on {result['backend']}, 1024x768, {rounds} rounds: median frame "
          f"harbour {statistics.median(times['harbour']):.1f} ms, WaterMesh + SkyMesh "
          f"{statistics.median(times['watermesh']):.1f} ms; median ratio within a round {ratio:.2f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--backend", choices=[*BACKENDS, "both"], default="both")
    parser.add_argument("--rounds", type=int, default=20)
    args = parser.parse_args()
    compare(BACKENDS if args.backend == "both" else (args.backend,), args.rounds)


if __name__ == "__main__":
    main()
