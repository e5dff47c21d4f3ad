"""The Python DSL: graph construction by tracing operator-overloaded values.

Calling a ``@graph`` function runs it once with :class:`Value` objects; each operation appends a
typed node that records the user's file and line. The modules:

- :mod:`.scopes`: which graph, function or loop body a value belongs to, and who may use it;
- :mod:`.values`: :class:`Value`, its operators, literals, the promotion rule, swizzles;
- :mod:`.constructors`: ``wg.vec3`` and friends, types and constructors at once;
- :mod:`.builtin_functions`: ``wg.sin``, ``wg.mix``, ... (one op each, the elementwise ones made from the op table);
- :mod:`.bits`: ``uint``, the bit operations and the packing builtins (public as ``watergraph.bits``);
- :mod:`.inputs`: uniforms, textures, renderer-provided builtins;
- :mod:`.functions`: ``@wg.function`` and ``wg.loop``;
- :mod:`.graphs`: ``@wg.graph``;
- :mod:`.materials`: ``@wg.material`` (vertex and fragment stages) and the stage pins.

The public surface is :mod:`watergraph` (``import watergraph as wg``); this package re-exports
what the rest of watergraph (the GLSL importer, the CLI) builds graphs with.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .. import types as t
from ..builtins import BUILTIN_STAGES, BUILTINS
from .builtin_functions import OP_FUNCTIONS
from .constructors import (
    TypeConstructor,
    array,
    bool_,
    color2d,
    depth2d,
    float_,
    int_,
    ivec2,
    ivec3,
    ivec4,
    mat2,
    mat3,
    mat4,
    uint,
    uvec2,
    uvec3,
    uvec4,
    vec2,
    vec3,
    vec4,
)
from .derivatives import DerivedFunction, derivative, gradient, partials, tangent_of
from .functions import MAX_LOOP_COUNT, ShaderFunction, function, loop
from .graphs import graph, trace_graph
from .inputs import (
    builtin,
    camera_far,
    camera_near,
    camera_position,
    frag_coord,
    inverse_projection,
    inverse_view,
    model_matrix,
    projection,
    resolution,
    screen_uv,
    texture,
    time,
    uniform,
    vertex_normal,
    vertex_position,
    vertex_uv,
    view_matrix,
    view_normal,
    view_position,
    world_position,
)
from .materials import material, per_fragment, per_vertex, trace_material
from .scopes import global_values
from .values import ArrayValue, TextureValue, Value, constant

globals().update(OP_FUNCTIONS)  # the op table's DSL functions (watergraph.ops.DslFunction)
if TYPE_CHECKING:  # the same, spelt for a type checker
    from .builtin_functions import *  # noqa: F403

__all__ = [
    "BUILTINS", "BUILTIN_STAGES", "MAX_LOOP_COUNT", "ShaderFunction", "TextureValue", "TypeConstructor", "Value",
    "bool_", "builtin", "camera_far", "camera_near", "camera_position", "color2d", "constant", "depth2d", "float_",
    "frag_coord", "function", "global_values", "graph", "int_", "inverse_projection", "inverse_view", "ivec2", "ivec3",
    "ivec4", "loop", "mat2", "mat3", "mat4", "material", "model_matrix", "per_fragment", "per_vertex", "projection",
    "resolution", "screen_uv", "t", "texture", "time", "trace_graph", "trace_material", "uint", "uniform", "uvec2",
    "uvec3", "uvec4", "vec2", "vec3", "vec4", "vertex_normal", "vertex_position", "vertex_uv", "view_matrix",
    "view_normal", "view_position", "world_position"
]
__all__ += OP_FUNCTIONS  # wg.sin, wg.mix, ...: the op table's DSL functions
__all__ += ["ArrayValue", "array"]  # uniform arrays
__all__ += ["DerivedFunction", "derivative", "gradient", "partials", "tangent_of"]  # exact derivatives
