"""Render a frame through its generated three.js chain module (``.frame.tsl.js``), in the browser.

The chain harness (:mod:`.chain`) renders each pass on its own and wires the images in Python: that
proves every pass's shader on every backend. An application instead imports the chain module, in
which three.js wires the passes (``convertToTexture`` into RGBA8 targets) and renders the
intermediate targets itself; this renders that module, so what it proves is the module's own
wiring: the order of the passes, which target each one reads, the targets' format and size.

The module takes the application's targets and a camera, not per-draw values, so a pass that reads
``time`` (three's clock) or a G-buffer builtin (three's own) cannot be given the reference's value:
such passes are refused here; ``start`` skips them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..backends.frame_emit import emit_frame, frame_factory_name, frame_uniform_keys
from ..backends.glsl import GBUFFER_BUILTINS
from ..errors import InputError
from ..frame import PREVIOUS_COLOR, Frame
from ..naming import file_stem
from ..passes import compile_graph
from .browser import THREE_TEXTURE_ROWS, BrowserSession, _b64, _call_with_restart, _pixels, three_uniform_value
from .chain import pass_inputs
from .gpu import texture_arrays, texture_wraps, uniform_values
from .render import DEPTH_CONVENTION, Inputs, inputs_in_convention

THREE_FRAME_BACKENDS = ("three-webgl2", "three-webgpu")
INPUT_KEY = "(input)"
"""The job's name for the image the first pass reads as frame_color (not an identifier: no target's)."""
_CAMERA = {"projection": "wg_projection", "inverseProjection": "wg_inverse_projection", "view": "wg_view",
           "inverseView": "wg_inverse_view"}
_IDENTITY = [1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0]


def render_frame_module(frame: Frame, backend: str, inputs: Inputs = None, size: tuple[int, int] = (256, 256),
                        start: str | None = None, previous: np.ndarray | None = None) -> np.ndarray:
    """The frame's final image on ``backend`` (a three.js one) through its chain module.

    ``inputs`` feeds the application targets and uniforms as for :func:`.chain.render_frame` (None:
    the fixture scene); ``start`` names the first pass to run, which then reads ``previous`` (any
    image; stored as RGBA8, as the chain harness stores it) as its frame_color.
    """
    if backend not in THREE_FRAME_BACKENDS:
        raise InputError("a frame module renders on three.js", expected=", ".join(THREE_FRAME_BACKENDS),
                         found=backend)
    names = [p.graph.name for p in frame.passes]
    first = 0 if start is None else names.index(start)
    if first > 0 and previous is None:
        raise InputError(f"frame '{frame.name}' started at '{start}' needs the image its frame_color reads",
                         expected="previous=an image", found="None")
    programs = [compile_graph(p.graph) for p in frame.passes]
    frame_keys = frame_uniform_keys(programs)
    convention = DEPTH_CONVENTION[backend]
    flip_rows = THREE_TEXTURE_ROWS[backend] == "bottom-first"
    textures: dict[str, dict[str, Any]] = {}
    targets: dict[str, str] = {}
    uniforms: dict[str, list[Any]] = {}
    camera: dict[str, Any] = {key: list(_IDENTITY) for key in _CAMERA} | {"position": [0.0, 0.0, 0.0],
                                                                           "near": 0.1, "far": 100.0}
    for index in range(first, len(programs)):
        program, frame_pass = programs[index], frame.passes[index]
        unsupported = sorted(b for b in program.builtins if b == "time" or b in GBUFFER_BUILTINS)
        if unsupported:
            raise InputError(f"pass '{frame_pass.graph.name}' reads {', '.join(unsupported)}, which the frame "
                             "module takes from three.js", expected="a pass reading targets, uniforms and the camera",
                             found=", ".join(unsupported), hint="start the frame after it")
        # a later pass's frame_color is the module's own render: a stand-in passes the input checks
        stand_in = np.zeros((size[1], size[0], 4), np.float32)
        offered = pass_inputs(inputs, previous if index == first else stand_in)
        # what render() hands a backend: checked, colour textures quantised to 8 bits
        given = inputs_in_convention(program, convention, size, offered)
        arrays = texture_arrays(program, given)
        wraps = texture_wraps(program)
        for texture in program.textures:
            if texture.name == PREVIOUS_COLOR and index > first:
                continue  # the module's own render of the pass before
            key = INPUT_KEY if texture.name == PREVIOUS_COLOR else frame_pass.reads[texture.name]
            kind, data = arrays[texture.name]
            textures[key] = {"kind": kind, "width": data.shape[1], "height": data.shape[0],
                             "wrap": wraps[texture.name], "data": _b64(data[::-1] if flip_rows else data)}
            if key != INPUT_KEY:
                targets[key] = key
        values = uniform_values(program, given, size)
        for u in program.uniforms:  # set once for the frame (frame.uniforms): every pass's node follows
            uniforms.setdefault(frame_keys[u.name], three_uniform_value(u.type, values[u.name]))
        for key, name in _CAMERA.items():
            if name in values:
                camera[key] = [float(v) for v in values[name].T.reshape(-1)]  # column-major, as three
        if "wg_camera_position" in values:
            camera["position"] = [float(v) for v in values["wg_camera_position"].reshape(-1)]
        for key in ("near", "far"):
            if f"wg_camera_{key}" in values:
                camera[key] = float(values[f"wg_camera_{key}"].reshape(-1)[0])
    files = emit_frame(frame)

    def job(current: BrowserSession) -> dict[str, Any]:
        if current.three is None:
            raise current.three_missing
        folder = current.publish_folder(files)
        return {"backend": "webgl2" if backend == "three-webgl2" else "webgpu",
                "module": folder + f"{file_stem(frame.name)}.frame.tsl.js", "factory": frame_factory_name(frame.name),
                "width": size[0], "height": size[1], "textures": textures, "targets": targets,
                "input": INPUT_KEY if INPUT_KEY in textures else None, "start": start, "camera": camera,
                "uniforms": uniforms}

    return _pixels(_call_with_restart("wgRenderThreeFrame", job, backend), size)


__all__ = ["THREE_FRAME_BACKENDS", "render_frame_module"]
