"""CPU evaluation of ``@wg.function`` s: what the ``js`` target and :func:`watergraph.sample` accept.

A function is *CPU-evaluable* when its body (and everything it calls) is math on its parameters:
no texture, no uniform, no builtin (those belong to a renderer; pass the value as a parameter, as
``wave_height(xz, time, amplitude_scale)`` does). :func:`cpu_program` compiles one function through
the ordinary passes and refuses anything else with an error that names the node and its line.

:func:`sample_function` (``watergraph.sample``) runs the compiled function with the NumPy reference
evaluator on many points at once, in float32, exactly as the evaluator shades pixels.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np

from watergraph.errors import InputError, TargetError
from watergraph.ir import Function, Graph, Node, user_location
from watergraph.passes import compile_graph
from watergraph.program import FunctionDef, Program, expr_nodes, walk_exprs

from .numpy_reference import _Frame

CPU_KEEPS_FUNCTIONS = frozenset({"inline"})
"""The passes a CPU program skips: an exported function must stay a function, not be inlined."""
NOT_ON_CPU = {
    "sample": "a texture", "sample_level": "a texture", "load": "a texture",
    "texture_size": "a texture's size", "texture": "a texture", "uniform": "a uniform", "builtin": "a builtin",
    "view_from_depth": "a depth unprojection (its depth convention belongs to a GPU target)",
}


@runtime_checkable
class TracedFunction(Protocol):
    """What a CPU target needs of a ``@wg.function`` (:class:`watergraph.dsl.ShaderFunction`): its name
    and its traced body. A protocol, so that backends stay below the DSL that makes the functions."""

    name: str

    def traced(self) -> Function: ...


def cpu_program(function: Any, target: str) -> tuple[Program, FunctionDef]:
    """Compile one ``@wg.function`` for a CPU target; returns the Program and the function's definition."""
    if not isinstance(function, TracedFunction):
        raise TargetError(f"only a @wg.function can be compiled for {target}", location=user_location(),
                          expected="a function decorated with @wg.function", found=type(function).__name__)
    traced = function.traced()
    args = tuple(Node("uniform", (), (f"cpu_argument_{i}", (0,) * p.type.components, "", None), p.type, None, None)
                 for i, p in enumerate(traced.params))
    call = Node("call", args, (traced,), traced.return_type, None, traced.loc)
    program = compile_graph(Graph(function.name, call, traced.doc, traced.loc), CPU_KEEPS_FUNCTIONS)
    definition = program.fragment.result.attrs[0] if program.fragment.result.op == "call" else None
    if definition is None:  # the call was folded away: the result does not depend on anything
        raise TargetError(f"function '{function.name}' folded to a constant", location=traced.loc,
                          expected="a function of its parameters", found="a constant")
    refuse_non_cpu(program, target)
    return program, definition


def refuse_non_cpu(program: Program, target: str) -> None:
    """Raise a TargetError naming the first texture, uniform or builtin any function reads."""
    for candidate in program.functions:
        for root in [*walk_exprs(candidate.body), candidate.result]:
            for node in expr_nodes(root):
                if node.op in NOT_ON_CPU:
                    name = node.attrs[0] if node.op in ("uniform", "builtin", "texture") else (
                        node.args[0].attrs[0] if node.args and node.args[0].op == "texture" else None)
                    raise TargetError(
                        f"function '{candidate.label}' cannot run on the CPU ({target}): it reads "
                        f"{NOT_ON_CPU[node.op]}", op=node.op, label=node.label or name,
                        location=node.loc or candidate.loc,
                        expected="math on the function's parameters only (no texture, uniform or builtin)",
                        found=f"{NOT_ON_CPU[node.op]}{' ' + repr(name) if name else ''} in '{candidate.label}'",
                        hint="pass the value in as a parameter" if node.op in ("uniform", "builtin") else None)


def _argument(value: Any, type_: Any, name: str, function_name: str) -> tuple[np.ndarray, tuple[int, ...]]:
    """One argument as (points, C) or (points, n, n) plus its point shape (() when broadcast)."""
    dtype = {"int": np.int32, "uint": np.uint32, "bool": np.bool_}.get(type_.scalar, np.float32)
    array = np.asarray(value)
    if type_.kind == "matrix":
        n = type_.size
        if array.shape[-2:] != (n, n):
            raise InputError(f"argument '{name}' of '{function_name}' has the wrong shape", label=name,
                             location=user_location(), expected=f"(..., {n}, {n}) for {type_}",
                             found=str(array.shape))
        points = array.shape[:-2]
        return np.swapaxes(array.reshape(-1, n, n), 1, 2).astype(dtype), points
    width = type_.components
    if width == 1:
        return array.reshape(-1, 1).astype(dtype), array.shape
    if array.shape[-1:] != (width,):
        raise InputError(f"argument '{name}' of '{function_name}' has the wrong shape", label=name,
                         location=user_location(), expected=f"(..., {width}) for {type_}", found=str(array.shape))
    return array.reshape(-1, width).astype(dtype), array.shape[:-1]


def sample_function(function: Any, arrays: dict[str, Any]) -> np.ndarray:
    """``watergraph.sample``: the function at every point, float32, vectorised (see the module docstring)."""
    program, definition = cpu_program(function, "watergraph.sample")
    traced = function.traced()
    names = list(traced.param_names)
    missing = [n for n in names if n not in arrays]
    unknown = sorted(set(arrays) - set(names))
    if missing or unknown:
        raise InputError(f"wrong arguments for '{function.name}'", location=user_location(),
                         expected="keyword arguments " + ", ".join(names),
                         found=", ".join([*(f"missing {n}" for n in missing), *(f"unknown {n}" for n in unknown)]))
    converted = []
    shape: tuple[int, ...] | None = None
    shape_from = ""
    for name, param in zip(names, traced.params, strict=True):
        array, points = _argument(arrays[name], param.type, name, function.name)
        if points != ():
            if shape is not None and points != shape:
                raise InputError(f"arguments of '{function.name}' have mismatched shapes", label=name,
                                 location=user_location(), expected=f"points of shape {shape} (as '{shape_from}')",
                                 found=f"'{name}' with points of shape {points}")
            shape, shape_from = points, name
        converted.append(array)
    shape = shape if shape is not None else ()
    count = int(np.prod(shape)) if shape else 1
    frame = _Frame(program, {}, count, 1, "gl")
    with np.errstate(all="ignore"):
        result = frame.call(definition, converted)
    result = np.broadcast_to(result, (count, *result.shape[1:]))
    if definition.return_type.kind == "matrix":
        result = np.swapaxes(result, 1, 2)
        return np.array(result.reshape(*shape, *result.shape[1:]))
    width = definition.return_type.components
    return np.array(result.reshape(*shape, width) if width > 1 else result.reshape(shape))
