"""One function to render a graph on any backend, by name: :func:`render`.

Backends and the clip-space depth convention their inputs must use:

==================  ==========  ===============================================================
name                depth       what runs
==================  ==========  ===============================================================
numpy               gl          the reference evaluator
moderngl            gl          GLSL 330 core through moderngl / EGL
wgpu                zero_one    WGSL through wgpu-py (Vulkan)
chromium-webgl2     gl          GLSL ES 3.00 in a raw WebGL2 page in headless Chromium
chromium-webgpu     zero_one    WGSL in a raw WebGPU page in headless Chromium (Dawn / Tint)
three-webgl2        gl          the TSL module in three.js WebGPURenderer({ forceWebGL: true })
three-webgpu        zero_one    the TSL module in three.js WebGPURenderer on WebGPU
==================  ==========  ===============================================================
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import InputError
from ..ir import Graph
from ..passes import compile_graph
from ..program import Program
from .inputs import check_render_inputs, check_size

BACKENDS = ("numpy", "moderngl", "wgpu", "chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu")
DEPTH_CONVENTION = {
    "numpy": "gl", "moderngl": "gl", "wgpu": "zero_one", "chromium-webgl2": "gl", "chromium-webgpu": "zero_one",
    "three-webgl2": "gl", "three-webgpu": "zero_one",
}
Inputs = dict[str, Any] | Callable[[Program, tuple[int, int], str], dict[str, Any]] | None


def _renderer(backend: str) -> Callable[[Program, dict[str, Any], tuple[int, int]], np.ndarray]:
    if backend == "numpy":
        from ..backends.numpy_reference import evaluate_program

        return lambda program, inputs, size: evaluate_program(program, inputs, size)
    if backend == "moderngl":
        from .gpu import render_moderngl

        return render_moderngl
    if backend == "wgpu":
        from .gpu import render_wgpu

        return render_wgpu
    if backend in BACKENDS:
        from .browser import browser_renderer

        return browser_renderer(backend)
    raise InputError("unknown backend", expected=", ".join(BACKENDS), found=repr(backend))


def inputs_for(program: Program, backend: str, size: tuple[int, int], inputs: Inputs = None) -> dict[str, Any]:
    """The inputs one backend receives: the standard fixture scene in its depth convention, unless given.

    Colour textures are quantised to 8 bits for every backend, the reference included, because
    every GPU backend uploads them as RGBA8: all backends then see the very same texel values.
    """
    return inputs_in_convention(program, DEPTH_CONVENTION[backend], size, inputs)


def reference_image(program: Program, convention: str, inputs: Inputs = None, size: tuple[int, int] = (256, 256)
                    ) -> np.ndarray:
    """The NumPy reference as a backend of ``convention`` ("gl" or "zero_one") must render it: fed the
    inputs in that convention and unprojecting depth by it. A graph that uses ``projection()`` or a
    depth texture numerically (not only through ``view_from_depth``) differs between the two."""
    from ..backends.numpy_reference import evaluate_program

    given = inputs_in_convention(program, convention, size, inputs)
    return evaluate_program(program, given, (int(size[0]), int(size[1])), depth_range=convention)


def inputs_in_convention(program: Program, convention: str, size: tuple[int, int], inputs: Inputs = None
                         ) -> dict[str, Any]:
    """:func:`inputs_for`, by depth convention rather than by backend."""
    if inputs is None:
        from .fixtures import scene_inputs

        given = scene_inputs(program, size, convention)
    elif callable(inputs):
        given = inputs(program, size, convention)
    else:
        given = inputs
    given = check_render_inputs(program, given, size)  # once, for every backend (rules in harness/inputs.py)
    for texture in program.textures:
        if texture.kind == "color":
            data = given[texture.name]
            given[texture.name] = (np.clip(np.rint(data * 255.0), 0, 255) / 255.0).astype(np.float32)
    return given


def render(graph: Graph | Program, backend: str, inputs: Inputs = None, size: tuple[int, int] = (256, 256)
           ) -> np.ndarray:
    """Render ``graph`` on ``backend``: (H, W, 4) float32, top row first, whatever the API's habits.

    ``inputs`` may be a dict (given to the backend as is), a callable
    ``(program, size, depth_convention) -> dict``, or None for the standard fixture scene.
    """
    program = graph if isinstance(graph, Program) else compile_graph(graph)
    renderer = _renderer(backend)
    size = check_size(size)
    return renderer(program, inputs_for(program, backend, size, inputs), size)
