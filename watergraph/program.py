"""The scheduled, linear form of a graph that every backend (and the NumPy evaluator) reads.

A :class:`Program` is a list of :class:`Stage` s (a full-screen graph has one, a fragment stage; a
material a vertex and a fragment stage) plus the inputs they share. A stage is statements (``Let``
temporaries and bounded ``LoopStmt`` loops) whose values are small :class:`Expr` trees, its named
outputs, and what it reads (:class:`Reads`), found once by the scheduler so that no backend scans
a stage again to learn what to declare. Values used more than once, texture reads, labelled values
and loop-carried state are named :class:`Temp` s; everything else is inlined (naga's rule). Names
are filled in by the naming pass; the scheduler leaves them empty.
"""

from __future__ import annotations

from collections.abc import Iterable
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
    reads: Reads = field(default_factory=lambda: Reads())  # itself and its callees: see read_facts


@dataclass(frozen=True)
class Reads:
    """The inputs a body reads and the functions it calls, itself or through its callees.

    Emitters declare from these (a uniform a stage never reads is not declared in it, a function that
    reads a screen builtin is given it as a parameter in TSL, ...); :func:`read_facts` finds them in
    one scan per body, callees first, so a call adds its callee's facts without rescanning it.
    """

    builtins: frozenset[str] = frozenset()
    uniforms: frozenset[str] = frozenset()
    textures: frozenset[str] = frozenset()
    calls: frozenset[int] = frozenset()  # id() of every FunctionDef reached

    def __or__(self, other: Reads) -> Reads:
        return Reads(self.builtins | other.builtins, self.uniforms | other.uniforms,
                     self.textures | other.textures, self.calls | other.calls)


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
class Varying:
    """A value the vertex stage writes and the fragment stage reads, interpolated (``varying`` op)."""

    type: Type
    label: str | None
    value: Expr  # in the vertex stage
    name: str = ""


STAGE_KINDS = ("vertex", "fragment")
"""In pipeline order: a Program's stages are listed in this order."""


@dataclass(eq=False)
class Stage:
    """One stage of a Program: its statements, its named outputs and what it reads.

    A fragment stage has one output, ``color``. A vertex stage has ``clip`` (projection * view *
    model * position, what ``gl_Position`` receives), ``position`` and, when the material gives one,
    ``normal`` (both in object space: three.js ``positionNode`` / ``normalNode``), and the
    ``varyings`` the fragment stage reads interpolated. ``functions`` are those the stage calls,
    callees first (a function both stages call is the same :class:`FunctionDef` in both lists).
    ``uniform_prefix`` counts the top-level statements before the first loop: only there (and in the
    outputs, when the body has no loop) is control flow uniform in a fragment stage, which is where
    WGSL allows an implicit-derivative texture read.
    """

    kind: str
    body: list[Stmt]
    outputs: dict[str, Expr]
    functions: list[FunctionDef]
    reads: Reads
    varyings: list[Varying] = field(default_factory=list)
    uniform_prefix: int = 0

    @property
    def result(self) -> Expr:
        """A fragment stage's colour."""
        return self.outputs["color"]

    @property
    def builtins(self) -> list[str]:
        return sorted(self.reads.builtins)

    @property
    def normal(self) -> Expr | None:
        return self.outputs.get("normal")

    def roots(self) -> list[Expr]:
        """Every expression the stage writes out, in a fixed order (outputs, then varyings)."""
        return [*self.outputs.values(), *(v.value for v in self.varyings)]

    def uniform_outputs(self) -> bool:
        """Whether the outputs are computed in uniform control flow (no loop before them)."""
        return self.kind == "fragment" and self.uniform_prefix == len(self.body)


@dataclass(eq=False)
class Program:
    """A compiled graph or material: its stages (:data:`STAGE_KINDS` order) and the inputs they share.

    ``functions`` lists every function any stage calls, callees first; ``uniforms`` and ``textures``
    every input of any stage, sorted by name (the names renderers bind by).
    """

    name: str
    stages: list[Stage]
    functions: list[FunctionDef]
    uniforms: list[UniformInput]
    textures: list[TextureInput]
    loc: SourceLocation | None
    doc: str | None
    tolerance: dict[str, float] = field(default_factory=dict)
    pass_report: dict[str, int] = field(default_factory=dict)

    def stage(self, kind: str) -> Stage | None:
        return next((s for s in self.stages if s.kind == kind), None)

    @property
    def fragment(self) -> Stage:
        stage = self.stage("fragment")
        assert stage is not None, "every Program has a fragment stage"
        return stage

    @property
    def vertex(self) -> Stage | None:
        """A material's vertex stage; None for a full-screen graph."""
        return self.stage("vertex")

    @property
    def builtins(self) -> list[str]:
        """Every builtin any stage reads, sorted."""
        return sorted(set().union(*(s.reads.builtins for s in self.stages)))

    def function_named(self, name: str) -> FunctionDef:
        return next(f for f in self.functions if f.name == name)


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


def read_facts(stmts: list[Stmt], results: Iterable[Expr]) -> Reads:
    """What ``stmts`` and ``results`` read, with the facts of every function they call (which must
    already be known: functions are scheduled callees first). One scan of the body, none of a callee."""
    builtins: set[str] = set()
    uniforms: set[str] = set()
    textures: set[str] = set()
    callees: dict[int, FunctionDef] = {}
    for root in [*walk_exprs(stmts), *results]:
        for node in expr_nodes(root):
            if node.op == "builtin":
                builtins.add(node.attrs[0])
            elif node.op == "uniform":
                uniforms.add(node.attrs[0])
            elif node.op == "texture":
                textures.add(node.attrs[0])
            elif node.op == "call":
                callees[id(node.attrs[0])] = node.attrs[0]
    reads = Reads(frozenset(builtins), frozenset(uniforms), frozenset(textures), frozenset(callees))
    for callee in callees.values():
        reads = reads | callee.reads
    return reads


def make_stage(kind: str, body: list[Stmt], outputs: dict[str, Expr], functions: list[FunctionDef],
               varyings: list[Varying] | None = None) -> Stage:
    """A stage with its facts: what it reads, the functions it calls (those of ``functions`` it
    reaches, in that order) and how many statements come before its first loop."""
    varyings = varyings or []
    reads = read_facts(body, [*outputs.values(), *(v.value for v in varyings)])
    uniform_prefix = next((i for i, stmt in enumerate(body) if isinstance(stmt, LoopStmt)), len(body))
    return Stage(kind, body, outputs, [f for f in functions if id(f) in reads.calls], reads, varyings,
                 uniform_prefix)
