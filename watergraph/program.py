"""The scheduled, linear form of a graph that every backend (and the NumPy evaluator) reads.

A :class:`Program` is made of statements (``Let`` temporaries and bounded ``LoopStmt`` loops)
whose values are small :class:`Expr` trees. Values used more than once, texture reads, labelled
values and loop-carried state are named :class:`Temp` s; everything else is inlined (naga's rule).
Names are filled in by the naming pass; the scheduler leaves them empty.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .errors import SourceLocation
from .types import Type


@dataclass(eq=False, slots=True)  # one per scheduled value: no per-instance dict
class Temp:
    """A named value: a ``let`` temporary, a function parameter, a loop state or loop index."""

    type: Type
    label: str | None
    kind: str  # "let", "param", "state", "index"
    fallback: str = "value"
    name: str = ""

    def __repr__(self) -> str:
        return f"<Temp {self.kind} {self.name or self.label}: {self.type}>"


@dataclass(eq=False, slots=True)  # one per scheduled value: no per-instance dict
class Expr:
    """An inlined operation; ``op == "ref"`` reads a :class:`Temp`."""

    op: str
    args: tuple[Expr, ...]
    attrs: tuple[Any, ...]
    type: Type
    temp: Temp | None = None
    label: str | None = None
    loc: SourceLocation | None = None

    @staticmethod
    def ref(temp: Temp) -> Expr:
        return Expr("ref", (), (), temp.type, temp)


@dataclass(eq=False, slots=True)  # one per scheduled value: no per-instance dict
class Let:
    temp: Temp
    value: Expr
    loc: SourceLocation | None


@dataclass(eq=False)
class LoopStmt:
    """``for index in range(count): body; states = updates; if stop: break``.

    Every update and the stop condition are already baked into temporaries (or are constants) by
    the scheduler, so an emitter may assign the states one after another without a hazard.
    """

    count: int
    index: Temp
    states: list[Temp]
    inits: list[Expr]
    body: list[Stmt]
    updates: list[Expr]
    stop: Expr | None
    label: str | None
    loc: SourceLocation | None


Stmt = Let | LoopStmt


@dataclass(eq=False)
class FunctionDef:
    label: str
    params: list[Temp]
    body: list[Stmt]
    result: Expr
    return_type: Type
    loc: SourceLocation | None
    doc: str | None
    name: str = ""


@dataclass(frozen=True)
class UniformInput:
    name: str
    type: Type
    default: tuple[Any, ...]
    doc: str
    range: tuple[float, float] | None


@dataclass(frozen=True)
class TextureInput:
    name: str
    type: Type
    doc: str
    wrap: str = "clamp"  # "clamp" or "repeat": the sampler state a renderer must set for it
    required: bool = False  # no stand-in anywhere: see watergraph.dsl.texture

    @property
    def kind(self) -> str:
        return "depth" if self.type.name == "depth2d" else "color"


@dataclass(eq=False)
class Program:
    name: str
    functions: list[FunctionDef]
    body: list[Stmt]
    result: Expr
    uniforms: list[UniformInput]
    textures: list[TextureInput]
    builtins: list[str]
    loc: SourceLocation | None
    doc: str | None
    tolerance: dict[str, float] = field(default_factory=dict)
    pass_report: dict[str, int] = field(default_factory=dict)
    vertex: VertexStage | None = None  # a material's vertex stage; None for a full-screen graph

    def function_named(self, name: str) -> FunctionDef:
        return next(f for f in self.functions if f.name == name)


@dataclass(eq=False)
class Varying:
    """A value the vertex stage writes and the fragment stage reads, interpolated (``varying`` op)."""

    type: Type
    label: str | None
    value: Expr  # in the vertex stage
    name: str = ""


@dataclass(eq=False)
class VertexStage:
    """A material's per-vertex statements and outputs. ``position`` and ``normal`` are in object
    space (three.js ``positionNode`` / ``normalNode``); ``clip`` is projection * view * model *
    position, what ``gl_Position`` receives. ``functions`` are those this stage calls (a function
    both stages call is the same :class:`FunctionDef` in both lists)."""

    functions: list[FunctionDef]
    body: list[Stmt]
    position: Expr
    normal: Expr | None
    clip: Expr
    varyings: list[Varying]
    builtins: list[str]

    def results(self) -> list[Expr]:
        """Every expression the stage writes out, in a fixed order."""
        extra = [self.normal] if self.normal is not None else []
        return [self.clip, self.position, *extra, *(v.value for v in self.varyings)]


def walk_exprs(stmts: list[Stmt]) -> list[Expr]:
    """Every top-level expression of a statement list (recursing into loops)."""
    found: list[Expr] = []
    for stmt in stmts:
        if isinstance(stmt, Let):
            found.append(stmt.value)
        else:
            found.extend(stmt.inits)
            found.extend(walk_exprs(stmt.body))
            found.extend(stmt.updates)
            if stmt.stop is not None:
                found.append(stmt.stop)
    return found


def expr_nodes(expr: Expr) -> list[Expr]:
    """An expression tree's nodes, iteratively (pre-order)."""
    out: list[Expr] = []
    stack = [expr]
    while stack:
        e = stack.pop()
        out.append(e)
        stack.extend(reversed(e.args))
    return out


def fragment_functions(program: Program) -> list[FunctionDef]:
    """The functions the fragment stage calls (all of them for a full-screen graph), callees first."""
    if program.vertex is None:
        return program.functions
    used: set[int] = set()
    pending = [*walk_exprs(program.body), program.result]
    while pending:
        for node in expr_nodes(pending.pop()):
            if node.op == "call" and id(node.attrs[0]) not in used:
                used.add(id(node.attrs[0]))
                function = node.attrs[0]
                pending.extend([*walk_exprs(function.body), function.result])
    return [f for f in program.functions if id(f) in used]
