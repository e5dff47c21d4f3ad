"""Compile random graphs of 1,000 / 10,000 / 100,000 nodes through every pass; print time and memory.

Targets: 10,000 nodes through all passes in under 1 s on a 2-core machine (issue 2); 100,000 nodes
traced in under 1 s, and time(100k) / time(10k) through all passes <= 11, the median of 5 runs in
one process (issue 15). Tracing is timed apart from drawing the random recipe (the random module's
own cost is not the compiler's). Figures are printed, never asserted.

Every traced value of a graph is reachable from its output, so a graph "of 100,000 nodes" gives the
passes 100,000 nodes (plus the ~70 additions that fold the unread values into the result); the
reachable count is printed beside each size. Until issue 15 the recipe let each value read any
earlier value, which left most values dead: the 10k and 100k graphs held only 3,778 and 41,081
reachable nodes (38% and 41%, a ratio of 10.87 rather than 10; no pass visits a dead node), and
the ratio measured on them was 15.0-16.3. The recipe now picks, three times in four, a value
nothing reads yet as a binary op's second operand: a value still reads one of the 64 before it and
a quarter of binary ops still read any earlier value, but nothing is left dead.
"""

from __future__ import annotations

import argparse
import dataclasses
import random
import statistics
import time
import tracemalloc

import watergraph as wg
from watergraph.backends.registry import emit_all

UNARY = [wg.sin, wg.cos, wg.fract, wg.abs, wg.sqrt, wg.exp2]
BINARY = [lambda a, b: a + b, lambda a, b: a * b, lambda a, b: a - b, wg.min, wg.max, wg.mod]
RUNS = 5
UNREAD_SHARE = 0.75


def random_recipe(size: int, seed: int) -> list[tuple[int, int, int]]:
    """What each new value does: (op index or -1 - unary index, first operand, second operand).

    Each value reads one of the 64 values before it and, for a binary op, a value nothing reads yet
    (three times in four, while there is one) or any earlier value: so nearly every value is read,
    and the few left unread at the end are folded into the result (see ``random_graph``).
    """
    rng = random.Random(seed)
    unread = [0, 1, 2]  # values nothing reads yet, in no particular order
    where = {0: 0, 1: 1, 2: 2}  # value -> its position in ``unread``

    def read(value: int) -> None:
        position = where.pop(value, None)
        if position is not None:
            last = unread.pop()
            if last != value:
                unread[position] = last
                where[last] = position

    recipe = []
    for count in range(3, size):
        recent = rng.randrange(max(0, count - 64), count)
        read(recent)
        if rng.random() < 0.4:
            recipe.append((-1 - rng.randrange(len(UNARY)), recent, recent))
        else:
            if unread and rng.random() < UNREAD_SHARE:
                second = unread[rng.randrange(len(unread))]
            else:
                second = rng.randrange(count)
            read(second)
            recipe.append((rng.randrange(len(BINARY)), recent, second))
        where[count] = len(unread)
        unread.append(count)
    return recipe


def unread_values(size: int, recipe: list[tuple[int, int, int]]) -> list[int]:
    """The values of ``recipe`` that no later value reads, in order (the graph's sinks)."""
    read = [False] * size
    for op, first, second in recipe:
        read[first] = True
        if op >= 0:
            read[second] = True
    return [value for value in range(size) if not read[value]]


def random_graph(size: int, seed: int, recipe: list[tuple[int, int, int]] | None = None) -> wg.Graph:
    """A DAG of about ``size`` float ops over screen_uv and time, traced from ``random_recipe``,
    in which every traced value is reachable from the output: the values no other value reads
    (about a hundred, whatever the size) are summed into the result's first component."""
    steps = recipe if recipe is not None else random_recipe(size, seed)
    sinks = unread_values(len(steps) + 3, steps)

    def body() -> wg.Value:
        uv = wg.screen_uv()
        values = [uv.x, uv.y, wg.time()]
        for op, first, second in steps:
            if op < 0:
                values.append(UNARY[-1 - op](values[first]))
            else:
                values.append(BINARY[op](values[first], values[second]))
        total = values[sinks[0]]
        for sink in sinks[1:]:
            total = total + values[sink]
        return wg.vec3(total, values[-2], values[-3])

    return wg.trace_graph(body, name=f"random_{size}")


def reachable_nodes(graph: wg.Graph) -> int:
    """Nodes the output depends on, before any pass (what the passes are given to work on)."""
    return len(graph.reachable()[0])


