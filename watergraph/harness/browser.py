"""Browser renderers: raw WebGL2 and WebGPU pages, and three.js on both of its backends.

One headless Debian Chromium (``/usr/bin/chromium``, driven by Python playwright; never a
downloaded browser) is launched per process on first use and reused; pages come from a static
server on 127.0.0.1 (a free port) that serves the harness page, the pinned three.js from
``node_modules`` and the emitted TSL modules. A crashed or hung browser is restarted once with a
clear message; :func:`shutdown_browser` (also run at exit) leaves no process behind.

Row order, per API (normalised here, once): WebGL2 reads the framebuffer bottom row first and
takes texture rows bottom-first; WebGPU does both top-first. three.js reads render targets back
top-first on WebGPU and bottom-first on WebGL2 (``readRenderTargetPixelsAsync``); the data
textures the harness gives it are uploaded with the rows :data:`THREE_TEXTURE_ROWS` says, which
the convention-probe test pins down.
"""

from __future__ import annotations

import atexit
import base64
import contextlib
import functools
import hashlib
import http.server
import os
import secrets
import shutil
import sys
import tempfile
import threading
from collections.abc import Callable
from importlib.resources import files
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ..backends.glsl import GBUFFER_BUILTINS, emit_glsl_es
from ..backends.tsl import BUILTIN_DEFAULTS, camel_case, emit_tsl, factory_name, uniform_keys
from ..backends.validate import FULLSCREEN_VERTEX_300ES
from ..backends.wgsl import BINDING_LAYOUT, bindings, emit_wgsl
from ..builtins import BUILTINS
from ..errors import BackendUnavailable, WatergraphError
from ..program import Program
from ..tools import find_chromium, find_three
from ..types import Type
from .gpu import pack_uniforms, texture_arrays, texture_wraps, uniform_values
from .processes import Process, marked_process_tree

CHROMIUM = os.environ.get("WATERGRAPH_CHROMIUM", "/usr/bin/chromium")
"""For scripts that launch Chromium themselves (bench/); the harness uses tools.find_chromium()."""
CHROMIUM_FLAGS = [
    "--headless=new", "--no-sandbox", "--enable-unsafe-webgpu", "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader", "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--no-first-run",
    # Without these two, a WebGPU canvas that has presented a frame breaks every later GPU read-back
    # in the page ("A valid external Instance reference no longer exists"): the browser demo needs both.
    "--enable-features=Vulkan", "--use-vulkan=swiftshader",
]
SESSION_MARKER = "WATERGRAPH_BROWSER_SESSION"
"""The environment variable a session's Chromium is launched with, set to the session's own token, by
which :meth:`BrowserSession.processes` finds that Chromium's processes and no other browser's."""
WEB_DIR = Path(__file__).parent / "web"
RENDER_TIMEOUT_MS = 120_000
THREE_TEXTURE_ROWS = {"three-webgl2": "top-first", "three-webgpu": "top-first"}
"""How the harness orders rows of the DataTextures it hands three.js (see the probe test)."""


def _b64(array: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(array).tobytes()).decode("ascii")


class _Handler(http.server.SimpleHTTPRequestHandler):
    """Static files from four roots: /harness, /nodes (the node library), /three (node_modules/three), /jobs."""

    roots: ClassVar[dict[str, Path]] = {}

    def translate_path(self, path: str) -> str:
        clean = path.split("?", 1)[0].split("#", 1)[0]
        for prefix, root in self.roots.items():
            if clean.startswith(prefix + "/"):
                relative = Path(clean[len(prefix) + 1:])
                if ".." in relative.parts:
                    return str(root / "__forbidden__")
                return str(root / relative)
        return str(WEB_DIR / "__missing__")

    def end_headers(self) -> None:
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, format: str, *args: Any) -> None:  # quiet: tests read stdout
        pass


