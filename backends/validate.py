"""Run emitted files through their real compilers: glslang, moderngl (GL link), naga (wgpu), Node + three.

Each validator returns :class:`ValidationResult` s; a tool that this machine lacks raises
:class:`~watergraph.errors.BackendUnavailable` with what to install, never a silent pass.
:func:`validate_files` with ``report_missing=True`` (the CLI) turns each missing tool into an
"unavailable" result for the files it would have checked and runs the validators that are there.
"""

from __future__ import annotations

import functools
import json
import os
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from watergraph.errors import BackendUnavailable, InputError
from watergraph.tools import find_command, node_root, private_runtime_dir

NODE_TOOLS = Path(__file__).parent / "node_tools"
FULLSCREEN_VERTEX_330 = """#version 330 core
// A full-screen triangle from gl_VertexID: no vertex buffer needed.
void main() {
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
"""
FULLSCREEN_VERTEX_300ES = FULLSCREEN_VERTEX_330.replace("#version 330 core", "#version 300 es")
MESH_BUFFER_LAYOUT: list[dict[str, Any]] = [{"array_stride": 32, "step_mode": "vertex", "attributes": [
    {"format": "float32x3", "offset": 0, "shader_location": 0},
    {"format": "float32x3", "offset": 12, "shader_location": 1},
    {"format": "float32x2", "offset": 24, "shader_location": 2},
]}]
"""A material's mesh: one interleaved buffer, position (0), normal (1), uv (2), 32 bytes a vertex."""
VALIDATORS = ("glslang", "moderngl", "naga", "node-three", "node-three-frame")
"""Every validator by the name its results carry (``--only`` / ``--skip`` choose among them)."""


@dataclass(frozen=True)
class ValidationResult:
    path: str
    validator: str
    ok: bool
    message: str = ""
    available: bool = True  # False: the validator's tool is missing here (``message`` says which and the fix)


def glslang(path: str) -> ValidationResult:
    """glslangValidator on a .frag / .es.frag / .vert / .es.vert file (the #version line picks desktop or ES)."""
    tool = find_command("glslangValidator")
    stage = "vert" if path.endswith(".vert") else "frag"
    run = subprocess.run([tool, "-S", stage, path], capture_output=True, text=True, timeout=60)
    return ValidationResult(path, "glslang", run.returncode == 0, (run.stdout + run.stderr).strip())


@functools.cache
def gl_context() -> Any:
    """One standalone OpenGL context per process (EGL: headless, llvmpipe here, any GPU elsewhere)."""
    try:
        import moderngl

        return moderngl.create_standalone_context(require=330, backend="egl")  # type: ignore[arg-type]  # stub types each setting as a dict
    except Exception as error:
        raise BackendUnavailable("no OpenGL 3.3 context through EGL", expected="Mesa EGL (libegl1, "
                                 "libgl1-mesa-dri) or a GPU driver", found=f"{type(error).__name__}: {error}") from None


def moderngl_link(path: str) -> ValidationResult:
    """Compile and link a #version 330 fragment shader with its material's ``.vert`` beside it, else
    with the full-screen vertex shader."""
    ctx = gl_context()
    vertex = Path(path[: -len(".frag")] + ".vert")
    vertex_source = vertex.read_text() if vertex.exists() else FULLSCREEN_VERTEX_330
    try:
        with ctx:  # make it current again: other libraries (wgpu's GL probe) may have switched EGL contexts
            program = ctx.program(vertex_shader=vertex_source, fragment_shader=Path(path).read_text())
            program.release()
        return ValidationResult(path, "moderngl", True)
    except Exception as error:
        return ValidationResult(path, "moderngl", False, str(error))


@functools.cache
def wgpu_device() -> Any:
    """One wgpu device per process (Vulkan: lavapipe here, any GPU elsewhere)."""
    private_runtime_dir()  # no libwayland complaint from wgpu's EGL probe on a headless machine
    try:
        import wgpu

        adapter = wgpu.gpu.request_adapter_sync(power_preference="high-performance")
        if adapter is None:
            raise RuntimeError("no adapter")
        return adapter.request_device_sync()
    except Exception as error:
        raise BackendUnavailable("no wgpu device", expected="Vulkan (mesa-vulkan-drivers) or another wgpu backend",
                                 found=f"{type(error).__name__}: {error}") from None


def naga_pipeline(path: str) -> ValidationResult:
    """naga parses and validates the module, then a render pipeline is created from it."""
    device = wgpu_device()
    source = Path(path).read_text()
    try:
        module = device.create_shader_module(code=source)
        device.create_render_pipeline(
            layout="auto",
            vertex={"module": module, "entry_point": "wg_vertex",
                    "buffers": MESH_BUFFER_LAYOUT if "struct wg_Attributes" in source else []},
            fragment={"module": module, "entry_point": "wg_fragment", "targets": [{"format": "rgba32float"}]},
            primitive={"topology": "triangle-list"},
        )
        return ValidationResult(path, "naga", True)
    except Exception as error:
        return ValidationResult(path, "naga", False, str(error))


