"""Per-fragment cost of the shaders: texture reads and loop iterations (from the program), the emitted
size on every target, SPIR-V instruction counts before and after spirv-opt, and render time at 1024x1024.

Which graphs: every graph and material each file in ``examples/`` defines (found by
:func:`watergraph.loader.load_graphs`, as ``watergraph compile`` finds them), every module-level graph
of ``tests/op_graphs.py`` (the op families), and every module-level graph of the node library's tests
(``tests/test_NODE.py`` and ``tests/test_NODE_*.py`` for each ``nodes/NODE.py``, and any test module
that defines a ``*family*`` graph), so that a node gets its figures here as soon as its test lands.
The table (texture reads and loop iterations per stage, emitted bytes / lines per target) covers all
of them; the SPIR-V and render figures below it cover the full-screen examples.

Targets (issue 5): the SSR march does at most 64 + 6 depth reads plus a constant number of colour
reads; the emitted code is close to optimal. glslang's own SPIR-V keeps every local in memory, so
the fair question is what ``spirv-opt -O`` still removes after the canonical clean-up (inlining and
promoting locals to registers), which is printed as "removed by -O after canonicalisation".
Issue 15's target: under 10% for every example, of the emitted code's own redundancy (below).

The canonical clean-up (:data:`CANONICAL`) promotes to registers what GLSL source cannot write any
other way: function locals, locals read a component at a time (``tmp.w`` is an access chain to
glslang, which ``--eliminate-local-*`` alone cannot promote), and the private globals that hand
per-pixel builtins to functions. Issue 5's shorter list (:data:`CANONICAL_ISSUE5`, no private or
access-chain promotion) is printed too, for comparison. What -O removes beyond that is broken
down, and what is glslang's encoding rather than the emitted code's redundancy is counted apart
(:data:`ENCODING`): repeated loads of uniforms, samplers and inputs (one per use in GLSL source,
merged by -O), constant vectors glslang builds at run time, and the multiply-adds -O contracts into
``Fma`` (a rounding change the IR does not make on purpose: the NumPy reference and every target
would disagree in the last bit). Issue 15's target applies to what is left, the redundancy.
Figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import importlib
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import watergraph as wg
from watergraph.backends.glsl import emit_glsl
from watergraph.backends.registry import TARGETS, emit_all, material_files
from watergraph.ir import Graph, Material
from watergraph.loader import load_graphs
from watergraph.program import Expr, FunctionDef, Let, LoopStmt, Program, Stmt, expr_nodes

ROOT = Path(__file__).resolve().parent.parent
FAMILY_GRAPH = re.compile(r"^def \w*family\w*\(", re.MULTILINE)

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


def function_costs(program: Program) -> dict[int, Cost]:
    """Each function's cost, keyed by the id of its FunctionDef."""
    functions: dict[int, Cost] = {}
    for function in program.functions:  # callees come first
        functions[id(function)] = function_cost(function, functions)
    return functions


def costs(program: Program) -> tuple[Cost, dict[str, Cost]]:
    """The whole fragment's cost, and each function's."""
    functions = function_costs(program)
    by_name = {function.name: functions[id(function)] for function in program.functions}
    return add(block_cost(program.fragment.body, functions), expr_cost(program.fragment.result, functions)), by_name


def stage_costs(program: Program) -> dict[str, Cost]:
    """The cost of each stage: ``fragment``, and ``vertex`` for a material (per vertex)."""
    result = {"fragment": costs(program)[0]}
    if program.vertex is not None:
        functions = function_costs(program)
        vertex = block_cost(program.vertex.body, functions)
        for expr in program.vertex.roots():
            vertex = add(vertex, expr_cost(expr, functions))
        result = {"vertex": vertex, **result}
    return result


def emitted_sizes(program: Program) -> dict[str, tuple[int, int]]:
    """Target -> (bytes, lines) of what it emits (a material's target: its stages' files together)."""
    if program.vertex is None:
        texts = {target: [text] for target, text in emit_all(program).items()}
    else:
        texts = {target: list(material_files(program, [target]).values()) for target in TARGETS}
    return {target: (sum(len(t.encode()) for t in parts), sum(t.count("\n") for t in parts))
            for target, parts in texts.items()}


