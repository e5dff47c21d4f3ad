"""``watergraph transpile``: a GLSL file's functions as one graph that calls each, so each is
emitted (and validated) for another target.

Every function is lowered on its own first, so one unsupported construct does not hide the
others: all the file's errors are reported together, or, with ``skip_unsupported``, the
functions that lower are emitted and the others are listed. The emitted header names the GLSL
file, not the CLI, as the source.
"""

from __future__ import annotations

import dataclasses
import os
from typing import Any

from .. import dsl as wg
from ..errors import GlslImportError, InputError, SourceLocation
from ..ir import Graph, display_path
from ..types import FLOAT
from .module import GlslModule
from .values import FunctionAst


@dataclasses.dataclass
class Transpiled:
    graph: Graph
    skipped: list[GlslImportError]  # the unsupported functions left out (only with skip_unsupported)


def function_errors(module: GlslModule) -> dict[str, GlslImportError]:
    """Each function that cannot be lowered, by name, with its first error."""
    errors = dict(module.broken)
    for name, overloads in module.functions.items():
        for function in overloads:
            try:
                _lower_alone(module, function)
            except GlslImportError as error:
                errors.setdefault(name, error)
    return errors


def _lower_alone(module: GlslModule, function: FunctionAst) -> None:
    from .lowering import Lowering

    def body() -> wg.Value:
        lowering = Lowering(module, None)
        args = [wg.texture(f"check_{name}") if t.kind == "sampler" else lowering.zero(t)
                for _, name, t in function.params]
        if function.simple:
            module.shader_function(function).traced()
        else:
            Lowering(module, function).run(args)
        return wg.constant(0.0)

    wg.trace_graph(body, name=f"check_{function.emitted_name}")


def transpile_graph(path: str, skip_unsupported: bool = False) -> Transpiled:
    from ..arguments import read_text_input

    source = read_text_input(path, "GLSL file")
    shown = display_path(path)
    module = GlslModule(source, shown, include_paths=[os.path.dirname(os.path.abspath(path))])
    errors = function_errors(module)
    if errors and not skip_unsupported:
        first, *rest = sorted(errors.values(), key=lambda e: (e.location.line if e.location else 0))
        if not rest:
            raise first
        raise GlslImportError(f"{len(errors)} functions of {shown} cannot be imported", location=first.location,
                              expected="the supported GLSL subset (--skip-unsupported emits the others)",
                              found="\n    " + "\n    ".join(str(e).replace("\n", "\n      ") for e in
                                                          [first, *rest]))
    names = [n for n in module.names() if n not in errors]
    if not names:
        raise InputError(f"{shown} has no function callable from a graph", expected="a function with 'in' "
                         "parameters returning a value", found=", ".join(sorted(errors)) + " unsupported"
                         if errors else "none")

    def body() -> wg.Value:
        total = wg.constant(0.0)
        for name in names:
            for function in module.functions[name]:
                if not function.simple:
                    continue
                result = module.shader_function(function)(*[_zero(t.value) for _, _, t in function.params])
                total = total + _as_float(result)
        return wg.vec3(total)

    graph = wg.trace_graph(body, name=os.path.splitext(os.path.basename(path))[0])
    graph = dataclasses.replace(graph, loc=SourceLocation(shown, 1))
    return Transpiled(graph, sorted(errors.values(), key=lambda e: e.location.line if e.location else 0))


def _zero(type_: Any) -> wg.Value:
    if type_.kind == "matrix":
        return wg.constant(tuple([0.0] * type_.components), type_)
    return wg.constant(0 if type_.scalar == "int" else (False if type_.scalar == "bool" else 0.0), type_)


def _as_float(result: wg.Value) -> wg.Value:
    kind = result.type
    if kind.kind == "vector":
        result = result.x
    elif kind.kind == "matrix":
        result = (result * wg.TypeConstructor(wg.t.float_vector(kind.size))(*([1.0] * kind.size))).x
    return result if result.type == FLOAT else wg.to_float(result)
