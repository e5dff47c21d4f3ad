"""The ``watergraph`` command line: each command is one function here, its options in ``build_parser``.

Every WatergraphError is printed as its message (no traceback) with exit status 2; outputs are
written atomically, so a failed command never leaves a half-written file.
"""

from __future__ import annotations

import argparse
import io
import os
import sys
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .errors import InputError, WatergraphError
from .files import png_bytes, write_bytes_atomically, write_text_atomically
from .loader import cpu_functions, load_cpu_functions, load_file, pick_graphs, pick_graphs_and_hooks


def parse_size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 256x256, not {text!r}") from None
    if not (1 <= width <= 8192 and 1 <= height <= 8192):
        raise argparse.ArgumentTypeError("size must be between 1x1 and 8192x8192")
    return width, height


def parse_shard_argument(text: str) -> tuple[int, int]:
    from .conformance.shard import parse_shard

    try:
        return parse_shard(text)
    except WatergraphError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def parse_assignment(text: str) -> tuple[str, Any]:
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, not {text!r}")
    name, raw = text.split("=", 1)
    try:
        values = [float(v) for v in raw.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"value of {name} must be numbers separated by commas") from None
    return name, values[0] if len(values) == 1 else values


# --- commands -------------------------------------------------------------------------------------


def cmd_list(args: argparse.Namespace) -> int:
    """Each graph's inputs by their Python name, with the JavaScript key the TSL factory gives each:
    ``uniforms.waveAmplitude`` for ``wave_amplitude``, ``sceneDepth`` among its options for a texture."""
    from .backends.tsl_helpers import javascript_names
    from .passes import compile_graph

    for graph in pick_graphs(args.file, None):
        program = compile_graph(graph)
        js = javascript_names(program)
        print(f"{graph.name}  ({graph.loc})")
        if graph.doc:
            print(f"  {graph.doc.splitlines()[0]}")
        for uniform in program.uniforms:
            values = [np.format_float_positional(np.float32(v), unique=True, trim="-") for v in uniform.default]
            default = values[0] if len(values) == 1 else f"({', '.join(values)})"
            extra = f"  range {uniform.range}" if uniform.range else ""
            doc = f"  {uniform.doc}" if uniform.doc else ""
            print(f"  uniform  {uniform.name}: {uniform.type} = {default}  (JS {js[uniform.name]}){extra}{doc}")
        for texture in program.textures:
            doc = f"  {texture.doc}" if texture.doc else ""
            print(f"  texture  {texture.name}: {texture.kind}  (JS option {js[texture.name]}){doc}")
        if program.builtins:
            print(f"  builtins {', '.join(program.builtins)}")
    return 0


def parse_texture(text: str) -> tuple[str, str]:
    """``--texture NAME=IMAGE``: a texture by its Python name and the image file that holds it."""
    name, _, path = text.partition("=")
    if not name or not path:
        raise argparse.ArgumentTypeError(f"expected NAME=IMAGE (flow_map=flow.png), not {text!r}")
    return name, path


def cmd_eval(args: argparse.Namespace) -> int:
    from . import evaluate
    from .harness.given_inputs import SceneWith, user_inputs
    from .passes import compile_graph
    from .passes.probe import probe, unread_inputs

    graphs, hooks = pick_graphs_and_hooks(args.file, args.graph)
    graph = graphs[0]
    probed = probe(graph, args.node) if args.node else graph
    program = compile_graph(probed)
    # what the user gives is checked against the whole graph: a probe of it takes all of the graph's inputs
    whole = compile_graph(graph) if args.node else program
    given = user_inputs(args.file, args.inputs, args.texture, [whole], hooks.get("CONFORMANCE_INPUTS"))
    inputs = SceneWith(given)(program, args.size, "gl")
    arrays = {u.name: u.type for u in program.uniforms if u.type.kind == "array"}
    for name, value in args.set or []:  # a uniform array's components come flat, element after element
        flat = np.asarray(value, dtype=np.float64).reshape(-1)
        fits = name in arrays and flat.size == arrays[name].components and arrays[name].components > arrays[name].size
        inputs[name] = flat.reshape(arrays[name].size, -1) if fits else value
    if args.node:  # the whole graph's --set and --inputs work for any of its probes
        unread = unread_inputs(graph, program)
        inputs = {name: value for name, value in inputs.items() if name not in unread}
    image = evaluate(program, inputs, args.size)
    write_bytes_atomically(args.out, npy_bytes(image) if args.out.endswith(".npy") else png_bytes(image))
    print(f"wrote {args.out} ({args.size[0]}x{args.size[1]}, graph {graph.name})")
    return 0