def _module_graphs(module: object) -> list[Graph | Material]:
    return [value for value in vars(module).values() if isinstance(value, Graph | Material)]


def graph_test_modules() -> list[str]:
    """The test modules whose graphs are measured: tests/op_graphs.py, the node library's tests, and
    any test module that defines a ``*family*`` graph (module names, sorted, op_graphs first)."""
    nodes = sorted(p.stem for p in (ROOT / "nodes").glob("*.py") if p.stem != "__init__")
    found = set()
    for path in (ROOT / "tests").glob("test_*.py"):
        of_a_node = any(path.stem == f"test_{node}" or path.stem.startswith(f"test_{node}_") for node in nodes)
        if of_a_node or FAMILY_GRAPH.search(path.read_text()):
            found.add(f"tests.{path.stem}")
    return ["tests.op_graphs", *sorted(found)]


def measured_graphs() -> dict[str, tuple[str, Graph | Material]]:
    """Graph name -> (where it was found, the graph), examples first; a name already taken is skipped."""
    graphs: dict[str, tuple[str, Graph | Material]] = {}
    for path in sorted((ROOT / "examples").glob("*.py")):
        for name, graph in load_graphs(str(path)).items():
            graphs.setdefault(name, (f"examples/{path.name}", graph))
    sys.path.insert(0, str(ROOT))
    for module_name in graph_test_modules():
        try:
            module = importlib.import_module(module_name)
        except Exception as error:  # a test module that needs what this machine lacks: say so, go on
            print(f"(skipped {module_name}: {type(error).__name__}: {error})")
            continue
        for graph in _module_graphs(module):
            graphs.setdefault(graph.name, (module_name.replace(".", "/") + ".py", graph))
    return graphs


def print_table(graphs: dict[str, tuple[str, Graph | Material]]) -> dict[str, Program]:
    """One row per graph and stage: texture reads and loop iterations (at most, per fragment or per
    vertex), then the emitted bytes / lines per target; returns the compiled programs."""
    programs = {}
    header = f"{'graph':<28} {'from':<30} {'stage':<8} {'depth':>5} {'colour':>6} {'loops':>6}"
    print(header + "".join(f" {target:>13}" for target in TARGETS) + "   (emitted bytes/lines)")
    for name, (source, graph) in graphs.items():
        try:
            program = programs[name] = wg.compile_graph(graph)
            sizes = emitted_sizes(program)
        except wg.WatergraphError as error:
            print(f"{name:<28} {source:<30} does not compile: {error.summary}")
            continue
        for k, (stage, (depth, colour, iterations)) in enumerate(stage_costs(program).items()):
            row = f"{name if k == 0 else '':<28} {source if k == 0 else '':<30} {stage:<8} {depth:>5} {colour:>6} " \
                  f"{iterations:>6}"
            if k == 0:
                row += "".join(f" {f'{sizes[t][0]}/{sizes[t][1]}':>13}" for t in TARGETS)
            print(row)
    return programs


@dataclass(frozen=True)
class SpirvCounts:
    glslang: int
    canonical: int  # after CANONICAL
    canonical_issue5: int  # after CANONICAL_ISSUE5
    optimised: int  # after spirv-opt -O
    loads_removed: int  # loads of read-only memory (uniforms, samplers, inputs) -O merged
    splats_folded: int  # OpCompositeConstruct of constants only (glslang's scalar-in-vector-arithmetic) -O folded
    fma_created: int  # Fma instructions -O made out of multiplies and adds

    @property
    def encoding(self) -> int:
        """What -O removes that the GLSL source cannot write any other way (see :data:`ENCODING`)."""
        return self.loads_removed + self.splats_folded + self.fma_created

    @property
    def redundant(self) -> int:
        """What -O removes beyond that: the emitted code's own redundancy."""
        return self.canonical - self.optimised - self.encoding


ENCODING = """\
what the GLSL source cannot write any other way, counted apart from the redundancy figure: a load of
a uniform, sampler or input per use (glslang loads a name at each use; GLSL cannot hold a sampler in a
local), a vector constant built at run time for a scalar literal in vector arithmetic (glslang writes
`v - 1` as OpCompositeConstruct of constants, which -O folds), and each Fma -O contracts from a
multiply and an add (one instruction for two, the same arithmetic: counted as the two it replaced)"""

