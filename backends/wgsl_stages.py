"""WGSL for materials: one module with ``@vertex`` and ``@fragment`` entry points and a shared struct.

The vertex stage is printed as ``fn wg_vertex_stage(wg_Attributes) -> wg_VertexOutputs`` (object-
space position and normal, clip position, varyings) and the ``@vertex`` entry point returns its
``wg_Interface`` part; the fragment entry point reads the varyings from that same struct. Bindings
and the uniform layout are the full-screen module's (:func:`.wgsl.bindings`, :func:`.wgsl.uniform_layout`),
with the vertex stage's builtins (matrices, time) in the same uniform struct.
"""

from __future__ import annotations

from typing import ClassVar

from watergraph.builtins import BUILTINS
from watergraph.naming import comment_text
from watergraph.program import Program

from .clike import VERTEX_ATTRIBUTES
from .glsl_stages import ATTRIBUTE_LOCATIONS
from .templating import render
from .wgsl import WgslEmitter

ATTRIBUTE_FIELDS = {"vertex_position": "position", "vertex_normal": "normal", "vertex_uv": "uv"}


class WgslMaterialEmitter(WgslEmitter):
    """Prints a Program that has a vertex stage (a material) as one two-stage WGSL module."""

    target: ClassVar[str] = "wgsl"

    def __init__(self, program: Program) -> None:
        super().__init__(program)
        if program.vertex is None:
            raise ValueError("a two-stage module needs a material (a Program with a vertex stage)")

    def builtin_ref(self, name: str) -> str:
        if name in ATTRIBUTE_FIELDS:
            return f"wg_{name}"  # a private global the vertex stage sets first, so functions can read it
        return super().builtin_ref(name)

    def varying_ref(self, index: int) -> str:
        assert self.program.vertex is not None
        return f"wg_in.{self.program.vertex.varyings[index].name}"

    def emit(self) -> str:
        program = self.program
        stage = program.vertex
        assert stage is not None
        functions = self.function_rows()
        vertex_body = self.block(stage.body, 1)
        normal = self.expr(stage.normal) if stage.normal is not None else (
            "wg_vertex_normal" if "vertex_normal" in stage.builtins else "vec3f(0.0)")
        varyings = [{"name": v.name, "type": self.type_name(v.type), "value": self.expr(v.value),
                     "comment": comment_text(v.label or "")} for v in stage.varyings]
        outputs = [self.expr(stage.outputs["position"]), normal, self.expr(stage.outputs["clip"]),
                   *(v["value"] for v in varyings)]
        interface = ["outputs.clip", *(f"outputs.{v['name']}" for v in varyings)]
        used = [name for name in VERTEX_ATTRIBUTES if name in stage.builtins] or ["vertex_position"]
        attributes = [{"location": ATTRIBUTE_LOCATIONS[name], "name": ATTRIBUTE_FIELDS[name], "builtin": name,
                       "type": self.type_name(BUILTINS[name])} for name in used]
        return render(
            "wgsl.material.j2",
            attributes=attributes,
            varyings=varyings,
            vertex_body=vertex_body,
            outputs=outputs,
            interface=interface,
            **self.module_fields(functions),  # the fragment stage, printed after the vertex stage
        )


def emit_wgsl_material(program: Program) -> str:
    return WgslMaterialEmitter(program).emit()
