"""WGSL emitter (WebGPU): one module with a full-screen vertex stage and the graph's fragment stage.

What differs from GLSL, all decided here (see :data:`CONVENTIONS`):

* framebuffer origin top-left, y down: ``screen_uv = (x / w, 1 - y / h)`` from ``@builtin(position)``;
  textures have row 0 at the top, so a screen-oriented uv is flipped once, in its own expression where
  that is exact (:mod:`.texture_rows`), else in ``wg_texture_uv``;
* clip-space depth in [0, 1]: ``view_from_depth`` uses the depth as NDC z directly;
* no implicit conversions; ``select(if_false, if_true, cond)``; ``%`` truncates, so GLSL ``mod`` is a
  helper ``x - y * floor(x / y)``; ``atan2(y, x)``;
* ``textureSample`` needs uniform control flow: it is used only at the top level of the fragment
  entry point before any loop (a loop may exit early per pixel); inside and after loops and in
  functions a colour read is rewritten to ``sample_level(..., 0.0)`` before printing
  (:func:`derivative_free_reads`, CONVENTIONS ``uniform_control_flow``).

Bindings (group 0): binding 0 is the uniform struct (layout in :func:`uniform_layout`), then each
texture in name order (a colour texture takes two bindings: the texture, then its sampler), then
the G-buffer maps. :func:`bindings` lists them for renderers. A uniform array is a struct member
``array<vec4f, N>`` (the uniform address space needs a 16-byte element stride): a float, vec2 or
vec3 element sits in the leading components of its slot, the rest is padding.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from watergraph.builtins import BUILTINS
from watergraph.constants import constant_array
from watergraph.naming import texture_binding_names
from watergraph.ops import evaluate_op
from watergraph.program import Expr, Program
from watergraph.types import FLOAT, Type, vector_of

from .clike import (
    BINARY_OPERATORS,
    PRIMARY,
    RELATIONAL,
    SAME_NAME_CALLS,
    UNARY,
    CLikeEmitter,
    literals_only,
    per_pixel_builtins,
    uniform_builtins,
    wrapped_integer_literal,
)
from .glsl import GBUFFER_BUILTINS
from .legalize import map_program
from .packing_helpers import PACKING_OPS, wgsl_helper, wgsl_inverse
from .templating import helper_text, render
from .texture_rows import row_flipped

CONVENTIONS = {
    "depth_range": "zero_one",  # NDC z in [0, 1]
    "framebuffer_origin": "top-left",
    "texture_row0": "top: a colour read's flip (u, 1 - v) is folded into its uv where exact (texture_rows)",
    "mod": "wg_mod(x, y) = x - y * floor(x / y); WGSL % truncates",
    "atan2": "atan2(y, x)",
    "select": "select(if_false, if_true, cond); on matrices wg_select_matNxNf, column by column",
    "precedence": "comparisons take no comparison operand unparenthesised; && and || do not mix; "
                  "`name < x` is parenthesised (WGSL's template-list discovery)",
    "constant_conversion": "a conversion of a constant is printed as the converted literal, of another "
                           "expression of literals as a conversion of its concrete type first (u32(i32(...))): "
                           "u32(-5) is an error, a constant expression must represent its abstract value",
    "packing": "the packing builtins are helpers of integer and float operations (wg_pack_snorm4x8 ...), "
               "as in GLSL 330: lavapipe's constant folder drops the mask of a negative pack4x8snorm field, "
               "reads unpack2x16float's high half as 0 and rounds pack4x8unorm's ties to even, and a constant "
               "reaches a builtin through any call it inlines",
    "literal_calls": "a builtin call whose every operand is a scalar expression of float literals spells them "
                     "f32 (1.5f, f32(...)): naga leaves such a call abstract and refuses it in runtime code",
    "constant_integers": "an integer add, sub, mul, negation or shift of literals only is printed as its value, "
                         "wrapped: WGSL evaluates it when the shader is created and refuses an overflow",
    "uniform_control_flow": "a colour sample outside the fragment stage's uniform prefix (in a function, in or "
                            "after a loop, in the vertex stage) is rewritten to sample_level(..., 0.0) before "
                            "printing: textureSample needs uniform control flow for its derivatives",
}
WGSL_NON_ASSOCIATIVE = frozenset({"lt", "le", "gt", "ge", "eq", "ne", "and", "or"})
"""Binary operators whose operands WGSL's grammar restricts (see :meth:`WgslEmitter.print_binary`)."""
_SIZE_ALIGN = {
    "float": (4, 4), "int": (4, 4), "uint": (4, 4), "vec2": (8, 8), "ivec2": (8, 8), "uvec2": (8, 8),
    "vec3": (12, 16), "ivec3": (12, 16), "uvec3": (12, 16), "vec4": (16, 16), "ivec4": (16, 16), "uvec4": (16, 16),
    "mat2": (16, 8), "mat3": (48, 16), "mat4": (64, 16),
}


