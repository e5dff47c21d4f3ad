"""What ``make demo`` and ``watergraph demo`` run: compile the shipped examples to every target,
validate them with the real compilers, render them on every backend, write the conformance report
and screenshot the browser demo. The examples come from the package (``watergraph.examples``), so
the demo runs from an install as from a checkout; everything it writes goes under ``out``."""

from __future__ import annotations

import os
import time
from pathlib import Path

EXAMPLES = ("mirror_lake.py", "ssr_pond.py")
DEMO_SIZE = (256, 256)


def run_demo(out: str, size: tuple[int, int] = DEMO_SIZE) -> int:
    from .backends.validate import validate_files
    from .conformance.run import run_conformance, summary_lines
    from .emit import compile_to_files
    from .harness.browser import shutdown_browser
    from .harness.render import BACKENDS
    from .loader import pick_graphs, shipped_examples

    started = time.perf_counter()
    shaders = os.path.join(out, "shaders")
    graphs = []
    for example in EXAMPLES:
        for graph in pick_graphs(str(shipped_examples() / example), None):
            graphs.append(graph)
            for path in compile_to_files(graph, "all", shaders):
                print(f"compiled  {path}")
    results = validate_files([str(p) for p in Path(shaders).iterdir()], report_missing=True)
    for result in results:
        status = "valid" if result.ok else ("n/a" if not result.available else "INVALID")
        print(f"{status:<9} {result.validator:<10} {result.path}")
    try:
        report = run_conformance(graphs, list(BACKENDS), size, os.path.join(out, "conformance"))
    finally:
        shutdown_browser()
    for line in summary_lines(report):
        print(line)
    web_ok = True
    try:
        from .webdemo import build_and_screenshot

        web_ok = build_and_screenshot(os.path.join(out, "web"))
    except ImportError:
        pass
    print(f"conformance report: {os.path.join(out, 'conformance', 'index.html')}")
    print(f"demo finished in {time.perf_counter() - started:.1f} s")
    return 0 if report["ok"] and all(r.ok for r in results) and web_ok else 1