class BrowserSession:
    """A static server, a playwright driver, one Chromium and one harness page."""

    def __init__(self) -> None:
        chromium = find_chromium()
        try:
            from playwright.sync_api import sync_playwright
        except ImportError:
            raise BackendUnavailable("playwright is not installed", expected="the playwright Python package",
                                     found="no module", hint="pip install 'watergraph[render]'") from None
        # The raw WebGL2 / WebGPU pages need no three.js: it is served when found and asked for
        # only by the three.js renders (three_backends_ready).
        try:
            self.three: Path | None = find_three()
        except BackendUnavailable as missing:
            self.three, self.three_missing = None, missing
        self.jobs = Path(tempfile.mkdtemp(prefix="wg-jobs-"))
        # /nodes: the node library's folder, so the pages import its three.js helpers (hull_mask.js) from
        # where users get them and the harness tests the shipped helper, not a copy.
        roots = {"/harness": WEB_DIR, "/nodes": Path(str(files("watergraph.nodes"))), "/jobs": self.jobs,
                 **({"/three": self.three} if self.three else {})}
        handler = type("Handler", (_Handler,), {"roots": roots})
        self.server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(handler))
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self.thread.start()
        self.console: list[str] = []
        self.token = secrets.token_hex(16)
        self.playwright = sync_playwright().start()
        try:
            self.browser = self.playwright.chromium.launch(executable_path=chromium, args=CHROMIUM_FLAGS,
                                                           headless=True,
                                                           env={**os.environ, SESSION_MARKER: self.token})
            self.page = self.browser.new_page()
            self.page.on("console", lambda m: self.console.append(f"{m.type}: {m.text}"))
            self.page.on("pageerror", lambda e: self.console.append(f"pageerror: {e}"))
            self.page.goto(f"{self.origin}/harness/index.html")
            self.page.wait_for_function("window.wgReady === true", timeout=30_000)
        except Exception:
            self.close()
            raise

    def processes(self) -> set[Process]:
        """The live processes of this session's Chromium (the browser and all it started)."""
        return marked_process_tree(SESSION_MARKER, self.token)

    @property
    def origin(self) -> str:
        return f"http://127.0.0.1:{self.server.server_port}"

    def call(self, function: str, job: dict[str, Any]) -> dict[str, Any]:
        self.console.clear()
        script = f"""async (job) => {{
            const timeout = new Promise((_, reject) => setTimeout(() => reject(new Error('timed out after
                {RENDER_TIMEOUT_MS} ms')), {RENDER_TIMEOUT_MS}));
            return await Promise.race([window.{function}(job), timeout]);
        }}""".replace("\n                ", " ")
        return self.page.evaluate(script, job)

    def publish(self, text: str, suffix: str) -> str:
        """Serve ``text`` under /jobs (content-addressed, so a changed module is a new URL)."""
        name = hashlib.sha256(text.encode()).hexdigest()[:16] + suffix
        path = self.jobs / name
        if not path.exists():
            path.write_text(text)
        return f"{self.origin}/jobs/{name}"

    def publish_folder(self, texts: dict[str, str]) -> str:
        """Serve several files side by side under /jobs (a module and the modules it imports by
        relative path); returns the folder's URL, ending in ``/``. Content-addressed like :meth:`publish`."""
        digest = hashlib.sha256()
        for name in sorted(texts):
            digest.update(name.encode() + b"\0" + texts[name].encode() + b"\0")
        folder = self.jobs / digest.hexdigest()[:16]
        if not folder.exists():
            partial = Path(tempfile.mkdtemp(dir=self.jobs))  # renamed when whole: no half-written folder
            for name, text in texts.items():
                (partial / name).write_text(text)
            partial.rename(folder)
        return f"{self.origin}/jobs/{folder.name}/"

    def close(self) -> None:
        for closer in (lambda: self.browser.close(), lambda: self.playwright.stop(), self.server.shutdown,
                       self.server.server_close):
            with contextlib.suppress(Exception):
                closer()
        shutil.rmtree(self.jobs, ignore_errors=True)


_session: BrowserSession | None = None
_lock = threading.Lock()


