"""The targets by name, and the files each makes for each kind of program: the one table the CLI,
packaging, frames, validation and the harness look targets up in.

A target lists, per kind of program (``"graph"``: a full-screen graph, one fragment stage;
``"material"``: a vertex and a fragment stage), the files it writes as ``(suffix, maker)`` pairs in
the order they are written, and the declarations it writes beside them for both kinds (TSL's
``.tsl.d.ts``). A maker takes the compiled Program and the file stem (TSL's module names its
``.d.ts`` by it). Nothing here compiles a graph: callers hand in Programs (:mod:`watergraph.emit`
compiles and writes).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field

from watergraph.naming import file_stem
from watergraph.program import Program

from . import glsl, glsl_stages, tsl, tsl_stages, tsl_types, wgsl, wgsl_stages

Maker = Callable[[Program, str], str]
"""``maker(program, stem)``: one file's text."""


@dataclass(frozen=True)
class Target:
    name: str
    emitter: type
    conventions: dict[str, str]
    files: dict[str, tuple[tuple[str, Maker], ...]]  # program kind -> (suffix, maker), in writing order
    declarations: tuple[tuple[str, Maker], ...] = field(default=())  # beside the files, for every kind

    @property
    def suffix(self) -> str:
        """The suffix of a full-screen graph's one file (a frame pass's shader)."""
        (suffix, _), = self.files["graph"]
        return suffix

    def emit(self, program: Program, stem: str | None = None) -> str:
        """A full-screen graph's one file."""
        (_, make), = self.files["graph"]
        return make(program, stem or file_stem(program.name))


def _program_only(emit: Callable[[Program], str]) -> Maker:
    return lambda program, stem: emit(program)


TARGETS: dict[str, Target] = {
    "glsl": Target("glsl", glsl.GlslEmitter, glsl.CONVENTIONS, {
        "graph": ((".frag", _program_only(glsl.emit_glsl)),),
        "material": ((".vert", _program_only(glsl_stages.emit_glsl_vertex)), (".frag", _program_only(glsl.emit_glsl))),
    }),
    "glsl-es": Target("glsl-es", glsl.GlslEsEmitter, glsl.CONVENTIONS, {
        "graph": ((".es.frag", _program_only(glsl.emit_glsl_es)),),
        "material": ((".es.vert", _program_only(glsl_stages.emit_glsl_es_vertex)),
                     (".es.frag", _program_only(glsl.emit_glsl_es))),
    }),
    "wgsl": Target("wgsl", wgsl.WgslEmitter, wgsl.CONVENTIONS, {
        "graph": ((".wgsl", _program_only(wgsl.emit_wgsl)),),
        "material": ((".wgsl", _program_only(wgsl_stages.emit_wgsl_material)),),
    }),
    "tsl": Target("tsl", tsl.TslEmitter, tsl.CONVENTIONS, {
        "graph": ((".tsl.js", tsl.emit_tsl),),
        "material": ((".tsl.js", tsl_stages.emit_tsl_material),),
    }, declarations=((".tsl.d.ts", _program_only(tsl_types.emit_tsl_types)),)),
}


def program_kind(program: Program) -> str:
    return "material" if program.vertex is not None else "graph"


def program_files(program: Program, targets: list[str] | None = None, stem: str | None = None,
                  declarations: bool = True) -> dict[str, str]:
    """Every file the ``targets`` (default: all) make for ``program``, by suffix, in writing order;
    each target's declarations follow its files unless ``declarations`` is False. Nothing is written."""
    stem = stem or file_stem(program.name)
    kind = program_kind(program)
    files: dict[str, str] = {}
    for name in targets or list(TARGETS):
        target = TARGETS[name]
        for suffix, make in (*target.files[kind], *(target.declarations if declarations else ())):
            files[suffix] = make(program, stem)
    return files


def emit_all(program: Program, targets: list[str] | None = None) -> dict[str, str]:
    """Every requested target's source text by target name (nothing is written); a full-screen graph's only."""
    return {name: TARGETS[name].emit(program) for name in (targets or list(TARGETS))}


def material_files(program: Program, targets: list[str] | None = None) -> dict[str, str]:
    """A material's files by suffix: ``.vert`` + ``.frag`` (GLSL 330), ``.es.vert`` + ``.es.frag``,
    one two-stage ``.wgsl``, one ``.tsl.js`` factory of material nodes (no declarations)."""
    return program_files(program, targets, declarations=False)


def output_path(out_dir: str, graph_name: str, target: str) -> str:
    return os.path.join(out_dir, file_stem(graph_name) + TARGETS[target].suffix)


def types_path(out_dir: str, graph_name: str) -> str:
    """``<stem>.tsl.d.ts``: where TypeScript looks for the declarations of ``<stem>.tsl.js``."""
    return os.path.join(out_dir, file_stem(graph_name) + ".tsl.d.ts")
