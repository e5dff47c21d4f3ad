"""Stage placement: which values a material computes per vertex, which per fragment, and the varyings.

The rule, implemented by :func:`split_stages` and nowhere else:

1. **Needs.** Every value needs the stages its inputs require. Mesh attributes (``vertex_position``,
   ``vertex_normal``, ``vertex_uv``) need the vertex stage; per-pixel inputs (``screen_uv``,
   ``frag_coord``) and every texture read need the fragment stage; constants, uniforms and per-draw
   builtins (``time``, the matrices) need neither: they are *uniform*. A value needs the union of
   what its operands need; a call adds what its function's body reads.
2. **Placement.** A value that needs the fragment stage is computed per fragment. Otherwise a value
   that needs the vertex stage is computed per vertex: the earliest stage all its inputs allow. A
   uniform value is computed in each stage that uses it and is never interpolated.
3. **Pins.** ``wg.per_fragment(v)`` makes ``v`` need the fragment stage (its operands still follow
   rule 2, so ``per_fragment(normalize(n))`` interpolates ``n`` and normalises per fragment);
   ``wg.per_vertex(v)`` makes ``v`` need the vertex stage, and is an error if ``v`` needs the
   fragment stage. A pin inside a ``@wg.function`` body has no effect: a call runs whole in one stage.
4. **Loops.** A value in a loop body that depends on the loop's index or state is computed in the
   loop's stage.
5. **Varyings.** Where a per-fragment value reads a per-vertex one, that operand becomes a varying:
   the vertex stage writes it, the rasteriser interpolates it (perspective-correct), the fragment
   stage reads it. Only ``float`` and ``vecN`` values can be varyings: a per-vertex value of another
   type (``bool``, ``int``, a matrix) read per fragment is computed again in the fragment stage from
   its operands, by this same rule (so ``vertex_position().x < 0.5`` read by the colour compares the
   interpolated position per fragment, as three.js does). Loops, and calls of functions that read a
   mesh attribute, are not recomputed: one of those read per fragment is an error that says so and
   names ``wg.per_fragment``.
6. **Outputs.** ``position`` and ``normal`` are vertex-stage outputs: needing the fragment stage is
   an error that names the fragment-only input they reach.

7. **Surface reads in functions.** A ``@wg.function`` whose body reads ``view_position``,
   ``view_normal`` or ``world_position`` is inlined where it is called in a material: those are made
   from the material's own interpolated surface, which a function called per fragment could not
   otherwise see; its operations then follow rules 1 to 6 like any others.

In a material, ``view_position`` is ``(view * model * vec4(position, 1)).xyz``, ``world_position``
is ``(model * vec4(position, 1)).xyz`` and ``view_normal``
is ``normalize((view * model * vec4(normal, 0)).xyz)`` (``normal`` defaults to ``vertex_normal``;
the model matrix is assumed to scale uniformly), built from the material's own outputs, so the
water nodes written for full-screen graphs shade a displaced mesh unchanged. A full-screen graph
has only the fragment stage: :func:`check_fragment_graph` removes its pins and rejects vertex inputs.
"""

from __future__ import annotations

from dataclasses import dataclass

from .. import types as t
from ..builtins import BUILTIN_STAGES
from ..errors import StageError
from ..ir import STAGE_PIN, Function, Graph, LoopBody, Material, Node, nodes_and_functions, operands, topological_order
from .inline import inline_where
from .rewrite import PassResult, Rewriter

VERTEX = "vertex"
FRAGMENT = "fragment"
UNIFORM = "uniform"
FRAGMENT_OPS = frozenset({"sample", "sample_level", "load", "texture_size"})
MAX_VARYINGS = 15
"""GLSL ES 3.00 guarantees 15 vec4 varyings (``GL_MAX_VARYING_VECTORS``); WebGPU 15 inter-stage
locations besides the position: every target can take this many, each of any float width."""


@dataclass
class StagedMaterial:
    """The split: the fragment colour (reading ``varying`` leaves), the vertex outputs, the varyings."""

    name: str
    color: Node
    position: Node
    normal: Node | None
    clip: Node
    varyings: list[Node]  # vertex-stage values; varying leaf k reads varyings[k]


def _builtin(name: str, type_: t.Type, like: Node) -> Node:
    return Node("builtin", (), (name,), type_, name, like.loc)


def _to_view(vector: Node, w: float, model: Node, view: Node, label: str | None) -> Node:
    """``(view * (model * vec4(vector, w))).xyz`` as IR nodes."""
    one = Node("const", (), ((w,),), t.FLOAT, None, vector.loc)
    homogeneous = Node("construct", (vector, one), ("vec4",), t.VEC4, None, vector.loc)
    world = Node("matmul", (model, homogeneous), (), t.VEC4, None, vector.loc)
    eye = Node("matmul", (view, world), (), t.VEC4, None, vector.loc)
    return Node("swizzle", (eye,), ((0, 1, 2),), t.VEC3, label, vector.loc)


