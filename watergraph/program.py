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


@dataclass(eq=False)
class Temp:
    """A named value: a ``let`` temporary, a function parameter, a loop state or loop index."""

    type: Type
    label: str | None
    kind: str  # "let", "param", "state", "index"
    fallback: str = "value"
    name: str = ""

    def __repr__(self) -> str:
        return f"<Temp {self.kind} {self.name or self.label}: {self.type}>"


@dataclass(eq=False)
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


@dataclass(eq=False)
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