def npy_bytes(image: np.ndarray) -> bytes:
    """An image as a .npy file: float32, (H, W, 4), top row first, every value as rendered."""
    buffer = io.BytesIO()
    np.save(buffer, np.asarray(image, dtype=np.float32))
    return buffer.getvalue()


CPU_TARGET = "js"
"""The target of a file's ``CPU_FUNCTIONS`` (not of its graphs): ``<file>.js`` and ``<file>.d.ts``,
one module per file, named after the file's stem as ``write_js_module`` names it."""


def cmd_compile(args: argparse.Namespace) -> int:
    from .emit import compile_to_files

    graphs, functions = compile_inputs(args.file, args.graph, args.target)
    cpu_files = {}
    if functions:  # made before any write: a function the js target refuses leaves nothing written
        from .backends.js import emit_js_module
        from .naming import file_stem

        stem = file_stem(os.path.splitext(os.path.basename(args.file))[0])
        js, dts = emit_js_module(functions, stem)
        cpu_files = {os.path.join(args.out, stem + ".js"): js, os.path.join(args.out, stem + ".d.ts"): dts}
    written = []
    for graph in graphs:
        written += compile_to_files(graph, args.target, args.out)
    for path, text in cpu_files.items():
        write_text_atomically(path, text)
        written.append(path)
    for path in written:
        print(f"wrote {path}")
    return 0


def compile_inputs(path: str, graph: str | None, target: str) -> tuple[list[Any], list[Any]]:
    """What ``compile`` emits from ``path``: the graphs (none for the js target) and the
    ``CPU_FUNCTIONS`` (for js, and for ``all`` when the file lists them); the file runs once."""
    if target != CPU_TARGET:
        graphs, hooks = pick_graphs_and_hooks(path, graph)
        return graphs, cpu_functions(hooks, path) if target == "all" else []
    if graph is not None:
        raise InputError("--graph picks a graph, but the js target emits the file's CPU_FUNCTIONS",
                         expected="--target js without --graph (or a shader target with it)", found=f"--graph {graph}")
    functions = cpu_functions(load_file(path)[1], path)
    if not functions:
        raise InputError(f"{path} lists no CPU_FUNCTIONS for the js target",
                         expected="a module-level CPU_FUNCTIONS = [...] of @wg.function s", found="none")
    return [], functions


def cmd_package(args: argparse.Namespace) -> int:
    from .npm_package import write_package

    graphs = [graph for path in args.files for graph in pick_graphs(path, None)]
    cpu_modules = {os.path.splitext(os.path.basename(path))[0]: functions for path in args.files
                   if (functions := load_cpu_functions(path))}
    for path in write_package(graphs, args.out, args.name, args.version, cpu_modules):
        print(f"wrote {path}")
    return 0


def cmd_watch(args: argparse.Namespace) -> int:
    from .watch import watch

    return watch(args.file, args.target, args.out, args.graph)