def _to_world(position: Node, model: Node) -> Node:
    """``(model * vec4(position, 1)).xyz``: the same nodes as :func:`_to_view` builds on its way, so
    CSE computes the world point once where both are read."""
    one = Node("const", (), ((1.0,),), t.FLOAT, None, position.loc)
    homogeneous = Node("construct", (position, one), ("vec4",), t.VEC4, None, position.loc)
    world = Node("matmul", (model, homogeneous), (), t.VEC4, None, position.loc)
    return Node("swizzle", (world,), ((0, 1, 2),), t.VEC3, "world_position", position.loc)


class _PinStripper:
    """Removes pins (recording them) and, in a material, replaces the surface builtins."""

    def __init__(self, surface: dict[str, Node] | None, context: str) -> None:
        self.pins: dict[int, tuple[str, Node]] = {}
        self.surface = surface
        self.context = context
        self.rewriter = Rewriter(self.visit)

    def visit(self, node: Node) -> Node:
        if node.op == STAGE_PIN:
            target = node.args[0]
            self.pins[id(target)] = (node.attrs[0], node)
            return target
        if node.op == "builtin" and BUILTIN_STAGES.get(node.attrs[0]) == "surface" and self.surface is not None:
            replacement = self.surface.get(node.attrs[0])
            if replacement is None:
                raise StageError(f"the material's {self.context} reads {node.attrs[0]}, which is made from it",
                                 op=node.op, label=node.label, location=node.loc,
                                 expected="position and normal computed without view_position, view_normal, "
                                          "world_position",
                                 found=f"{node.attrs[0]} in {self.context}")
            return replacement
        return node


def _leaf_needs(node: Node) -> frozenset[str]:
    if node.op == "builtin":
        stage = BUILTIN_STAGES.get(node.attrs[0])
        if stage == VERTEX:
            return frozenset((VERTEX,))
        if stage in (FRAGMENT, "surface"):
            return frozenset((FRAGMENT,))
    if node.op in FRAGMENT_OPS:
        return frozenset((FRAGMENT,))
    return frozenset()


def _first_input_needing(roots: list[Node], stage: str) -> Node | None:
    """The first input (builtin or texture read) under ``roots`` that needs ``stage``, for messages."""
    nodes, _ = nodes_and_functions(roots)
    return next((n for n in nodes if stage in _leaf_needs(n)), None)


class _Placement:
    """Rules 1 to 4: the needs and the stage of every node reachable from the material's roots."""

    def __init__(self, roots: list[Node], pins: dict[int, tuple[str, Node]]) -> None:
        self.pins = pins
        self.needs: dict[int, frozenset[str]] = {}
        self.loops_reached: dict[int, frozenset[int]] = {}
        self.loop_nodes: dict[int, Node] = {}
        self.function_needs: dict[int, frozenset[str]] = {}
        self.stages: dict[int, str] = {}
        _, functions = nodes_and_functions(roots)
        for function in functions:  # callees first
            body, _ = nodes_and_functions([function.result])
            needs: frozenset[str] = frozenset()
            for node in body:
                needs |= _leaf_needs(node)
                if node.op == "call" and id(node.function) in self.function_needs:
                    needs |= self.function_needs[id(node.function)]
            self.function_needs[id(function)] = needs
        self.order = topological_order(roots)
        for node in self.order:
            self._measure(node)

    def _measure(self, node: Node) -> None:
        key = id(node)
        if node.op in ("loop_index", "loop_state"):
            self.needs[key] = frozenset()
            self.loops_reached[key] = frozenset((node.attrs[0],))
            return
        needs = _leaf_needs(node)
        reached: frozenset[int] = frozenset()
        for arg in operands(node):
            needs |= self.needs[id(arg)]
            reached |= self.loops_reached[id(arg)]
        if node.op == "call":
            needs |= self.function_needs[id(node.function)]
        if node.op == "loop":
            self.loop_nodes[node.loop_body.loop_id] = node
            reached -= {node.loop_body.loop_id}
        pin = self.pins.get(key)
        if pin is not None:
            stage, pin_node = pin
            if stage == VERTEX and FRAGMENT in needs:
                source = _first_input_needing([node], FRAGMENT)
                raise StageError("wg.per_vertex on a value that needs a fragment-only input", op=node.op,
                                 label=node.label, location=pin_node.loc, expected="a value the vertex stage can "
                                 "compute (mesh attributes, uniforms, per-draw builtins)",
                                 found=_describe_input(source))
            needs |= {stage}
        self.needs[key] = needs
        self.loops_reached[key] = reached

    def stage(self, node: Node) -> str:
        key = id(node)
        known = self.stages.get(key)
        if known is not None:
            return known
        needs = self.needs[key]
        stage = FRAGMENT if FRAGMENT in needs else VERTEX if VERTEX in needs else UNIFORM
        for loop_id in self.loops_reached[key]:
            stage = _later(stage, self.stage(self.loop_nodes[loop_id]))
        self.stages[key] = stage
        return stage