def session() -> BrowserSession:
    global _session
    with _lock:
        if _session is None:
            try:
                _session = BrowserSession()
            except BackendUnavailable:
                raise
            except Exception as error:
                raise BackendUnavailable("headless Chromium did not start", expected="chromium with the harness "
                                         "flags", found=f"{type(error).__name__}: {error}") from None
        return _session


def shutdown_browser() -> None:
    """Close the browser, the driver and the server (idempotent)."""
    global _session
    with _lock:
        if _session is not None:
            _session.close()
            _session = None


atexit.register(shutdown_browser)


def _call_with_restart(function: str, job_for: Callable[[BrowserSession], dict[str, Any]], backend: str
                       ) -> dict[str, Any]:
    """Run a render; if the browser crashed or hung, restart it once and say so."""
    for attempt in (1, 2):
        current = session()
        try:
            return current.call(function, job_for(current))
        except BackendUnavailable:
            raise
        except Exception as error:
            text = str(error)
            console = "\n".join(current.console[-20:])
            crashed = "Target crashed" in text or "closed" in text or "timed out" in text
            if crashed and attempt == 1:
                print(f"watergraph: the browser failed during a {backend} render ({text.splitlines()[0]}); "
                      "restarting it once", file=sys.stderr)  # stdout stays the results (--json)
                shutdown_browser()
                continue
            unavailable = any(s in text for s in ("is not available", "no adapter", "started its"))
            kind = BackendUnavailable if unavailable else RenderError
            raise kind(f"{backend} render failed", expected="a rendered image",
                       found=text.splitlines()[0] + (f"\n  console:\n{console}" if console else "")) from None
    raise AssertionError("unreachable")


class RenderError(WatergraphError):
    """A browser backend ran but the render failed (compile error, validation error, exception)."""


def _pixels(result: dict[str, Any], size: tuple[int, int]) -> np.ndarray:
    width, height = size
    image = np.frombuffer(base64.b64decode(result["pixels"]), dtype=np.float32).reshape(height, width, 4)
    if result["rowOrder"] == "bottom-first":
        image = image[::-1]
    return np.ascontiguousarray(image)


