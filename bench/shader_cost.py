"""Per-fragment cost of the example shaders: texture reads and loop iterations (from the program),
SPIR-V instruction counts before and after spirv-opt, and render time at 1024x1024.

Targets (issue 5): the SSR march does at most 64 + 6 depth reads plus a constant number of colour
reads; the emitted code is close to optimal. glslang's own SPIR-V keeps every local in memory, so
the fair question is what ``spirv-opt -O`` still removes after the canonical clean-up (inlining and
promoting locals to registers), which is printed as "removed by -O after canonicalisation".
Figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import mirror_lake  # noqa: E402
import ssr_pond  # noqa: E402

import watergraph as wg  # noqa: E402
from watergraph.backends.glsl import emit_glsl  # noqa: E402
from watergraph.program import Expr, FunctionDef, Let, LoopStmt, Program, Stmt, expr_nodes  # noqa: E402

CANONICAL = ["--inline-entry-points-exhaustive", "--eliminate-dead-functions", "--eliminate-local-single-block",
             "--eliminate-local-single-store", "--eliminate-local-multi-store", "--eliminate-dead-code-aggressive"]


Cost = tuple[int, int, int]  # depth reads, colour reads, loop iterations (at most, per fragment)


def expr_cost(expr: Expr, functions: dict[int, Cost]) -> Cost:
    depth = colour = iterations = 0
    for node in expr_nodes(expr):
        if node.op in ("sample", "sample_level", "load"):
            if node.args[0].type.name == "depth2d":
                depth += 1
            else:
                colour += 1
        elif node.op == "call":
            d, c, n = functions[id(node.attrs[0])]
            depth, colour, iterations = depth + d, colour + c, iterations + n
    return depth, colour, iterations


def add(a: Cost, b: Cost, times: int = 1) -> Cost:
    return a[0] + times * b[0], a[1] + times * b[1], a[2] + times * b[2]


def block_cost(stmts: list[Stmt], functions: dict[int, Cost]) -> Cost:
    """The most one execution of ``stmts`` can cost: loops count fully, early exit ignored."""
    total: Cost = (0, 0, 0)
    for stmt in stmts:
        if isinstance(stmt, Let):
            total = add(total, expr_cost(stmt.value, functions))
        elif isinstance(stmt, LoopStmt):
            for init in stmt.inits:
                total = add(total, expr_cost(init, functions))
            iteration = block_cost(stmt.body, functions)
            for expr in [*stmt.updates, *([stmt.stop] if stmt.stop else [])]:
                iteration = add(iteration, expr_cost(expr, functions))
            total = add(total, add(iteration, (0, 0, 1)), stmt.count)
    return total


def function_cost(function: FunctionDef, functions: dict[int, Cost]) -> Cost:
    return add(block_cost(function.body, functions), expr_cost(function.result, functions))


def costs(program: Program) -> tuple[Cost, dict[str, Cost]]:
    """The whole fragment's cost, and each function's."""
    functions: dict[int, Cost] = {}
    by_name: dict[str, Cost] = {}
    for function in program.functions:  # callees come first
        functions[id(function)] = by_name[function.name] = function_cost(function, functions)
    return add(block_cost(program.body, functions), expr_cost(program.result, functions)), by_name


def spirv_counts(source: str) -> tuple[int, int, int]:
    with tempfile.TemporaryDirectory() as scratch:
        frag = Path(scratch) / "shader.frag"
        frag.write_text(source)
        spv = Path(scratch) / "shader.spv"
        subprocess.run(["glslangValidator", "-G", "--auto-map-locations", "--auto-map-bindings", "-S", "frag",
                        str(frag), "-o", str(spv)], check=True, capture_output=True)

        def count(path: Path) -> int:
            text = subprocess.run(["spirv-dis", str(path)], check=True, capture_output=True, text=True).stdout
            return sum(1 for line in text.splitlines() if line.strip() and not line.lstrip().startswith(";"))

        canonical = Path(scratch) / "canonical.spv"
        optimised = Path(scratch) / "optimised.spv"
        subprocess.run(["spirv-opt", *CANONICAL, str(spv), "-o", str(canonical)], check=True)
        subprocess.run(["spirv-opt", "-O", str(spv), "-o", str(optimised)], check=True)
        return count(spv), count(canonical), count(optimised)


def render_seconds(graph: wg.Graph, backend: str, size: tuple[int, int], repeats: int) -> float:
    from watergraph.harness.render import render

    render(graph, backend, size=size)  # warm-up: compile, upload
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        render(graph, backend, size=size)
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    for graph in (mirror_lake.mirror_lake, ssr_pond.ssr_pond):
        program = wg.compile_graph(graph)
        (depth, colour, iterations), by_function = costs(program)
        raw, canonical, optimised = spirv_counts(emit_glsl(program))
        print(f"{graph.name}:")
        print(f"  per fragment at most: {depth} depth reads, {colour} colour reads, {iterations} loop iterations")
        if "screen_reflection" in by_function:
            d, c, n = by_function["screen_reflection"]
            print(f"  of which the SSR march (screen_reflection): {d} depth reads, {c} colour reads, {n} iterations")
        print(f"  SPIR-V instructions: glslang {raw}, canonicalised {canonical}, spirv-opt -O {optimised}")
        print(f"  removed by -O: {1 - optimised / raw:.1%} of glslang's output; "
              f"{1 - optimised / canonical:.1%} after canonicalisation")
        for backend in ("moderngl", "wgpu"):
            seconds = render_seconds(graph, backend, (args.size, args.size), args.repeats)
            print(f"  render {args.size}x{args.size} on {backend}: {seconds * 1000:.1f} ms (best of {args.repeats}, "
                  "includes upload and read-back)")


if __name__ == "__main__":
    main()
