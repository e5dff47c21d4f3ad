"""GLSL emitter: ``#version 330 core`` (desktop, moderngl) and ``#version 300 es`` (WebGL2), one emitter.

Conventions (the numbers a test reads, in :data:`CONVENTIONS`): framebuffer and texture origin at
the bottom-left, so ``screen_uv = gl_FragCoord.xy / resolution`` and textures are sampled at uv
directly (the harness uploads top-row-first images flipped, as ``glTexImage2D`` expects); clip-space
depth in [-1, 1]; GLSL's own ``mod`` and two-argument ``atan(y, x)``; ``select`` as ``c ? a : b``.

Per-pixel builtins that a full-screen pass cannot derive (``view_position``, ``view_normal``,
``world_position``) are read from RGBA32F G-buffer textures ``wg_view_position_map``,
``wg_view_normal_map``, ``wg_world_position_map``.
"""

from __future__ import annotations

from typing import ClassVar

from watergraph.naming import comment_text
from watergraph.program import Expr, FunctionDef, Program, UniformInput
from watergraph.types import Type

from .clike import (
    CONDITIONAL,
    GBUFFER_BUILTINS,
    PRIMARY,
    SAME_NAME_CALLS,
    CLikeEmitter,
    per_pixel_builtins,
    uniform_builtins,
)
from .packing_helpers import GLSL_ES_NATIVE, PACKING_OPS, glsl_helper
from .templating import helper_text, render

CONVENTIONS = {
    "depth_range": "gl",  # NDC z in [-1, 1]
    "framebuffer_origin": "bottom-left",
    "texture_row0": "bottom",
    "mod": "mod(x, y) = x - y * floor(x / y)",
    "atan2": "atan(y, x)",
    "select": "cond ? a : b",
}

