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

A material (``@wg.material``) needs geometry: ``render(..., mesh=...)`` draws the given
:class:`~watergraph.harness.mesh.Mesh` (default :func:`~watergraph.harness.mesh.plane_mesh`, 128 x 128
quads over [-16, 16]^2) through :data:`~watergraph.harness.mesh.MESH_CAMERA`; "numpy" is then the
reference rasteriser (``backends/numpy_raster.py``) and :func:`reference_raster` also says which
pixels every GPU must reproduce.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError
from ..ir import Graph
from ..passes import compile_graph
from ..passes.probe import probed
from ..program import Program
from .inputs import check_render_inputs, check_size

if TYPE_CHECKING:
    from ..backends.numpy_raster import Raster
    from .mesh import Mesh

BACKENDS = ("numpy", "moderngl", "wgpu", "chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu")
DEPTH_CONVENTION = {
    "numpy": "gl", "moderngl": "gl", "wgpu": "zero_one", "chromium-webgl2": "gl", "chromium-webgpu": "zero_one",
    "three-webgl2": "gl", "three-webgpu": "zero_one",
}
SUBPIXEL_BITS = {
    "numpy": 8, "moderngl": 8, "wgpu": 8, "chromium-webgl2": 4, "chromium-webgpu": 4, "three-webgl2": 4,
    "three-webgpu": 4,
}
"""The sub-pixel precision each backend snaps vertices to: llvmpipe and lavapipe 8 bits, SwiftShader
(under Chromium) 4. A material's reference mask depends on it (``backends/numpy_raster.py``)."""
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


def _material_renderer(backend: str) -> Callable[[Program, dict[str, Any], tuple[int, int], Mesh], np.ndarray]:
    if backend == "numpy":
        return lambda program, inputs, size, mesh: _raster(program, inputs, size, mesh, "gl").image
    if backend == "moderngl":
        from .mesh import render_material_moderngl

        return render_material_moderngl
    if backend == "wgpu":
        from .mesh import render_material_wgpu

        return render_material_wgpu
    if backend in BACKENDS:
        from .mesh_browser import render_material_browser

        return lambda program, inputs, size, mesh: render_material_browser(backend, program, inputs, size, mesh)
    raise InputError("unknown backend", expected=", ".join(BACKENDS), found=repr(backend))


def _raster(program: Program, inputs: dict[str, Any], size: tuple[int, int], mesh: Mesh, convention: str,
            subpixel_bits: int | None = None) -> Raster:
    from ..backends.numpy_raster import rasterise_material
    from ..backends.numpy_raster import reference_raster as masked_raster

    if subpixel_bits is None:
        return rasterise_material(program, mesh.attributes, mesh.indices, inputs, size, convention)
    return masked_raster(program, mesh.attributes, mesh.indices, inputs, size, convention, subpixel_bits)


def material_scene_inputs(program: Program, size: tuple[int, int], convention: str, stand_ins: bool = True
                          ) -> dict[str, Any]:
    """A material's inputs when none are given: the fixture scene's textures and uniforms, seen
    through :data:`~watergraph.harness.mesh.MESH_CAMERA` (its matrices in ``convention``);
    ``stand_ins`` as for ``fixtures.scene_inputs``."""
    from .fixtures import scene_inputs
    from .mesh import mesh_inputs

    given = scene_inputs(program, size, convention, stand_ins=stand_ins)
    camera = mesh_inputs(size, convention, time=float(given.get("time", 1.25)))
    given.update({name: value for name, value in camera.items() if name in program.builtins})
    return given


def reference_raster(graph: Graph | Program, backend: str, inputs: Inputs = None, size: tuple[int, int] = (256, 256),
                     mesh: Mesh | None = None) -> Raster:
    """A material's NumPy reference as ``backend`` must draw it (in its depth convention): the image
    and the mask of the pixels it must reproduce, for its vertex snapping (``backends/numpy_raster.py``)."""
    from .mesh import plane_mesh

    program = graph if isinstance(graph, Program) else compile_graph(graph)
    size = check_size(size)
    convention = DEPTH_CONVENTION[backend]
    given = inputs_in_convention(program, convention, size, inputs)
    return _raster(program, given, size, mesh if mesh is not None else plane_mesh(), convention,
                   SUBPIXEL_BITS[backend])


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
    if inputs is None and program.vertex is not None:
        given = material_scene_inputs(program, size, convention)
    elif inputs is None:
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


def render(graph: Graph | Program, backend: str, inputs: Inputs = None, size: tuple[int, int] = (256, 256),
           mesh: Mesh | None = None, node: str | None = None) -> np.ndarray:
    """Render ``graph`` on ``backend``: (H, W, 4) float32, top row first, whatever the API's habits.

    ``inputs`` may be a dict (given to the backend as is), a callable
    ``(program, size, depth_convention) -> dict``, or None for the standard fixture scene (for a
    material: :func:`material_scene_inputs`). A material draws ``mesh`` (default: the plane mesh);
    a full-screen graph takes none. ``node`` renders that node's value instead of the colour (a
    label or ``"FILE:LINE"``, see :mod:`watergraph.passes.probe`).
    """
    program, inputs = probed(graph, node, inputs)
    size = check_size(size)
    if program.vertex is None:
        if mesh is not None:
            raise InputError(f"'{program.name}' is a full-screen graph: it draws no mesh",
                             expected="mesh=None", found="a mesh")
        return _renderer(backend)(program, inputs_for(program, backend, size, inputs), size)
    if mesh is None:
        from .mesh import plane_mesh

        mesh = plane_mesh()
    return _material_renderer(backend)(program, inputs_for(program, backend, size, inputs), size, mesh)
