"""The browser demo (``examples/web``): build its generated shaders, serve it, take its screenshots.

``watergraph serve examples/`` compiles the example graphs into ``examples/web/generated/`` (every
target, plus a manifest the raw-shader panel reads: uniform layout, bindings, inputs) and serves
the page on 127.0.0.1 with three.js from the pinned ``node_modules``. ``watergraph serve`` alone
serves the examples watergraph ships (``watergraph.examples``): their page is copied into a site
folder of the user's (``--site``, default ``watergraph-web``), never built inside the install.
"""

from __future__ import annotations

import functools
import http.server
import json
import os
import sys
import threading
import time
from pathlib import Path
from typing import Any

from .backends.clike import uniform_builtins
from .backends.validate import FULLSCREEN_VERTEX_300ES
from .backends.wgsl import BINDING_LAYOUT, bindings, uniform_layout
from .builtins import BUILTINS
from .emit import compile_to_files
from .errors import InputError
from .files import write_text_atomically
from .ir import Graph, Material
from .passes import compile_graph
from .tools import find_three

HARNESS_WEB = Path(__file__).resolve().parent / "harness" / "web"
DEMO_GRAPHS = ("mirror_lake.py", "ssr_pond.py")
DEMO_MATERIALS = ("boat.py", "harbour.py")  # a material (vertex stage) and its CPU_FUNCTIONS for the js target
DEMO_FRAMES = ("lake_frame.py",)
WATERS = ("mirror", "ssr", "boat", "harbour")
POSTS = ("msaa", "fxaa")
"""Post-processing toggles: MSAA on the scene pass, then fog; or a single-sampled scene, fog, FXAA."""
THREE_BACKENDS = ("webgpu", "webgl2")
DEMO_TIME = 1.25


def manifest(graph: Graph | Material) -> dict[str, Any]:
    """What the raw-shader panel needs to feed the emitted GLSL ES / WGSL by itself."""
    from .backends.tsl import factory_name, uniform_keys

    program = compile_graph(graph)
    keys = uniform_keys([u.name for u in program.uniforms])
    fields, struct_size = uniform_layout(program)
    types = {u.name: u.type.name for u in program.uniforms}
    types.update({f"wg_{name}": type_.name for name, type_ in BUILTINS.items()})
    return {
        "graph": graph.name,
        "factory": factory_name(graph.name),
        "textures": [{"name": t.name, "kind": t.kind} for t in program.textures],
        "builtins": program.builtins,
        "uniformBuiltins": uniform_builtins(program),
        "uniforms": [{"name": u.name, "key": keys[u.name], "type": u.type.name, "default": list(u.default)}
                     for u in program.uniforms],
        # uniform arrays: element count (values are flat components; WGSL gives each element 16 bytes)
        "lengths": {u.name: u.type.size for u in program.uniforms if u.type.kind == "array"},
        "types": types,
        "vertex": FULLSCREEN_VERTEX_300ES,
        "wgsl": {
            "fields": [{"name": f.name, "type": f.type.name, "offset": f.offset} for f in fields],
            "size": struct_size,
            "bindings": [{"binding": b.binding, "kind": b.kind, "name": b.name} for b in bindings(program)],
            "bindingLayout": BINDING_LAYOUT,
        },
    }


PAGE_SUFFIXES = (".html", ".js", ".png")


def build_site(examples_dir: str | os.PathLike[str], site_dir: str | os.PathLike[str] | None = None) -> Path:
    """Compile the example graphs into ``<site>/generated``; returns the site folder.

    The site is ``<examples>/web`` itself by default; given ``site_dir``, the page's files
    (``web/*.html``, ``web/*.js``, ``web/*.png``) are copied there first, so an installed package is only read."""
    from .files import write_bytes_atomically
    from .loader import pick_graphs

    examples = Path(examples_dir)
    page = examples / "web"
    if not (page / "index.html").exists():
        raise InputError(f"no demo page in {page}", expected="index.html", found="nothing")
    site = page if site_dir is None else Path(site_dir)
    if site.resolve() != page.resolve():
        for source in sorted(page.iterdir()):
            if source.is_file() and source.suffix in PAGE_SUFFIXES:
                write_bytes_atomically(str(site / source.name), source.read_bytes())
    generated = site / "generated"
    for name in DEMO_GRAPHS:
        for graph in pick_graphs(str(examples / name), None):
            compile_to_files(graph, "all", str(generated))
            write_text_atomically(generated / f"{graph.name}.manifest.json",
                                  json.dumps(manifest(graph), indent=1, sort_keys=True) + "\n")
    for name in DEMO_MATERIALS:
        build_material_example(examples / name, generated)
    for name in DEMO_FRAMES:
        write_frame_files(examples / name, generated)
    write_node_helpers(generated)
    return site


def write_node_helpers(generated: Path) -> list[Path]:
    """Copy the node library's hand-written three.js helpers (``watergraph/nodes/*.js`` and their
    ``.d.ts``, e.g. the clipmap mesh) beside the generated modules, so the page imports them from
    ``./generated/`` as an app imports them from its own folder."""
    from importlib.resources import files

    written = []
    for helper in sorted(files("watergraph.nodes").iterdir(), key=lambda entry: entry.name):
        if helper.name.endswith((".js", ".d.ts")):
            write_text_atomically(generated / helper.name, helper.read_text(encoding="utf-8"))
            written.append(generated / helper.name)
    return written


