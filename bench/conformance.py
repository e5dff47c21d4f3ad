"""Wall time of a full conformance run: every example on all seven backends at 512x512, one browser.

Target (issue 4): under 60 s on a 2-core machine. Prints the total and each backend's render time.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import mirror_lake  # noqa: E402
import ssr_pond  # noqa: E402

from watergraph.conformance.run import run_conformance  # noqa: E402
from watergraph.harness.browser import shutdown_browser  # noqa: E402
from watergraph.harness.render import BACKENDS  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--size", type=int, default=512)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        try:
            report = run_conformance([mirror_lake.mirror_lake, ssr_pond.ssr_pond], list(BACKENDS),
                                     (args.size, args.size), out, show_progress=False)
        finally:
            shutdown_browser()
        total = time.perf_counter() - start
    per_backend: dict[str, float] = defaultdict(float)
    for graph in report["graphs"]:
        per_backend["numpy"] += graph["reference_seconds"]
        for backend in graph["backends"]:
            per_backend[backend["backend"]] += backend["seconds"]
    print(f"full conformance run, 2 examples x {len(BACKENDS)} backends at {args.size}x{args.size}: {total:.1f} s "
          f"(target < 60 s); all within tolerance: {report['ok']}")
    for backend in BACKENDS:
        print(f"  {backend:<16} {per_backend[backend]:6.2f} s for both examples (first browser render includes "
              "the browser's start)" if backend == "chromium-webgl2" else f"  {backend:<16} "
              f"{per_backend[backend]:6.2f} s for both examples")


if __name__ == "__main__":
    main()
