"""Statements: blocks and scopes, declarations, ``if`` (predicated), ``switch`` (predicated, with
fall-through), ``return`` / ``break`` / ``continue`` (static where unconditional, flags otherwise)."""

from __future__ import annotations

import contextlib
from typing import TYPE_CHECKING, Any

from lark import Token, Tree

from .. import dsl as wg
from ..types import BOOL
from .values import Lit, LoopContext, StaticBreak, StaticContinue, StaticReturn, both, either

if TYPE_CHECKING:
    from .host import LoweringHost as _Base
else:
    _Base = object

UNSUPPORTED_STATEMENTS = {
    "discard_statement": ("'discard' is not supported: an imported function computes a value for the graph and "
                          "cannot end the fragment that calls it (the graph has no 'no pixel' value; the NumPy "
                          "reference and the js target have no fragment to end)",
                          "return a mask (0.0 or 1.0) and apply it in the graph, e.g. as the alpha"),
    "case_label": ("'case' outside a switch", "case labels directly inside a switch block"),
    "default_label": ("'default' outside a switch", "a default label directly inside a switch block"),
}


class StatementLowering(_Base):
    active: Any  # LoweringHost's, declared again: through the import cycle mypy cannot infer it here

    def block(self, node: Tree, new_scope: bool = True) -> None:
        if new_scope:
            self.scopes.append({})
        try:
            statements = node.children if node.data == "block" else [node]
            for statement in statements:
                self.statement(statement)
        finally:
            if new_scope:
                self.scopes.pop()

    def statement(self, node: Tree) -> None:
        kind = node.data
        if kind == "block":
            self.block(node)
        elif kind == "declaration":
            self.declaration(node)
        elif kind == "expression_statement":
            if node.children and node.children[0] is not None:
                self.expression(node.children[0])
        elif kind == "if_statement":
            self.if_statement(node)
        elif kind == "for_statement":
            self.for_statement(node)
        elif kind == "while_statement":
            self.while_statement(node)
        elif kind == "do_statement":
            self.do_statement(node)
        elif kind == "switch_statement":
            self.switch_statement(node)
        elif kind == "return_statement":
            self.return_statement(node)
        elif kind == "break_statement" or kind == "continue_statement":
            self.jump(node, kind)
        elif kind == "continue_scope":  # made by loops.py around a body that a step or condition follows
            with contextlib.suppress(StaticContinue):
                self.block(node.children[0])
            self.frame.loops[-1].continued = None
        elif kind in UNSUPPORTED_STATEMENTS:
            summary, expected = UNSUPPORTED_STATEMENTS[kind]
            raise self.module.fail(node, summary, expected)
        else:
            raise self.module.fail(node, f"unsupported statement ({kind})", "a statement of the subset")

    def declaration(self, node: Tree) -> None:
        qualifiers, type_node = self.module.qualifiers(node.children[0])
        const = "const" in qualifiers
        base_type = self.module.type_of(type_node)
        for declarator in node.children[1:]:
            name, size, initial = self.module.declarator(declarator)
            type_ref = self.module.with_array(base_type, size)
            if initial is not None:
                with self.at(declarator):
                    raw = self.expression(initial)
                    value = self.keep_literal(raw, type_ref, declarator) if const else self.convert(raw, type_ref,
                                                                                                  declarator)
            elif const:
                raise self.module.fail(declarator, f"const '{name}' has no value", "const TYPE NAME = value;")
            else:
                value = self.zero(type_ref)
            self.declare(name, type_ref, value, declarator, const)

    def boolean(self, node: Tree) -> Any:
        """A condition: a bool Lit or a bool graph value."""
        with self.at(node):
            condition = self.expression(node)
        if (isinstance(condition, wg.Value) and condition.type != BOOL) or (isinstance(condition, Lit) and
                                                                            condition.kind != "bool") or \
                not isinstance(condition, wg.Value | Lit):
            raise self.module.fail(node, "a condition must be a bool", "bool", str(self.type_of_value(condition)))
        return condition

    @staticmethod
    def static_truth(condition: Any) -> bool | None:
        if isinstance(condition, Lit):
            return bool(condition.value)
        return bool(condition.node.attrs[0][0]) if condition.node.op == "const" else None

    def if_statement(self, node: Tree) -> None:
        condition_node, then_branch = node.children[0], node.children[1]
        else_branch = node.children[2] if len(node.children) > 2 else None
        condition = self.boolean(condition_node)
        static = self.static_truth(condition)
        if static is not None:
            branch = then_branch if static else else_branch
            if branch is not None:
                self.block(branch)
            return
        saved = self.active
        try:
            self.active = both(saved, condition)
            self.block(then_branch)  # under a condition, so jumps inside are predicated, not static
            if else_branch is not None:
                self.active = both(saved, ~condition)
                self.block(else_branch)
        finally:
            self.active = saved

    def switch_statement(self, node: Tree) -> None:
        """``case`` labels open a condition that stays open (fall-through) until ``break``."""
        selector_node, body = node.children
        with self.at(selector_node):
            selector = self.as_value(self.expression(selector_node))
        if not isinstance(selector, wg.Value) or selector.type.name != "int":
            raise self.module.fail(selector_node, "a switch selects on an int", "int",
                                   str(self.type_of_value(selector)))
        labels = [self.constant_int(s.children[0]) for s in body.children if s.data == "case_label"]
        saved = self.active
        loop = LoopContext(switch=True)
        self.frame.loops.append(loop)
        self.scopes.append({})
        falling: Any = wg.constant(False)
        try:
            for statement in body.children:
                if statement.data in ("case_label", "default_label"):
                    with self.at(statement):
                        if statement.data == "case_label":
                            hit = selector == self.constant_int(statement.children[0])
                        else:
                            hit = wg.constant(True)
                            for label in labels:
                                hit = hit & (selector != label)
                        falling = falling | hit
                    self.active = both(saved, falling)
                    continue
                try:
                    self.statement(statement)
                except StaticBreak:
                    loop.broken = either(loop.broken, self.active)
        finally:
            self.scopes.pop()
            self.frame.loops.pop()
            self.active = saved

    def return_statement(self, node: Tree) -> None:
        frame = self.frame
        value = None
        if node.children and node.children[0] is not None:
            if frame.return_type.kind == "void":
                raise self.module.fail(node, "a void function returns a value", "return;")
            with self.at(node):
                value = self.convert(self.expression(node.children[0]), frame.return_type, node)
        elif frame.return_type.kind != "void":
            raise self.module.fail(node, "return without a value", f"return <{frame.return_type}>;", "return;")
        cond = self.condition()
        if cond is None:
            raise StaticReturn(value)
        with self.at(node):
            if value is not None:
                frame.value = value if frame.value is None else self.merge(frame.value, value, cond)
                if frame.returned is None:  # before this point nothing returned: the value is only read
                    frame.value = value     # where returned holds, so no select with an undefined value
            frame.returned = either(frame.returned, cond)

    def jump(self, node: Tree | Token, kind: str) -> None:
        if not self.frame.loops:
            raise self.module.fail(node, f"'{kind.split('_')[0]}' outside a loop", "a loop around it")
        cond = self.condition()
        if kind == "continue_statement" and self.frame.loops[-1].switch:
            # a continue in a switch ends the switch (like a break) and continues the loop around it
            loops = [c for c in self.frame.loops if not c.switch]
            if not loops:
                raise self.module.fail(node, "'continue' in a switch outside a loop", "a loop around the switch")
            with self.at(node):
                cond = cond if cond is not None else wg.constant(True)
                for context in self.frame.loops[self.frame.loops.index(loops[-1]) + 1:]:
                    context.broken = either(context.broken, cond)
                loops[-1].continued = either(loops[-1].continued, cond)
            return
        if cond is None:
            raise StaticBreak() if kind == "break_statement" else StaticContinue()
        loop = self.frame.loops[-1]
        if kind == "break_statement":
            loop.broken = either(loop.broken, cond)
        else:
            loop.continued = either(loop.continued, cond)