READ_ONLY = frozenset({"UniformConstant", "Uniform", "PushConstant", "Input"})


def _disassemble(path: Path) -> list[str]:
    text = subprocess.run(["spirv-dis", str(path)], check=True, capture_output=True, text=True).stdout
    return [line for line in text.splitlines() if line.strip() and not line.lstrip().startswith(";")]


def _encoding_counts(lines: list[str]) -> tuple[int, int, int]:
    """(loads of read-only memory, composite constructs of constants only, Fma) in a disassembly."""
    storage: dict[str, str] = {}  # pointer id -> storage class (variables, and access chains into them)
    constants: set[str] = set()
    loads = splats = fmas = 0
    for line in lines:
        words = line.split()
        if len(words) < 3 or words[1] != "=":
            continue
        result, op, operands = words[0], words[2], words[3:]
        if op == "OpVariable":
            storage[result] = operands[1]
        elif op in ("OpAccessChain", "OpInBoundsAccessChain") and operands[1] in storage:
            storage[result] = storage[operands[1]]
        elif op.startswith(("OpConstant", "OpSpecConstant")):
            constants.add(result)
        elif op == "OpLoad":
            loads += storage.get(operands[1]) in READ_ONLY
        elif op == "OpCompositeConstruct":
            splats += all(operand in constants for operand in operands[1:])
        elif op == "OpExtInst" and "Fma" in operands:
            fmas += 1
    return loads, splats, fmas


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
        before, after = _encoding_counts(canonical), _encoding_counts(optimised)
        return SpirvCounts(
            glslang=len(_disassemble(spv)), canonical=len(canonical),
            canonical_issue5=len(_disassemble(outputs["issue5"])), optimised=len(optimised),
            loads_removed=before[0] - after[0], splats_folded=before[1] - after[1], fma_created=after[2] - before[2],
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
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-render", action="store_true", help="print the static figures only")
    parser.add_argument("--table-only", action="store_true", help="print the table only (no SPIR-V, no render)")
    args = parser.parse_args()
    graphs = measured_graphs()
    programs = print_table(graphs)
    if args.table_only:
        return
    for name, (source, graph) in graphs.items():
        program = programs.get(name)
        if not source.startswith("examples/") or program is None or program.vertex is not None:
            continue
        (depth, colour, iterations), by_function = costs(program)
        counts = spirv_counts(emit_glsl(program))
        raw, canonical, optimised = counts.glslang, counts.canonical, counts.optimised
        removed = canonical - optimised
        print(f"{graph.name} ({source}):")
        print(f"  per fragment at most: {depth} depth reads, {colour} colour reads, {iterations} loop iterations")
        if "screen_reflection" in by_function:
            d, c, n = by_function["screen_reflection"]
            print(f"  of which the SSR march (screen_reflection): {d} depth reads, {c} colour reads, {n} iterations")
        print(f"  SPIR-V instructions: glslang {raw}, canonicalised {canonical} (issue 5's list: "
              f"{counts.canonical_issue5}), spirv-opt -O {optimised}")
        print(f"  removed by -O: {1 - optimised / raw:.1%} of glslang's output; {removed / canonical:.1%} after "
              f"canonicalisation ({1 - optimised / counts.canonical_issue5:.1%} after issue 5's list)")
        print(f"    of the {removed} removed, encoding: {counts.loads_removed} repeated loads of uniforms, samplers "
              f"and inputs, {counts.splats_folded} constant vectors built at run time, {counts.fma_created} Fma "
              "contracted from a multiply and an add")
        print(f"    the emitted code's own redundancy: {counts.redundant} instructions, "
              f"{counts.redundant / canonical:.1%} after canonicalisation (target < 10%; below 0 where -O's "
              "rewrites add more than they remove)")
        if args.no_render:
            continue
        for backend in ("moderngl", "wgpu"):
            seconds = render_seconds(graph, backend, (args.size, args.size), args.repeats)
            print(f"  render {args.size}x{args.size} on {backend}: {seconds * 1000:.1f} ms (best of {args.repeats}, "
                  "includes upload and read-back)")


if __name__ == "__main__":
    main()