def cmd_validate(args: argparse.Namespace) -> int:
    from .backends.validate import validate_directory

    results = validate_directory(args.dir, report_missing=True, validators=chosen_validators(args.only, args.skip))
    failed = sum(1 for r in results if r.available and not r.ok)
    missing = sum(1 for r in results if not r.available)
    if args.json:
        import json

        print(json.dumps({"ok": not failed and not missing, "passed": len(results) - failed - missing,
                          "failed": failed, "unavailable": missing,
                          "results": [{"path": r.path, "validator": r.validator,
                                       "status": "ok" if r.ok else ("unavailable" if not r.available else "failed"),
                                       "message": r.message} for r in results]}, indent=2))
        return 1 if failed or missing else 0
    explained: set[str] = set()
    for result in results:
        if result.ok and args.quiet:
            continue
        status = "ok  " if result.ok else ("n/a " if not result.available else "FAIL")
        print(f"{status} {result.validator:<12} {result.path}")
        if not result.available:
            if result.validator in explained:
                continue
            explained.add(result.validator)
        if not result.ok:
            for line in result.message.strip().splitlines()[:20]:
                print(f"       {line}")
    if not args.quiet:
        print(f"{len(results) - failed - missing} passed, {failed} failed" + (f", {missing} unavailable" if missing
                                                                                 else ""))
    return 1 if failed or missing else 0


def validator_names(text: str) -> frozenset[str]:
    """``--only`` / ``--skip``: validator names separated by commas, each one of VALIDATORS."""
    from .backends.validate import VALIDATORS

    names = frozenset(name.strip() for name in text.split(",") if name.strip())
    unknown = sorted(names - set(VALIDATORS))
    if unknown or not names:
        raise argparse.ArgumentTypeError(f"unknown validator {', '.join(unknown) or repr(text)}: "
                                         f"choose from {', '.join(VALIDATORS)} (comma-separated)")
    return names


def chosen_validators(only: frozenset[str] | None, skip: frozenset[str] | None) -> frozenset[str] | None:
    """The validators ``validate`` runs: ``--only``'s, all but ``--skip``'s, or every one (None)."""
    from .backends.validate import VALIDATORS

    if only is not None:
        return only
    return None if skip is None else frozenset(VALIDATORS) - skip


def cmd_doctor(args: argparse.Namespace) -> int:
    from .doctor import checks, doctor_lines

    found = checks()
    for line in doctor_lines(found):
        print(line)
    return 0 if all(check.found for check in found) else 1


def cmd_conformance(args: argparse.Namespace) -> int:
    from .conformance.run import run_conformance_cli

    return run_conformance_cli(args)


def cmd_transpile(args: argparse.Namespace) -> int:
    from .backends.registry import TARGETS
    from .glsl_import.transpile import transpile_graph
    from .passes import compile_graph

    transpiled = transpile_graph(args.file, skip_unsupported=args.skip_unsupported)
    for error in transpiled.skipped:
        print(f"watergraph: skipped: {error}", file=sys.stderr)
    # The point is the functions themselves, so the inliner must not fold them into the caller.
    text = TARGETS[args.target].emit(compile_graph(transpiled.graph, disable=frozenset({"inline"})))
    if args.out:
        write_text_atomically(args.out, text)
        print(f"wrote {args.out}")
    else:
        sys.stdout.write(text)
    return 0


def cmd_serve(args: argparse.Namespace) -> int:
    from .webdemo import serve

    return serve(args.dir, args.port, args.site)


def cmd_demo(args: argparse.Namespace) -> int:
    from .demo import run_demo

    return run_demo(args.out, args.size)


