"""The backends by name: which emitter makes which file, and emitting all of them at once."""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from dataclasses import dataclass

from watergraph.errors import InputError
from watergraph.files import write_text_atomically
from watergraph.ir import Graph
from watergraph.passes import compile_graph
from watergraph.program import Program

from . import glsl, tsl, wgsl


@dataclass(frozen=True)
class Target:
    name: str
    suffix: str
    emit: Callable[[Program], str]
    emitter: type
    conventions: dict[str, str]


TARGETS: dict[str, Target] = {
    "glsl": Target("glsl", ".frag", glsl.emit_glsl, glsl.GlslEmitter, glsl.CONVENTIONS),
    "glsl-es": Target("glsl-es", ".es.frag", glsl.emit_glsl_es, glsl.GlslEsEmitter, glsl.CONVENTIONS),
    "wgsl": Target("wgsl", ".wgsl", wgsl.emit_wgsl, wgsl.WgslEmitter, wgsl.CONVENTIONS),
    "tsl": Target("tsl", ".tsl.js", tsl.emit_tsl, tsl.TslEmitter, tsl.CONVENTIONS),
}


def emit_all(program: Program, targets: list[str] | None = None) -> dict[str, str]:
    """Every requested target's source text (nothing is written)."""
    return {name: TARGETS[name].emit(program) for name in (targets or list(TARGETS))}


def file_stem(graph_name: str) -> str:
    """A graph name as a file name: letters, digits, '_' and '-' only (no path tricks)."""
    stem = re.sub(r"[^A-Za-z0-9_-]+", "_", graph_name).strip("_-")
    return stem or "graph"


def output_path(out_dir: str, graph_name: str, target: str) -> str:
    return os.path.join(out_dir, file_stem(graph_name) + TARGETS[target].suffix)


def compile_to_files(graph: Graph, target: str, out_dir: str) -> list[str]:
    """Emit ``graph`` for ``target`` (or ``"all"``) into ``out_dir``; all text is made before any write."""
    names = list(TARGETS) if target == "all" else [target]
    for name in names:
        if name not in TARGETS:
            raise InputError("unknown target", expected=", ".join([*TARGETS, "all"]), found=name)
    program = compile_graph(graph)
    files = {output_path(out_dir, graph.name, name): text for name, text in emit_all(program, names).items()}
    if "tsl" in names:  # the module's TypeScript declarations beside it
        from .tsl_types import emit_tsl_types

        files[types_path(out_dir, graph.name)] = emit_tsl_types(program)
    for path, text in files.items():
        write_text_atomically(path, text)
    return list(files)


def types_path(out_dir: str, graph_name: str) -> str:
    """``<stem>.tsl.d.ts``: where TypeScript looks for the declarations of ``<stem>.tsl.js``."""
    return os.path.join(out_dir, file_stem(graph_name) + ".tsl.d.ts")
