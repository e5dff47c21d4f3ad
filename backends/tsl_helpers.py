"""The helpers an emitted TSL module defines for itself, typed for ``tsc --checkJs``, and the JSDoc
types of its values.

Each helper is a small JavaScript function the TSL emitter adds once to a module that needs it
(``wgTextureUv``, ``wgDepthAt``, ``wgMod``, ...), with a JSDoc ``@type`` written against
``@types/three`` 0.187.0. Where those typings lack a declaration three.js's own code has, one
helper states it, with the comment saying which and why: ``wgTextureSize`` (``textureSize`` is a
uvec2), the integer ``min``/``max``/``clamp`` aliases, ``wgLoop`` (``Loop``'s ``name`` option).
"""

from __future__ import annotations

import re
from collections import Counter
from typing import Any

from watergraph.program import Expr, Program
from watergraph.types import MAT2, VEC4, Type

from .clike import literal_value, literals_only, wrapped_integer_literal
from .packing_helpers import TSL_NAMES
from .templating import helper_text

TYPE_NAMES = {"bool": "bool", "int": "int", "float": "float", "vec2": "vec2", "vec3": "vec3", "vec4": "vec4",
              "ivec2": "ivec2", "mat2": "mat2", "mat3": "mat3", "mat4": "mat4", "uint": "uint", "ivec3": "ivec3",
              "ivec4": "ivec4", "uvec2": "uvec2", "uvec3": "uvec3", "uvec4": "uvec4"}


INTEGER_UNTYPED = frozenset({"min", "max", "clamp"})
INT_IVEC2 = Type("ivec2", "vector", "int", 2)
ELEMENT_COMMENT = helper_text("tsl/array_element.js")
INTEGER_COMMENT = helper_text("tsl/integer_min_max.js")
REQUIRED_TEXTURE_HELPER = helper_text("tsl/required_texture.js")
MOD_COMMENT = helper_text("tsl/mod.js")
UV_HELPER = helper_text("tsl/texture_uv.js")
ROWS_COMMENT = helper_text("tsl/texture_rows.js")
SIZE_HELPER = helper_text("tsl/texture_size.js")
DEPTH_HELPER = helper_text("tsl/depth_at.js")
LOAD_HELPER = helper_text("tsl/texel_at.js")
LOOP_HELPER = helper_text("tsl/loop.js")
STRICT_UNIFORMS_HELPER = helper_text("tsl/strict_uniforms.js")


VIEW_FROM_DEPTH_HELPER = helper_text("tsl/view_from_depth.js")


FREE_CALLS = {
    "add": "add", "sub": "sub", "mul": "mul", "div": "div", "matmul": "mul", "neg": "negate",
    "abs": "abs", "sign": "sign", "floor": "floor", "ceil": "ceil", "fract": "fract", "min": "min", "max": "max",
    "clamp": "clamp", "saturate": "saturate", "mix": "mix", "step": "step", "smoothstep": "smoothstep",
    "sqrt": "sqrt", "inversesqrt": "inverseSqrt", "pow": "pow", "exp": "exp", "exp2": "exp2", "log": "log",
    "log2": "log2", "sin": "sin", "cos": "cos", "tan": "tan", "asin": "asin", "acos": "acos", "atan2": "atan",
    "length": "length", "distance": "distance", "dot": "dot", "cross": "cross", "normalize": "normalize",
    "reflect": "reflect", "refract": "refract", "transpose": "transpose", "lt": "lessThan", "le": "lessThanEqual",
    "gt": "greaterThan", "ge": "greaterThanEqual", "eq": "equal", "ne": "notEqual", "and": "and", "or": "or",
    "not": "not", "select": "select", "bit_and": "bitAnd", "bit_or": "bitOr", "bit_xor": "bitXor",
    "bit_not": "bitNot", "shl": "shiftLeft", "shr": "shiftRight", "float_bits_to_uint": "floatBitsToUint",
    "uint_bits_to_float": "uintBitsToFloat", "inverse": "inverse", **TSL_NAMES,
}
"""Ops TSL writes as one call of a three.js function of this name (the rest: ``TslEmitter.print_expr``)."""


def node_type(type_: Type) -> str:
    """The ``@types/three`` type of a node holding a value of ``type_`` (JSDoc in the module, the ``.d.ts``)."""
    if type_.kind == "texture":
        return "TextureNode"
    return f"Node<'{TYPE_NAMES[type_.name]}'>"