def add_output_flags(parser: argparse.ArgumentParser) -> None:
    """--quiet / --json for the commands whose output tools read; the exit status is the same."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--quiet", "-q", action="store_true", help="print only failures (no progress, no summary)")
    group.add_argument("--json", action="store_true", help="print one JSON document on stdout, nothing else")


def add_input_flags(parser: argparse.ArgumentParser) -> None:
    """--texture / --inputs for eval and conformance: laid over the test scene, which stands in for
    no texture it does not define (``harness/given_inputs.py``)."""
    parser.add_argument("--texture", type=parse_texture, action="append", metavar="NAME=IMAGE",
                        help="a texture from an image file: PNG (its 8- or 16-bit values as stored, scaled to "
                        "0..1, no sRGB decoding) or NPY (numpy.save of an (H, W[, C]) array); top row first; "
                        "EXR needs a reader watergraph does not install (save it as NPY); repeatable")
    parser.add_argument("--inputs", metavar="FILE.npz",
                        help="an .npz file of textures / uniforms by input name (numpy.savez), laid over the "
                        "test scene; --texture wins over it, it over the file's CONFORMANCE_INPUTS")


GRAPH_FILE = "a Python file defining graphs with @wg.graph (or @wg.material)"
ONE_GRAPH = "only this graph, by name (default: every graph of the file)"
OUT_FOLDER = "the folder to write into (created if missing)"
SIZE_HELP = "the image size, WIDTHxHEIGHT (default: 256x256)"
DESCRIPTION = ("watergraph compiles shader graphs written in Python to GLSL, WGSL and three.js TSL, renders them "
               "on every backend and compares each with the NumPy reference.")


def build_parser() -> argparse.ArgumentParser:
    from . import __version__
    from .backends.registry import TARGETS
    from .harness.render import BACKENDS

    # The targets are the registry's: a target added there is a choice here, in the registry's order.
    targets = list(TARGETS)
    parser = argparse.ArgumentParser(prog="watergraph", description=DESCRIPTION)
    parser.add_argument("--version", action="version", version=f"watergraph {__version__}",
                        help="print watergraph's version and exit")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = commands.add_parser("list", help="the graphs a Python file defines, with their inputs")
    p.add_argument("file", help=GRAPH_FILE)
    p.set_defaults(run=cmd_list)

    p = commands.add_parser("eval", help="render a graph with the NumPy reference evaluator to a PNG")
    p.add_argument("file", help=GRAPH_FILE)
    p.add_argument("--graph", help="the graph to render, by name (default: the file's first)")
    p.add_argument("--out", required=True, help="the PNG file to write")
    p.add_argument("--size", type=parse_size, default=(256, 256), help=SIZE_HELP)
    p.add_argument("--set", type=parse_assignment, action="append", metavar="NAME=VALUE",
                   help="override a uniform by its Python name, as `watergraph list` prints it; a vector's or "
                   "array's components separated by commas (--set extinction=0.3,0.05,0.01); repeatable")
    add_input_flags(p)
    p.add_argument("--node", metavar="LABEL", help="render this node's value instead of the colour: a label "
                   "(.named) or FILE:LINE; its encoding is in watergraph.passes.probe (an --out ending .npy "
                   "keeps the float32 values, a PNG clamps them to 0..1)")
    p.set_defaults(run=cmd_eval)

    p = commands.add_parser("compile", help="emit shader code for one or all targets")
    p.add_argument("file", help=GRAPH_FILE)
    p.add_argument("--graph", help=ONE_GRAPH)
    p.add_argument("--target", default="all", choices=[*targets, CPU_TARGET, "all"],
                   help="a shader target, js (the file's CPU_FUNCTIONS), or all (js too when the file lists them)")
    p.add_argument("--out", required=True, help=OUT_FOLDER)
    p.set_defaults(run=cmd_compile)

    p = commands.add_parser("watch", help="compile FILE again on every save (errors are printed, the watch goes on)")
    p.add_argument("file", help=GRAPH_FILE)
    p.add_argument("--graph", help=ONE_GRAPH)
    p.add_argument("--target", default="tsl", choices=[*targets, CPU_TARGET, "all"],
                   help="what to emit on each save, as for compile (default: tsl)")
    p.add_argument("--out", required=True, help=OUT_FOLDER)
    p.set_defaults(run=cmd_watch)

    p = commands.add_parser("package", help="the graphs of FILES as an npm package (TSL modules, types, exports)")
    p.add_argument("files", nargs="+", metavar="FILE", help="Python files whose graphs the package exports")
    p.add_argument("--out", required=True, help="the package's folder (created if missing)")
    p.add_argument("--name", help="npm package name (default: the output folder's name)")
    p.add_argument("--version", default="0.1.0", help="package version (default: 0.1.0)")
    p.set_defaults(run=cmd_package)

    p = commands.add_parser("validate", help="run every emitted file in DIR through its real compiler")
    p.add_argument("dir", help="a folder of emitted files (what compile --out wrote)")
    chosen = p.add_mutually_exclusive_group()
    chosen.add_argument("--only", type=validator_names, metavar="NAMES",
                        help="run only these validators (comma-separated: glslang, moderngl, naga, node-three, "
                        "node-three-frame); the others are not run and do not count")
    chosen.add_argument("--skip", type=validator_names, metavar="NAMES",
                        help="run every validator but these (a GLSL-only job: --skip node-three,node-three-frame)")
    add_output_flags(p)
    p.set_defaults(run=cmd_validate)

    p = commands.add_parser("doctor", help="which outside tools (three.js, Chromium, glslang, ...) are found, "
                            "and the command that installs each missing one")
    p.set_defaults(run=cmd_doctor)

    p = commands.add_parser("conformance", help="render graphs on every backend and diff against NumPy")
    p.add_argument("file", help=GRAPH_FILE)
    p.add_argument("--graph", help="one graph to check, by name (default: every graph of the file)")
    p.add_argument("--backends", metavar="NAMES",
                   help=f"comma-separated, from {', '.join(BACKENDS)} (default: all of them)")
    p.add_argument("--size", type=parse_size, default=(256, 256), help=SIZE_HELP)
    p.add_argument("--out", required=True, help="the report's folder: report.json, index.html and the images")
    p.add_argument("--shard", type=parse_shard_argument, metavar="I/N",
                   help="run only shard I of N (the sorted graph names dealt round-robin): N machines running "
                   "1/N .. N/N run every graph once")
    add_input_flags(p)
    add_output_flags(p)
    p.set_defaults(run=cmd_conformance)

    p = commands.add_parser("transpile", help="GLSL functions to WGSL, TSL or GLSL ES (a shader calling each)")
    p.add_argument("file", help="a GLSL file of functions")
    p.add_argument("--target", required=True, choices=targets, help="the language to write the functions in")
    p.add_argument("--out", help="output file (default: standard output)")
    p.add_argument("--skip-unsupported", action="store_true",
                   help="emit the functions that import, list the others (default: report them all, emit nothing)")
    p.set_defaults(run=cmd_transpile)

    p = commands.add_parser("serve", help="compile the examples into the browser demo and serve it on 127.0.0.1")
    p.add_argument("dir", nargs="?", default=None,
                   help="a folder of examples with the page in web/ (default: the examples watergraph ships)")
    p.add_argument("--site", help="where the page and its generated shaders go (default: DIR/web; for the "
                   "shipped examples ./watergraph-web)")
    p.add_argument("--port", type=int, default=8000, help="the port on 127.0.0.1 (default: 8000)")
    p.set_defaults(run=cmd_serve)

    p = commands.add_parser("demo", help="compile, render and check the examples (what make demo runs)")
    p.add_argument("--out", default="build/demo", help="where the demo writes its files (default: build/demo)")
    p.add_argument("--size", type=parse_size, default=(256, 256), help="conformance image size, WxH (default 256x256)")
    p.set_defaults(run=cmd_demo)
    parser.epilog = "commands: " + ", ".join(commands.choices) + ". Run watergraph COMMAND --help for its options."
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    from .arguments import check_arguments

    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser.parse_args(argv)
    run: Callable[[argparse.Namespace], int] = args.run
    try:
        check_arguments(args.command, args, argv)  # paths and repeated options, before any work
        return run(args)
    except WatergraphError as error:
        print(f"watergraph: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("watergraph: interrupted", file=sys.stderr)
        return 130
