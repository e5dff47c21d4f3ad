"""Loops: ``for``, ``while`` and ``do`` become bounded graph loops (``wg.loop``).

A ``for`` whose counter runs between compile-time constants gets exactly its trip count. Any
other loop (``while``, ``do``, a ``for`` with a non-constant bound or condition) runs at most an
explicit iteration cap, given by ``#pragma watergraph loop_limit N`` (in the source, before the
loop) or ``wg.glsl(..., loop_limit=N)``; its condition is checked at the top of every iteration
and ends the loop early. Without a cap such a loop is an error that says so: never silently.
The loop state is every outer variable the body assigns, plus the return / stop flags.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from lark import Token, Tree

from .. import dsl as wg
from ..types import INT
from .values import Lit, LoopContext, StaticBreak, StaticContinue, StaticReturn, TypeRef, Variable, both, either

if TYPE_CHECKING:
    from .host import LoweringHost as _Base
else:
    _Base = object

MAX_ITERATIONS = wg.MAX_LOOP_COUNT
HIDDEN_COUNTER = "wg loop"  # not a GLSL identifier, so it never meets a user's name


class LoopLowering(_Base):
    active: Any  # LoweringHost's, declared again: through the import cycle mypy cannot infer them here
    scopes: list[dict[str, Variable]]

    # -- the forms -----------------------------------------------------------------------------------

    def for_statement(self, node: Tree) -> None:
        init, condition, step, body = node.children
        self.scopes.append({})  # the counter's scope
        try:
            counted = self.constant_count(init, condition, step)
            if counted is not None:
                index_name, start, increment, count = counted
                if count == 0:
                    return
                if self.assigns(body, {index_name}):
                    raise self.module.fail(node, f"the loop body assigns the loop counter '{index_name}'",
                                           "a counter changed only by the loop's step")
                self.bounded_loop(node, [body], count, index_name, start, increment)
                return
            if init is not None and init.data == "declaration":
                self.declaration(init)
            elif init is not None and init.children and init.children[0] is not None:
                self.expression(init.children[0])
            statements = ([self.exit_unless(condition)] if condition is not None else []) + [self.until_continue(body)]
            if step is not None:  # after the body's continues: a continue skips to the step, as in C
                statements.append(Tree("expression_statement", [step], meta=step.meta))
            self.bounded_loop(node, statements, self.iteration_cap(node), HIDDEN_COUNTER, 0, 1)
        finally:
            self.scopes.pop()

    def while_statement(self, node: Tree) -> None:
        condition, body = node.children
        self.bounded_loop(node, [self.exit_unless(condition), body], self.iteration_cap(node), HIDDEN_COUNTER, 0, 1)

    def do_statement(self, node: Tree) -> None:
        body, condition = node.children
        self.bounded_loop(node, [self.until_continue(body), self.exit_unless(condition)], self.iteration_cap(node),
                          HIDDEN_COUNTER, 0, 1)

    @staticmethod
    def until_continue(body: Tree) -> Tree:
        """The body, as far as a ``continue`` skips: what follows it (a step, a do-while condition) runs."""
        return Tree("continue_scope", [body], meta=body.meta)

    @staticmethod
    def exit_unless(condition: Tree) -> Tree:
        """``if (!(condition)) break;`` at the condition's position."""
        negation = Tree("unary", [Token("UNARY_OP", "!"), condition], meta=condition.meta)
        return Tree("if_statement", [negation, Tree("break_statement", [], meta=condition.meta)], meta=condition.meta)

    def iteration_cap(self, node: Tree) -> int:
        line = self.module.location(node).line
        cap = self.module.loop_limit(line)
        if cap is None:
            word = node.data.split("_")[0]
            raise self.module.fail(node, f"a '{word}' loop without a constant trip count needs an iteration cap",
                                   "an iteration cap: '#pragma watergraph loop_limit N' before the loop, or "
                                   "wg.glsl(..., loop_limit=N); or a for loop between constants")
        return cap

    def constant_count(self, init: Tree | None, condition: Tree | None,
                       step: Tree | None) -> tuple[str, int, int, int] | None:
        """(counter, start, increment, trip count) of ``for (int i = A; i OP B; i += k)`` with
        constant A, B, k; None for any other for loop."""
        if init is None or init.data != "declaration" or len(init.children) != 2 or condition is None or step is None:
            return None
        if self.module.type_of(self.module.qualifiers(init.children[0])[1]) != TypeRef("value", INT):
            return None
        index_name, size, initial = self.module.declarator(init.children[1])
        if size is not None or initial is None:
            return None
        start = self.literal_int(initial)
        bound = self.loop_bound(condition, index_name)
        increment = self.loop_step(step, index_name)
        if start is None or bound is None or increment is None:
            return None
        op, limit = bound
        count, i = 0, start
        while self.compare(i, op, limit):
            count += 1
            i += increment
            if count > MAX_ITERATIONS:
                raise self.module.fail(condition, "loop runs too many iterations", f"at most {MAX_ITERATIONS}",
                                       "more (or no end)")
        return index_name, start, increment, count

    def literal_int(self, node: Tree) -> int | None:
        value = self.expression(node)
        return int(value.value) if isinstance(value, Lit) and value.kind == "int" else None

    def loop_bound(self, condition: Tree, index_name: str) -> tuple[str, int] | None:
        if condition.data == "binary" and len(condition.children) == 3:
            left, op, right = condition.children
            if self.is_name(left, index_name) and str(op) in ("<", "<=", ">", ">=", "!="):
                limit = self.literal_int(right)
                return (str(op), limit) if limit is not None else None
        return None

    def loop_step(self, step: Tree, index_name: str) -> int | None:
        if step.data in ("post_increment", "pre_increment"):
            operand, op = (step.children[0], step.children[1]) if step.data == "post_increment" else (
                step.children[1], step.children[0])
            if self.is_name(operand, index_name):
                return 1 if str(op) == "++" else -1
        if step.data == "assign" and self.is_name(step.children[0], index_name) and str(step.children[1]) in (
                "+=", "-="):
            amount = self.literal_int(step.children[2])
            if amount is None:
                return None
            return amount if str(step.children[1]) == "+=" else -amount
        return None

    @staticmethod
    def is_name(node: Any, name: str) -> bool:
        return isinstance(node, Tree) and node.data == "variable" and str(node.children[0]) == name

    @staticmethod
    def compare(a: int, op: str, b: int) -> bool:
        return {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b, "!=": a != b}[op]

    # -- the graph loop ------------------------------------------------------------------------------

    def bounded_loop(self, node: Tree, statements: list[Tree], count: int, index_name: str, start: int,
                     increment: int) -> None:
        body = Tree("block", statements, meta=node.meta)
        state_names = sorted(self.assigned_outer_names(body))
        has_return = self.contains(body, {"return_statement"})
        can_stop = has_return or self.breaks_this_loop(body)
        variables = [self.lookup(name, node) for name in state_names]
        for name, variable in zip(state_names, variables, strict=True):
            if variable.const:
                raise self.module.fail(node, f"the loop assigns const '{name}'", "a non-const variable")
        outer_cond = self.condition()
        frame = self.frame
        with self.at(node):
            leaves, shapes, labels = [], [], []
            for name, variable in zip(state_names, variables, strict=True):
                flat, shape = self.flatten(self.convert(variable.value, variable.type, node), variable.type)
                leaves.extend(flat)
                shapes.append(shape)
                labels.extend([name] if len(flat) == 1 else [f"{name}_{k}" for k in range(len(flat))])
            carry_return = has_return and frame.return_type.kind == "value"
            if has_return:
                leaves.append(self.as_value(Lit(False, "bool")) if frame.returned is None else frame.returned)
                if carry_return:
                    leaves.append(frame.value if frame.value is not None else self.zero(frame.return_type))
                labels += ["returned", "result"] if carry_return else ["returned"]
            if can_stop:
                leaves.append(wg.constant(False))  # the stop flag, read by until=
                labels.append("stop")
            if not leaves:  # the loop changes nothing outside itself: nothing to lower
                return

            def loop_body(index: wg.Value, *state: Any) -> tuple[Any, ...]:
                return self.iteration(index, list(state), body, index_name, start, increment, variables, shapes,
                                      has_return, carry_return, can_stop)

            label = index_name if index_name != HIDDEN_COUNTER else node.data.split("_")[0]
            results = wg.loop(count, tuple(leaves), loop_body, until=(lambda i, *s: s[-1]) if can_stop else None,
                              name=f"{node.data.split('_')[0]} {label}".strip(), labels=labels)
            results = list(results) if isinstance(results, tuple) else [results]
        position = 0
        for variable, shape in zip(variables, shapes, strict=True):
            value, position = self.unflatten(results, position, variable.type, shape)
            with self.at(node):
                variable.value = self.merge(variable.value, value, outer_cond)
        if has_return:
            returned = results[position]
            position += 1
            with self.at(node):
                if carry_return:
                    value = results[position]
                    frame.value = value if frame.value is None else self.merge(frame.value, value, outer_cond)
                frame.returned = both(outer_cond, returned) if frame.returned is None else either(
                    frame.returned, both(outer_cond, returned))

    def iteration(self, index: wg.Value, state: list[Any], body: Tree, index_name: str, start: int, increment: int,
                  variables: list[Variable], shapes: list[Any], has_return: bool, carry_return: bool,
                  can_stop: bool) -> tuple[Any, ...]:
        saved_scopes = self.scopes
        saved_frame_flags = (self.frame.returned, self.frame.value)
        saved_active = self.active
        self.scopes = [*saved_scopes, {}]
        position = 0
        originals = []
        for variable, shape in zip(variables, shapes, strict=True):
            value, position = self.unflatten(state, position, variable.type, shape)
            originals.append(variable.value)
            variable.value = value
        if has_return:
            self.frame.returned = state[position]
            position += 1
            if carry_return:
                self.frame.value = state[position]
                position += 1
        self.active = None
        counter = index if start == 0 and increment == 1 else index * increment + start
        self.scopes[-1][index_name] = Variable(TypeRef("value", INT), counter, const=True)
        loop = LoopContext()
        self.frame.loops.append(loop)
        try:
            try:
                self.block(body)
            except StaticBreak:
                loop.broken = wg.constant(True)
            except StaticContinue:
                pass
            except StaticReturn as done:
                self.frame.value = done.value if self.frame.value is None or self.frame.returned is None else \
                    self.merge(self.frame.value, done.value, ~self.frame.returned)
                self.frame.returned = wg.constant(True)
            new_leaves: list[Any] = []
            for variable in variables:
                flat, _ = self.flatten(self.convert(variable.value, variable.type, body), variable.type)
                new_leaves.extend(flat)
            stop = loop.broken
            if has_return:
                new_leaves.append(self.frame.returned)
                stop = either(stop, self.frame.returned)
                if carry_return:
                    new_leaves.append(self.frame.value)
            if can_stop:
                new_leaves.append(stop if stop is not None else wg.constant(False))
            return tuple(new_leaves)
        finally:
            self.frame.loops.pop()
            for variable, original in zip(variables, originals, strict=True):
                variable.value = original
            self.scopes = saved_scopes
            self.frame.returned, self.frame.value = saved_frame_flags
            self.active = saved_active

    # -- what a body touches -------------------------------------------------------------------------

    def assigned_outer_names(self, body: Tree) -> set[str]:
        """Variables of enclosing scopes that the body may assign (its own declarations excluded)."""
        declared = {str(d.children[0]) for decl in body.find_data("declaration")
                    for d in decl.children if isinstance(d, Tree) and d.data == "init_declarator"}
        return {name for name in self.assigned_names(body) if name not in declared and (any(
            name in scope for scope in self.scopes) or name in self.module.mutables)}

    def assigned_names(self, body: Tree) -> set[str]:
        names: set[str] = set()
        for node in body.iter_subtrees():
            if node.data in ("assign", "post_increment"):
                names.add(self.base_name(node.children[0]))
            elif node.data == "pre_increment":
                names.add(self.base_name(node.children[1]))
            elif node.data == "call":
                name = str(node.children[0])
                arguments = node.children[1].children if len(node.children) > 1 and node.children[1] else []
                overloads = self.module.functions.get(name, [])
                for function in overloads:
                    names.update(function.writes_globals)  # an inlined callee assigns these
                    for (qualifier, _, _), arg in zip(function.params, arguments, strict=False):
                        if qualifier in ("out", "inout"):
                            names.add(self.base_name(arg))
                if name == "modf" and len(arguments) == 2:
                    names.add(self.base_name(arguments[1]))
        names.discard("")
        return names

    def assigns(self, body: Tree, names: set[str]) -> bool:
        return bool(self.assigned_names(body) & names)

    @staticmethod
    def breaks_this_loop(body: Tree) -> bool:
        """A break that belongs to this loop (not to a loop or switch nested in it)."""
        stack = [body]
        while stack:
            node = stack.pop()
            if node.data == "break_statement":
                return True
            if node.data not in ("for_statement", "while_statement", "do_statement", "switch_statement"):
                stack.extend(c for c in node.children if isinstance(c, Tree))
        return False

    @staticmethod
    def contains(body: Tree, kinds: set[str]) -> bool:
        return any(node.data in kinds for node in body.iter_subtrees())

    def base_name(self, node: Any) -> str:
        while isinstance(node, Tree) and node.data in ("field", "index"):
            node = node.children[0]
        if isinstance(node, Tree) and node.data == "variable":
            return str(node.children[0])
        return ""
