"""The backends by name: which emitter makes which file, and emitting all of them at once."""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

from watergraph.errors import InputError
from watergraph.files import write_text_atomically
from watergraph.ir import Graph, Material
from watergraph.naming import file_stem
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
    """Every requested target's source text (nothing is written); a full-screen graph's only."""
    return {name: TARGETS[name].emit(program) for name in (targets or list(TARGETS))}


def material_files(program: Program, targets: list[str] | None = None) -> dict[str, str]:
    """A material's files by suffix: ``.vert`` + ``.frag`` (GLSL 330), ``.es.vert`` + ``.es.frag``,
    one two-stage ``.wgsl``, one ``.tsl.js`` factory of material nodes."""
    from . import glsl_stages, tsl_stages, wgsl_stages

    makers: dict[str, list[tuple[str, Callable[[Program], str]]]] = {
        "glsl": [(".vert", glsl_stages.emit_glsl_vertex), (".frag", glsl.emit_glsl)],
        "glsl-es": [(".es.vert", glsl_stages.emit_glsl_es_vertex), (".es.frag", glsl.emit_glsl_es)],
        "wgsl": [(".wgsl", wgsl_stages.emit_wgsl_material)],
        "tsl": [(".tsl.js", tsl_stages.emit_tsl_material)],
    }
    return {suffix: make(program) for name in (targets or list(makers)) for suffix, make in makers[name]}


def output_path(out_dir: str, graph_name: str, target: str) -> str:
    return os.path.join(out_dir, file_stem(graph_name) + TARGETS[target].suffix)


def compile_to_files(graph: Graph | Material, target: str, out_dir: str) -> list[str]:
    """Emit ``graph`` for ``target`` (or ``"all"``) into ``out_dir``; all text is made before any write."""
    names = list(TARGETS) if target == "all" else [target]
    for name in names:
        if name not in TARGETS:
            raise InputError("unknown target", expected=", ".join([*TARGETS, "all"]), found=name)
    program = compile_graph(graph)
    if program.vertex is not None:
        files = {os.path.join(out_dir, file_stem(graph.name) + suffix): text
                 for suffix, text in material_files(program, names).items()}
    else:
        files = {output_path(out_dir, graph.name, name): text for name, text in emit_all(program, names).items()}
    if "tsl" in names:  # the module's TypeScript declarations beside it (its JSDoc imports them too)
        from .tsl_types import emit_tsl_types

        files[types_path(out_dir, graph.name)] = emit_tsl_types(program)
    for path, text in files.items():
        write_text_atomically(path, text)
    return list(files)


def types_path(out_dir: str, graph_name: str) -> str:
    """``<stem>.tsl.d.ts``: where TypeScript looks for the declarations of ``<stem>.tsl.js``."""
    return os.path.join(out_dir, file_stem(graph_name) + ".tsl.d.ts")
