"""The compiler's middle: typecheck -> inline -> cse -> fold -> cse -> dce -> schedule -> name.

(For a graph that calls no function, the first cse runs before the checks, in the walk that finds
the nodes: see :func:`optimize`.)

Each pass is one module and returns what it changed; :func:`compile_graph` runs them in order and
records the counts in ``Program.pass_report``.
"""

from __future__ import annotations

import gc
from collections.abc import Callable

from ..ir import WALKS, Graph, Material
from ..program import Program
from .cse import cse, cse_while_walking
from .dce import dce
from .fold import check_constants, fold
from .inline import inline
from .name import name_program
from .rewrite import PassResult
from .schedule import schedule
from .stages import check_fragment_graph
from .typecheck import typecheck

__all__ = ["compile_graph", "cse", "dce", "fold", "inline", "name_program", "optimize", "schedule", "typecheck"]


OPTIONAL_PASSES = frozenset({"cse", "fold", "inline"})
"""Passes that only make code smaller: switching them off must not change any value (the fuzzer's
metamorphic check renders both ways)."""


def optimize(graph: Graph, disable: frozenset[str] = frozenset(),
             check: Callable[[Graph], PassResult] | None = None) -> tuple[Graph, dict[str, int]]:
    """Run the graph-to-graph passes (less those in ``disable``); returns the new graph and each pass's
    edit count. ``check`` (the full-screen stage check) runs before typecheck.

    CSE comes first when it can merge in the walk that finds the graph's nodes (a graph that calls
    no function, see ``cse_while_walking``): the checks and passes after it then read the merged
    graph, laid out in their order, instead of the traced one. It only merges, so the checks see
    what they saw before, less the twins: a twin fails a check where its survivor does.
    """
    unknown = disable - OPTIONAL_PASSES
    if unknown:
        raise ValueError(f"only {sorted(OPTIONAL_PASSES)} can be disabled, not {sorted(unknown)}")
    report: dict[str, int] = {}
    merged_first = None if "cse" in disable else cse_while_walking(graph)
    if merged_first is not None:
        graph = merged_first.graph
    edited = 0  # edits since the first merge, which may have made new twins
    if check is not None:
        result = check(graph)
        graph = result.graph
        edited += result.changes
    graph = typecheck(graph).graph
    report["typecheck"] = 0
    # inline first: the CSE after it merges what inlined bodies share with each other and the caller.
    if "inline" not in disable:
        result = inline(graph)
        graph = result.graph
        report["inline"] = result.changes
        edited += result.changes
    # cse before fold lets fold see merged constants; fold may expose new duplicates, so cse again.
    for name, run in (("cse", cse), ("fold", fold), ("cse_after_fold", cse), ("dce", dce)):
        if name.split("_")[0] in disable:
            continue
        if name == "cse" and merged_first is not None:
            report[name] = merged_first.changes
            if not edited:
                continue  # merged in the walk, and nothing has been edited since
        if name == "cse_after_fold" and report.get("fold", 0) == 0:
            report[name] = 0  # fold replaced nothing, so the graph is cse's own output: nothing to merge
            continue
        result = run(graph)
        graph = result.graph
        report[name] = report.get(name, 0) + result.changes
    if "fold" in disable:
        check_constants(graph)  # what fold would refuse is refused all the same
    return graph, report


def compile_graph(graph: Graph | Material, disable: frozenset[str] = frozenset()) -> Program:
    """A graph (or a material, with its vertex stage) all the way to a named, scheduled Program.

    The passes allocate many small objects and create no reference cycles, so the cyclic garbage
    collector is paused while they run: on 100k-node graphs its repeated full scans made the cost
    grow faster than linearly.
    """
    with WALKS:  # one compile at a time: the passes' marks and notes live on shared nodes
        return _compile(graph, disable)


def _compile(graph: Graph | Material, disable: frozenset[str]) -> Program:
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        if isinstance(graph, Material):
            from .material import compile_material_stages

            # no inlining yet: the stage roots travel as one call's arguments (see .material)
            return compile_material_stages(graph, lambda g: optimize(g, disable | {"inline"}))
        optimized, report = optimize(graph, disable, check_fragment_graph)
        program = schedule(optimized)
        # the optimised graph is done with: freed now, its memory holds the names (on 100k nodes,
        # 400-600 fewer fresh pages faulted in per compile, of ~9,700)
        del optimized
        report["named"] = name_program(program)
    finally:
        if was_enabled:
            gc.enable()
    program.pass_report = report
    return program
