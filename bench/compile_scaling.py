"""Compile random graphs of 1,000 / 10,000 / 100,000 nodes through every pass; print time and memory.

Target (issue 2): 10,000 nodes in under 1 s on a 2-core machine, and linear growth:
time(100k) / time(10k) <= 12. Figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import random
import time
import tracemalloc

import watergraph as wg
from watergraph.backends.registry import emit_all

UNARY = [wg.sin, wg.cos, wg.fract, wg.abs, wg.sqrt, wg.exp2]
BINARY = [lambda a, b: a + b, lambda a, b: a * b, lambda a, b: a - b, wg.min, wg.max, wg.mod]


def random_graph(size: int, seed: int) -> wg.Graph:
    """A DAG of about ``size`` float ops over screen_uv, each reading one or two earlier values."""
    rng = random.Random(seed)

    def body() -> wg.Value:
        uv = wg.screen_uv()
        values = [uv.x, uv.y, wg.time()]
        while len(values) < size:
            if rng.random() < 0.4:
                values.append(rng.choice(UNARY)(rng.choice(values[-64:])))
            else:
                values.append(rng.choice(BINARY)(rng.choice(values[-64:]), rng.choice(values)))
        return wg.vec3(values[-1], values[-2], values[-3])

    return wg.trace_graph(body, name=f"random_{size}")


def measure(size: int, seed: int) -> tuple[float, float, float, int]:
    start = time.perf_counter()
    graph = random_graph(size, seed)
    traced = time.perf_counter() - start
    compiled = float("inf")
    for _ in range(3):  # best of three: the figure is the cost of the passes, not of a noisy neighbour
        start = time.perf_counter()
        program = wg.compile_graph(graph)
        compiled = min(compiled, time.perf_counter() - start)
    tracemalloc.start()  # a second, traced run for memory (tracing slows Python down, so not timed)
    wg.compile_graph(graph)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    start = time.perf_counter()
    emit_all(program, ["glsl"])
    emitted = time.perf_counter() - start
    return traced, compiled, emitted, peak


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sizes", default="1000,10000,100000")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    results = {}
    print(f"{'nodes':>8} {'trace s':>9} {'passes s':>9} {'glsl s':>8} {'peak MiB':>9}")
    for size in (int(s) for s in args.sizes.split(",")):
        traced, compiled, emitted, peak = measure(size, args.seed)
        results[size] = compiled
        print(f"{size:>8} {traced:>9.3f} {compiled:>9.3f} {emitted:>8.3f} {peak / 2**20:>9.1f}")
    if 10000 in results and 100000 in results:
        print(f"passes time(100k) / time(10k) = {results[100000] / results[10000]:.1f} (target <= 12)")
    if 10000 in results:
        print(f"10k nodes through all passes: {results[10000]:.3f} s (target < 1 s)")


if __name__ == "__main__":
    main()
