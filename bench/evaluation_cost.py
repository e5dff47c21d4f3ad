"""The evaluation budget's basis: estimated pixel-operations of the examples against NumPy seconds.

Usage: python bench/evaluation_cost.py [WIDTHxHEIGHT]   (default 256x256)
Prints, per example graph, harness.inputs.estimated_cost, the NumPy reference's time and the rate.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import watergraph as wg
from watergraph.harness.fixtures import scene_inputs
from watergraph.harness.inputs import EVALUATION_BUDGET, estimated_cost

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "examples"))


def main() -> None:
    import mirror_lake
    import ssr_pond

    width, height = (int(v) for v in (sys.argv[1] if len(sys.argv) > 1 else "256x256").split("x"))
    for graph in (mirror_lake.mirror_lake, ssr_pond.ssr_pond):
        program = wg.compile_graph(graph)
        cost = estimated_cost(program, (width, height))
        inputs = scene_inputs(program, (width, height))
        start = time.perf_counter()
        wg.evaluate(program, inputs, (width, height))
        seconds = time.perf_counter() - start
        print(f"{graph.name:<12} {cost:10.3g} pixel-ops  {seconds:6.2f} s  {cost / seconds:9.3g} ops/s  "
              f"budget {EVALUATION_BUDGET:.3g} = {EVALUATION_BUDGET / cost:.0f}x this frame")


if __name__ == "__main__":
    main()
