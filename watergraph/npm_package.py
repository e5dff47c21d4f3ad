"""``watergraph package``: graphs as an npm package an app adds with ``npm install ./DIR``.

The package holds each graph's and material's ``.tsl.js`` and ``.tsl.d.ts``, an ``index.js`` /
``index.d.ts`` re-exporting every factory, the CPU functions a file lists in ``CPU_FUNCTIONS`` (the
``js`` target: ``<file>.cpu.js`` and its ``.d.ts``, exported as the subpath ``./<file>.cpu``, not
from the index, since two files may name a function alike), the node library's three.js helpers
(``nodes/clipmap_geometry.js``, ``nodes/hull_mask.js`` and their ``.d.ts``, subpaths ``./nodes/NAME``:
the harbour page needs both beside its graphs), and a ``package.json`` with
``"type": "module"``, an ``exports`` map (``.`` and one subpath per graph), ``types``,
``sideEffects: false`` (an unused factory leaves no bytes in a bundle) and a ``peerDependencies``
entry on the exact three release the modules were tested with: the app provides three, so there
is one copy of it.
"""

from __future__ import annotations

import json
import os
import re
from typing import Any

from .errors import InputError
from .files import write_text_atomically
from .ir import Graph, Material
from .passes import compile_graph

NPM_NAME = re.compile(r"^(@[a-z0-9][a-z0-9._~-]*/)?[a-z0-9][a-z0-9._~-]*$")


def default_name(out_dir: str) -> str:
    """The output folder's name as an npm package name (lower case; anything else becomes '-')."""
    name = re.sub(r"[^a-z0-9._~-]+", "-", os.path.basename(os.path.abspath(out_dir)).lower()).strip("-._~")
    return name or "watergraph-shaders"


def package_files(graphs: list[Graph | Material], name: str, version: str,
                  cpu_modules: dict[str, list[Any]] | None = None) -> dict[str, str]:
    """Every file of the package by its path inside it (nothing is written). ``cpu_modules`` maps a
    module name (a file's stem) to the ``@wg.function`` s it exports on the ``js`` target."""
    from .backends.js import emit_js_module
    from .backends.tsl import THREE_VERSION, emit_tsl, factory_name
    from .backends.tsl_stages import emit_tsl_material
    from .backends.tsl_types import emit_tsl_types
    from .naming import file_stem
    from .version import __version__

    if not NPM_NAME.match(name) or len(name) > 214:
        raise InputError("not a valid npm package name", expected="lower-case letters, digits, '-', '.', '_', "
                         "optionally @scope/", found=name)
    if not graphs:
        raise InputError("no graph to package", expected="files defining @wg.graph", found="none")
    files: dict[str, str] = {}
    exports: dict[str, dict[str, str]] = {".": {"types": "./index.d.ts", "default": "./index.js"}}
    index_js, index_dts = [], []
    seen: dict[str, str] = {}
    for graph in graphs:
        stem, factory = file_stem(graph.name), factory_name(graph.name)
        for key in (stem, factory):
            if key in seen:
                raise InputError(f"two graphs would share the name '{key}'", expected="distinct graph names",
                                 found=f"{seen[key]} and {graph.name}", location=graph.loc)
            seen[key] = graph.name
        program = compile_graph(graph)
        files[f"{stem}.tsl.js"] = emit_tsl_material(program) if program.vertex is not None else emit_tsl(program)
        files[f"{stem}.tsl.d.ts"] = emit_tsl_types(program)
        exports[f"./{stem}"] = {"types": f"./{stem}.tsl.d.ts", "default": f"./{stem}.tsl.js"}
        index_js.append(f"export {{ {factory} }} from './{stem}.tsl.js';")
        index_dts.append(f"export {{ {factory} }} from './{stem}.tsl.js';")  # types: from the graph's subpath
    for module, functions in sorted((cpu_modules or {}).items()):
        stem = file_stem(module) + ".cpu"
        if f"./{stem}" in exports:
            raise InputError(f"two files would share the CPU module '{stem}'", expected="distinct file names",
                             found=module)
        files[f"{stem}.js"], files[f"{stem}.d.ts"] = emit_js_module(functions, file_stem(module))
        exports[f"./{stem}"] = {"types": f"./{stem}.d.ts", "default": f"./{stem}.js"}
    for helper, (script, declarations) in node_helpers().items():  # under nodes/: no graph stem has a '/'
        files[f"nodes/{helper}.js"], files[f"nodes/{helper}.d.ts"] = script, declarations
        exports[f"./nodes/{helper}"] = {"types": f"./nodes/{helper}.d.ts", "default": f"./nodes/{helper}.js"}
    first = file_stem(graphs[0].name)
    header = f"// watergraph {__version__}: the package's entry; every graph's factory. Generated code."
    files["index.js"] = "\n".join([header, *index_js, f"export {{ THREE_VERSION }} from './{first}.tsl.js';"]) + "\n"
    files["index.d.ts"] = "\n".join([header, *index_dts, f"export {{ THREE_VERSION }} from './{first}.tsl.js';"]) + "\n"
    manifest = {
        "name": name,
        "version": version,
        "description": f"Shaders compiled by watergraph {__version__} to three.js TSL: "
                       + ", ".join(g.name for g in graphs),
        "type": "module",
        "sideEffects": False,
        "main": "./index.js",
        "types": "./index.d.ts",
        "exports": exports,
        "files": sorted(files),
        "peerDependencies": {"three": THREE_VERSION},
    }
    files["package.json"] = json.dumps(manifest, indent=2) + "\n"
    return files


def node_helpers() -> dict[str, tuple[str, str]]:
    """The node library's three.js helpers (``clipmap_geometry``, ``hull_mask``: what a page needs beside
    the graphs that use them) by name: (script, declarations), as installed with watergraph."""
    from importlib.resources import files

    folder = files("watergraph.nodes")
    return {entry.name[:-3]: (entry.read_text(), folder.joinpath(entry.name[:-3] + ".d.ts").read_text())
            for entry in sorted(folder.iterdir(), key=lambda e: e.name) if entry.name.endswith(".js")}


def write_package(graphs: list[Graph | Material], out_dir: str, name: str | None = None, version: str = "0.1.0",
                  cpu_modules: dict[str, list[Any]] | None = None) -> list[str]:
    """Write the package into ``out_dir`` (every text made before the first write); returns the paths."""
    files = package_files(graphs, name or default_name(out_dir), version, cpu_modules)
    paths = []
    for relative, text in files.items():
        path = os.path.join(out_dir, relative)
        write_text_atomically(path, text)
        paths.append(path)
    return paths