class GlslEmitter(CLikeEmitter):
    target: ClassVar[str] = "glsl"
    file_suffix: ClassVar[str] = ".frag"
    version_line: ClassVar[str] = "#version 330 core"
    conventions: ClassVar[dict[str, str]] = CONVENTIONS
    type_names: ClassVar[dict[str, str]] = {
        "bool": "bool", "int": "int", "float": "float", "vec2": "vec2", "vec3": "vec3", "vec4": "vec4",
        "ivec2": "ivec2", "mat2": "mat2", "mat3": "mat3", "mat4": "mat4", "texture2d": "sampler2D",
        "depth2d": "sampler2D", "uint": "uint", "ivec3": "ivec3", "ivec4": "ivec4", "uvec2": "uvec2",
        "uvec3": "uvec3", "uvec4": "uvec4",
    }
    calls: ClassVar[dict[str, str]] = {**{name: name for name in SAME_NAME_CALLS}, "inverse": "inverse"}
    native_packing: ClassVar[dict[str, str]] = {}  # GLSL 330 has no packing builtin (they are 4.00+)

    def __init__(self, program: Program) -> None:
        super().__init__(program)
        for op in PACKING_OPS:
            self.special[op] = self.print_packing

    def print_packing(self, e: Expr) -> tuple[str, int]:
        """The dialect's builtin where it has one, else a ``wg_<op>`` helper (packing_helpers.py)."""
        name = self.native_packing.get(e.op)
        if name is None:
            self.helpers[e.op] = glsl_helper(e.op)
            name = f"wg_{e.op}"
        return f"{name}({self.expr(e.args[0])})", PRIMARY

    def let_statement(self, name: str, type_: Type, value: str) -> str:
        return f"{self.type_name(type_)} {name} = {value};"

    var_statement = let_statement

    def loop_header(self, index: str, count: int) -> str:
        return f"for (int {index} = 0; {index} < {count}; ++{index}) {{"

    def print_select(self, e: Expr) -> tuple[str, int]:
        condition, if_true, if_false = e.args
        return (f"{self.expr(condition, CONDITIONAL + 1)} ? {self.expr(if_true, CONDITIONAL + 1)} : "
                f"{self.expr(if_false, CONDITIONAL)}"), CONDITIONAL

    def print_mod(self, e: Expr) -> tuple[str, int]:
        return f"mod({self.expr(e.args[0])}, {self.expr(e.args[1])})", PRIMARY

    def print_atan2(self, e: Expr) -> tuple[str, int]:
        return f"atan({self.expr(e.args[0])}, {self.expr(e.args[1])})", PRIMARY

    def print_saturate(self, e: Expr) -> tuple[str, int]:
        zero, one = ("0.0", "1.0")
        return f"clamp({self.expr(e.args[0])}, {zero}, {one})", PRIMARY

    def print_inversesqrt(self, e: Expr) -> tuple[str, int]:
        return f"inversesqrt({self.expr(e.args[0])})", PRIMARY

    def print_sample(self, e: Expr) -> tuple[str, int]:
        texture = e.args[0].attrs[0]
        uv = self.expr(e.args[1])
        if e.args[0].type.name == "depth2d":
            self.helpers["depth"] = DEPTH_HELPER
            return f"wg_depth_at({texture}, {uv})", PRIMARY
        if e.op == "sample_level":
            return f"textureLod({texture}, {uv}, {self.expr(e.args[2])})", PRIMARY
        return f"texture({texture}, {uv})", PRIMARY

    def print_load(self, e: Expr) -> tuple[str, int]:
        self.helpers["load"] = LOAD_HELPER
        texture = e.args[0].attrs[0]
        value = f"wg_texel_at({texture}, {self.expr(e.args[1])})"
        return (f"{value}.x", PRIMARY) if e.args[0].type.name == "depth2d" else (value, PRIMARY)

    def print_texture_size(self, e: Expr) -> tuple[str, int]:
        return f"vec2(textureSize({e.args[0].attrs[0]}, 0))", PRIMARY

    def print_view_from_depth(self, e: Expr) -> tuple[str, int]:
        self.helpers["view_from_depth"] = VIEW_FROM_DEPTH_HELPER
        return f"wg_view_from_depth({', '.join(self.expr(a) for a in e.args)})", PRIMARY

    def builtin_ref(self, name: str) -> str:
        return f"wg_{name}"

    def function_rows(self, functions: list[FunctionDef]) -> list[dict[str, object]]:
        """``functions`` as template rows (comment, signature, body), printed in order."""
        return [
            {"comment": self.function_comment(f),
             "signature": f"{self.type_name(f.return_type)} {f.name}("
                          + ", ".join(f"{self.type_name(p.type)} {p.name}" for p in f.params) + ")",
             "body": self.function_lines(f)}
            for f in functions
        ]

    def uniform_rows(self, uniforms: list[UniformInput]) -> list[dict[str, str]]:
        """``uniforms`` as template rows (type, name, the comment from their doc and range)."""
        return [{"type": self.type_name(u.type), "name": u.name, "comment": self.uniform_comment(u)} for u in uniforms]

    def emit(self) -> str:
        program = self.program
        stage = program.fragment
        functions = self.function_rows(stage.functions)
        main_body = self.block(stage.body, 1)
        result = self.expr(stage.result)
        varyings = [{"type": self.type_name(v.type), "name": v.name, "comment": comment_text(v.label or "")}
                    for v in (program.vertex.varyings if program.vertex is not None else [])]
        uniforms = self.uniform_rows(program.uniforms)
        read = {*stage.reads.builtins, "resolution"}
        builtin_uniforms = [{"type": self.type_name(_builtin_type(b)), "name": f"wg_{b}"}
                            for b in uniform_builtins(program) if b in read]
        textures = [{"name": t.name, "comment": f"{t.kind} texture" + (", wrap REPEAT" if t.wrap == "repeat" else "")
                     + (f": {comment_text(t.doc)}" if t.doc else "")} for t in program.textures]
        gbuffer = [b for b in GBUFFER_BUILTINS if b in program.builtins]
        return render(
            "glsl.frag.j2",
            version_line=self.version_line,
            es=self.target == "glsl-es",
            header=self.header_lines(),
            uniforms=uniforms,
            builtin_uniforms=builtin_uniforms,
            textures=textures,
            gbuffer=gbuffer,
            varyings=varyings,
            per_pixel=per_pixel_builtins(program),
            helpers=[self.helpers[k] for k in sorted(self.helpers)],
            functions=functions,
            main_body=main_body,
            result=result,
        )

    @staticmethod
    def uniform_comment(u: object) -> str:
        from watergraph.naming import comment_text

        doc = getattr(u, "doc", "")
        value_range = getattr(u, "range", None)
        parts = [doc] if doc else []
        if value_range:
            parts.append(f"range {value_range[0]:g}..{value_range[1]:g}")
        return comment_text("; ".join(parts))


class GlslEsEmitter(GlslEmitter):
    target: ClassVar[str] = "glsl-es"
    file_suffix: ClassVar[str] = ".es.frag"
    version_line: ClassVar[str] = "#version 300 es"
    native_packing: ClassVar[dict[str, str]] = GLSL_ES_NATIVE  # the 2x16 forms; 4x8 is ES 3.10


def _builtin_type(name: str) -> Type:
    from watergraph.builtins import BUILTINS

    return BUILTINS[name]


DEPTH_HELPER = helper_text("glsl/depth_at.glsl")
LOAD_HELPER = helper_text("glsl/texel_at.glsl")
VIEW_FROM_DEPTH_HELPER = helper_text("glsl/view_from_depth.glsl")


def emit_glsl(program: Program) -> str:
    return GlslEmitter(program).emit()


def emit_glsl_es(program: Program) -> str:
    return GlslEsEmitter(program).emit()