@dataclass(frozen=True)
class UniformField:
    name: str  # the WGSL member name (user uniform name, or wg_<builtin>)
    type: Type
    offset: int
    source: str  # "uniform" or "builtin"
    input_name: str


@dataclass(frozen=True)
class Binding:
    binding: int
    name: str  # the key renderers look the resource up by (texture input name, sampler name, G-buffer map)
    kind: str  # "uniforms", "color", "sampler", "depth", "gbuffer"
    input_name: str
    identifier: str = ""  # the WGSL variable, from the namer (differs from name only to avoid a collision)


def texture_identifiers(program: Program) -> dict[str, tuple[str, str]]:
    """Texture input name -> (WGSL texture variable, WGSL sampler variable): see
    :func:`watergraph.naming.texture_binding_names`, which the naming pass reserves."""
    return texture_binding_names([t.name for t in program.textures])


def uniform_layout(program: Program) -> tuple[list[UniformField], int]:
    """Members of the uniform struct with WGSL's alignment rules; returns (fields, struct size)."""
    entries = [(f"wg_{b}", BUILTINS[b], "builtin", b) for b in uniform_builtins(program)]
    entries += [(u.name, u.type, "uniform", u.name) for u in program.uniforms]
    fields = []
    offset = 0
    largest = 4
    for name, type_, source, input_name in entries:
        size, align = (16 * type_.size, 16) if type_.kind == "array" else _SIZE_ALIGN[type_.name]
        offset = (offset + align - 1) // align * align
        fields.append(UniformField(name, type_, offset, source, input_name))
        offset += size
        largest = max(largest, align)
    total = (offset + largest - 1) // largest * largest
    return fields, max(total, 16)


BINDING_LAYOUT = {
    "uniforms": ("buffer", "uniform"),
    "sampler": ("sampler", "filtering"),
    "color": ("texture", "float"),
    "depth": ("texture", "unfilterable-float"),
    "gbuffer": ("texture", "unfilterable-float"),
}
"""Each binding kind's bind group layout entry (resource, type). Renderers build the layout from this
table rather than asking for ``layout: "auto"``, which drops every binding the shader happens not to
read (a graph that uses no uniform) and then refuses the bind group that supplies it."""


def bindings(program: Program) -> list[Binding]:
    """Every binding of group 0, in order."""
    result = [Binding(0, "u", "uniforms", "", "u")]
    identifiers = texture_identifiers(program)
    for texture in program.textures:
        ident, sampler = identifiers[texture.name]
        if texture.kind == "depth":
            result.append(Binding(len(result), texture.name, "depth", texture.name, ident))
        else:
            result.append(Binding(len(result), texture.name, "color", texture.name, ident))
            result.append(Binding(len(result), f"{texture.name}_sampler", "sampler", texture.name, sampler))
    for builtin in GBUFFER_BUILTINS:
        if builtin in program.builtins:
            result.append(Binding(len(result), f"wg_{builtin}_map", "gbuffer", builtin, f"wg_{builtin}_map"))
    return result


def _abstract(e: Expr) -> bool:
    """Whether ``e`` is made of literals only: WGSL evaluates it as a constant expression, of an
    abstract type when it is a scalar, which its conversions and naga's builtins refuse (CONVENTIONS)."""
    return literals_only(e) and e.type.kind == "scalar"


def derivative_free_reads(e: Expr, uniform: bool) -> Expr | None:
    """A colour ``sample`` outside uniform control flow as ``sample_level(..., 0.0)`` (a :data:`.legalize.Rule`)."""
    if e.op != "sample" or uniform or e.args[0].type.name == "depth2d":
        return None
    return Expr("sample_level", (*e.args, Expr("const", (), ((0.0,),), FLOAT)), e.attrs, e.type, None, e.label, e.loc)


def legalize(program: Program) -> Program:
    """The Program as WGSL can print it: see CONVENTIONS ``uniform_control_flow``."""
    if not any(stage.reads.textures for stage in program.stages):
        return program
    return map_program(program, derivative_free_reads)


