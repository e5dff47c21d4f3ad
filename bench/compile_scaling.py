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


def _timed(run: object) -> tuple[object, float, float]:
    """``run()``'s result, wall seconds and this process's CPU seconds (the latter is what the
    compiler costs; on a shared machine the wall clock also counts other processes' turns)."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = run()  # type: ignore[operator]
    return result, time.perf_counter() - wall, time.process_time() - cpu


def measure(size: int, seed: int) -> dict[str, float]:
    """Medians of trace and passes times (wall and CPU), GLSL emission time, peak pass memory."""
    recipe = random_recipe(size, seed)
    traces = [_timed(lambda: random_graph(size, seed, recipe)) for _ in range(RUNS)]
    graph = traces[-1][0]
    passes = [_timed(lambda: wg.compile_graph(graph)) for _ in range(RUNS)]
    program = passes[-1][0]
    tracemalloc.start()  # a further, traced run for memory (tracing slows Python down, so not timed)
    wg.compile_graph(graph)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    _, emitted, _ = _timed(lambda: emit_all(program, ["glsl"]))
    return {
        "trace": statistics.median(t[1] for t in traces), "trace_cpu": statistics.median(t[2] for t in traces),
        "passes": statistics.median(p[1] for p in passes), "passes_cpu": statistics.median(p[2] for p in passes),
        "glsl": emitted, "peak": peak,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sizes", default="1000,10000,100000")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    results: dict[int, dict[str, float]] = {}
    print(f"median of {RUNS} runs in one process; wall clock and (cpu) this process's CPU time")
    print(f"{'nodes':>8} {'trace s':>9} {'(cpu)':>7} {'passes s':>9} {'(cpu)':>7} {'glsl s':>8} {'peak MiB':>9}")
    for size in (int(s) for s in args.sizes.split(",")):
        r = results[size] = measure(size, args.seed)
        print(f"{size:>8} {r['trace']:>9.3f} {r['trace_cpu']:>7.3f} {r['passes']:>9.3f} {r['passes_cpu']:>7.3f} "
              f"{r['glsl']:>8.3f} {r['peak'] / 2**20:>9.1f}")
    if 10000 in results and 100000 in results:
        big, small = results[100000], results[10000]
        print(f"passes time(100k) / time(10k) = {big['passes'] / small['passes']:.1f} wall, "
              f"{big['passes_cpu'] / small['passes_cpu']:.1f} cpu (target <= 11)")
    if 100000 in results:
        print(f"100k nodes traced: {results[100000]['trace']:.3f} s wall, {results[100000]['trace_cpu']:.3f} s cpu "
              "(target < 1 s)")
    if 10000 in results:
        print(f"10k nodes through all passes: {results[10000]['passes']:.3f} s (target < 1 s)")


if __name__ == "__main__":
    main()
