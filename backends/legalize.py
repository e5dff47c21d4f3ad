"""Program-to-Program rewrites a target needs before printing (its own rules, in its own module).

A target whose language forbids something the IR allows (WGSL's implicit-derivative texture read
outside uniform control flow, for example) rewrites the Program into one that says the same thing
in a form it accepts, and its printer then prints what it is given. :func:`map_program` is the one
walk they share: it rebuilds only what a rule changed (every untouched expression, temporary and
function is the original object), so the emitters of other targets, which print the same Program,
never see the rewrite.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from watergraph.program import Expr, FunctionDef, Let, Program, Stage, Stmt

Rule = Callable[[Expr, bool], Expr | None]
"""``rule(expr, uniform)``: a replacement for ``expr`` (whose operands are already rewritten), or None
to keep it. ``uniform`` says whether the expression is evaluated in uniform control flow: at the
top of a fragment stage before its first loop (see :attr:`Stage.uniform_prefix`)."""


NONE_UNIFORM = -1
"""A block's ``uniform_prefix`` when no statement of it, not even the first loop's inits, is in
uniform control flow."""


class _Mapper:
    def __init__(self, rule: Rule) -> None:
        self.rule = rule
        self.functions: dict[int, FunctionDef] = {}  # id(original) -> its rewritten copy (or itself)

    def expr(self, e: Expr, uniform: bool) -> Expr:
        args = tuple(self.expr(a, uniform) for a in e.args)
        attrs = e.attrs
        if e.op == "call":
            callee = self.functions.get(id(e.attrs[0]), e.attrs[0])
            attrs = (callee, *e.attrs[1:]) if callee is not e.attrs[0] else attrs
        changed = attrs is not e.attrs or any(new is not old for new, old in zip(args, e.args, strict=True))
        current = dataclasses.replace(e, args=args, attrs=attrs) if changed else e
        return self.rule(current, uniform) or current

    def block(self, stmts: list[Stmt], uniform_prefix: int) -> list[Stmt]:
        """``stmts`` rewritten; the first ``uniform_prefix`` of them (and the inits of the loop that
        follows them) are in uniform control flow, a loop's body never is. ``NONE_UNIFORM``: none is
        (a function's body, a loop's, a vertex stage's)."""
        result: list[Stmt] = []
        for index, stmt in enumerate(stmts):
            uniform = index < uniform_prefix
            if isinstance(stmt, Let):
                value = self.expr(stmt.value, uniform)
                result.append(stmt if value is stmt.value else Let(stmt.temp, value, stmt.loc))
                continue
            inits = [self.expr(e, index <= uniform_prefix) for e in stmt.inits]
            body = self.block(stmt.body, NONE_UNIFORM)
            updates = [self.expr(e, False) for e in stmt.updates]
            stop = self.expr(stmt.stop, False) if stmt.stop is not None else None
            same = (all(a is b for a, b in zip(inits, stmt.inits, strict=True))
                    and all(a is b for a, b in zip(body, stmt.body, strict=True))
                    and all(a is b for a, b in zip(updates, stmt.updates, strict=True)) and stop is stmt.stop)
            result.append(stmt if same else dataclasses.replace(stmt, inits=inits, body=body, updates=updates,
                                                                stop=stop))
        return result

    def function(self, function: FunctionDef) -> FunctionDef:
        body = self.block(function.body, NONE_UNIFORM)
        result = self.expr(function.result, False)
        if result is function.result and all(a is b for a, b in zip(body, function.body, strict=True)):
            return function
        return dataclasses.replace(function, body=body, result=result)

    def stage(self, stage: Stage) -> Stage:
        prefix = stage.uniform_prefix if stage.kind == "fragment" else NONE_UNIFORM
        uniform_outputs = stage.uniform_outputs()
        body = self.block(stage.body, prefix)
        outputs = {name: self.expr(e, uniform_outputs) for name, e in stage.outputs.items()}
        varyings = [dataclasses.replace(v, value=self.expr(v.value, False)) for v in stage.varyings]
        functions = [self.functions.get(id(f), f) for f in stage.functions]
        return dataclasses.replace(stage, body=body, outputs=outputs, varyings=varyings, functions=functions)


def map_program(program: Program, rule: Rule) -> Program:
    """``program`` with ``rule`` applied to every expression of every function and stage (see :data:`Rule`)."""
    mapper = _Mapper(rule)
    functions = []
    for function in program.functions:  # callees first, so a call can point at its callee's copy
        mapped = mapper.function(function)
        mapper.functions[id(function)] = mapped
        functions.append(mapped)
    stages = [mapper.stage(stage) for stage in program.stages]
    return dataclasses.replace(program, stages=stages, functions=functions)


__all__ = ["Rule", "map_program"]