def mod_helper(x: Type, y: Type) -> tuple[str, str]:
    """The floored-mod helper for operands of types ``x`` and ``y``: its name and its typed line.

    One per pair of types the module uses: @types/three types each operator per operand type, so a
    helper generic over types would not type-check (``wgMod`` is the float one)."""
    words = [TYPE_NAMES[t.name][:1].upper() + TYPE_NAMES[t.name][1:] for t in ((x,) if x == y else (x, y))]
    name = "wgMod" if x.name == y.name == "float" else "wgMod" + "".join(words)
    result = x if x.kind != "scalar" else y
    return name, (f"/** @type {{( x: {node_type(x)}, y: {node_type(y)} ) => {node_type(result)}}} */\n"
                  f"const {name} = ( x, y ) => sub( x, mul( y, floor( div( x, y ) ) ) );")


def uniform_storage(type_: Type) -> Type:
    """The type a uniform of ``type_`` has in three.js: its own, but a mat2 is a vec4 of its two columns
    (x, y = column 0; z, w = column 1). three r187 declares a ``mat2`` uniform but never uploads it
    (its ``UniformsGroup`` has no Matrix2 update, so the shader reads zeros)."""
    return VEC4 if type_ == MAT2 else type_


CONVERSIONS = frozenset({"to_float", "to_int", "to_uint"})


def converted_constant(e: Expr) -> tuple[Any, ...] | None:
    """The values of a conversion of literals, converted here by the op table's semantics, or of an
    integer op of literals (``clike.wrapped_integer_literal``); None for anything else. For the
    first: three builds a constant at the type it is converted to and writes a negative one
    as ``0u`` (``NodeBuilder.generateConst``), so ``uint( int( -5 ) )`` would be 0, not 4294967291;
    and three's WGSL spells ``uint( negate( int( 8 ) ) )`` as a conversion of an abstract -8, which
    WGSL refuses (a constant expression must represent its value), so the pipeline is never built."""
    if e.op not in CONVERSIONS or not literals_only(e.args[0]):
        return wrapped_integer_literal(e)  # an integer op of literals: printed as its value too (wgsl.py)
    return tuple(v.item() for v in literal_value(e).reshape(-1))


def reading_uniform_arrays(program: Program) -> set[str]:
    """The functions that read a uniform array, themselves or through the functions they call.

    three.js r187 turns a ``Fn`` with a layout into a real shader function, and a uniform array read
    inside one that runs in the vertex stage is left undeclared there when the fragment stage reads
    the same array and a texture ("unresolved value 'wg_table'" on WebGPU, "undeclared identifier"
    on WebGL2: material seed 250005). Such a function gets no layout, so three inlines its body."""
    arrays = {u.name for u in program.uniforms if u.type.kind == "array"}
    return {function.name for function in program.functions if function.reads.uniforms & arrays}


# --- the module's JavaScript names -----------------------------------------------------------------


def camel_case(name: str) -> str:
    head, *rest = name.split("_")
    return head + "".join(part[:1].upper() + part[1:] for part in rest)


def uniform_keys(names: list[str]) -> dict[str, str]:
    """The key of each uniform in the factory's returned ``uniforms`` (and in the ``.d.ts``).

    camelCase, as JavaScript APIs spell keys (the Python side keeps the graph's own names); where
    two uniforms would share a key (``fog_color`` and ``fogColor``), each of them keeps its graph
    name, which are distinct, and which no camelCase key of another uniform can equal (a name with
    an underscore is never a camelCase key; one without is its own camelCase form)."""
    camel = {name: camel_case(name) for name in names}
    shared = Counter(camel.values())
    return {name: key if shared[key] == 1 else name for name, key in camel.items()}


def javascript_names(program: Program) -> dict[str, str]:
    """Each input's spelling in JavaScript, by its Python (graph) name, as the TSL factory has it:
    ``uniforms.waveAmplitude`` for a uniform, the option key ``sceneDepth`` for a texture. What
    ``watergraph list`` and the conformance report print beside the Python name."""
    keys = uniform_keys([u.name for u in program.uniforms])
    return {**{u.name: f"uniforms.{keys[u.name]}" for u in program.uniforms},
            **{t.name: camel_case(t.name) for t in program.textures}}


def factory_name(graph_name: str) -> str:
    words = re.sub(r"[^A-Za-z0-9]+", "_", graph_name).strip("_").split("_")
    return "create" + "".join(w[:1].upper() + w[1:] for w in words if w)[:64]