def _later(a: str, b: str) -> str:
    order = (UNIFORM, VERTEX, FRAGMENT)
    return a if order.index(a) >= order.index(b) else b


def _describe_input(node: Node | None) -> str:
    if node is None:
        return "a value pinned with wg.per_fragment"
    what = node.attrs[0] if node.op == "builtin" else f"a read of texture '{node.args[0].attrs[0]}' ({node.op})"
    return f"{what}, {node.op} node" + (f" at {node.loc}" if node.loc else "")


class _FragmentBuilder:
    """Rule 5: the fragment colour rebuilt so that every per-vertex operand is a varying leaf."""

    def __init__(self, placement: _Placement) -> None:
        self.placement = placement
        self.memo: dict[int, Node] = {}
        self.varyings: list[Node] = []
        self.varying_leaves: dict[int, Node] = {}

    def varying(self, source: Node, reader: Node) -> Node:
        leaf = self.varying_leaves.get(id(source))
        if leaf is not None:
            return leaf
        if len(self.varyings) == MAX_VARYINGS:
            raise StageError("too many varyings", op=source.op, label=source.label, location=source.loc,
                             expected=f"at most {MAX_VARYINGS} per-vertex values read per fragment",
                             found=f"{MAX_VARYINGS + 1} or more",
                             hint="compute more per fragment (wg.per_fragment) or pack values into vectors")
        leaf = Node("varying", (), (len(self.varyings),), source.type, None, source.loc)
        self.varyings.append(source)
        self.varying_leaves[id(source)] = leaf
        return leaf

    def operand(self, arg: Node, reader: Node) -> Node:
        if arg.op not in ("loop_index", "loop_state") and self.placement.stage(arg) == VERTEX:
            if _interpolatable(arg):
                return self.varying(arg, reader)
            return self.recompute(arg, reader)
        return self.node(arg)

    def recompute(self, source: Node, reader: Node) -> Node:
        """A per-vertex value that cannot be interpolated, computed per fragment from its operands."""
        done = self.memo.get(id(source))
        if done is not None:
            return done
        reads_attributes = source.op == "call" and VERTEX in self.placement.function_needs[id(source.function)]
        if source.op in ("loop", "loop_out") or reads_attributes or self.placement.loops_reached[id(source)]:
            raise StageError(f"a per-vertex {source.type} value is read per fragment", op=source.op,
                             label=source.label, location=source.loc,
                             expected="a float or vecN value (interpolated), or a plain operation (computed "
                             "again per fragment)",
                             found=f"{source.type} from a {'call' if source.op == 'call' else 'loop'}, read by "
                             f"'{reader.op}'" + (f" at {reader.loc}" if reader.loc else ""),
                             hint="pin the value with wg.per_fragment(...) to compute it per fragment")
        rebuilt = self.rebuild(source)
        self.memo[id(source)] = rebuilt
        return rebuilt

    def node(self, root: Node) -> Node:
        """Iterative: rebuild ``root`` and every non-vertex node under it, operands first."""
        stack: list[tuple[Node, bool]] = [(root, False)]
        while stack:
            node, ready = stack.pop()
            if id(node) in self.memo:
                continue
            children = [a for a in operands(node) if id(a) not in self.memo and (
                a.op in ("loop_index", "loop_state") or self.placement.stage(a) != VERTEX)]
            if not ready and children:
                stack.append((node, True))
                stack.extend((c, False) for c in reversed(children))
                continue
            self.memo[id(node)] = self.rebuild(node)
        return self.memo[id(root)]

    def rebuild(self, node: Node) -> Node:
        if node.op in ("loop_index", "loop_state", "param"):
            return node
        if node.op == "call" and VERTEX in self.placement.function_needs[id(node.function)]:
            source = _first_input_needing([node.function.result], VERTEX)
            raise StageError(f"function '{node.function.name}' reads a vertex-only input but is needed per "
                             "fragment", op="call", label=node.label, location=node.loc,
                             expected="a function called per fragment reads no mesh attribute",
                             found=_describe_input(source), hint="pass the attribute in as a parameter")
        args = tuple(self.operand(a, node) for a in node.args)
        attrs = node.attrs
        if node.op == "loop":
            body = node.loop_body
            next_states = tuple(self.operand(n, node) for n in body.next_states)
            stop = self.operand(body.stop, node) if body.stop is not None else None
            attrs = (attrs[0], LoopBody(body.loop_id, body.index, body.states, next_states, stop, body.state_labels))
        if attrs is node.attrs and all(a is b for a, b in zip(args, node.args, strict=True)):
            return node
        return Node(node.op, args, attrs, node.type, node.label, node.loc)


