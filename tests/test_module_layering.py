"""The module layering: the CLI sits on top (nothing imports it), no modules import each other in a circle,
and the passes and backends stand below the DSL and the package face (they read the op table, the
builtin table, the types and the version from the modules beneath, never ``watergraph.dsl`` or
``watergraph/__init__.py``, directly or through another module).

Imports are read from the source with ``ast`` (function-level imports included, since a lazy import
is still a dependency), so the test sees what the code says, not what one run happened to load.
"""

from __future__ import annotations

import ast
from collections.abc import Callable
from pathlib import Path

from .conftest import ROOT

# Source folder -> the package name it is installed as (pyproject's package-dir).
PACKAGE_DIRS = {"watergraph": "watergraph", "nodes": "watergraph.nodes", "backends": "watergraph.backends"}
ENTRY_POINTS = {"watergraph.__main__"}  # `python -m watergraph` is the CLI's own entry


def module_files() -> dict[str, Path]:
    modules = {}
    for folder, package in PACKAGE_DIRS.items():
        for path in sorted((ROOT / folder).rglob("*.py")):
            parts = list(path.relative_to(ROOT / folder).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            modules[".".join([package, *parts])] = path
    return modules


def imported_modules(name: str, path: Path, known: set[str]) -> set[str]:
    """The watergraph modules ``name`` imports (``from .x import y`` counts ``x.y`` when that is a module)."""
    is_package = path.name == "__init__.py"
    found: set[str] = set()
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    # Imports under `if TYPE_CHECKING:` never run: they are annotations, not dependencies.
    type_only = {id(inner) for block in ast.walk(tree) if isinstance(block, ast.If)
                 and getattr(block.test, "id", getattr(block.test, "attr", None)) == "TYPE_CHECKING"
                 for statement in block.body for inner in ast.walk(statement)}
    for node in ast.walk(tree):
        if id(node) in type_only:
            continue
        elif isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if is_package else name.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:  # a submodule by name, else a name defined in the module itself
                found.add(f"{target}.{alias.name}" if f"{target}.{alias.name}" in known else target)
    return {module for module in found if module in known and module != name}


def import_graph() -> dict[str, set[str]]:
    files = module_files()
    return {name: imported_modules(name, path, set(files)) for name, path in files.items()}


def test_nothing_imports_the_cli():
    graph = import_graph()
    assert "watergraph.cli" in graph
    importers = sorted(name for name, imports in graph.items() if "watergraph.cli" in imports)
    assert set(importers) <= ENTRY_POINTS, f"modules importing watergraph.cli: {importers}"


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import circle as a list of modules, or None (depth-first search with colours)."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(module: str) -> list[str] | None:
        state[module] = 1
        stack.append(module)
        for target in sorted(graph[module]):
            if state.get(target) == 1:
                return [*stack[stack.index(target):], target]
            if target not in state and (cycle := visit(target)):
                return cycle
        stack.pop()
        state[module] = 2
        return None

    for module in sorted(graph):
        if module not in state and (cycle := visit(module)):
            return cycle
    return None


def test_find_cycle_sees_a_circle():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set(), "c": {"a", "b"}}) is None


def test_no_import_circle():
    graph = import_graph()
    assert find_cycle(graph) is None, " -> ".join(find_cycle(graph) or [])


BELOW_THE_DSL = ("watergraph.passes", "watergraph.backends")
"""The passes and the backends: what compiles and emits a graph, whoever built it."""


def is_dsl_or_face(module: str) -> bool:
    return module in ("watergraph", "watergraph.dsl") or module.startswith("watergraph.dsl.")


def reaching(graph: dict[str, set[str]], start: str, wanted: Callable[[str], bool]) -> list[str] | None:
    """The shortest import chain from ``start`` to a module ``wanted`` accepts, or None (breadth first)."""
    came_from: dict[str, str] = {}
    frontier = [start]
    while frontier:
        following = []
        for module in frontier:
            for target in sorted(graph[module]):
                if target in came_from or target == start:
                    continue
                came_from[target] = module
                if wanted(target):
                    chain = [target]
                    while chain[-1] != start:
                        chain.append(came_from[chain[-1]])
                    return chain[::-1]
                following.append(target)
        frontier = following
    return None


def test_reaching_follows_a_chain():
    graph = {"a": {"b"}, "b": {"c"}, "c": set(), "d": {"a"}}
    assert reaching(graph, "a", lambda m: m == "c") == ["a", "b", "c"]
    assert reaching(graph, "c", lambda m: m == "a") is None


def test_passes_and_backends_import_neither_the_dsl_nor_the_package_face():
    graph = import_graph()
    floor = sorted(m for m in graph if m.startswith(BELOW_THE_DSL))
    assert "watergraph.passes.typecheck" in floor and "watergraph.backends.glsl" in floor
    chains = [chain for m in floor if (chain := reaching(graph, m, is_dsl_or_face))]
    assert chains == [], "\n".join(" -> ".join(chain) for chain in chains)
