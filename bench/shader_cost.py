"""Per-fragment cost of the example shaders: texture reads and loop iterations (from the program),
SPIR-V instruction counts before and after spirv-opt, and render time at 1024x1024.

Targets (issue 5): the SSR march does at most 64 + 6 depth reads plus a constant number of colour
reads; the emitted code is close to optimal. glslang's own SPIR-V keeps every local in memory, so
the fair question is what ``spirv-opt -O`` still removes after the canonical clean-up (inlining and
promoting locals to registers), which is printed as "removed by -O after canonicalisation".
Issue 15's target: under 10% for every example.

The canonical clean-up (:data:`CANONICAL`) promotes to registers what GLSL source cannot write any
other way: function locals, locals read a component at a time (``tmp.w`` is an access chain to
glslang, which ``--eliminate-local-*`` alone cannot promote), and the private globals that hand
per-pixel builtins to functions. Issue 5's shorter list (:data:`CANONICAL_ISSUE5`, no private or
access-chain promotion) is printed too, for comparison. What -O removes beyond that is broken
down: repeated loads of uniforms and samplers (one per use in GLSL source, merged by -O), and the
multiply-adds -O contracts into ``Fma`` (a rounding change the IR does not make on purpose: the
NumPy reference and every target would disagree in the last bit).
Figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples"))

import mirror_lake  # noqa: E402
import ssr_pond  # noqa: E402

import watergraph as wg  # noqa: E402
from watergraph.backends.glsl import emit_glsl  # noqa: E402
from watergraph.program import Expr, FunctionDef, Let, LoopStmt, Program, Stmt, expr_nodes  # noqa: E402

CANONICAL_ISSUE5 = ["--inline-entry-points-exhaustive", "--eliminate-dead-functions",
                    "--eliminate-local-single-block", "--eliminate-local-single-store",
                    "--eliminate-local-multi-store", "--eliminate-dead-code-aggressive"]
CANONICAL = [*CANONICAL_ISSUE5[:2], "--private-to-local", "--convert-local-access-chains", *CANONICAL_ISSUE5[2:]]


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


@dataclass(frozen=True)
class SpirvCounts:
    glslang: int
    canonical: int  # after CANONICAL
    canonical_issue5: int  # after CANONICAL_ISSUE5
    optimised: int  # after spirv-opt -O
    loads_removed: int  # OpLoad instructions -O removed from the canonical form
    fma_created: int  # Fma instructions -O made out of multiplies and adds


def _disassemble(path: Path) -> list[str]:
    text = subprocess.run(["spirv-dis", str(path)], check=True, capture_output=True, text=True).stdout
    return [line for line in text.splitlines() if line.strip() and not line.lstrip().startswith(";")]


def spirv_counts(source: str) -> SpirvCounts:
    with tempfile.TemporaryDirectory() as scratch:
        frag = Path(scratch) / "shader.frag"
        frag.write_text(source)
        spv = Path(scratch) / "shader.spv"
        subprocess.run(["glslangValidator", "-G", "--auto-map-locations", "--auto-map-bindings", "-S", "frag",
                        str(frag), "-o", str(spv)], check=True, capture_output=True)
        outputs = {}
        for name, passes in (("canonical", CANONICAL), ("issue5", CANONICAL_ISSUE5), ("optimised", ["-O"])):
            outputs[name] = Path(scratch) / f"{name}.spv"
            subprocess.run(["spirv-opt", *passes, str(spv), "-o", str(outputs[name])], check=True)
        canonical, optimised = _disassemble(outputs["canonical"]), _disassemble(outputs["optimised"])

        def count(lines: list[str], needle: str) -> int:
            return sum(1 for line in lines if needle in line)

        return SpirvCounts(
            glslang=len(_disassemble(spv)), canonical=len(canonical),
            canonical_issue5=len(_disassemble(outputs["issue5"])), optimised=len(optimised),
            loads_removed=count(canonical, " OpLoad ") - count(optimised, " OpLoad "),
            fma_created=count(optimised, " Fma ") - count(canonical, " Fma "),
        )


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
    parser.add_argument("--no-render", action="store_true", help="print the static figures only")
    args = parser.parse_args()
    for graph in (mirror_lake.mirror_lake, ssr_pond.ssr_pond):
        program = wg.compile_graph(graph)
        (depth, colour, iterations), by_function = costs(program)
        counts = spirv_counts(emit_glsl(program))
        raw, canonical, optimised = counts.glslang, counts.canonical, counts.optimised
        removed = canonical - optimised
        print(f"{graph.name}:")
        print(f"  per fragment at most: {depth} depth reads, {colour} colour reads, {iterations} loop iterations")
        if "screen_reflection" in by_function:
            d, c, n = by_function["screen_reflection"]
            print(f"  of which the SSR march (screen_reflection): {d} depth reads, {c} colour reads, {n} iterations")
        print(f"  SPIR-V instructions: glslang {raw}, canonicalised {canonical} (issue 5's list: "
              f"{counts.canonical_issue5}), spirv-opt -O {optimised}")
        print(f"  removed by -O: {1 - optimised / raw:.1%} of glslang's output; "
              f"{removed / canonical:.1%} after canonicalisation (target < 10%; "
              f"{1 - optimised / counts.canonical_issue5:.1%} after issue 5's list)")
        print(f"    of the {removed} removed: {counts.loads_removed} repeated loads of uniforms and samplers; "
              f"-O also made {counts.fma_created} Fma out of multiply-adds")
        if args.no_render:
            continue
        for backend in ("moderngl", "wgpu"):
            seconds = render_seconds(graph, backend, (args.size, args.size), args.repeats)
            print(f"  render {args.size}x{args.size} on {backend}: {seconds * 1000:.1f} ms (best of {args.repeats}, "
                  "includes upload and read-back)")


if __name__ == "__main__":
    main()
