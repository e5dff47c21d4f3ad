"""three.js TSL for materials: the factory returns ``positionNode``, ``normalNode`` and ``colorNode``.

The vertex stage's values are plain node constants that three.js builds into its vertex shader:
``positionNode`` (object space, what ``material.positionNode`` expects) and one ``varying( node,
name )`` per value the fragment stage reads interpolated. ``normalNode`` is the object-space normal,
interpolated and turned to view space with three's ``transformNormalToView`` (what
``material.normalNode`` expects). Mesh attributes default to ``positionGeometry``,
``normalGeometry`` and ``uv()``, the model matrix to ``modelWorldMatrix``: the module works as is
on a stock ``Mesh`` with either three.js backend.
"""

from __future__ import annotations

from watergraph.naming import js_string
from watergraph.program import Expr, Let, Program, Stmt, expr_nodes, read_facts, walk_exprs

from .templating import render
from .tsl import TslEmitter, node_type


class TslMaterialEmitter(TslEmitter):
    """Prints a Program with a vertex stage as a TSL factory of material nodes."""

    def __init__(self, program: Program, module_stem: str | None = None) -> None:
        super().__init__(program, module_stem)
        if program.vertex is None:
            raise ValueError("material nodes need a material (a Program with a vertex stage)")

    def vertex_statements(self) -> tuple[list[Stmt], set[str]]:
        """The vertex statements three.js needs (its own clip position replaces ours), and the
        builtins that they and the stage outputs read."""
        stage = self.program.vertex
        assert stage is not None
        roots = [stage.outputs["position"], *([stage.normal] if stage.normal is not None else []),
                 *(v.value for v in stage.varyings)]
        needed: set[int] = set()
        pending = list(roots)
        for stmt in reversed(stage.body):
            if isinstance(stmt, Let):
                continue
            pending.extend(walk_exprs([stmt]))  # its inits, body, updates and stop
        lets = {id(stmt.temp): stmt for stmt in stage.body if isinstance(stmt, Let)}
        while pending:
            for node in expr_nodes(pending.pop()):
                if node.op == "ref" and node.temp is not None and id(node.temp) in lets and id(node.temp) not in needed:
                    needed.add(id(node.temp))
                    pending.append(lets[id(node.temp)].value)
        kept = [s for s in stage.body if not isinstance(s, Let) or id(s.temp) in needed]
        return kept, set(read_facts(kept, roots).builtins)

    def factory_builtins(self) -> list[str]:
        """The builtins the factory takes as options: those the fragment stage, the functions and the
        vertex statements three.js needs read (the ``.tsl.d.ts`` declares the same list)."""
        program = self.program
        builtins = set(program.fragment.reads.builtins).union(*(f.reads.builtins for f in program.functions))
        return sorted(builtins | self.vertex_statements()[1])

    def vertex_lines(self) -> list[str]:
        """Straight-line vertex statements as plain node constants; a stage with a loop as a
        ``Fn`` (TSL's ``Loop`` needs one) returning every vertex output in one ``struct``, whose
        members :meth:`vertex_output` then reads."""
        statements = self.vertex_statements()[0]
        self.vertex_struct = any(not isinstance(stmt, Let) for stmt in statements)
        if not self.vertex_struct:
            return [f"\tconst {stmt.temp.name} = {self.expr(stmt.value)};" for stmt in statements
                    if isinstance(stmt, Let)]
        stage = self.program.vertex
        assert stage is not None
        self.use("Fn", "struct")
        members = [("position", stage.outputs["position"]), *(("normal", n) for n in [stage.normal] if n is not None),
                   *((v.name, v.value) for v in stage.varyings)]
        layout = ", ".join(f"{name}: {js_string(value.type.name)}" for name, value in members)
        body = self.block(statements, 2)
        values = ", ".join(self.expr(value) for _, value in members)
        return [f"\tconst wgVertexOutputs = struct( {{ {layout} }} );", "\tconst wgVertex = Fn( () => {", *body,
                f"\t\treturn wgVertexOutputs( {values} );", "\t} )();",
                "\t// @types/three 0.187 types a struct member (StructNode.get) as a Node of no type: each read",
                "\t// below states its member's type, as the struct's layout declares it (one cast per output)."]

    def vertex_output(self, name: str, value: Expr) -> str:
        if not self.vertex_struct:
            return self.expr(value)
        return f"/** @type {{{node_type(value.type)}}} */ ( wgVertex.get( {js_string(name)} ) )"

    def emit(self) -> str:
        program = self.program
        stage = program.vertex
        assert stage is not None
        self.use("Fn", "varying")
        functions = [self.function_block(f) for f in program.functions]
        vertex_body = self.vertex_lines()
        position = self.vertex_output("position", stage.outputs["position"])
        varyings = [{"name": v.name, "value": self.vertex_output(v.name, v.value), "quoted": js_string(v.name)}
                    for v in stage.varyings]
        normal = self.vertex_output("normal", stage.normal) if stage.normal is not None else None
        if normal is not None:
            self.use("normalize", "transformNormalToView")
        main_body = self.block(program.fragment.body, 2)
        result = self.expr(program.fragment.result)
        used_builtins = self.factory_builtins()
        return render(
            "tsl.material.js.j2",
            functions=functions,
            vertex_body=vertex_body,
            position=position,
            varyings=varyings,
            has_normal=normal is not None,
            normal=normal,
            normal_name=js_string("v_wg_normal"),
            main_body=main_body,
            result=result,
            **self.factory_parts("material", used_builtins, functions),
        )


def emit_tsl_material(program: Program, module_stem: str | None = None) -> str:
    """The material's module; ``module_stem`` as for :func:`.tsl.emit_tsl`."""
    return TslMaterialEmitter(program, module_stem).emit()
