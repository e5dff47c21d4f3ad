"""Emitted size of each example on each target: characters and non-blank lines of the whole file.

Figures are printed, never asserted.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import mirror_lake  # noqa: E402
import ssr_pond  # noqa: E402

import watergraph as wg  # noqa: E402
from watergraph.backends.registry import TARGETS, emit_all  # noqa: E402


def main() -> None:
    print(f"{'graph':<14} {'target':<8} {'chars':>7} {'lines':>6}")
    for graph in (mirror_lake.mirror_lake, ssr_pond.ssr_pond):
        texts = emit_all(wg.compile_graph(graph), list(TARGETS))
        for target, text in texts.items():
            lines = [line for line in text.splitlines() if line.strip()]
            print(f"{graph.name:<14} {target:<8} {len(text):>7} {len(lines):>6}")


if __name__ == "__main__":
    main()
