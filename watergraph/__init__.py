"""watergraph: write water shading once as a typed Python node graph, emit every target, prove they agree.

The public API is this module: ``import watergraph as wg``.
"""

from __future__ import annotations

import builtins as _builtins  # (watergraph.builtins, the submodule, would shadow a plain "builtins")
from typing import TYPE_CHECKING, Any

from . import dsl as _dsl
from .dsl import (
    BUILTINS,
    ArrayValue,
    DerivedFunction,
    TextureValue,
    TypeConstructor,
    Value,
    array,
    builtin,
    camera_far,
    camera_near,
    camera_position,
    color2d,
    constant,
    depth2d,
    derivative,
    frag_coord,
    function,
    gradient,
    graph,
    inverse_projection,
    inverse_view,
    ivec2,
    ivec3,
    ivec4,
    loop,
    mat2,
    mat3,
    mat4,
    material,
    model_matrix,
    partials,
    per_fragment,
    per_vertex,
    projection,
    resolution,
    screen_uv,
    tangent_of,
    texture,
    time,
    trace_graph,
    uint,
    uniform,
    uvec2,
    uvec3,
    uvec4,
    vec2,
    vec3,
    vec4,
    vertex_normal,
    vertex_position,
    vertex_uv,
    view_matrix,
    view_normal,
    view_position,
    world_position,
)
from .dsl import OP_FUNCTIONS as _OP_FUNCTIONS
from .errors import WatergraphError
from .frame import Frame, frame
from .ir import Graph, Material
from .passes import compile_graph
from .program import Program
from .serialize import load, loads, save
from .version import __version__ as __version__

# The shading-language type names; ``float``, ``int`` and ``bool`` shadow Python's only as attributes.
# The same three names, spelt so that a type checker sees ``wg.float``; this module's own annotations
# therefore say ``_builtins.int``.
if TYPE_CHECKING:
    from .dsl import bool_ as bool  # noqa: F401
    from .dsl import float_ as float  # noqa: F401
    from .dsl import int_ as int  # noqa: F401
globals()["float"] = _dsl.float_
globals()["int"] = _dsl.int_
globals()["bool"] = _dsl.bool_
globals().update(_OP_FUNCTIONS)  # the op table's DSL functions (watergraph.ops.DslFunction)
if TYPE_CHECKING:  # the same, spelt for a type checker
    from .dsl.builtin_functions import *  # noqa: F403


def glsl(source: str, filename: str = "<glsl>", **options: Any) -> Any:
    """Import GLSL functions as graph functions (see :mod:`watergraph.glsl_import` for the subset
    and the options: include_paths, includes, defines, uniforms, inputs, loop_limit)."""
    from .glsl_import import import_glsl

    return import_glsl(source, filename, **options)


def sample(function: Any, **arrays: Any) -> Any:
    """Evaluate a CPU-evaluable ``@wg.function`` on NumPy arrays of points, vectorised, in float32.

    Each argument is given by its parameter name: an array of shape ``S`` (scalar parameters) or
    ``S + (N,)`` (vecN parameters), or a Python number / one vector, broadcast to every point. Returns
    an array of shape ``S`` (or ``S + (N,)``) float32. See :mod:`watergraph.backends.cpu_sample`.
    """
    from .backends.cpu_sample import sample_function

    return sample_function(function, arrays)


def evaluate(graph: Graph | Program, inputs: dict[str, Any] | None = None,
             size: tuple[_builtins.int, _builtins.int] = (64, 64), node: str | None = None) -> Any:
    """Render a graph with the NumPy reference evaluator: ``(H, W, 4)`` float32, top row first.

    ``node``: show that node's value instead of the colour, a label or ``"FILE:LINE"`` (selection
    and encoding: :mod:`watergraph.passes.probe`); it needs the graph, not a compiled Program, and
    takes the graph's inputs (those the node does not read are left out)."""
    from .backends.numpy_reference import evaluate_program
    from .harness.inputs import check_render_inputs, check_size
    from .passes.probe import probed

    program, inputs = probed(graph, node, inputs)
    size = check_size(size)
    return evaluate_program(program, check_render_inputs(program, inputs, size), size)


__all__ = [
    "BUILTINS", "Graph", "Material", "Program", "TextureValue", "TypeConstructor", "Value", "WatergraphError",
    "builtin", "camera_far", "camera_near", "camera_position", "color2d", "compile_graph", "constant", "depth2d",
    "evaluate", "frag_coord", "function", "glsl", "graph", "inverse_projection", "inverse_view", "ivec2", "ivec3",
    "ivec4", "load", "loads", "loop", "mat2", "mat3", "mat4", "material", "model_matrix", "per_fragment", "per_vertex",
    "projection", "resolution", "sample", "save", "screen_uv", "texture", "time", "trace_graph", "uint", "uniform",
    "uvec2", "uvec3", "uvec4", "vec2", "vec3", "vec4", "vertex_normal", "vertex_position", "vertex_uv", "view_matrix",
    "view_normal", "view_position", "world_position"
]
__all__ += _OP_FUNCTIONS  # wg.sin, wg.mix, ...: the op table's DSL functions
__all__ += ["ArrayValue", "array"]  # uniform arrays: wg.uniform(name, wg.array(wg.vec4, 16), ...)
__all__ += ["Frame", "frame"]  # frames: chains of full-frame passes (watergraph.frame)
__all__ += ["DerivedFunction", "derivative", "gradient", "partials", "tangent_of"]  # exact derivatives