def _interpolatable(node: Node) -> bool:
    return node.type.scalar == "float" and node.type.kind in ("scalar", "vector")


def _reads_the_surface(function: Function) -> bool:
    """Whether ``function``'s body reads view_position, view_normal or world_position (rule 7)."""
    return any(node.op == "builtin" and BUILTIN_STAGES.get(node.attrs[0]) == "surface"
               for node in topological_order([function.result]))


def split_stages(material: Material) -> StagedMaterial:
    """Apply the placement rule to a traced material (see the module docstring)."""
    roots = inline_where([material.position, *([material.normal] if material.normal is not None else []),
                          material.color], _reads_the_surface)  # rule 7
    material_position, material_color = roots[0], roots[-1]
    material_normal = roots[1] if material.normal is not None else None
    vertex_outputs = _PinStripper({}, "position or normal")
    position = vertex_outputs.rewriter.node(material_position)
    normal = vertex_outputs.rewriter.node(material_normal) if material_normal is not None else None
    model = _builtin("model_matrix", t.MAT4, position)
    view = _builtin("view", t.MAT4, position)
    projection = _builtin("projection", t.MAT4, position)
    surface_normal = normal if normal is not None else _builtin("vertex_normal", t.VEC3, position)
    view_position = _to_view(position, 1.0, model, view, "view_position")
    view_normal_raw = _to_view(surface_normal, 0.0, model, view, None)
    view_normal = Node("normalize", (view_normal_raw,), (), t.VEC3, "view_normal", position.loc)
    homogeneous_view = Node("construct", (view_position, Node("const", (), ((1.0,),), t.FLOAT, None, position.loc)),
                            ("vec4",), t.VEC4, None, position.loc)
    clip = Node("matmul", (projection, homogeneous_view), (), t.VEC4, "clip_position", position.loc)
    world_position = _to_world(position, model)
    fragment_inputs = _PinStripper({"view_position": view_position, "view_normal": view_normal,
                                    "world_position": world_position}, "color")
    fragment_inputs.rewriter.memo.update(vertex_outputs.rewriter.memo)
    fragment_inputs.rewriter.functions.update(vertex_outputs.rewriter.functions)
    color = fragment_inputs.rewriter.node(material_color)
    pins = {**vertex_outputs.pins, **fragment_inputs.pins}

    roots = [position, *([normal] if normal is not None else []), clip, color]
    placement = _Placement(roots, pins)
    for output, what in ((position, "position"), (normal, "normal")):
        if output is not None and FRAGMENT in placement.needs[id(output)]:
            raise StageError(f"the material's {what} needs a fragment-only input", op=output.op,
                             label=output.label, location=output.loc,
                             expected=f"{what} computed per vertex (mesh attributes, uniforms, per-draw builtins)",
                             found=_describe_input(_first_input_needing([output], FRAGMENT)))
    builder = _FragmentBuilder(placement)
    fragment_color = builder.operand(color, color)
    return StagedMaterial(material.name, fragment_color, position, normal, clip, builder.varyings)


def check_fragment_graph(graph: Graph) -> PassResult:
    """A full-screen graph: remove pins (``per_fragment`` is a no-op) and reject vertex-stage inputs."""
    nodes, _, _ = graph.reachable()
    # only a builtin can need the vertex stage (_leaf_needs), so the others are not asked (it makes
    # a frozenset per call)
    if not any(n.op == STAGE_PIN or (n.op == "builtin" and VERTEX in _leaf_needs(n)) for n in nodes):
        return PassResult(graph, 0)
    for node in nodes:
        if VERTEX in _leaf_needs(node):
            raise StageError(f"graph '{graph.name}' reads the vertex-only input {node.attrs[0]}", op=node.op,
                             label=node.label, location=node.loc,
                             expected="per-pixel and per-draw inputs (a full-screen graph has no vertex stage)",
                             found=node.attrs[0], hint="make it a @wg.material to use mesh attributes")
        if node.op == STAGE_PIN and node.attrs[0] == VERTEX:
            raise StageError(f"wg.per_vertex in graph '{graph.name}', which has no vertex stage", op=node.args[0].op,
                             label=node.args[0].label, location=node.loc, expected="a @wg.material",
                             found="a @wg.graph")
    stripper = _PinStripper(None, "color")
    output = stripper.rewriter.node(graph.output)
    return PassResult(Graph(graph.name, output, graph.doc, graph.loc, graph.traced_node_count, graph.tolerance),
                      len(stripper.pins))


__all__ = ["MAX_VARYINGS", "StagedMaterial", "check_fragment_graph", "split_stages"]
