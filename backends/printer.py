"""The statement structure every target prints alike, on which each emitter spells its own statements.

A block is its statements in order: a ``let`` for each temporary and, for a loop, its header comment,
its states, the loop, its body, the state updates (a state that carries itself over is left out)
and the early exit. Before the first statement of a run copied from an inlined function goes one
comment naming that function and where it is defined. Targets differ only in how each piece is
written (:class:`StatementPrinter`'s hooks): C-like languages (``backends.clike``) with ``let`` /
``for``, TSL (``backends.tsl``) with node constants and ``Loop``.
"""

from __future__ import annotations

from typing import ClassVar

from watergraph.naming import comment_text
from watergraph.program import Expr, FunctionDef, Let, LoopStmt, Stmt, Temp


def inlined_comment(loc: object, current: tuple[str, object] | None) -> tuple[str | None, tuple[str, object] | None]:
    """The provenance comment text for a statement copied out of an inlined function, when it is
    the first of that function's statements in a row, and the new "current function"."""
    function = getattr(loc, "function", "")
    if not function:
        return None, None
    origin = (function, getattr(loc, "function_loc", None))
    if origin == current:
        return None, current
    where = f" (defined at {origin[1]})" if origin[1] else ""
    return comment_text(f"inlined {function}{where}"), origin


def loop_comment(stmt: LoopStmt) -> str:
    """The comment above a loop: its label, where it was written, and its iteration bound."""
    where = f"at {stmt.loc}" if stmt.loc else ""
    return f"// loop '{comment_text(stmt.label or 'loop')}' {comment_text(where)}: at most {stmt.count} iterations"


def function_comment(function: FunctionDef) -> str:
    """A function's comment text: its name, where it is defined and its docstring's first line."""
    origin = f" (defined at {function.loc})" if function.loc else ""
    doc = f": {function.doc.strip().splitlines()[0]}" if function.doc else ""
    return comment_text(f"{function.label}{origin}{doc}")


class StatementPrinter:
    """Prints statement lists through per-target hooks; a subclass also implements :meth:`expr`."""

    indent_unit: ClassVar[str] = "    "
    inlined_from: tuple[str, object] | None = None  # the inlined function the last statement came from

    # --- hooks -------------------------------------------------------------------------------------

    def expr(self, e: Expr) -> str:
        raise NotImplementedError

    def let_line(self, stmt: Let) -> str:
        raise NotImplementedError

    def state_declaration(self, state: Temp, init: Expr) -> str:
        raise NotImplementedError

    def loop_open(self, stmt: LoopStmt) -> str:
        raise NotImplementedError

    def state_update(self, state: Temp, update: Expr) -> str:
        raise NotImplementedError

    def loop_exit(self, stop: Expr) -> list[tuple[int, str]]:
        """The early exit's lines, each with its indent relative to the loop body."""
        raise NotImplementedError

    def loop_close(self) -> str:
        raise NotImplementedError

    # --- the structure -----------------------------------------------------------------------------

    def line(self, indent: int, text: str) -> str:
        return self.indent_unit * indent + text

    def block(self, stmts: list[Stmt], indent: int) -> list[str]:
        lines: list[str] = []
        for stmt in stmts:
            comment, self.inlined_from = inlined_comment(stmt.loc, self.inlined_from)
            if comment:
                lines.append(self.line(indent, f"// {comment}"))
            if isinstance(stmt, Let):
                lines.append(self.line(indent, self.let_line(stmt)))
            else:
                lines.extend(self.loop(stmt, indent))
        return lines

    def loop(self, stmt: LoopStmt, indent: int) -> list[str]:
        lines = [self.line(indent, loop_comment(stmt))]
        lines += [self.line(indent, self.state_declaration(state, init))
                  for state, init in zip(stmt.states, stmt.inits, strict=True)]
        lines.append(self.line(indent, self.loop_open(stmt)))
        lines.extend(self.block(stmt.body, indent + 1))
        for state, update in zip(stmt.states, stmt.updates, strict=True):
            if not (update.op == "ref" and update.temp is state):
                lines.append(self.line(indent + 1, self.state_update(state, update)))
        if stmt.stop is not None:
            lines += [self.line(indent + 1 + depth, text) for depth, text in self.loop_exit(stmt.stop)]
        lines.append(self.line(indent, self.loop_close()))
        return lines

    def function_comment(self, function: FunctionDef) -> str:
        return function_comment(function)