def node_tsl(paths: list[str]) -> list[ValidationResult]:
    """Import each module with the pinned three in Node, call its factory, build a NodeMaterial.

    The modules are loaded as ES modules whatever the nearest ``package.json`` says (``npm init -y``
    writes ``"type": "commonjs"``), and ``three`` resolves to the one :func:`find_three` found."""
    return _run_node_check("check_tsl.mjs", "node-three", paths)


def node_frame_tsl(paths: list[str]) -> list[ValidationResult]:
    """Import each frame module (``<frame>.frame.tsl.js``, its pass modules beside it) with the pinned
    three in Node and build the frame from every start with the targets its description names
    (``check_frame.mjs``); a frame module has no single pass's factory for :func:`node_tsl` to call."""
    return _run_node_check("check_frame.mjs", "node-three-frame", paths, timeout=300)


def is_frame_module(path: str) -> bool:
    """Whether ``path`` is a frame's three.js module: ``<frame>.frame.tsl.js`` beside its
    ``<frame>.frame.json`` (a pass named "frame" has the module ``<frame>.<index>.frame.tsl.js``)."""
    return path.endswith(".frame.tsl.js") and Path(path.removesuffix(".tsl.js") + ".json").exists()


def _run_node_check(script: str, validator: str, paths: list[str], timeout: int = 120) -> list[ValidationResult]:
    """One Node process running ``node_tools/<script>`` on ``paths``: one JSON line per file (a frame
    builds each of its passes several times: its batches get more time)."""
    node = find_command("node")
    root = node_root()
    env = dict(os.environ, WATERGRAPH_NODE_ROOT=root.as_uri() + "/")
    run = subprocess.run([node, str(NODE_TOOLS / script), *[os.path.abspath(p) for p in paths]],
                         capture_output=True, text=True, timeout=timeout, env=env)
    results = []
    by_file = {}
    for line in run.stdout.splitlines():
        if line.startswith("{"):
            entry = json.loads(line)
            by_file[entry["file"]] = entry
    for path in paths:
        entry = by_file.get(os.path.abspath(path))
        if entry is None:
            results.append(ValidationResult(path, validator, False, run.stderr.strip() or "no result"))
        else:
            results.append(ValidationResult(path, validator, bool(entry["ok"]), entry.get("message", "")))
    return results


def validate_files(paths: list[str], report_missing: bool = False,
                   validators: frozenset[str] | None = None) -> list[ValidationResult]:
    """Every validator that applies to each file, by suffix (only those in ``validators``, when given:
    a validator left out is not run, so its missing tool is no result at all).

    A missing tool raises BackendUnavailable, or with ``report_missing`` gives one unavailable
    result per file it would have checked while the other validators still run."""
    results: list[ValidationResult] = []
    tsl_files: list[str] = []
    frame_files: list[str] = []

    def run(validator: str, check: Any, path: Any) -> None:
        if validators is not None and validator not in validators:
            return
        try:
            outcome = check(path)
        except BackendUnavailable as error:
            if not report_missing:
                raise
            for one in path if isinstance(path, list) else [path]:
                results.append(ValidationResult(one, validator, False, str(error), available=False))
            return
        results.extend(outcome if isinstance(outcome, list) else [outcome])

    for path in sorted(paths):
        if path.endswith((".es.frag", ".vert")):
            run("glslang", glslang, path)
        elif path.endswith(".frag"):
            run("glslang", glslang, path)
            run("moderngl", moderngl_link, path)
        elif path.endswith(".wgsl"):
            run("naga", naga_pipeline, path)
        elif path.endswith(".tsl.js"):
            (frame_files if is_frame_module(path) else tsl_files).append(path)
    if tsl_files:
        run("node-three", node_tsl, tsl_files)
    if frame_files:
        run("node-three-frame", node_frame_tsl, frame_files)
    return results


def validate_directory(directory: str, report_missing: bool = False,
                       validators: frozenset[str] | None = None) -> list[ValidationResult]:
    """:func:`validate_files` on the emitted files of ``directory``; a choice of ``validators`` that
    checks none of them is an error, not a pass of nothing."""
    paths = [str(p) for p in Path(directory).iterdir() if p.name.endswith((".frag", ".vert", ".wgsl", ".tsl.js"))]
    if not paths:
        raise BackendUnavailable(f"no emitted files in {directory}", expected="*.frag, *.es.frag, *.wgsl, *.tsl.js",
                                 found="none")
    results = validate_files(paths, report_missing, validators)
    if not results:
        raise InputError(f"no emitted file in {directory} is checked by {', '.join(sorted(validators or ()))}",
                         expected="a validator for one of its files (*.frag: glslang, moderngl; *.es.frag, *.vert: "
                         "glslang; *.wgsl: naga; *.tsl.js: node-three, node-three-frame)",
                         found=", ".join(sorted({Path(p).name for p in paths})[:8]))
    return results


def validate_sources(sources: dict[str, str], stem: str = "shader") -> list[ValidationResult]:
    """Validate in-memory sources keyed by target name (writes them to a scratch folder)."""
    from .registry import TARGETS

    with tempfile.TemporaryDirectory(prefix="wg-validate-") as scratch:
        paths = []
        for target, text in sources.items():
            path = os.path.join(scratch, stem + TARGETS[target].suffix)
            Path(path).write_text(text)
            paths.append(path)
        return validate_files(paths)