class WgslEmitter(CLikeEmitter):
    target: ClassVar[str] = "wgsl"
    file_suffix: ClassVar[str] = ".wgsl"
    conventions: ClassVar[dict[str, str]] = CONVENTIONS
    type_names: ClassVar[dict[str, str]] = {
        "bool": "bool", "int": "i32", "float": "f32", "vec2": "vec2f", "vec3": "vec3f", "vec4": "vec4f",
        "ivec2": "vec2i", "mat2": "mat2x2f", "mat3": "mat3x3f", "mat4": "mat4x4f", "texture2d": "texture_2d<f32>",
        "depth2d": "texture_2d<f32>", "uint": "u32", "ivec3": "vec3i", "ivec4": "vec4i", "uvec2": "vec2u",
        "uvec3": "vec3u", "uvec4": "vec4u",
    }
    calls: ClassVar[dict[str, str]] = {**{name: name for name in SAME_NAME_CALLS}}

    def __init__(self, program: Program) -> None:
        super().__init__(legalize(program))
        self.special["inverse"] = self.print_inverse
        for op in PACKING_OPS:
            self.special[op] = self.print_packing

    def print_conversion(self, e: Expr) -> tuple[str, int]:
        """A constant is converted here, by the op table's own NumPy semantics (see CONVENTIONS)."""
        source = e.args[0]
        if source.op != "const":
            if _abstract(source) and source.type.scalar != e.type.scalar:  # concrete first, then convert
                return f"{self.type_name(e.type)}({self.type_name(source.type)}({self.expr(source)}))", PRIMARY
            return super().print_conversion(e)
        value = evaluate_op(e.op, [constant_array(source.type, source.attrs[0])], e.attrs, (source.type,))
        converted = Expr("const", (), (tuple(v.item() for v in value.reshape(-1)),), e.type, None, e.label, e.loc)
        return self.print_const(converted)

    def print_expr(self, e: Expr) -> tuple[str, int]:
        wrapped = wrapped_integer_literal(e)  # see CONVENTIONS: constant_integers
        if wrapped is not None:
            return self.print_const(Expr("const", (), (wrapped,), e.type, None, e.label, e.loc))
        name = self.calls.get(e.op)
        if name is not None and e.args and all(_abstract(a) and a.type.scalar == "float" for a in e.args):
            return f"{name}({', '.join(self.concrete(a) for a in e.args)})", PRIMARY  # see CONVENTIONS
        return super().print_expr(e)

    def concrete(self, operand: Expr) -> str:
        """A float scalar constant expression as an f32: a literal with the ``f`` suffix, anything
        else through ``f32(...)``; a vector is typed by its constructor already."""
        text = self.expr(operand)
        if operand.type.kind != "scalar":
            return text
        return f"{text}f" if operand.op == "const" and not text.endswith(")") else f"f32({text})"

    def print_packing(self, e: Expr) -> tuple[str, int]:
        """A pack or unpack through its helper, not the builtin (see CONVENTIONS: packing)."""
        self.helpers[e.op] = wgsl_helper(e.op)
        return f"wg_{e.op}({self.expr(e.args[0])})", PRIMARY

    def print_inverse(self, e: Expr) -> tuple[str, int]:
        size = e.type.size
        self.helpers[f"inverse_{size}"] = wgsl_inverse(size)
        return f"wg_inverse_{size}({self.expr(e.args[0])})", PRIMARY

    def uniform_ref(self, name: str) -> str:
        return f"u.{name}"

    def array_type_name(self, type_: Type) -> str:
        """Uniform arrays need a 16-byte element stride: every element is stored in a vec4f."""
        return f"array<vec4f, {type_.size}>"

    def array_element_suffix(self, type_: Type) -> str:
        assert type_.element is not None
        return {1: ".x", 2: ".xy", 3: ".xyz", 4: ""}[type_.element.size]

    def shift_amount(self, amount: Expr) -> str:
        """WGSL shifts by a u32 (a vecNu for a vector)."""
        if amount.type.scalar == "uint":
            return self.expr(amount, UNARY)
        return f"{self.type_name(vector_of('uint', amount.type.size))}({self.expr(amount)})"

    def print_bitcast(self, e: Expr) -> tuple[str, int]:
        return f"bitcast<{self.type_name(e.type)}>({self.expr(e.args[0])})", PRIMARY

    def texture_ref(self, texture: Expr) -> str:
        if not hasattr(self, "_textures"):
            self._textures = texture_identifiers(self.program)
        return self._textures[texture.attrs[0]][0]

    def sampler_ref(self, texture: Expr) -> str:
        self.texture_ref(texture)
        return self._textures[texture.attrs[0]][1]

    def builtin_ref(self, name: str) -> str:
        if name in ("screen_uv", "frag_coord", *GBUFFER_BUILTINS):
            return f"wg_{name}"
        return f"u.wg_{name}"

    def let_statement(self, name: str, type_: Type, value: str) -> str:
        return f"let {name}: {self.type_name(type_)} = {value};"

    def var_statement(self, name: str, type_: Type, value: str) -> str:
        return f"var {name}: {self.type_name(type_)} = {value};"

    def loop_header(self, index: str, count: int) -> str:
        return f"for (var {index}: i32 = 0; {index} < {count}; {index}++) {{"

    def print_binary(self, e: Expr) -> tuple[str, int]:
        """WGSL's grammar is stricter than C's precedence: a comparison's operands cannot be comparisons
        (``a == b != c`` and ``a < b == c`` need parentheses), and ``&&`` and ``||`` do not mix (their
        operands are comparisons or tighter; a chain of one of them is fine)."""
        if e.op not in WGSL_NON_ASSOCIATIVE:
            return super().print_binary(e)
        symbol, precedence = BINARY_OPERATORS[e.op]
        left, right = e.args
        if e.op in ("and", "or"):  # operands are comparisons or a left chain of the same operator
            left_context = precedence if left.op == e.op else RELATIONAL
            return f"{self.expr(left, left_context)} {symbol} {self.expr(right, RELATIONAL)}", precedence
        strict = RELATIONAL + 1  # a comparison's operands are shift expressions or tighter
        left_text = self.expr(left, strict)
        text = f"{left_text} {symbol} {self.expr(right, strict)}"
        if e.op == "lt" and (left_text[-1:].isalnum() or left_text.endswith("_")):
            # `name < ...` opens a candidate template list that a later `>` at the same depth closes
            # (`select(a < b, c > d, e)` reads as `a<b, c>`): inside parentheses it cannot
            return f"({text})", PRIMARY
        return text, precedence

    def print_select(self, e: Expr) -> tuple[str, int]:
        condition, if_true, if_false = (self.expr(a) for a in e.args)
        if e.type.kind == "matrix":
            # WGSL's select takes scalars and vectors only: a matrix is chosen column by column, in a
            # helper so that neither operand is printed twice.
            type_name = self.type_name(e.type)
            columns = ", ".join(f"select(if_false[{k}], if_true[{k}], condition)" for k in range(e.type.size))
            self.helpers[f"select_{type_name}"] = (
                f"// select() on a matrix, column by column (WGSL's select takes scalars and vectors only).\n"
                f"fn wg_select_{type_name}(if_false: {type_name}, if_true: {type_name}, condition: bool) -> "
                f"{type_name} {{\n    return {type_name}({columns});\n}}"
            )
            return f"wg_select_{type_name}({if_false}, {if_true}, {condition})", PRIMARY
        return f"select({if_false}, {if_true}, {condition})", PRIMARY

    def print_mod(self, e: Expr) -> tuple[str, int]:
        type_name = self.type_name(e.type)
        self.helpers[f"mod_{type_name}"] = (
            f"// GLSL mod (floored): WGSL's % truncates toward zero, which differs on negatives.\n"
            f"fn wg_mod_{type_name}(x: {type_name}, y: {type_name}) -> {type_name} {{\n"
            f"    return x - y * floor(x / y);\n}}"
        )
        return f"wg_mod_{type_name}({self.expr(e.args[0])}, {self.expr(e.args[1])})", PRIMARY

    def print_atan2(self, e: Expr) -> tuple[str, int]:
        return f"atan2({self.expr(e.args[0])}, {self.expr(e.args[1])})", PRIMARY

    def print_saturate(self, e: Expr) -> tuple[str, int]:
        return f"saturate({self.expr(e.args[0])})", PRIMARY

    def print_inversesqrt(self, e: Expr) -> tuple[str, int]:
        return f"inverseSqrt({self.expr(e.args[0])})", PRIMARY

    def print_sample(self, e: Expr) -> tuple[str, int]:
        texture = self.texture_ref(e.args[0])
        if e.args[0].type.name == "depth2d":
            self.helpers["depth"] = DEPTH_HELPER
            return f"wg_depth_at({texture}, {self.expr(e.args[1])})", PRIMARY
        folded = row_flipped(e.args[1], e.args[0].attrs[2])  # see CONVENTIONS: texture_row0
        self.helpers["uv" if folded is None else "rows"] = UV_HELPER if folded is None else ROWS_COMMENT
        flipped = f"wg_texture_uv({self.expr(e.args[1])})" if folded is None else self.expr(folded)
        sampler = self.sampler_ref(e.args[0])
        if e.op == "sample_level":
            return f"textureSampleLevel({texture}, {sampler}, {flipped}, {self.expr(e.args[2])})", PRIMARY
        return f"textureSample({texture}, {sampler}, {flipped})", PRIMARY

    def print_load(self, e: Expr) -> tuple[str, int]:
        self.helpers["load"] = LOAD_HELPER
        value = f"wg_texel_at({self.texture_ref(e.args[0])}, {self.expr(e.args[1])})"
        return (f"{value}.x", PRIMARY) if e.args[0].type.name == "depth2d" else (value, PRIMARY)

    def print_texture_size(self, e: Expr) -> tuple[str, int]:
        return f"vec2f(textureDimensions({self.texture_ref(e.args[0])}))", PRIMARY

    def print_view_from_depth(self, e: Expr) -> tuple[str, int]:
        self.helpers["view_from_depth"] = VIEW_FROM_DEPTH_HELPER
        return f"wg_view_from_depth({', '.join(self.expr(a) for a in e.args)})", PRIMARY

    def emit(self) -> str:
        return render("wgsl.j2", **self.module_fields(self.function_rows()))

    def function_rows(self) -> list[dict[str, object]]:
        """The program's functions as template rows (comment, signature, body), printed in order."""
        return [
            {"comment": self.function_comment(f),
             "signature": f"fn {f.name}(" + ", ".join(f"{p.name}: {self.type_name(p.type)}" for p in f.params)
                          + f") -> {self.type_name(f.return_type)}",
             "body": self.function_lines(f)}
            for f in self.program.functions
        ]

    def module_fields(self, functions: list[dict[str, object]]) -> dict[str, object]:
        """The template fields every WGSL module has: the fragment body and result (printed here, after
        whatever the caller printed first), the uniform struct, the bindings, and the helpers that all
        the printing so far asked for (so this comes last)."""
        main_body = self.block(self.program.fragment.body, 1)
        result = self.expr(self.program.fragment.result)
        members, struct_size, binding_rows = self.resource_declarations()
        return {
            "header": self.header_lines(),
            "members": members,
            "struct_size": struct_size,
            "bindings": binding_rows,
            "per_pixel": [(b, self.type_name(BUILTINS[b])) for b in per_pixel_builtins(self.program)],
            "helpers": [self.helpers[k] for k in sorted(self.helpers)],
            "functions": functions,
            "main_body": main_body,
            "result": result,
        }

    def resource_declarations(self) -> tuple[list[dict[str, object]], int, list[dict[str, object]]]:
        """The uniform struct's members, its size, and the texture/sampler binding rows, for templates."""
        program = self.program
        fields, struct_size = uniform_layout(program)
        docs = {u.name: self.uniform_comment(u) for u in program.uniforms}
        members = [{"name": f.name, "type": self.type_name(f.type), "offset": f.offset,
                    "comment": docs.get(f.name, "")} for f in fields]
        binding_rows = []
        for b in bindings(program):
            if b.kind == "uniforms":
                continue
            declared = {"color": "texture_2d<f32>", "sampler": "sampler", "depth": "texture_2d<f32>",
                        "gbuffer": "texture_2d<f32>"}[b.kind]
            wrap = next((t.wrap for t in program.textures if t.name == b.input_name), "clamp")
            note = {"color": "colour texture, filterable",
                    "sampler": "linear, " + ("repeat" if wrap == "repeat" else "clamp-to-edge"),
                    "depth": "depth as r32float, read with textureLoad",
                    "gbuffer": f"G-buffer: {b.input_name} per pixel (rgba32float, xyz)"}[b.kind]
            binding_rows.append({"binding": b.binding, "name": b.identifier, "type": declared, "comment": note})
        return members, struct_size, binding_rows

    @staticmethod
    def uniform_comment(u: object) -> str:
        from .glsl import GlslEmitter

        return GlslEmitter.uniform_comment(u)


ROWS_COMMENT = helper_text("wgsl/texture_rows.wgsl")
UV_HELPER = helper_text("wgsl/texture_uv.wgsl")
DEPTH_HELPER = helper_text("wgsl/depth_at.wgsl")
LOAD_HELPER = helper_text("wgsl/texel_at.wgsl")
VIEW_FROM_DEPTH_HELPER = helper_text("wgsl/view_from_depth.wgsl")


def emit_wgsl(program: Program) -> str:
    return WgslEmitter(program).emit()
