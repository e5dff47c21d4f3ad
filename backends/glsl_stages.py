"""GLSL vertex shaders for materials: ``NAME.vert`` (330 core) and ``NAME.es.vert`` (300 es).

The fragment shader of a material is the ordinary fragment emitter's output (:mod:`.glsl`), which
declares the varyings as ``in``; this module prints the vertex stage from the same printer. Mesh
attributes sit at fixed locations (:data:`ATTRIBUTE_LOCATIONS`) so that any renderer can bind one
vertex buffer layout; ``gl_Position`` receives ``projection * view * model * vec4(position, 1)``.
"""

from __future__ import annotations

from typing import ClassVar

from watergraph.naming import comment_text
from watergraph.program import Program

from .clike import VERTEX_ATTRIBUTES
from .glsl import GlslEmitter, _builtin_type
from .templating import render

ATTRIBUTE_LOCATIONS = {name: location for location, name in enumerate(VERTEX_ATTRIBUTES)}
"""vertex_position at 0 (vec3), vertex_normal at 1 (vec3), vertex_uv at 2 (vec2), on every target."""


class GlslVertexEmitter(GlslEmitter):
    """Prints ``program.vertex``; ``capture`` adds the object-space outputs for transform feedback."""

    file_suffix: ClassVar[str] = ".vert"

    def __init__(self, program: Program, capture: bool = False) -> None:
        super().__init__(program)
        if program.vertex is None:
            raise ValueError("a vertex shader needs a material (a Program with a vertex stage)")
        self.capture = capture

    def emit(self) -> str:
        stage = self.program.vertex
        assert stage is not None
        functions = self.function_rows(stage.functions)
        main_body = self.block(stage.body, 1)
        attributes = [{"location": ATTRIBUTE_LOCATIONS[name], "type": self.type_name(_builtin_type(name)),
                       "name": f"wg_{name}"} for name in VERTEX_ATTRIBUTES if name in stage.builtins]
        uniforms = self.uniform_rows([u for u in self.program.uniforms if u.name in stage.reads.uniforms])
        builtin_uniforms = [{"type": self.type_name(_builtin_type(b)), "name": f"wg_{b}"}
                            for b in stage.builtins if b not in VERTEX_ATTRIBUTES]
        varyings = [{"type": self.type_name(v.type), "name": v.name, "value": self.expr(v.value),
                     "comment": comment_text(v.label or "")} for v in stage.varyings]
        normal = self.expr(stage.normal) if stage.normal is not None else (
            "wg_vertex_normal" if "vertex_normal" in stage.builtins else "vec3(0.0)")
        return render(
            "glsl.vert.j2",
            version_line=self.version_line,
            es=self.target == "glsl-es",
            header=self.header_lines(),
            attributes=attributes,
            builtin_uniforms=builtin_uniforms,
            uniforms=uniforms,
            varyings=varyings,
            capture=self.capture,
            functions=functions,
            main_body=main_body,
            clip=self.expr(stage.outputs["clip"]),
            position=self.expr(stage.outputs["position"]),
            normal=normal,
            helpers=[self.helpers[k] for k in sorted(self.helpers)],  # filled by the printing above
        )


class GlslEsVertexEmitter(GlslVertexEmitter):
    target: ClassVar[str] = "glsl-es"
    file_suffix: ClassVar[str] = ".es.vert"
    version_line: ClassVar[str] = "#version 300 es"


def emit_glsl_vertex(program: Program, capture: bool = False) -> str:
    return GlslVertexEmitter(program, capture).emit()


def emit_glsl_es_vertex(program: Program, capture: bool = False) -> str:
    return GlslEsVertexEmitter(program, capture).emit()
