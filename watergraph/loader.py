"""Loading a user's graph file: run the Python (or read the .json) and collect the graphs it defines.

Lives apart from the CLI so that the CLI, the demo, the web demo and conformance all use it
without importing each other (the CLI sits on top; nothing imports it).
"""

from __future__ import annotations

import os
import runpy
import sys
import traceback
from pathlib import Path
from typing import Any

from .errors import InputError, WatergraphError
from .ir import Graph, Material

HOOKS = ("CONFORMANCE_MESH", "CONFORMANCE_INPUTS", "CPU_FUNCTIONS")
"""Module-level names a graph file may define for the tools: ``CONFORMANCE_MESH``, the geometry
``watergraph conformance`` draws the file's materials on (see ``conformance/run.py``),
``CONFORMANCE_INPUTS``, inputs by name laid over the test scene by ``conformance`` and ``eval``
(see ``harness/given_inputs.py``), and
``CPU_FUNCTIONS``, the ``@wg.function`` s it exports on the ``js`` target (read through
:func:`cpu_functions`, which checks them)."""


def _run(path: str) -> dict[str, Any]:
    """The module namespace of the user's Python file, run with its folder on ``sys.path``."""
    if not os.path.exists(path):
        raise InputError(f"no such file: {path}", expected="a Python file defining graphs", found="nothing")
    directory = os.path.dirname(os.path.abspath(path))
    sys.path.insert(0, directory)
    try:
        return runpy.run_path(path, run_name="__watergraph__")
    except WatergraphError:
        raise
    except Exception as error:
        frames = [f for f in traceback.extract_tb(error.__traceback__) if os.path.abspath(f.filename) ==
                  os.path.abspath(path)]
        where = f" at {path}:{frames[-1].lineno}" if frames else ""
        raise WatergraphError(f"running {path} failed{where}", expected="a file that runs",
                              found=f"{type(error).__name__}: {error}") from None
    finally:
        sys.path.remove(directory)


def load_graphs(path: str) -> dict[str, Graph | Material]:
    """Run a user's Python file (or load a .json graph) and collect the graphs it defines."""
    return load_file(path)[0]


def load_file(path: str) -> tuple[dict[str, Graph | Material], dict[str, Any]]:
    """:func:`load_graphs`, and the module-level :data:`HOOKS` the file defines (by name)."""
    if path.endswith(".json"):
        from .serialize import load

        graph = load(path)
        return {graph.name: graph}, {}
    namespace = _run(path)
    graphs: dict[str, Graph | Material] = {}
    for value in namespace.values():
        if isinstance(value, Graph | Material) and value.name not in graphs:
            graphs[value.name] = value
    return dict(sorted(graphs.items())), {name: namespace[name] for name in HOOKS if name in namespace}


def load_cpu_functions(path: str) -> list[Any]:
    """The ``@wg.function`` s a Python graph file lists in ``CPU_FUNCTIONS`` for the ``js`` target
    (empty when it has none; a .json graph has none)."""
    return cpu_functions(load_file(path)[1], path)


def cpu_functions(hooks: dict[str, Any], path: str) -> list[Any]:
    """The ``CPU_FUNCTIONS`` of a file's :data:`HOOKS` (from :func:`load_file`), each checked to be a
    ``@wg.function``; empty when the file lists none."""
    from .dsl import ShaderFunction

    listed = hooks.get("CPU_FUNCTIONS", [])
    if not isinstance(listed, list | tuple):
        raise InputError(f"{path}: CPU_FUNCTIONS is not a list", expected="a list of @wg.function s",
                         found=type(listed).__name__)
    functions = list(listed)
    for function in functions:
        if not isinstance(function, ShaderFunction):
            raise InputError(f"{path}: CPU_FUNCTIONS lists something that is not a @wg.function",
                             expected="a list of @wg.function s", found=type(function).__name__)
    return functions


def shipped_examples() -> Path:
    """The folder of the examples watergraph ships (``watergraph.examples``: the checkout's ``examples/``,
    installed beside the package's own modules), with the demo page in ``web/``."""
    import watergraph.examples

    return Path(watergraph.examples.__file__).resolve().parent


def pick_graphs(path: str, name: str | None) -> list[Graph | Material]:
    """The graphs of ``path`` (all, or the one named ``name``); an error when there is none."""
    return pick_graphs_and_hooks(path, name)[0]


def pick_graphs_and_hooks(path: str, name: str | None) -> tuple[list[Graph | Material], dict[str, Any]]:
    """:func:`pick_graphs`, and the file's :data:`HOOKS`."""
    graphs, hooks = load_file(path)
    if not graphs:
        raise InputError(f"{path} defines no graph", expected="a module-level @wg.graph", found="none")
    if name is None:
        return list(graphs.values()), hooks
    if name not in graphs:
        raise InputError(f"{path} has no graph named '{name}'", expected=", ".join(graphs), found=name)
    return [graphs[name]], hooks
