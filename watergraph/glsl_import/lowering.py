"""Lowering GLSL into the graph IR by interpreting its syntax tree with the DSL.

Every GLSL expression becomes DSL operations, so imported code gets the same type checks, passes and
backends as code written in Python. Control flow is lowered by predication: inside a data-dependent
``if`` every assignment becomes ``x = select(condition, new, old)``; ``return``, ``break`` and
``continue`` under a condition set flags that predicate what follows. Loops become ``wg.loop`` s
whose state is every outer variable the body assigns (plus the flags). GLSL functions whose
parameters are all ``in`` values and which return a value become ``@wg.function`` s (emitted
once); the others (``out`` / ``inout`` parameters, structs, arrays, uniforms) are inlined.

:class:`Lowering` holds one activation's scopes and the value helpers; the statements, loops and
expressions it interprets live in their own modules, mixed in here.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

import numpy as np
from lark import Token, Tree

from .. import dsl as wg
from ..errors import GlslImportError, WatergraphError
from ..ir import located_at
from ..types import BOOL, FLOAT, INT, UINT, Type
from .expressions import ExpressionLowering
from .loops import LoopLowering
from .matrices import MatrixLowering
from .statements import StatementLowering
from .values import (
    VOID,
    ArrayValue,
    BoolVector,
    Frame,
    FunctionAst,
    Lit,
    MatrixColumns,
    StaticBreak,
    StaticContinue,
    StaticReturn,
    StructValue,
    TypeRef,
    Variable,
    both,
    negated,
)

if TYPE_CHECKING:
    from .module import GlslModule


def type_of_value(value: Any) -> TypeRef:
    if isinstance(value, Lit):
        return TypeRef("value", {"int": INT, "uint": UINT, "float": FLOAT, "bool": BOOL}[value.kind])
    if isinstance(value, StructValue):
        return TypeRef("struct", struct=value.type_name)
    if isinstance(value, ArrayValue):
        return TypeRef("array", element=value.element, length=len(value.items))
    if isinstance(value, BoolVector):
        return TypeRef("bvec", length=len(value.items))
    if isinstance(value, MatrixColumns):
        return TypeRef("columns", value=value.columns[0].type, length=len(value.columns))
    if isinstance(value, wg.TextureValue):
        return TypeRef("sampler")
    return TypeRef("value", value.type)


class Lowering(StatementLowering, LoopLowering, MatrixLowering, ExpressionLowering):
    """Interprets one function body (or a constant expression) with the DSL."""

    def __init__(self, module: GlslModule, function: FunctionAst | None) -> None:
        self.module = module
        self.function = function
        self.scopes: list[dict[str, Variable]] = [{}]
        # the global variables as this call sees them: made from their initializers when first read,
        # shared with the functions it inlines, so a write in one is read in the next
        self.global_state: dict[str, Variable] = {}
        self.active: Any = None
        self.frame = Frame(function.name if function else "<constant>", function.return_type if function else VOID)

    # -- entry -------------------------------------------------------------------------------------

    def run(self, args: list[Any]) -> Any:
        """Bind the arguments, run the body, return its value (None for void); the parameters stay
        in the outermost scope afterwards, so an inlining caller can read its out arguments."""
        function = self.function
        assert function is not None
        stack = self.module._stack
        if function.emitted_name in stack:
            chain = " -> ".join([*stack[stack.index(function.emitted_name):], function.emitted_name])
            raise GlslImportError(f"recursion in GLSL function '{function.name}'", location=function.location,
                                  expected="no function calling itself", found=chain)
        stack.append(function.emitted_name)
        try:
            for (_, name, type_ref), arg in zip(function.params, args, strict=True):
                self.scopes[0][name] = Variable(type_ref, arg)
            value = self.run_body(function.body)
        finally:
            stack.pop()
        if function.return_type.kind == "void":
            return None
        if value is None:
            raise GlslImportError(f"function '{function.name}' can end without returning a value",
                                  location=function.location, expected="a return statement on every path",
                                  found="the end of the function")
        return value

    def run_body(self, body: Tree) -> Any:
        """Run statements; returns the function's (possibly predicated) return value."""
        try:
            self.block(body, new_scope=False)
        except StaticReturn as done:
            if self.frame.returned is None:
                return done.value
            return self.merge(self.frame.value, done.value, ~self.frame.returned)
        if self.frame.returned is not None:
            return self.frame.value
        return None

    # -- helpers -------------------------------------------------------------------------------------

    @contextmanager
    def at(self, node: Tree | Token | None) -> Iterator[None]:
        """Nodes built here point at this GLSL position; DSL errors are reported at it."""
        location = self.module.location(node)
        try:
            with located_at(location):
                yield
        except (GlslImportError, StaticReturn, StaticBreak, StaticContinue):
            raise
        except WatergraphError as error:
            raise GlslImportError(f"{error.summary} in `{self.module.text(node)}`", location=location,
                                  expected=error.expected, found=error.found, hint=error.hint) from None

    def condition(self) -> Any:
        """What must hold for a statement here to take effect (None: always)."""
        cond = both(self.active, negated(self.frame.returned))
        for loop in self.frame.loops[-1:]:
            cond = both(cond, negated(loop.broken))
            cond = both(cond, negated(loop.continued))
        return cond

    def lookup(self, name: str, node: Tree | Token) -> Variable:
        for scope in reversed(self.scopes):
            if name in scope:
                return scope[name]
        if name in self.module.mutables:
            if name not in self.global_state:
                self.global_state[name] = Variable(*self.module.initial_value(name))
            return self.global_state[name]
        constant = self.module.constant(name)
        if constant is not None:
            return constant
        raise self.module.fail(node, f"unknown name '{name}'", "a variable, parameter, const, uniform or #define")

    def declare(self, name: str, type_ref: TypeRef, value: Any, node: Tree | Token, const: bool = False) -> None:
        if name in self.scopes[-1]:
            raise self.module.fail(node, f"'{name}' is declared twice in the same scope", "a new name")
        self.scopes[-1][name] = Variable(type_ref, value, const)

    def zero(self, type_ref: TypeRef) -> Any:
        if type_ref.kind == "value":
            assert type_ref.value is not None
            return wg.constant(0 if type_ref.value.scalar != "bool" else False, type_ref.value) \
                if type_ref.value.kind != "matrix" else wg.constant(tuple([0.0] * type_ref.value.components),
                                                                     type_ref.value)
        if type_ref.kind == "struct":
            return StructValue(str(type_ref.struct), {n: self.zero(t) for n, t in self.module.structs[str(
                type_ref.struct)]})
        if type_ref.kind == "bvec":
            return BoolVector([wg.constant(False) for _ in range(type_ref.length)])
        if type_ref.kind == "columns":
            assert type_ref.value is not None
            return MatrixColumns([wg.constant(0.0, type_ref.value) for _ in range(type_ref.length)])
        assert type_ref.element is not None
        return ArrayValue(type_ref.element, [self.zero(type_ref.element) for _ in range(type_ref.length)])

    type_of_value = staticmethod(type_of_value)

    def convert(self, value: Any, type_ref: TypeRef, node: Tree | Token | None) -> Any:
        """``value`` as a ``type_ref`` value: literals adopt the type (int literal -> float is allowed)."""
        if type_ref.kind == "value":
            assert type_ref.value is not None
            target = type_ref.value
            if isinstance(value, Lit):
                if value.kind == "float" and target.scalar in ("int", "uint"):
                    raise self.module.fail(node, f"a float where an {target} is expected", str(target),
                                           str(value.value))
                if (value.kind == "uint" and target.scalar != "uint") or (target.scalar == "uint" and (
                        value.kind == "int" and value.value < 0)):
                    raise self.module.fail(node, f"a {value.kind} where a {target} is expected", str(target),
                                           str(value.value))
                if (value.kind == "bool") != (target.scalar == "bool"):
                    raise self.module.fail(node, f"a {value.kind} where a {target} is expected", str(target),
                                           str(value.value))
                if target.kind == "matrix":
                    return self.construct(target.name, [value], node)
                with self.at(node):
                    return wg.constant(value.value, target)
            if isinstance(value, wg.Value) and value.type == target:
                return value
            raise self.module.fail(node, f"cannot use a {type_of_value(value)} as a {target}", str(target),
                                   str(type_of_value(value)))
        if type_of_value(value) != type_ref:
            raise self.module.fail(node, f"cannot use a {type_of_value(value)} as a {type_ref}", str(type_ref),
                                   str(type_of_value(value)))
        return value

    def keep_literal(self, value: Any, type_ref: TypeRef, node: Tree | Token) -> Any:
        """A const keeps a literal value (so it can bound a loop), typed as declared."""
        if isinstance(value, Lit) and type_ref.kind == "value" and type_ref.value in (INT, UINT, FLOAT, BOOL):
            kind = type_ref.value.scalar
            if (value.kind == "float" and kind in ("int", "uint")) or (value.kind == "bool") != (kind == "bool") or (
                    value.kind == "uint" and kind != "uint"):
                raise self.module.fail(node, f"a {value.kind} where a {type_ref} is expected", str(type_ref),
                                       str(value.value))
            return Lit(float(np.float32(value.value)) if kind == "float" else value.value, kind)
        return self.convert(value, type_ref, node)

    def merge(self, old: Any, new: Any, cond: Any) -> Any:
        """``new`` where ``cond`` holds, else ``old`` (element-wise for structs and arrays)."""
        if cond is None:
            return new
        if isinstance(new, StructValue):
            return StructValue(new.type_name, {k: self.merge(old.fields[k], v, cond) for k, v in new.fields.items()})
        if isinstance(new, ArrayValue):
            return ArrayValue(new.element, [self.merge(o, n, cond) for o, n in zip(old.items, new.items,
                                                                                   strict=True)])
        if isinstance(new, BoolVector):
            return BoolVector([self.merge(o, n, cond) for o, n in zip(old.items, new.items, strict=True)])
        if isinstance(new, MatrixColumns):
            return MatrixColumns([self.merge(o, n, cond) for o, n in zip(old.columns, new.columns, strict=True)])
        if isinstance(new, Lit):
            new = wg.constant(new.value, old.type) if isinstance(old, wg.Value) else new
        if isinstance(old, Lit):
            old = wg.constant(old.value, new.type)
        if old is new:
            return new
        return wg.select(cond, new, old)

    def as_value(self, value: Any, like: Type | None = None) -> Any:
        if isinstance(value, Lit):
            return wg.constant(value.value, like) if like is not None else wg.constant(value.value)
        return value

    def constant_int(self, node: Tree) -> int:
        value = self.expression(node)
        if isinstance(value, Lit) and value.kind == "int":
            return int(value.value)
        raise self.module.fail(node, "not a compile-time integer constant", "an int built from literals, const "
                               "ints and #defines", repr(self.module.text(node)))

    def flatten(self, value: Any, type_ref: TypeRef) -> tuple[list[Any], Any]:
        if type_ref.kind == "value":
            return [value], None
        if type_ref.kind == "bvec":
            return list(value.items), None
        if type_ref.kind == "columns":
            return list(value.columns), None
        if type_ref.kind == "struct":
            leaves, shapes = [], []
            for name, member in self.module.structs[str(type_ref.struct)]:
                flat, shape = self.flatten(value.fields[name], member)
                leaves.extend(flat)
                shapes.append(shape)
            return leaves, shapes
        leaves, shapes = [], []
        assert type_ref.element is not None
        for item in value.items:
            flat, shape = self.flatten(item, type_ref.element)
            leaves.extend(flat)
            shapes.append(shape)
        return leaves, shapes

    def unflatten(self, leaves: list[Any], position: int, type_ref: TypeRef, shape: Any) -> tuple[Any, int]:
        if type_ref.kind == "value":
            return leaves[position], position + 1
        if type_ref.kind == "bvec":
            return BoolVector(list(leaves[position:position + type_ref.length])), position + type_ref.length
        if type_ref.kind == "columns":
            return MatrixColumns(list(leaves[position:position + type_ref.length])), position + type_ref.length
        if type_ref.kind == "struct":
            fields = {}
            for (name, member), sub in zip(self.module.structs[str(type_ref.struct)], shape, strict=True):
                fields[name], position = self.unflatten(leaves, position, member, sub)
            return StructValue(str(type_ref.struct), fields), position
        assert type_ref.element is not None
        items = []
        for sub in shape:
            item, position = self.unflatten(leaves, position, type_ref.element, sub)
            items.append(item)
        return ArrayValue(type_ref.element, items), position
