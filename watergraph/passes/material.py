"""A material all the way to a two-stage Program: stages -> (typecheck, cse, fold, cse, dce) -> schedule -> name.

The stage pass (:mod:`.stages`) splits the traced material; the ordinary graph passes then run once
over both stages together, so a function or an expression both stages use is merged and optimised
once. They take one root, so the roots travel as the arguments of one ``call`` of a function that
returns nothing anyone reads (:func:`~watergraph.ir.bundle_roots`): every pass already rewrites call arguments. The
bundle is opened again before scheduling and never reaches a Program.
"""

from __future__ import annotations

from collections.abc import Callable

from ..ir import Graph, Material, Node, bundle_roots, functions_in_order, nodes_and_functions
from ..program import FunctionDef, Program, Varying, make_stage
from .name import name_bodies, name_globals, name_scope
from .schedule import _NEVER_BAKED, _check_roots_on_top, _Scheduler, program_inputs, schedule_function
from .stages import split_stages


class _StageScheduler(_Scheduler):
    """The vertex stage has several roots: a root that other values also read is baked, so that
    it is printed once (the scheduler alone counts only uses as an operand)."""

    def choose_baked(self) -> None:
        read = [root for root in self.roots if self.uses(root) >= 1 and root.op not in _NEVER_BAKED]
        super().choose_baked()
        for root in read:
            self.bake(root)

    def __init__(self, roots: list[Node], params: dict, functions: dict[int, FunctionDef],
                 root_names: dict[int, str] | None = None) -> None:
        super().__init__(roots, params, functions)
        self.root_names = root_names or {}

    def fallback_name(self, node: Node) -> str:
        return self.root_names.get(id(node)) or super().fallback_name(node)


def _stage_functions(roots: list[Node], definitions: dict[int, FunctionDef]) -> list[FunctionDef]:
    return [definitions[id(f)] for f in functions_in_order(roots)]


def compile_material_stages(material: Material, optimize: Callable[[Graph], tuple[Graph, dict[str, int]]]) -> Program:
    """Split, optimise, schedule and name ``material``; returns the Program with ``vertex`` set."""
    staged = split_stages(material)
    vertex_roots = [staged.position, *([staged.normal] if staged.normal is not None else []), staged.clip,
                    *staged.varyings]
    roots = [staged.color, *vertex_roots]
    carrier = bundle_roots(roots, "wg_stage_roots", "root")
    optimized, report = optimize(Graph(material.name, carrier, material.doc, material.loc, material.traced_node_count,
                                       material.tolerance))
    roots = list(optimized.output.args)
    color, vertex_roots = roots[0], roots[1:]
    has_normal = staged.normal is not None
    position = vertex_roots[0]
    normal = vertex_roots[1] if has_normal else None
    clip = vertex_roots[2 if has_normal else 1]
    varying_sources = vertex_roots[3 if has_normal else 2:]

    all_nodes, functions = nodes_and_functions(roots)
    definitions: dict[int, FunctionDef] = {}
    ordered: list[FunctionDef] = []
    for function in functions:
        definition = schedule_function(function, definitions)
        definitions[id(function)] = definition
        ordered.append(definition)
    fragment = _Scheduler([color], {}, definitions)
    fragment_body = fragment.build()
    _check_roots_on_top(fragment, color)
    names = {id(position): "position", id(clip): "clip_position"}
    if normal is not None:
        names[id(normal)] = "normal"
    vertex = _StageScheduler(vertex_roots, {}, definitions, names)
    vertex_body = vertex.build()
    for root in vertex_roots:
        _check_roots_on_top(vertex, root)

    uniforms, textures = program_inputs(all_nodes)
    varyings = [Varying(source.type, source.label or (source.function.name if source.op == "call" else None),
                        vertex.expr(source)) for source in varying_sources]
    outputs = {"clip": vertex.expr(clip), "position": vertex.expr(position)}
    if normal is not None:
        outputs["normal"] = vertex.expr(normal)
    vertex_stage = make_stage("vertex", vertex_body, outputs, _stage_functions(vertex_roots, definitions), varyings)
    fragment_stage = make_stage("fragment", fragment_body, {"color": fragment.expr(color)}, ordered)
    program = Program(
        name=material.name,
        stages=[vertex_stage, fragment_stage],
        functions=ordered,
        uniforms=uniforms,
        textures=textures,
        loc=material.loc,
        doc=material.doc,
        tolerance=dict(material.tolerance),
    )
    report["stages_varyings"] = len(varyings)
    report["named"] = name_material(program)
    program.pass_report = report
    return program


def name_material(program: Program) -> int:
    """As :func:`~.name.name_program` (the same input checks and reserved names), plus the varyings
    (global names) and the vertex body (a scope of its own)."""
    assert program.vertex is not None
    globals_, count = name_globals(program)
    for varying in program.vertex.varyings:
        varying.name = globals_.fresh(f"v_{varying.label or 'interpolated'}")
        count += 1
    count += name_bodies(program, globals_)
    return count + name_scope(program.vertex.body, program.vertex.roots(), globals_)


__all__ = ["compile_material_stages", "name_material"]
