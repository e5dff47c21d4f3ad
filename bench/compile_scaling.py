"""Compile random graphs of 1,000 / 10,000 / 100,000 nodes through every pass; print time and memory.

Targets: 10,000 nodes through all passes in under 1 s on a 2-core machine (issue 2); 100,000 nodes
traced in under 1 s, and time(100k) / time(10k) through all passes <= 11, the median of 5 runs in
one process (issue 15). Tracing is timed apart from drawing the random recipe (the random module's
own cost is not the compiler's). Figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import random
import statistics
import time
import tracemalloc

import watergraph as wg
from watergraph.backends.registry import emit_all

UNARY = [wg.sin, wg.cos, wg.fract, wg.abs, wg.sqrt, wg.exp2]
BINARY = [lambda a, b: a + b, lambda a, b: a * b, lambda a, b: a - b, wg.min, wg.max, wg.mod]
RUNS = 5


def random_recipe(size: int, seed: int) -> list[tuple[int, int, int]]:
    """What each new value does: (op index or -1 - unary index, first operand, second operand).

    Each value reads one of the 64 values before it and, for a binary op, any earlier value.
    """
    rng = random.Random(seed)
    recipe = []
    for count in range(3, size):
        recent = rng.randrange(max(0, count - 64), count)
        if rng.random() < 0.4:
            recipe.append((-1 - rng.randrange(len(UNARY)), recent, recent))
        else:
            recipe.append((rng.randrange(len(BINARY)), recent, rng.randrange(count)))
    return recipe


def random_graph(size: int, seed: int, recipe: list[tuple[int, int, int]] | None = None) -> wg.Graph:
    """A DAG of about ``size`` float ops over screen_uv and time, traced from ``random_recipe``."""
    steps = recipe if recipe is not None else random_recipe(size, seed)

    def body() -> wg.Value:
        uv = wg.screen_uv()
        values = [uv.x, uv.y, wg.time()]
        for op, first, second in steps:
            if op < 0:
                values.append(UNARY[-1 - op](values[first]))
            else:
                values.append(BINARY[op](values[first], values[second]))
        return wg.vec3(values[-1], values[-2], values[-3])

    return wg.trace_graph(body, name=f"random_{size}")


def measure(size: int, seed: int) -> tuple[float, float, float, int]:
    """Median trace time, median time through all passes, GLSL emission time, peak pass memory."""
    recipe = random_recipe(size, seed)
    traces = []
    for _ in range(RUNS):
        start = time.perf_counter()
        graph = random_graph(size, seed, recipe)
        traces.append(time.perf_counter() - start)
    passes = []
    for _ in range(RUNS):
        start = time.perf_counter()
        program = wg.compile_graph(graph)
        passes.append(time.perf_counter() - start)
    tracemalloc.start()  # a further, traced run for memory (tracing slows Python down, so not timed)
    wg.compile_graph(graph)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    start = time.perf_counter()
    emit_all(program, ["glsl"])
    emitted = time.perf_counter() - start
    return statistics.median(traces), statistics.median(passes), emitted, peak


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sizes", default="1000,10000,100000")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    results: dict[int, float] = {}
    traced_at: dict[int, float] = {}
    print(f"median of {RUNS} runs in one process")
    print(f"{'nodes':>8} {'trace s':>9} {'passes s':>9} {'glsl s':>8} {'peak MiB':>9}")
    for size in (int(s) for s in args.sizes.split(",")):
        traced, compiled, emitted, peak = measure(size, args.seed)
        results[size] = compiled
        traced_at[size] = traced
        print(f"{size:>8} {traced:>9.3f} {compiled:>9.3f} {emitted:>8.3f} {peak / 2**20:>9.1f}")
    if 10000 in results and 100000 in results:
        print(f"passes time(100k) / time(10k) = {results[100000] / results[10000]:.1f} (target <= 11)")
    if 100000 in traced_at:
        print(f"100k nodes traced: {traced_at[100000]:.3f} s (target < 1 s)")
    if 10000 in results:
        print(f"10k nodes through all passes: {results[10000]:.3f} s (target < 1 s)")


if __name__ == "__main__":
    main()
