"""The Python DSL: graph construction by tracing operator-overloaded values.

Calling a ``@graph`` function runs it once with :class:`Value` objects; each operation appends a
typed node that records the user's file and line. The modules:

- :mod:`.scopes`: which graph, function or loop body a value belongs to, and who may use it;
- :mod:`.values`: :class:`Value`, its operators, literals, the promotion rule, swizzles;
- :mod:`.constructors`: ``wg.vec3`` and friends, types and constructors at once;
- :mod:`.builtin_functions`: ``wg.sin``, ``wg.mix``, ... (one op each);
- :mod:`.inputs`: uniforms, textures, renderer-provided builtins;
- :mod:`.functions`: ``@wg.function`` and ``wg.loop``;
- :mod:`.graphs`: ``@wg.graph``;
- :mod:`.materials`: ``@wg.material`` (vertex and fragment stages) and the stage pins.

The public surface is :mod:`watergraph` (``import watergraph as wg``); this package re-exports
what the rest of watergraph (the GLSL importer, the CLI) builds graphs with.
"""

from __future__ import annotations

from .. import types as t
from ..builtins import BUILTIN_STAGES, BUILTINS
from .builtin_functions import (
    abs,
    acos,
    asin,
    atan2,
    ceil,
    clamp,
    cos,
    cross,
    distance,
    dot,
    exp,
    exp2,
    floor,
    fract,
    inverse,
    inversesqrt,
    length,
    log,
    log2,
    max,
    min,
    mix,
    normalize,
    reflect,
    refract,
    saturate,
    select,
    sign,
    sin,
    smoothstep,
    sqrt,
    step,
    tan,
    to_float,
    to_int,
    transpose,
    view_from_depth,
)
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
from .values import ArrayValue, TextureValue, Value, constant, matmul, mod, pow

__all__ = [
    "BUILTINS", "BUILTIN_STAGES", "MAX_LOOP_COUNT", "ShaderFunction", "TextureValue", "TypeConstructor", "Value", "abs",
    "acos", "asin", "atan2", "bool_", "builtin", "camera_far", "camera_near", "camera_position", "ceil", "clamp",
    "color2d", "constant", "cos", "cross", "depth2d", "distance", "dot", "exp", "exp2", "float_", "floor", "fract",
    "frag_coord", "function", "global_values", "graph", "int_", "inverse", "inverse_projection", "inverse_view",
    "inversesqrt", "ivec2", "ivec3", "ivec4", "length", "log", "log2", "loop", "mat2", "mat3", "mat4", "material",
    "matmul", "max", "min", "mix", "mod", "model_matrix", "normalize", "per_fragment", "per_vertex", "pow",
    "projection", "reflect", "refract", "resolution", "saturate", "screen_uv", "select", "sign", "sin", "smoothstep",
    "sqrt", "step", "t", "tan", "texture", "time", "to_float", "to_int", "trace_graph", "trace_material", "transpose",
    "uint", "uniform", "uvec2", "uvec3", "uvec4", "vec2", "vec3", "vec4", "vertex_normal", "vertex_position",
    "vertex_uv", "view_from_depth", "view_matrix", "view_normal", "view_position", "world_position"
]
__all__ += ["ArrayValue", "array"]  # uniform arrays
