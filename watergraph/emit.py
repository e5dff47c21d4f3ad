"""Compile graphs and write their targets' files: the service ``watergraph compile``, the demo and the
web demo stand on (the backends' registry says which files; this module compiles and writes them)."""

from __future__ import annotations

import os

from .backends.registry import TARGETS, program_files
from .errors import InputError
from .files import write_text_atomically
from .ir import Graph, Material
from .naming import file_stem
from .passes import compile_graph


def compile_to_files(graph: Graph | Material, target: str, out_dir: str) -> list[str]:
    """Emit ``graph`` for ``target`` (or ``"all"``) into ``out_dir``, with TSL's declarations beside its
    module; every text is made before the first write. Returns the paths written, in order."""
    names = list(TARGETS) if target == "all" else [target]
    for name in names:
        if name not in TARGETS:
            raise InputError("unknown target", expected=", ".join([*TARGETS, "all"]), found=name)
    stem = file_stem(graph.name)
    files = {os.path.join(out_dir, stem + suffix): text
             for suffix, text in program_files(compile_graph(graph), names, stem).items()}
    for path, text in files.items():
        write_text_atomically(path, text)
    return list(files)
