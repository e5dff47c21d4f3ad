"""A stock Vite + TypeScript app uses a `watergraph package` output as an npm package would be used.

The app (``tests/vite_app``: its dependencies from the npm registry, pinned by its lock file) is
copied to a temporary folder, ``npm ci`` installs it, ``watergraph package`` writes the package
into it and ``npm install --no-save ./water-shaders`` adds it; then ``tsc --strict`` type-checks
the app against the package's declarations and ``@types/three``, ``vite build`` bundles it, and
Chromium renders the bundle on both three.js backends with no console error or warning. The
rendered row is checked against its formula: tint * gain * (i + 0.5) / width.

Tree shaking: the app imports one of the package's two factories, so the other leaves none of its
strings in the bundle; and a module bundled for ``THREE_VERSION`` alone (no ``sideEffects`` flag
to help: the top-level helpers must be pure) gives the same bytes as the version string alone.
"""

from __future__ import annotations

import functools
import http.server
import re
import shutil
import subprocess
import sys
import threading

import numpy as np
import pytest

from watergraph.errors import BackendUnavailable

from .conftest import ROOT, need

APP = ROOT / "tests" / "vite_app"
WIDTH = 64
TINT, GAIN = np.array([0.2, 0.6, 0.9]), 0.5
# Float32 render targets on both backends: the ramp is a product of three float32 values, exact to
# about 1e-7; 1e-4 is far below one 8-bit step (3.9e-3) and far above rounding.
TOLERANCE = 1e-4


def npm() -> str:
    found = shutil.which("npm")
    if found is None:
        raise BackendUnavailable("npm is not installed", hint="apt-get install npm")
    return found


def run(command: list[str], cwd, timeout: int = 300) -> str:
    result = subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    assert result.returncode == 0, f"{' '.join(command)}\n{result.stdout}\n{result.stderr}"
    return result.stdout


@pytest.fixture(scope="module")
def app(tmp_path_factory):
    npm_command = need(npm, "npm")
    folder = tmp_path_factory.mktemp("vite") / "app"
    shutil.copytree(APP, folder, ignore=shutil.ignore_patterns("node_modules", "dist", "__pycache__"))
    run([npm_command, "ci", "--no-audit", "--no-fund"], folder)
    run([sys.executable, "-m", "watergraph", "package", "shaders.py", str(ROOT / "examples" / "mirror_lake.py"),
         "--out", "water-shaders"], folder)
    run([npm_command, "install", "--no-save", "--no-audit", "--no-fund", "./water-shaders"], folder)
    return folder


def test_the_app_type_checks_and_builds_without_the_unused_factory(app):
    run([str(app / "node_modules" / ".bin" / "tsc"), "--noEmit", "-p", "."], app)
    run([str(app / "node_modules" / ".bin" / "vite"), "build", "--logLevel", "warn"], app)
    bundle = "".join(p.read_text() for p in (app / "dist" / "assets").glob("*.js"))
    assert re.search(r"[`'\"]wg_tint_color[`'\"]", bundle)  # the used factory, its uniform named in three.js
    assert "createMirrorLake" not in bundle and "the texture node" not in bundle and "distortion_strength" \
        not in bundle  # the unused factory: nothing


def strip_imports(code: str) -> str:
    """The bundle less its (external) import statements and the bundler's file-name comments."""
    code = "\n".join(line for line in code.splitlines() if not line.startswith("//"))
    return re.sub(r"import\s*(?:[^;\"']*?from\s*)?[\"'][^\"']+[\"'];?", "", code).strip()


def test_an_unused_factory_leaves_zero_bytes(app):
    shutil.copy(app / "water-shaders" / "mirror_lake.tsl.js", app / "mirror_lake.tsl.js")
    entries = {"module": "import { THREE_VERSION } from '../mirror_lake.tsl.js';\nconsole.log( THREE_VERSION );\n",
               "literal": "console.log( '0.187.0' );\n"}
    for folder, code in entries.items():
        (app / folder).mkdir()
        (app / folder / "entry.js").write_text(code)
    node = shutil.which("node") or "node"
    shaken = strip_imports(run([node, "shake.mjs", "module/entry.js"], app))
    baseline = strip_imports(run([node, "shake.mjs", "literal/entry.js"], app))
    assert shaken == baseline and len(baseline.encode()) < 40, (shaken, baseline)


@pytest.fixture(scope="module")
def served(app):
    if not (app / "dist" / "index.html").exists():
        run([str(app / "node_modules" / ".bin" / "vite"), "build", "--logLevel", "warn"], app)
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(app / "dist"))
    handler.log_message = lambda *args: None  # type: ignore[attr-defined]
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_port}"
    server.shutdown()
    server.server_close()


@pytest.mark.browser
@pytest.mark.parametrize("backend", ["webgpu", "webgl2"])
def test_the_bundle_renders_the_formula_on_both_three_backends(served, backend):
    from watergraph.harness.browser import session

    browser = need(session, "Chromium").browser
    page = browser.new_page()
    messages: list[str] = []
    page.on("console", lambda m: messages.append(f"{m.type}: {m.text}") if m.type in ("error", "warning") else None)
    page.on("pageerror", lambda e: messages.append(f"pageerror: {e}"))
    try:
        page.goto(f"{served}/?backend={backend}")
        page.wait_for_function("window.appResult !== undefined", timeout=120_000)
        result = page.evaluate("window.appResult")
    finally:
        page.close()
    assert "error" not in result, result
    assert messages == []
    assert result["backend"] == backend and result["version"] == "0.187.0"
    pixels = np.array(result["pixels"]).reshape(WIDTH, 4)
    expected = TINT * GAIN * ((np.arange(WIDTH) + 0.5) / WIDTH)[:, None]
    assert np.abs(pixels[:, :3] - expected).max() <= TOLERANCE
    assert np.all(pixels[:, 3] == 1.0)