def build_material_example(path: Path, generated: Path) -> None:
    """A material example: its stage files, and its ``CPU_FUNCTIONS`` as ``<stem>.js`` + ``.d.ts``."""
    import runpy

    from .backends.js import write_js_module
    from .loader import pick_graphs

    for material in pick_graphs(str(path), None):
        compile_to_files(material, "all", str(generated))
    sys.path.insert(0, str(path.parent))
    try:
        functions = runpy.run_path(str(path), run_name="__watergraph__").get("CPU_FUNCTIONS", [])
    finally:
        sys.path.remove(str(path.parent))
    if functions:
        write_js_module(functions, str(generated / f"{path.stem}.js"))


def write_frame_files(path: Path, out_dir: Path) -> None:
    """Emit every frame (``wg.frame``) a Python file defines: one shader per pass, the chain files."""
    import runpy

    from .backends.frame_emit import emit_frame
    from .frame import Frame

    frames = [value for value in runpy.run_path(str(path)).values() if isinstance(value, Frame)]
    if not frames:
        raise InputError(f"no frame in {path}", expected="a wg.frame(...) at module level", found="none")
    for frame in frames:
        for file_name, text in emit_frame(frame).items():
            write_text_atomically(out_dir / file_name, text)


class _SiteHandler(http.server.SimpleHTTPRequestHandler):
    """The site at /, three.js at /three/, the render harness at /harness/ (127.0.0.1 only)."""

    site: Path = Path()
    three: Path = Path()

    def translate_path(self, path: str) -> str:
        clean = path.split("?", 1)[0].split("#", 1)[0]
        for prefix, root in (("/three/", self.three), ("/harness/", HARNESS_WEB)):
            if clean.startswith(prefix):
                relative = Path(clean[len(prefix):])
                return str(root / relative) if ".." not in relative.parts else str(root / "__forbidden__")
        relative = Path(clean.lstrip("/") or "index.html")
        return str(self.site / relative) if ".." not in relative.parts else str(self.site / "__forbidden__")

    def end_headers(self) -> None:
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, format: str, *args: Any) -> None:
        pass


def start_server(site: Path, port: int = 0) -> http.server.ThreadingHTTPServer:
    three = find_three()
    handler = type("SiteHandler", (_SiteHandler,), {"site": site, "three": three})
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), functools.partial(handler))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def serve(examples_dir: str | None, port: int, site_dir: str | None = None) -> int:
    """Build the site (the shipped examples into ``site_dir`` or ``watergraph-web`` when ``examples_dir``
    is None) and serve it until interrupted."""
    from .loader import shipped_examples

    if examples_dir is None:
        site = build_site(shipped_examples(), site_dir or "watergraph-web")
    else:
        site = build_site(examples_dir, site_dir)
    server = start_server(site, port)
    print(f"serving {site} at http://127.0.0.1:{server.server_port}/  (Ctrl-C to stop)")
    print(f"  e.g. http://127.0.0.1:{server.server_port}/?water=ssr&backend=webgl2")
    sys.stdout.flush()
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        server.shutdown()
    return 0


def load_view(page: Any, origin: str, water: str, backend: str, raw: bool = True, post: str = "none"
              ) -> dict[str, Any]:
    """Open one view with frozen time and wait until it rendered (or failed); returns window.wgDemo."""
    messages: list[str] = []

    def on_console(message: Any) -> None:
        if message.type in ("error", "warning"):
            messages.append(f"{message.type}: {message.text}")

    page.on("console", on_console)
    page.on("pageerror", lambda error: messages.append(f"pageerror: {error}"))
    page.set_viewport_size({"width": 1320, "height": 480})
    page.goto(f"{origin}/?water={water}&backend={backend}&time={DEMO_TIME}&raw={1 if raw else 0}&post={post}")
    page.wait_for_function("window.wgDemo && (window.wgDemo.ready || window.wgDemo.errors.length > 0)",
                           timeout=120_000)
    state = page.evaluate("({ ...window.wgDemo, rerender: undefined })")
    state["console"] = messages
    return state


def build_and_screenshot(out_dir: str) -> bool:
    """For ``make demo``: build the site from the shipped examples into ``<out>/site``, then screenshot
    each water on each three.js backend into ``out``."""
    from .harness.browser import session, shutdown_browser
    from .loader import shipped_examples

    site = build_site(shipped_examples(), os.path.join(out_dir, "site"))
    server = start_server(site)
    origin = f"http://127.0.0.1:{server.server_port}"
    os.makedirs(out_dir, exist_ok=True)
    ok = True
    try:
        browser = session().browser
        for water in WATERS:
            for backend in THREE_BACKENDS:
                page = browser.new_page()
                try:
                    state = load_view(page, origin, water, backend)
                    path = os.path.join(out_dir, f"{water}-{backend}.png")
                    page.screenshot(path=path, full_page=True)
                    problems = state["errors"] + state["console"]
                    ok = ok and not problems
                    first = state.get("firstFrameMs", 0)
                    raw = state.get("raw", {}).get("milliseconds", 0)
                    note = f"\n          problems: {problems}" if problems else ""
                    print(f"web demo  {water:<6} on three.js {backend:<6}: first frame {first:.0f} ms, raw panel "
                          f"{raw:.0f} ms, screenshot {path}{note}")
                finally:
                    page.close()
    finally:
        server.shutdown()
        shutdown_browser()
    print(f"web demo: watergraph serve  (screenshots in {out_dir}, the page in {site})")
    return ok
