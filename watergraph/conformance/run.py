"""Render graphs on every backend, diff each against the NumPy reference, write the report.

``DIR/report.json`` (per graph and backend: the metrics, the tolerance that applied, render time),
``DIR/<graph>/<backend>.png`` and ``<backend>.diff.png`` (an amplified difference), and
``DIR/index.html``, a side-by-side page. Written atomically, after every render is done.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import dataclass, field
from typing import Any

import jinja2
import numpy as np

from ..errors import BackendUnavailable, WatergraphError
from ..files import png_bytes, write_bytes_atomically, write_text_atomically
from ..ir import Graph, Material
from ..passes import compile_graph
from ..version import __version__
from .metrics import compare_reliable, failures, heat_map, tolerance_for, where_to_look


@dataclass
class BackendResult:
    backend: str
    status: str  # "pass", "fail", "unavailable", "error"
    seconds: float
    metrics: dict[str, Any] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)
    image: str | None = None
    diff_image: str | None = None
    note: str = ""


@dataclass
class GraphResult:
    graph: str
    source: str
    tolerance: dict[str, float]
    reference_image: str
    reference_seconds: float
    backends: list[BackendResult]
    inputs: dict[str, str] = field(default_factory=dict)  # Python name -> JavaScript spelling
    from_scene: list[str] = field(default_factory=list)  # the inputs the test scene gave (not the user)

    @property
    def ok(self) -> bool:
        return all(b.status == "pass" for b in self.backends)


def conform_graph(graph: Graph | Material, backends: list[str], size: tuple[int, int], out_dir: str | None,
                  tolerance: dict[str, float] | None = None, progress: Any = None, inputs: Any = None,
                  mesh: Any = None) -> tuple[GraphResult, dict[str, np.ndarray]]:
    """Render one graph everywhere; returns its result and the images (reference under 'numpy').

    A material draws ``mesh`` (default: the harness's plane mesh) and is compared only on the pixels
    its reference raster marks reliable (``backends/numpy_raster.py``), at the same tolerance.
    ``inputs``: a dict is laid over the test scene (``harness/given_inputs.py``: the scene stands in
    for no texture it does not define), a callable ``(program, size, convention)`` gives them all."""
    from ..harness.given_inputs import SceneWith
    from ..harness.render import DEPTH_CONVENTION, SUBPIXEL_BITS, reference_image, reference_raster, render

    program = compile_graph(graph)
    from_scene: list[str] = []
    if not callable(inputs):
        inputs = SceneWith(inputs)
    if isinstance(inputs, SceneWith):
        from_scene = inputs.from_scene(program, size)
    applied = tolerance_for(graph.tolerance, tolerance)
    start = time.perf_counter()
    references: dict[str, np.ndarray] = {}
    masks: dict[str, np.ndarray] = {}  # a material's reliable pixels, by backend
    if program.vertex is None:
        for convention in {"gl"} | {DEPTH_CONVENTION[b] for b in backends if b in DEPTH_CONVENTION}:
            # each backend is compared with the reference fed its own depth convention (see reference_image)
            references[convention] = reference_image(program, convention, inputs, size)
    else:
        rasters: dict[tuple[str, int], Any] = {}  # one per depth convention and vertex snapping
        for backend in ["numpy", *backends]:
            key = (DEPTH_CONVENTION[backend], SUBPIXEL_BITS[backend])
            if key not in rasters:
                rasters[key] = reference_raster(program, backend, inputs, size, mesh)
            references[key[0]] = rasters[key].image
            masks[backend] = rasters[key].reliable
    reference_seconds = time.perf_counter() - start
    images = {"numpy": references["gl"]}
    if "zero_one" in references:
        images["numpy@zero_one"] = references["zero_one"]
    folder = os.path.join(out_dir, graph.name) if out_dir else None
    results = []
    for backend in backends:
        if backend == "numpy":
            continue
        if progress is not None:
            progress.set_description(f"{graph.name} on {backend}")
        start = time.perf_counter()
        try:
            image = render(program, backend, inputs, size, mesh=mesh if program.vertex is not None else None)
        except BackendUnavailable as error:
            results.append(BackendResult(backend, "unavailable", time.perf_counter() - start, note=str(error)))
        except WatergraphError as error:
            results.append(BackendResult(backend, "error", time.perf_counter() - start, note=str(error)))
        else:
            seconds = time.perf_counter() - start
            convention = DEPTH_CONVENTION[backend]
            comparison = compare_reliable(references[convention], image, masks.get(backend))
            problems = failures(comparison, applied)
            if problems:  # where to look: the worst pixel and the difference image
                problems.append(where_to_look(comparison, backend, f"{folder}/{backend}.diff.png" if folder else None))
            images[backend] = image
            metrics = comparison.to_dict()
            if backend in masks:
                metrics["unreliable_fraction"] = float(1.0 - masks[backend].mean())
            result = BackendResult(backend, "fail" if problems else "pass", seconds, metrics, problems)
            if folder:
                result.image = f"{graph.name}/{backend}.png"
                result.diff_image = f"{graph.name}/{backend}.diff.png"
            results.append(result)
        if progress is not None:
            progress.update(1)
    from ..backends.tsl_helpers import javascript_names

    graph_result = GraphResult(graph.name, str(graph.loc), applied,
                               f"{graph.name}/numpy.png" if folder else "", reference_seconds, results,
                               javascript_names(program), from_scene)
    return graph_result, images


def conformance_meshes(graphs: list[Graph | Material], hook: Any) -> dict[str, Any]:
    """The mesh each material draws, from a graph file's ``CONFORMANCE_MESH``: one mesh for every
    material, or a dict from material name to mesh; a mesh is anything with ``vertices`` (N, 8:
    position, normal, uv) and ``indices`` (a triangle list), such as ``harness.mesh.plane_mesh()``
    or ``nodes.clipmap_geometry.clipmap_geometry()``. Materials it leaves out draw the plane mesh."""
    from ..errors import InputError
    from ..harness.mesh import Mesh

    if hook is None:
        return {}
    by_name = hook if isinstance(hook, dict) else {g.name: hook for g in graphs if isinstance(g, Material)}
    meshes = {}
    for name, value in by_name.items():
        vertices = np.asarray(getattr(value, "vertices", None), dtype=np.float32)
        indices = np.asarray(getattr(value, "indices", None))
        if vertices.ndim != 2 or vertices.shape[1] != 8 or indices.ndim != 1 or indices.size % 3 or \
                not np.issubdtype(indices.dtype, np.integer) or (indices.size and indices.max() >= len(vertices)):
            raise InputError(f"CONFORMANCE_MESH for '{name}' is not a mesh", expected="vertices (N, 8) and a "
                             "triangle index list within them", found=type(value).__name__)
        meshes[name] = Mesh(vertices, indices.astype(np.uint32))
    return meshes


def run_conformance(graphs: list[Graph | Material], backends: list[str], size: tuple[int, int], out_dir: str,
                    tolerance: dict[str, float] | None = None, show_progress: bool | None = None,
                    inputs: Any = None, extra: dict[str, Any] | None = None,
                    meshes: dict[str, Any] | None = None) -> dict[str, Any]:
    """Render, compare and write the whole report; returns the report as a dict. ``meshes``: what
    each material draws, by name (:func:`conformance_meshes`; default the plane mesh).

    The progress bar is shown only on a terminal (``show_progress=None``), so logs and pipes get
    the results alone."""
    from ..harness.render import DEPTH_CONVENTION

    progress = None
    if show_progress is None:
        show_progress = sys.stderr.isatty()
    if show_progress:
        from tqdm import tqdm

        progress = tqdm(total=len(graphs) * len([b for b in backends if b != "numpy"]), unit="render",
                        leave=False)
    results = []
    files: dict[str, bytes] = {}
    try:
        for graph in graphs:
            result, images = conform_graph(graph, backends, size, out_dir, tolerance, progress, inputs,
                                           (meshes or {}).get(graph.name))
            results.append(result)
            files[f"{graph.name}/numpy.png"] = png_bytes(images["numpy"])
            for backend, image in images.items():
                if not backend.startswith("numpy"):
                    reference = images.get(f"numpy@{DEPTH_CONVENTION[backend]}", images["numpy"])
                    files[f"{graph.name}/{backend}.png"] = png_bytes(image)
                    files[f"{graph.name}/{backend}.diff.png"] = png_bytes(heat_map(reference, image))
    finally:
        if progress is not None:
            progress.close()
    report = {
        "watergraph": __version__,
        "size": list(size),
        "backends": backends,
        "ok": all(r.ok for r in results),
        "graphs": [_graph_dict(r) for r in results],
        **(extra or {}),
    }
    for name, data in files.items():
        write_bytes_atomically(os.path.join(out_dir, name), data)
    write_text_atomically(os.path.join(out_dir, "report.json"), json.dumps(report, indent=2, sort_keys=True,
                                                                          default=_json_default) + "\n")
    write_text_atomically(os.path.join(out_dir, "index.html"), render_html(report))
    return report


def _json_default(value: Any) -> Any:
    if isinstance(value, float) and not np.isfinite(value):
        return str(value)
    raise TypeError(type(value))


def _graph_dict(result: GraphResult) -> dict[str, Any]:
    return {
        "graph": result.graph,
        "source": result.source,
        "ok": result.ok,
        "tolerance": result.tolerance,
        "reference_image": result.reference_image,
        "reference_seconds": round(result.reference_seconds, 4),
        "inputs": [{"python": name, "javascript": js} for name, js in result.inputs.items()],
        "inputs_from_scene": result.from_scene,
        "backends": [
            {"backend": b.backend, "status": b.status, "seconds": round(b.seconds, 4),
             "metrics": {k: (v if not isinstance(v, float) or np.isfinite(v) else str(v))
                         for k, v in b.metrics.items()},
             "problems": b.problems, "image": b.image, "diff_image": b.diff_image, "note": b.note}
            for b in result.backends
        ],
    }


_html = jinja2.Environment(loader=jinja2.PackageLoader("watergraph.conformance", "templates"),
                           undefined=jinja2.StrictUndefined, autoescape=True)


def render_html(report: dict[str, Any]) -> str:
    return _html.get_template("index.html.j2").render(report=report)


def summary_lines(report: dict[str, Any]) -> list[str]:
    lines = []
    for graph in report["graphs"]:
        for b in graph["backends"]:
            m = b["metrics"]
            if b["status"] in ("pass", "fail"):
                flip = "n/a" if m.get("flip_mean") is None else f"{m['flip_mean']:.4f}"
                left_out = f" left out {m['unreliable_fraction']:.2%}" if "unreliable_fraction" in m else ""
                lines.append(f"{b['status']:<5} {graph['graph']:<22} {b['backend']:<16} "
                             f"max {m['max_abs'] * 255:6.2f}/255 over1 {m['fraction_over']:.4%} FLIP {flip}"
                             f"{left_out} {b['seconds']:.2f}s")
                lines.extend(f"        {problem}" for problem in b["problems"])
            else:
                lines.append(f"{b['status']:<5} {graph['graph']:<22} {b['backend']:<16} {b['note'].splitlines()[0]}")
    return lines


def run_conformance_cli(args: argparse.Namespace) -> int:
    from ..harness.given_inputs import user_inputs
    from ..harness.render import BACKENDS
    from ..loader import pick_graphs_and_hooks

    graphs, hooks = pick_graphs_and_hooks(args.file, args.graph)
    # what the user gives is checked against every picked graph, before sharding: an input the
    # graphs of another shard read is no typo
    given = user_inputs(args.file, args.inputs, args.texture, [compile_graph(g) for g in graphs],
                        hooks.get("CONFORMANCE_INPUTS"))
    shard, listed = getattr(args, "shard", None), len(graphs)
    extra = None
    if shard is not None:
        from .shard import shard_names

        chosen = shard_names([g.name for g in graphs], *shard)
        graphs = [g for g in graphs if g.name in chosen]
        extra = {"shard": f"{shard[0]}/{shard[1]}"}  # the report says which part of the file it covers
    meshes = conformance_meshes(graphs, hooks.get("CONFORMANCE_MESH"))
    backends = list(BACKENDS) if not args.backends else [b.strip() for b in args.backends.split(",") if b.strip()]
    unknown = [b for b in backends if b not in BACKENDS]
    if unknown:
        from ..errors import InputError

        raise InputError("unknown backend(s)", expected=", ".join(BACKENDS), found=", ".join(unknown))
    quiet, as_json = getattr(args, "quiet", False), getattr(args, "json", False)
    try:
        report = run_conformance(graphs, backends, args.size, args.out,
                                 show_progress=False if quiet or as_json else None, extra=extra, meshes=meshes,
                                 inputs=given)
    finally:
        from ..harness.browser import shutdown_browser

        shutdown_browser()
    if as_json:
        print(json.dumps(report, indent=2, sort_keys=True, default=_json_default))
        return 0 if report["ok"] else 1
    for line in summary_lines(report):
        if not quiet or not line.startswith("pass "):
            print(line)
    if not quiet:
        if shard is not None:
            print(f"shard {shard[0]}/{shard[1]}: {len(graphs)} of the file's {listed} graphs")
        print(f"report: {os.path.join(args.out, 'index.html')}")
    return 0 if report["ok"] else 1