def _gl_uniforms(program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> list[dict[str, Any]]:
    types = {u.name: u.type for u in program.uniforms}
    types.update({f"wg_{b}": BUILTINS[b] for b in BUILTINS})
    result = []
    for name, value in uniform_values(program, inputs, size).items():
        type_ = types[name]
        flat = np.asarray(value, dtype=np.float64)
        flat = flat.T.reshape(-1) if type_.kind == "matrix" else flat.reshape(-1)
        if flat.size == 1 and type_.components > 1:
            flat = np.repeat(flat, type_.components)
        entry: dict[str, Any] = {"name": name, "type": type_.name, "value": [float(v) for v in flat]}
        if type_.kind == "array":
            entry["length"] = type_.size  # set with uniform{N}fv, N = len(value) / length
        result.append(entry)
    return result


def three_uniform_value(type_: Type, value: Any) -> list[Any]:
    """A uniform's value as the three.js pages set it: flat components (matrices column-major), or
    for a uniform array one list of components per element (``node.array[k]``)."""
    array = np.asarray(value, dtype=np.float64)
    if type_.kind == "array":
        return [[float(v) for v in row] for row in array.reshape(type_.size, -1)]
    flat = array.T.reshape(-1) if type_.kind == "matrix" else array.reshape(-1)
    if flat.size == 1 and type_.components > 1:
        flat = np.repeat(flat, type_.components)
    return [float(v) for v in flat]


def render_webgl2(program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> np.ndarray:
    def job(_: BrowserSession) -> dict[str, Any]:
        wraps = texture_wraps(program)
        textures = [{"name": name, "kind": kind, "width": data.shape[1], "height": data.shape[0],
                     "wrap": wraps[name], "data": _b64(data[::-1])}
                    for name, (kind, data) in texture_arrays(program, inputs).items()]
        return {"vertex": FULLSCREEN_VERTEX_300ES, "fragment": emit_glsl_es(program), "width": size[0],
                "height": size[1], "uniforms": _gl_uniforms(program, inputs, size), "textures": textures}

    return _pixels(_call_with_restart("wgRenderWebGL2", job, "chromium-webgl2"), size)


def render_webgpu(program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> np.ndarray:
    def job(_: BrowserSession) -> dict[str, Any]:
        textures = {name: {"kind": kind, "width": data.shape[1], "height": data.shape[0], "data": _b64(data)}
                    for name, (kind, data) in texture_arrays(program, inputs).items()}
        return {"wgsl": emit_wgsl(program), "width": size[0], "height": size[1],
                "uniforms": base64.b64encode(pack_uniforms(program, inputs, size)).decode("ascii"),
                "bindings": [{"binding": b.binding, "kind": b.kind, "name": b.name,
                              "wrap": texture_wraps(program).get(b.input_name, "clamp")} for b in bindings(program)],
                "bindingLayout": BINDING_LAYOUT, "textures": textures}

    return _pixels(_call_with_restart("wgRenderWebGPU", job, "chromium-webgpu"), size)


def _three_renderer(backend: str) -> Callable[[Program, dict[str, Any], tuple[int, int]], np.ndarray]:
    which = "webgl2" if backend == "three-webgl2" else "webgpu"
    flip_rows = THREE_TEXTURE_ROWS[backend] == "bottom-first"

    def render(program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> np.ndarray:
        def job(current: BrowserSession) -> dict[str, Any]:
            if current.three is None:
                raise current.three_missing
            arrays = texture_arrays(program, inputs)
            wraps = texture_wraps(program)
            textures = {name: {"kind": kind, "width": data.shape[1], "height": data.shape[0], "wrap": wraps[name],
                               "data": _b64(data[::-1] if flip_rows else data)}
                        for name, (kind, data) in arrays.items()}
            parameters = three_parameters(program, inputs, size)
            values = uniform_values(program, inputs, size)
            uniforms = {}
            keys = uniform_keys([u.name for u in program.uniforms])
            for u in program.uniforms:
                uniforms[keys[u.name]] = three_uniform_value(u.type, values[u.name])
            return {"backend": which, "module": current.publish(emit_tsl(program), ".tsl.js"),
                    "factory": factory_name(program.name), "width": size[0], "height": size[1],
                    "textures": textures, "parameters": parameters, "uniforms": uniforms}

        return _pixels(_call_with_restart("wgRenderThree", job, backend), size)

    return render


def three_parameters(program: Program, inputs: dict[str, Any], size: tuple[int, int]) -> dict[str, Any]:
    """The TSL factory's arguments the page builds (``threeParameters`` in ``web/common.js``): every
    texture, and each builtin that three.js would otherwise take from its own camera or clock, as
    the value the other backends receive."""
    parameters: dict[str, Any] = {camel_case(t.name): {"texture": t.name} for t in program.textures}
    values = uniform_values(program, inputs, size)
    for builtin in program.builtins:
        if builtin not in BUILTIN_DEFAULTS or (f"wg_{builtin}" not in values and builtin not in GBUFFER_BUILTINS):
            continue  # a mesh attribute, or a value three.js derives per pixel
        parameter = BUILTIN_DEFAULTS[builtin][0]
        if builtin in GBUFFER_BUILTINS:
            parameters[parameter] = {"gbuffer": f"wg_{builtin}_map"}
        elif BUILTINS[builtin].kind == "matrix":
            parameters[parameter] = {"matrix": [float(v) for v in values[f"wg_{builtin}"].T.reshape(-1)]}
        elif builtin in ("time", "camera_near", "camera_far"):
            parameters[parameter] = {"float": float(values[f"wg_{builtin}"].reshape(-1)[0])}
        elif builtin == "camera_position":
            parameters[parameter] = {"vector": [float(v) for v in values["wg_camera_position"].reshape(-1)]}
    return parameters


def browser_renderer(backend: str) -> Callable[[Program, dict[str, Any], tuple[int, int]], np.ndarray]:
    if backend == "chromium-webgl2":
        return render_webgl2
    if backend == "chromium-webgpu":
        return render_webgpu
    return _three_renderer(backend)