def _timed(run: object) -> tuple[object, float, float]:
    """``run()``'s result, wall seconds and this process's CPU seconds (the latter is what the
    compiler costs; on a shared machine the wall clock also counts other processes' turns)."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = run()  # type: ignore[operator]
    return result, time.perf_counter() - wall, time.process_time() - cpu


def measure(size: int, seed: int) -> dict[str, float]:
    """Medians of trace and passes times (wall and CPU), GLSL emission time, peak pass memory, and
    the graph's reachable node count."""
    recipe = random_recipe(size, seed)
    # Each traced copy is dropped when the next is traced; one graph is kept, as a program keeps the
    # graph it compiles. Keeping all five (as this bench did until issue 15's last change) left four
    # more 100k-node graphs in the heap, and the compiles' allocations went into the gaps tracing had
    # left between their nodes (six invocations each, alternated: time(100k)/time(10k) 10.3-11.7,
    # median 11.2, with them; 10.7-11.5, median 10.9, without, leaving out one disturbed 8.2).
    traces: list[tuple[float, float]] = []
    graph: wg.Graph | None = None
    for _ in range(RUNS):
        graph = None
        graph, wall, cpu = _timed(lambda: random_graph(size, seed, recipe))  # type: ignore[assignment]
        traces.append((wall, cpu))
    assert graph is not None
    reachable = reachable_nodes(graph)
    # Each run gets a Graph object of its own: a graph keeps the walk of its nodes once made, and
    # compiling one graph five times would time its first walk once, not five times. Each run's
    # program is dropped before the next run starts, so that every run starts from the same heap
    # (kept programs made each later 100k run fault in 30 MB of fresh pages, the 10k runs hardly any).
    fresh = [dataclasses.replace(graph) for _ in range(RUNS)]
    passes: list[tuple[float, float]] = []
    for _ in range(RUNS):
        program = None  # the previous run's, freed before this run
        program, wall, cpu = _timed(lambda: wg.compile_graph(fresh.pop()))
        passes.append((wall, cpu))
    tracemalloc.start()  # a further, traced run for memory (tracing slows Python down, so not timed)
    wg.compile_graph(graph)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    _, emitted, _ = _timed(lambda: emit_all(program, ["glsl"]))
    return {
        "trace": statistics.median(t[0] for t in traces), "trace_cpu": statistics.median(t[1] for t in traces),
        "passes": statistics.median(p[0] for p in passes), "passes_cpu": statistics.median(p[1] for p in passes),
        "passes_cpu_min": min(p[1] for p in passes),
        "glsl": emitted, "peak": peak, "reachable": reachable,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sizes", default="1000,10000,100000")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    results: dict[int, dict[str, float]] = {}
    print(f"median of {RUNS} runs in one process; wall clock and (cpu) this process's CPU time")
    print(f"{'nodes':>8} {'reachable':>9} {'trace s':>9} {'(cpu)':>7} {'passes s':>9} {'(cpu)':>7} {'glsl s':>8} "
          f"{'peak MiB':>9}")
    for size in (int(s) for s in args.sizes.split(",")):
        r = results[size] = measure(size, args.seed)
        print(f"{size:>8} {r['reachable']:>9} {r['trace']:>9.3f} {r['trace_cpu']:>7.3f} {r['passes']:>9.3f} "
              f"{r['passes_cpu']:>7.3f} {r['glsl']:>8.3f} {r['peak'] / 2**20:>9.1f}")
    if 10000 in results and 100000 in results:
        big, small = results[100000], results[10000]
        print(f"passes time(100k) / time(10k) = {big['passes'] / small['passes']:.1f} wall, "
              f"{big['passes_cpu'] / small['passes_cpu']:.1f} cpu (target <= 11)")
        # Other processes evict this one's caches, which costs a 1 s run more than a 0.1 s one: on a
        # busy machine the fastest runs are the least disturbed (a figure beside the target's, not it).
        print(f"  fastest of {RUNS}: {big['passes_cpu_min'] / small['passes_cpu_min']:.1f} cpu")
    if 100000 in results:
        print(f"100k nodes traced: {results[100000]['trace']:.3f} s wall, {results[100000]['trace_cpu']:.3f} s cpu "
              "(target < 1 s)")
    if 10000 in results:
        print(f"10k nodes through all passes: {results[10000]['passes']:.3f} s (target < 1 s)")


if __name__ == "__main__":
    main()
