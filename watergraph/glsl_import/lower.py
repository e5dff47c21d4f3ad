"""Lowering GLSL into the graph IR by interpreting its syntax tree with the DSL.

Every GLSL expression becomes DSL operations, so imported code gets the same type checks, passes and
backends as code written in Python. Control flow is lowered by predication: inside a data-dependent
``if`` every assignment becomes ``x = select(condition, new, old)``; ``return``, ``break`` and
``continue`` under a condition set flags that predicate what follows. ``for`` loops with constant
bounds become ``wg.loop`` s whose state is every outer variable the body assigns (plus the flags).
GLSL functions whose parameters are all ``in`` values and which return a value become
``@wg.function`` s (emitted once); the others (``out`` / ``inout`` parameters, structs, arrays) are
inlined at each call.
"""

from __future__ import annotations

import functools
import inspect
import re
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from lark import Lark, Token, Tree, UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from .. import dsl as wg
from ..errors import GlslImportError, SourceLocation, WatergraphError
from ..ir import located_at
from ..types import BOOL, FLOAT, INT, IVEC2, MAT3, MAT4, VEC2, VEC3, VEC4, Type

GRAMMAR = Path(__file__).with_name("glsl_subset.lark")
VALUE_TYPES: dict[str, Type] = {"bool": BOOL, "int": INT, "float": FLOAT, "vec2": VEC2, "vec3": VEC3, "vec4": VEC4,
                                "ivec2": IVEC2, "mat3": MAT3, "mat4": MAT4}
UNSUPPORTED_TYPES = {"uint", "uvec2", "uvec3", "uvec4", "ivec3", "ivec4", "bvec2", "bvec3", "bvec4", "mat2", "mat2x2",
                     "mat2x3", "mat2x4", "mat3x2", "mat3x4", "mat4x2", "mat4x3", "mat3x3", "mat4x4", "double",
                     "dvec2", "dvec3", "dvec4", "sampler2D", "samplerCube", "sampler3D", "sampler2DShadow"}
MAX_ITERATIONS = wg.MAX_LOOP_COUNT


@functools.cache
def parser() -> Lark:
    return Lark(GRAMMAR.read_text(), start="translation_unit", parser="earley", propagate_positions=True,
                ambiguity="resolve")


# --- values during lowering --------------------------------------------------------------------


@dataclass(frozen=True)
class Lit:
    """A compile-time constant (GLSL literal or folded constant expression): 'int', 'float', 'bool'."""

    value: Any
    kind: str


@dataclass
class StructValue:
    type_name: str
    fields: dict[str, Any]


@dataclass
class ArrayValue:
    element: TypeRef
    items: list[Any]


@dataclass(frozen=True)
class TypeRef:
    """A GLSL type: a value type, a struct (by name) or an array of a TypeRef."""

    kind: str  # "value", "struct", "array", "void"
    value: Type | None = None
    struct: str | None = None
    element: TypeRef | None = None
    length: int = 0

    def __str__(self) -> str:
        if self.kind == "value":
            return str(self.value)
        if self.kind == "struct":
            return str(self.struct)
        if self.kind == "array":
            return f"{self.element}[{self.length}]"
        return "void"


VOID = TypeRef("void")


@dataclass
class Variable:
    type: TypeRef
    value: Any
    const: bool = False


@dataclass
class LoopContext:
    broken: Any = None  # bool Value, or None: not broken
    continued: Any = None


@dataclass
class Frame:
    """One function activation: its return type, flags and the (predicated) return value."""

    name: str
    return_type: TypeRef
    returned: Any = None
    value: Any = None
    loops: list[LoopContext] = field(default_factory=list)


class StaticReturn(Exception):
    def __init__(self, value: Any) -> None:
        self.value = value


class StaticBreak(Exception):
    pass


class StaticContinue(Exception):
    pass


@dataclass
class FunctionAst:
    name: str
    return_type: TypeRef
    params: list[tuple[str, str, TypeRef]]  # (qualifier, name, type)
    body: Tree
    location: SourceLocation

    @property
    def simple(self) -> bool:
        return (self.return_type.kind == "value" and all(q == "in" and t.kind == "value"
                                                         for q, _, t in self.params))


def _and(a: Any, b: Any) -> Any:
    if a is None:
        return b
    if b is None:
        return a
    return a & b


def _or(a: Any, b: Any) -> Any:
    if a is None:
        return b
    if b is None:
        return a
    return a | b


def _not(a: Any) -> Any:
    return None if a is None else ~a


# --- the module ---------------------------------------------------------------------------------


class GlslModule:
    """Imported GLSL: its functions by name, callable from the DSL like ``@wg.function`` s."""

    def __init__(self, source: str, filename: str = "<glsl>") -> None:
        self.filename = filename
        self.source = source
        self.lines = source.splitlines()
        clean, self.defines = self._preprocess(source)
        try:
            tree = parser().parse(clean)
        except UnexpectedInput as error:
            raise self._syntax_error(error, clean) from None
        self.structs: dict[str, list[tuple[str, TypeRef]]] = {}
        self.functions: dict[str, FunctionAst] = {}
        self.constants: dict[str, Variable] = {}
        self._lowered: dict[str, wg.ShaderFunction] = {}
        self._stack: list[str] = []
        self._pending_constants: dict[str, tuple[Tree, TypeRef, Any]] = {}
        for item in tree.children:
            self._declare(item)

    # -- errors ----------------------------------------------------------------------------------

    def location(self, node: Tree | Token | None) -> SourceLocation:
        line = getattr(node, "line", None) if isinstance(node, Token) else getattr(getattr(node, "meta", None),
                                                                                   "line", None)
        column = getattr(node, "column", None) if isinstance(node, Token) else getattr(
            getattr(node, "meta", None), "column", None)
        return SourceLocation(self.filename, line or 0, column)

    def text(self, node: Tree | Token | None) -> str:
        if isinstance(node, Token):
            return str(node)
        meta = getattr(node, "meta", None)
        if meta is None or getattr(meta, "empty", True):
            return ""
        if meta.line == meta.end_line:
            return self.lines[meta.line - 1][meta.column - 1 : meta.end_column - 1].strip()
        return self.lines[meta.line - 1][meta.column - 1 :].strip() + " ..."

    def fail(self, node: Tree | Token | None, summary: str, expected: str, found: str | None = None) -> GlslImportError:
        return GlslImportError(summary, location=self.location(node), expected=expected,
                               found=found if found is not None else repr(self.text(node)))

    def _syntax_error(self, error: UnexpectedInput, clean: str) -> GlslImportError:
        line = getattr(error, "line", 0) or 0
        column = getattr(error, "column", 0) or 0
        if isinstance(error, UnexpectedToken):
            found = repr(str(error.token)) if error.token.type != "$END" else "the end of the source"
            expected = sorted(error.expected)
        elif isinstance(error, UnexpectedCharacters):
            found = repr(clean.splitlines()[line - 1][column - 1 : column + 9]) if line else "?"
            expected = sorted(error.allowed or [])
        elif isinstance(error, UnexpectedEOF):
            found, expected = "the end of the source", sorted(error.expected)
        else:
            found, expected = str(error), []
        shown = ", ".join(expected[:8]) + (" ..." if len(expected) > 8 else "")
        context = self.lines[line - 1].strip() if 0 < line <= len(self.lines) else ""
        return GlslImportError(f"GLSL syntax error near `{context}`", location=SourceLocation(self.filename, line,
                                                                                              column),
                               expected=shown or "a GLSL construct of the supported subset", found=found)

    # -- preprocessing -----------------------------------------------------------------------------

    def _preprocess(self, source: str) -> tuple[str, dict[str, tuple[Tree, int]]]:
        lines = []
        defines: dict[str, tuple[Tree, int]] = {}
        for number, line in enumerate(source.splitlines(), 1):
            stripped = line.strip()
            if not stripped.startswith("#"):
                lines.append(line)
                continue
            lines.append("")
            column = line.index("#") + 1
            directive = stripped[1:].strip().split()
            if not directive or directive[0] in ("version", "extension") or stripped.startswith("#pragma"):
                continue
            if directive[0] != "define":
                raise GlslImportError(f"unsupported preprocessor directive #{directive[0]}",
                                      location=SourceLocation(self.filename, number, column),
                                      expected="#define NAME constant (or #version)", found=repr(stripped))
            match = re.match(r"#\s*define\s+([A-Za-z_]\w*)(\(?)\s*(.*)$", stripped)
            if match is None or match.group(2) == "(" or not match.group(3):
                raise GlslImportError("unsupported #define", location=SourceLocation(self.filename, number, column),
                                      expected="#define NAME constant-expression (no macro parameters)",
                                      found=repr(stripped))
            name, body = match.group(1), match.group(3).split("//")[0].strip()
            try:
                tree = parser().parse(f"const float {name}_wg_define = {body};")
            except UnexpectedInput:
                raise GlslImportError(f"#define {name} is not a constant expression",
                                      location=SourceLocation(self.filename, number, column),
                                      expected="a constant expression", found=repr(body)) from None
            defines[name] = (tree.children[0].children[2].children[1], number)
        return "\n".join(lines), defines

    # -- declarations ------------------------------------------------------------------------------

    def _declare(self, item: Tree) -> None:
        if item.data == "precision_statement" or item.data == "function_prototype":
            return
        if item.data == "struct_definition":
            name = str(item.children[0])
            members = []
            for member in item.children[1:]:
                type_ref = self.type_of(member.children[0])
                for declarator in member.children[1:]:
                    member_type = self.with_array(type_ref, declarator.children[1] if len(declarator.children) > 1
                                                  else None, {})
                    members.append((str(declarator.children[0]), member_type))
            self.structs[name] = members
            return
        if item.data == "unsupported_global":
            raise self.fail(item, f"global '{item.children[0]}' variables are not supported", "functions, structs "
                            "and const globals (pass inputs as function parameters)")
        if item.data == "global_declaration":
            type_ref = self.type_of(item.children[1])
            for declarator in item.children[2:]:
                name = str(declarator.children[0])
                self._pending_constants[name] = (declarator, type_ref, item)
            return
        if item.data == "function_definition":
            return_type = self.type_of(item.children[0], allow_void=True)
            name = str(item.children[1])
            params: list[tuple[str, str, TypeRef]] = []
            body = item.children[-1]
            if len(item.children) == 4 and item.children[2].data == "parameter_list":
                for parameter in item.children[2].children:
                    qualifier = "in"
                    parts = list(parameter.children)
                    while isinstance(parts[0], Token):
                        token = parts.pop(0)
                        if token.type == "PARAMETER_QUALIFIER":
                            qualifier = str(token)
                    type_ref = self.type_of(parts[0])
                    if len(parts) > 2:
                        type_ref = self.with_array(type_ref, parts[2], {})
                    params.append((qualifier, str(parts[1]), type_ref))
            if name in self.functions:
                raise self.fail(item, f"function '{name}' is defined twice", "one definition per name (no overloads)")
            if name in VALUE_TYPES or name in BUILTIN_FUNCTIONS:
                raise self.fail(item, f"function '{name}' redefines a builtin", "a new name")
            self.functions[name] = FunctionAst(name, return_type, params, body, self.location(item))

    def type_of(self, node: Tree, allow_void: bool = False) -> TypeRef:
        tokens = [c for c in node.children if isinstance(c, Token) and c.type == "NAME"]
        name = str(tokens[0])
        if name == "void":
            if not allow_void:
                raise self.fail(node, "void is not a value type", "a value type")
            return VOID
        if name in VALUE_TYPES:
            type_ref = TypeRef("value", VALUE_TYPES[name])
        elif name in self.structs:
            type_ref = TypeRef("struct", struct=name)
        elif name in UNSUPPORTED_TYPES:
            raise self.fail(node, f"type '{name}' is not supported", ", ".join(VALUE_TYPES) + ", structs, arrays")
        else:
            raise self.fail(node, f"unknown type '{name}'", ", ".join(VALUE_TYPES) + " or a struct defined above")
        sizes = [c for c in node.children if isinstance(c, Tree) and c.data == "array_size"]
        return self.with_array(type_ref, sizes[0], {}) if sizes else type_ref

    def with_array(self, type_ref: TypeRef, size: Tree | None, scope: dict[str, Any]) -> TypeRef:
        if size is None:
            return type_ref
        if not size.children:
            raise self.fail(size, "an array needs a constant size", "[N] with N a constant int")
        length = Lowering(self, None).constant_int(size.children[0])
        if not 1 <= length <= 1024:
            raise self.fail(size, "array size out of range", "1..1024", str(length))
        return TypeRef("array", element=type_ref, length=length)

    def constant(self, name: str) -> Variable | None:
        """A global const or a #define, evaluated on first use, outside any function's scope (it is
        shared by every function that reads it)."""
        if name in self.constants:
            return self.constants[name]
        if name not in self._pending_constants and name not in self.defines:
            return None
        with wg.global_values():
            return self._evaluate_constant(name)

    def _evaluate_constant(self, name: str) -> Variable | None:
        if name in self._pending_constants:
            declarator, type_ref, item = self._pending_constants.pop(name)
            if len(declarator.children) < 2 or isinstance(declarator.children[-1], Token):
                raise self.fail(item, f"const '{name}' has no value", "const TYPE NAME = value;")
            lowering = Lowering(self, None)
            value = lowering.expression(declarator.children[-1])
            value = lowering.keep_literal(value, type_ref, declarator)
            self.constants[name] = Variable(type_ref, value, const=True)
            return self.constants[name]
        if name in self.defines:
            tree, _ = self.defines[name]
            lowering = Lowering(self, None)
            value = lowering.expression(tree)
            type_ref = lowering.type_of_value(value)
            self.constants[name] = Variable(type_ref, value, const=True)
            return self.constants[name]
        return None

    # -- functions as graph functions --------------------------------------------------------------

    def __getattr__(self, name: str) -> wg.ShaderFunction:
        if name.startswith("_"):
            raise AttributeError(name)
        return self[name]

    def __getitem__(self, name: str) -> wg.ShaderFunction:
        if name not in self.functions:
            raise GlslImportError(f"no function '{name}' in {self.filename}", expected=", ".join(self.functions)
                                  or "a function", found=repr(name))
        function = self.functions[name]
        if not function.simple:
            raise GlslImportError(f"function '{name}' cannot be called from Python", location=function.location,
                                  expected="only 'in' parameters and value types, returning a value",
                                  found="out/inout parameters, a struct or array, or void")
        return self.shader_function(function)

    def names(self) -> list[str]:
        """The functions callable from Python, in source order."""
        return [name for name, function in self.functions.items() if function.simple]

    def shader_function(self, function: FunctionAst) -> wg.ShaderFunction:
        if function.name in self._lowered:
            return self._lowered[function.name]
        module = self

        def body(*args: Any) -> Any:
            return Lowering(module, function).run(list(args))

        parameters = [inspect.Parameter(name, inspect.Parameter.POSITIONAL_OR_KEYWORD) for _, name, _ in
                      function.params]
        body.__signature__ = inspect.Signature(parameters)  # type: ignore[attr-defined]
        body.__annotations__ = {name: wg.TypeConstructor(t.value) for _, name, t in function.params}
        body.__annotations__["return"] = wg.TypeConstructor(function.return_type.value)
        body.__name__ = function.name
        shader_function = wg.ShaderFunction(body, function.name)
        shader_function.loc = function.location
        shader_function.doc = "imported from GLSL"
        self._lowered[function.name] = shader_function
        return shader_function


def import_glsl(source: str, filename: str = "<glsl>") -> GlslModule:
    """Parse GLSL source and return its functions as graph functions (see the package docs)."""
    return GlslModule(source, filename)


# --- statement and expression lowering ----------------------------------------------------------


class Lowering:
    """Interprets one function body (or a constant expression) with the DSL."""

    def __init__(self, module: GlslModule, function: FunctionAst | None) -> None:
        self.module = module
        self.function = function
        self.scopes: list[dict[str, Variable]] = [{}]
        self.active: Any = None
        self.frame = Frame(function.name if function else "<constant>", function.return_type if function else VOID)

    # -- entry -------------------------------------------------------------------------------------

    def run(self, args: list[Any]) -> Any:
        """Bind the arguments, run the body, return its value (None for void); the parameters stay
        in the outermost scope afterwards, so an inlining caller can read its out arguments."""
        function = self.function
        assert function is not None
        if function.name in self.module._stack:
            chain = " -> ".join([*self.module._stack[self.module._stack.index(function.name):], function.name])
            raise GlslImportError(f"recursion in GLSL function '{function.name}'", location=function.location,
                                  expected="no function calling itself", found=chain)
        self.module._stack.append(function.name)
        try:
            for (_, name, type_ref), arg in zip(function.params, args, strict=True):
                self.scopes[0][name] = Variable(type_ref, arg)
            value = self.run_body(function.body)
        finally:
            self.module._stack.pop()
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
    def at(self, node: Tree | Token) -> Iterator[None]:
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
        cond = self.active
        cond = _and(cond, _not(self.frame.returned))
        for loop in self.frame.loops[-1:]:
            cond = _and(cond, _not(loop.broken))
            cond = _and(cond, _not(loop.continued))
        return cond

    def lookup(self, name: str, node: Tree | Token) -> Variable:
        for scope in reversed(self.scopes):
            if name in scope:
                return scope[name]
        constant = self.module.constant(name)
        if constant is not None:
            return constant
        raise self.module.fail(node, f"unknown name '{name}'", "a variable, parameter, const or #define")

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
        assert type_ref.element is not None
        return ArrayValue(type_ref.element, [self.zero(type_ref.element) for _ in range(type_ref.length)])

    def type_of_value(self, value: Any) -> TypeRef:
        if isinstance(value, Lit):
            return TypeRef("value", {"int": INT, "float": FLOAT, "bool": BOOL}[value.kind])
        if isinstance(value, StructValue):
            return TypeRef("struct", struct=value.type_name)
        if isinstance(value, ArrayValue):
            return TypeRef("array", element=value.element, length=len(value.items))
        return TypeRef("value", value.type)

    def convert(self, value: Any, type_ref: TypeRef, node: Tree | Token) -> Any:
        """``value`` as a ``type_ref`` value: literals adopt the type (int literal -> float is allowed)."""
        if type_ref.kind == "value":
            assert type_ref.value is not None
            target = type_ref.value
            if isinstance(value, Lit):
                if value.kind == "float" and target.scalar == "int":
                    raise self.module.fail(node, "a float where an int is expected", str(target), str(value.value))
                if (value.kind == "bool") != (target.scalar == "bool"):
                    raise self.module.fail(node, f"a {value.kind} where a {target} is expected", str(target),
                                           str(value.value))
                if target.kind == "matrix":
                    return self.construct(target.name, [value], node)
                with self.at(node):
                    return wg.constant(value.value, target)
            if isinstance(value, wg.Value) and value.type == target:
                return value
            raise self.module.fail(node, f"cannot use a {self.type_of_value(value)} as a {target}", str(target),
                                   str(self.type_of_value(value)))
        if self.type_of_value(value) != type_ref:
            raise self.module.fail(node, f"cannot use a {self.type_of_value(value)} as a {type_ref}", str(type_ref),
                                   str(self.type_of_value(value)))
        return value

    def keep_literal(self, value: Any, type_ref: TypeRef, node: Tree | Token) -> Any:
        """A const keeps a literal value (so it can bound a loop), typed as declared."""
        if isinstance(value, Lit) and type_ref.kind == "value" and type_ref.value in (INT, FLOAT, BOOL):
            kind = type_ref.value.scalar
            if (value.kind == "float" and kind == "int") or (value.kind == "bool") != (kind == "bool"):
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

    # -- statements --------------------------------------------------------------------------------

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
            if node.children:
                self.expression(node.children[0])
        elif kind == "if_statement":
            self.if_statement(node)
        elif kind == "for_statement":
            self.for_statement(node)
        elif kind == "return_statement":
            self.return_statement(node)
        elif kind == "break_statement" or kind == "continue_statement":
            self.jump(node, kind)
        elif kind in ("while_statement", "do_statement", "switch_statement", "discard_statement"):
            word = kind.split("_")[0]
            raise self.module.fail(node, f"'{word}' is not supported", "for loops with constant bounds, if/else"
                                   if word != "discard" else "a value returned to the graph")
        else:
            raise self.module.fail(node, f"unsupported statement ({kind})", "a statement of the subset")

    def declaration(self, node: Tree) -> None:
        parts = list(node.children)
        const = isinstance(parts[0], Token) and parts[0].type == "CONST"
        if const:
            parts.pop(0)
        base_type = self.module.type_of(parts[0])
        for declarator in parts[1:]:
            name = str(declarator.children[0])
            rest = declarator.children[1:]
            type_ref = base_type
            if rest and isinstance(rest[0], Tree) and rest[0].data == "array_size":
                type_ref = self.module.with_array(base_type, rest.pop(0), {})
            if rest:
                with self.at(declarator):
                    raw = self.expression(rest[0])
                    value = self.keep_literal(raw, type_ref, declarator) if const else self.convert(raw, type_ref,
                                                                                                  declarator)
            elif const:
                raise self.module.fail(declarator, f"const '{name}' has no value", "const TYPE NAME = value;")
            else:
                value = self.zero(type_ref)
            self.declare(name, type_ref, value, declarator, const)

    def if_statement(self, node: Tree) -> None:
        condition_node, then_branch = node.children[0], node.children[1]
        else_branch = node.children[2] if len(node.children) > 2 else None
        with self.at(condition_node):
            condition = self.expression(condition_node)
            if (isinstance(condition, wg.Value) and condition.type != BOOL) or (isinstance(condition, Lit) and \
                    condition.kind != "bool"):
                raise self.module.fail(condition_node, "an if condition must be a bool", "bool",
                                       str(self.type_of_value(condition)))
        static = condition.value if isinstance(condition, Lit) else (
            condition.node.attrs[0][0] if condition.node.op == "const" else None)
        if static is not None:
            branch = then_branch if static else else_branch
            if branch is not None:
                self.block(branch)
            return
        saved = self.active
        try:
            self.active = _and(saved, condition)
            self.block(then_branch)  # under a condition, so jumps inside are predicated, not static
            if else_branch is not None:
                self.active = _and(saved, ~condition)
                self.block(else_branch)
        finally:
            self.active = saved

    def return_statement(self, node: Tree) -> None:
        frame = self.frame
        value = None
        if node.children:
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
            frame.returned = _or(frame.returned, cond)

    def jump(self, node: Tree, kind: str) -> None:
        if not self.frame.loops:
            raise self.module.fail(node, f"'{kind.split('_')[0]}' outside a loop", "a for loop around it")
        cond = self.condition()
        if cond is None:
            raise StaticBreak() if kind == "break_statement" else StaticContinue()
        loop = self.frame.loops[-1]
        if kind == "break_statement":
            loop.broken = _or(loop.broken, cond)
        else:
            loop.continued = _or(loop.continued, cond)

    # -- for loops -----------------------------------------------------------------------------------

    def for_statement(self, node: Tree) -> None:
        init, *rest = node.children
        body = rest[-1]
        condition = rest[0] if len(rest) == 3 else None
        step = rest[1] if len(rest) == 3 else None
        if len(rest) == 2:  # the grammar drops an empty condition or step
            raise self.module.fail(node, "a for loop needs a condition and a step", "for (int i = A; i < B; i++)")
        index_name, start = self.loop_init(init)
        bound_op, bound = self.loop_condition(condition, index_name)
        increment = self.loop_step(step, index_name)
        values = []
        i = start
        while self.compare(i, bound_op, bound):
            values.append(i)
            i += increment
            if len(values) > MAX_ITERATIONS:
                raise self.module.fail(node, "loop runs too many iterations", f"at most {MAX_ITERATIONS}",
                                       "more (or no end)")
        if not values:
            return
        if self.assigns(body, {index_name}):
            raise self.module.fail(node, f"the loop body assigns the loop counter '{index_name}'",
                                   "a counter changed only by the loop's step")
        state_names = sorted(self.assigned_outer_names(body))
        has_return = self.contains(body, {"return_statement"})
        can_stop = has_return or self.breaks_this_loop(body)
        variables = [self.lookup(name, node) for name in state_names]
        for name, variable in zip(state_names, variables, strict=True):
            if variable.const:
                raise self.module.fail(node, f"the loop assigns const '{name}'", "a non-const variable")
        outer_cond = self.condition()
        with self.at(node):
            leaves, shapes, labels = [], [], []
            for name, variable in zip(state_names, variables, strict=True):
                flat, shape = self.flatten(self.convert(variable.value, variable.type, node), variable.type)
                leaves.extend(flat)
                shapes.append(shape)
                labels.extend([name] if len(flat) == 1 else [f"{name}_{k}" for k in range(len(flat))])
            frame = self.frame
            carry_return = has_return and frame.return_type.kind == "value"
            if has_return:
                leaves.append(self.as_value(Lit(False, "bool")) if frame.returned is None else frame.returned)
                if carry_return:
                    leaves.append(frame.value if frame.value is not None else self.zero(frame.return_type))
            if has_return:
                labels += ["returned", "result"] if carry_return else ["returned"]
            if can_stop:
                leaves.append(wg.constant(False))  # the stop flag, read by until=
                labels.append("stop")
            if not leaves:  # the loop changes nothing outside itself: nothing to lower
                return

            def loop_body(index: wg.Value, *state: Any) -> tuple[Any, ...]:
                return self.iteration(index, list(state), body, index_name, start, increment, state_names, variables,
                                      shapes, has_return, carry_return, can_stop)

            count = len(values)
            results = wg.loop(count, tuple(leaves), loop_body, until=(lambda i, *s: s[-1]) if can_stop else None,
                              name=f"for {index_name}", labels=labels)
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
                frame.returned = _and(outer_cond, returned) if frame.returned is None else _or(
                    frame.returned, _and(outer_cond, returned))

    def iteration(self, index: wg.Value, state: list[Any], body: Tree, index_name: str, start: int, increment: int,
                  names: list[str], variables: list[Variable], shapes: list[Any], has_return: bool,
                  carry_return: bool, can_stop: bool) -> tuple[Any, ...]:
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
                stop = _or(stop, self.frame.returned)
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

    def loop_init(self, init: Tree) -> tuple[str, int]:
        if init.data != "declaration" or len(init.children) != 2:
            raise self.module.fail(init, "unsupported for-loop initialiser", "int i = <constant>")
        if self.module.type_of(init.children[0]) != TypeRef("value", INT):
            raise self.module.fail(init, "the loop counter must be an int", "int i = <constant>")
        declarator = init.children[1]
        if len(declarator.children) != 2:
            raise self.module.fail(init, "the loop counter needs a start value", "int i = <constant>")
        return str(declarator.children[0]), self.constant_int(declarator.children[1])

    def loop_condition(self, condition: Tree | None, index_name: str) -> tuple[str, int]:
        if condition is not None and condition.data == "binary" and len(condition.children) == 3:
            left, op, right = condition.children
            if isinstance(left, Tree) and left.data == "variable" and str(left.children[0]) == index_name and \
                    str(op) in ("<", "<=", ">", ">=", "!="):
                return str(op), self.constant_int(right)
        raise self.module.fail(condition, "unsupported for-loop condition", f"{index_name} < <constant> (or <=, >, "
                               ">=, !=)")

    def loop_step(self, step: Tree | None, index_name: str) -> int:
        def is_index(node: Any) -> bool:
            return isinstance(node, Tree) and node.data == "variable" and str(node.children[0]) == index_name

        if step is not None:
            if step.data in ("post_increment", "pre_increment"):
                operand, op = (step.children[0], step.children[1]) if step.data == "post_increment" else (
                    step.children[1], step.children[0])
                if is_index(operand):
                    return 1 if str(op) == "++" else -1
            if step.data == "assign" and is_index(step.children[0]) and str(step.children[1]) in ("+=", "-="):
                amount = self.constant_int(step.children[2])
                return amount if str(step.children[1]) == "+=" else -amount
        raise self.module.fail(step, "unsupported for-loop step", f"{index_name}++, {index_name}--, "
                               f"{index_name} += <constant>")

    @staticmethod
    def compare(a: int, op: str, b: int) -> bool:
        return {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b, "!=": a != b}[op]

    def assigned_outer_names(self, body: Tree) -> set[str]:
        """Variables of enclosing scopes that the body may assign (its own declarations excluded)."""
        declared = {str(d.children[0]) for decl in body.find_data("declaration")
                    for d in decl.children if isinstance(d, Tree) and d.data == "init_declarator"}
        names = set()
        for name in self.assigned_names(body):
            if name in declared:
                continue
            if any(name in scope for scope in self.scopes):
                names.add(name)
        return names

    def assigned_names(self, body: Tree) -> set[str]:
        names: set[str] = set()
        for node in body.iter_subtrees():
            if node.data == "assign":
                names.add(self.base_name(node.children[0]))
            elif node.data == "post_increment":
                names.add(self.base_name(node.children[0]))
            elif node.data == "pre_increment":
                names.add(self.base_name(node.children[1]))
            elif node.data == "call":
                function = self.module.functions.get(str(node.children[0]))
                if function is not None and len(node.children) > 1:
                    for (qualifier, _, _), arg in zip(function.params, node.children[1].children, strict=False):
                        if qualifier in ("out", "inout"):
                            names.add(self.base_name(arg))
        names.discard("")
        return names

    def assigns(self, body: Tree, names: set[str]) -> bool:
        return bool(self.assigned_names(body) & names)

    @staticmethod
    def breaks_this_loop(body: Tree) -> bool:
        """A break that belongs to this loop (not to a loop nested in it)."""
        stack = [body]
        while stack:
            node = stack.pop()
            if node.data == "break_statement":
                return True
            if node.data != "for_statement":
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

    def flatten(self, value: Any, type_ref: TypeRef) -> tuple[list[Any], Any]:
        if type_ref.kind == "value":
            return [value], None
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

    # -- expressions -------------------------------------------------------------------------------

    def expression(self, node: Any) -> Any:
        if isinstance(node, Token):
            raise self.module.fail(node, "unexpected token", "an expression")
        method = getattr(self, f"x_{node.data}", None)
        if method is None:
            raise self.module.fail(node, f"unsupported expression ({node.data})", "an expression of the subset")
        with self.at(node):
            return method(node)

    def x_float_literal(self, node: Tree) -> Lit:
        return Lit(float(np.float32(str(node.children[0]).rstrip("fF"))), "float")

    def x_int_literal(self, node: Tree) -> Lit:
        text = str(node.children[0])
        if text[-1] in "uU":
            raise self.module.fail(node, "unsigned integers are not supported", "an int literal", text)
        return Lit(int(text, 16) if text.lower().startswith("0x") else int(text), "int")

    def x_bool_literal(self, node: Tree) -> Lit:
        return Lit(str(node.children[0]) == "true", "bool")

    def x_variable(self, node: Tree) -> Any:
        return self.lookup(str(node.children[0]), node).value

    def x_comma(self, node: Tree) -> Any:
        raise self.module.fail(node, "the comma operator is not supported", "one expression per statement")

    def x_bitwise(self, node: Tree) -> Any:
        raise self.module.fail(node, "bitwise and shift operators are not supported", "float arithmetic "
                               "(the op table has no integer bit operations)")

    def x_ternary(self, node: Tree) -> Any:
        condition = self.expression(node.children[0])
        a = self.expression(node.children[1])
        b = self.expression(node.children[2])
        if isinstance(condition, Lit):
            return a if condition.value else b
        if isinstance(a, StructValue | ArrayValue):
            return self.merge(b, a, condition)
        return wg.select(condition, self.plain(a), self.plain(b))

    def plain(self, value: Any) -> Any:
        """A value the DSL accepts as an operand: literals become Python numbers."""
        if isinstance(value, Lit):
            return value.value
        if isinstance(value, StructValue | ArrayValue):
            raise GlslImportError("a struct or array cannot be used in arithmetic", expected="a scalar, vector or "
                                  "matrix", found=value.type_name if isinstance(value, StructValue) else "an array")
        return value

    def x_logical_or(self, node: Tree) -> Any:
        return self.logical(node, "||")

    def x_logical_and(self, node: Tree) -> Any:
        return self.logical(node, "&&")

    def x_logical_xor(self, node: Tree) -> Any:
        return self.logical(node, "^^")

    def logical(self, node: Tree, op: str) -> Any:
        a, b = self.expression(node.children[0]), self.expression(node.children[1])
        if isinstance(a, Lit) and isinstance(b, Lit):
            return Lit({"||": a.value or b.value, "&&": a.value and b.value, "^^": a.value != b.value}[op], "bool")
        a, b = self.as_value(a, BOOL), self.as_value(b, BOOL)
        if op == "||":
            return a | b
        if op == "&&":
            return a & b
        return a != b

    def x_binary(self, node: Tree) -> Any:
        left, op, right = node.children
        a, b = self.expression(left), self.expression(right)
        op = str(op)
        if isinstance(a, Lit) and isinstance(b, Lit):
            return self.fold(a, op, b, node)
        if op == "%":
            raise self.module.fail(node, "'%' is not supported", "mod(x, y) for floats")
        a, b = self.plain(a), self.plain(b)
        if op in ("==", "!=") and any(isinstance(v, wg.Value) and v.type.kind != "scalar" for v in (a, b)):
            raise self.module.fail(node, "vector or matrix equality is not supported", "compare components")
        if op == "*" and isinstance(a, wg.Value) and isinstance(b, wg.Value) and (
                a.type.kind == "matrix" or b.type.kind == "matrix"):
            return wg.matmul(a, b)
        return {"+": lambda: a + b, "-": lambda: a - b, "*": lambda: a * b, "/": lambda: a / b,
                "<": lambda: a < b, "<=": lambda: a <= b, ">": lambda: a > b, ">=": lambda: a >= b,
                "==": lambda: a == b, "!=": lambda: a != b}[op]()

    def fold(self, a: Lit, op: str, b: Lit, node: Tree) -> Lit:
        """Constant arithmetic, with GLSL's rules: int/int truncates, floats round to float32."""
        if op in ("==", "!=", "<", "<=", ">", ">="):
            x, y = a.value, b.value
            return Lit({"==": x == y, "!=": x != y, "<": x < y, "<=": x <= y, ">": x > y, ">=": x >= y}[op], "bool")
        if "bool" in (a.kind, b.kind):
            raise self.module.fail(node, "arithmetic on bools", "numbers")
        if a.kind == b.kind == "int":
            x, y = int(a.value), int(b.value)
            if op == "/" and y == 0:
                raise self.module.fail(node, "integer division by zero", "a non-zero divisor")
            if op == "%":
                raise self.module.fail(node, "'%' is not supported", "mod(x, y) for floats")
            result = {"+": x + y, "-": x - y, "*": x * y, "/": int(x / y) if y else 0}[op]
            return Lit(result, "int")
        if op == "%":
            raise self.module.fail(node, "'%' is not supported", "mod(x, y) for floats")
        x, y = np.float32(a.value), np.float32(b.value)
        with np.errstate(all="ignore"):
            result = {"+": x + y, "-": x - y, "*": x * y, "/": x / y}[op]
        return Lit(float(np.float32(result)), "float")

    def x_unary(self, node: Tree) -> Any:
        op, operand = str(node.children[0]), self.expression(node.children[1])
        if op == "~":
            raise self.module.fail(node, "bitwise not is not supported", "float arithmetic")
        if isinstance(operand, Lit):
            if op == "-":
                return Lit(-operand.value if operand.kind == "int" else float(np.float32(-operand.value)),
                           operand.kind)
            if op == "!":
                return Lit(not operand.value, "bool")
            return operand
        if op == "-":
            return -operand
        if op == "!":
            return ~operand
        return operand

    def x_pre_increment(self, node: Tree) -> Any:
        return self.increment(node.children[1], str(node.children[0]), node, post=False)

    def x_post_increment(self, node: Tree) -> Any:
        return self.increment(node.children[0], str(node.children[1]), node, post=True)

    def increment(self, target: Tree, op: str, node: Tree, post: bool) -> Any:
        old = self.expression(target)
        one = Lit(1, "int") if self.type_of_value(old).value in (INT, IVEC2) else Lit(1.0, "float")
        new = self.fold(old, "+" if op == "++" else "-", one, node) if isinstance(old, Lit) else (
            old + one.value if op == "++" else old - one.value)
        self.store(target, new, node)
        return old if post else new

    def x_assign(self, node: Tree) -> Any:
        target, op, value_node = node.children
        value = self.expression(value_node)
        op = str(op)
        if op != "=":
            arithmetic = op[:-1]
            if arithmetic not in ("+", "-", "*", "/"):
                raise self.module.fail(node, f"'{op}' is not supported", "=, +=, -=, *=, /=")
            old = self.expression(target)
            if isinstance(old, Lit) and isinstance(value, Lit):
                value = self.fold(old, arithmetic, value, node)
            else:
                a, b = self.plain(old), self.plain(value)
                if arithmetic == "*" and isinstance(a, wg.Value) and isinstance(b, wg.Value) and (
                        a.type.kind == "matrix" or b.type.kind == "matrix"):
                    value = wg.matmul(a, b)
                else:
                    value = {"+": lambda: a + b, "-": lambda: a - b, "*": lambda: a * b, "/": lambda: a / b}[
                        arithmetic]()
        self.store(target, value, node)
        return value

    def store(self, target: Any, value: Any, node: Tree) -> None:
        """Assign to an lvalue: a variable, a field or swizzle of one, an element of one."""
        if isinstance(target, Tree) and target.data == "variable":
            name = str(target.children[0])
            variable = self.lookup(name, target)
            if variable.const:
                raise self.module.fail(target, f"assignment to const '{name}'", "a non-const variable")
            new = self.convert(value, variable.type, node)
            variable.value = self.merge(variable.value, new, self.condition())
            return
        if isinstance(target, Tree) and target.data == "field":
            base = self.expression(target.children[0])
            name = str(target.children[1])
            if isinstance(base, StructValue):
                members = dict(self.module.structs[base.type_name])
                if name not in members:
                    raise self.module.fail(target, f"struct {base.type_name} has no field '{name}'",
                                           ", ".join(members))
                fields = dict(base.fields)
                fields[name] = self.convert(value, members[name], node)
                self.store(target.children[0], StructValue(base.type_name, fields), node)
                return
            self.store(target.children[0], self.swizzle_write(base, name, value, target), node)
            return
        if isinstance(target, Tree) and target.data == "index":
            base = self.expression(target.children[0])
            index = self.expression(target.children[1])
            self.store(target.children[0], self.index_write(base, index, value, target), node)
            return
        raise self.module.fail(node, "not assignable", "a variable, field, swizzle or element")

    def swizzle_write(self, base: Any, pattern: str, value: Any, node: Tree) -> Any:
        if not isinstance(base, wg.Value) or base.type.kind != "vector":
            raise self.module.fail(node, f"'.{pattern}' on something that is not a vector", "a vector")
        sets = [s for s in ("xyzw", "rgba", "stpq") if all(c in s for c in pattern)]
        if not sets or len(set(pattern)) != len(pattern):
            raise self.module.fail(node, f"bad swizzle write '.{pattern}'", "distinct letters from one set")
        indices = [sets[0].index(c) for c in pattern]
        if max(indices) >= base.type.size:
            raise self.module.fail(node, f"'.{pattern}' writes past the end of a {base.type}", "existing components")
        value = self.plain(value)
        components = [getattr(base, "xyzw"[k]) for k in range(base.type.size)]
        for position, k in enumerate(indices):
            components[k] = value if len(indices) == 1 else getattr(value, "xyzw"[position])
        return wg.TypeConstructor(base.type)(*components)

    def index_write(self, base: Any, index: Any, value: Any, node: Tree) -> Any:
        if isinstance(base, ArrayValue):
            items = list(base.items)
            value = self.convert(value, base.element, node)
            if isinstance(index, Lit):
                if not 0 <= int(index.value) < len(items):
                    raise self.module.fail(node, "array index out of range", f"0..{len(items) - 1}", str(index.value))
                items[int(index.value)] = value
            else:
                items = [self.merge(item, value, index == k) for k, item in enumerate(items)]
            return ArrayValue(base.element, items)
        if isinstance(base, wg.Value) and base.type.kind == "vector" and isinstance(index, Lit):
            return self.swizzle_write(base, "xyzw"[int(index.value)], value, node)
        raise self.module.fail(node, "unsupported element write", "array[i] = ..., or vector[constant] = ...")

    def x_field(self, node: Tree) -> Any:
        base = self.expression(node.children[0])
        name = str(node.children[1])
        if isinstance(base, StructValue):
            if name not in base.fields:
                raise self.module.fail(node, f"struct {base.type_name} has no field '{name}'", ", ".join(base.fields))
            return base.fields[name]
        if isinstance(base, Lit):
            base = self.as_value(base)
        translated = name.translate(str.maketrans("stpq", "xyzw"))
        return getattr(base, translated)

    def x_index(self, node: Tree) -> Any:
        base = self.expression(node.children[0])
        index = self.expression(node.children[1])
        if isinstance(base, ArrayValue):
            if isinstance(index, Lit):
                if not 0 <= int(index.value) < len(base.items):
                    raise self.module.fail(node, "array index out of range", f"0..{len(base.items) - 1}",
                                           str(index.value))
                return base.items[int(index.value)]
            result = base.items[-1]
            for k in range(len(base.items) - 2, -1, -1):
                result = self.merge(result, base.items[k], index == k)
            return result
        if isinstance(base, wg.Value) and base.type.kind == "vector":
            if isinstance(index, Lit):
                return getattr(base, "xyzw"[int(index.value)])
            result = getattr(base, "xyzw"[base.type.size - 1])
            for k in range(base.type.size - 2, -1, -1):
                result = wg.select(index == k, getattr(base, "xyzw"[k]), result)
            return result
        if isinstance(base, wg.Value) and base.type.kind == "matrix" and isinstance(index, Lit):
            unit = [0.0] * base.type.size
            unit[int(index.value)] = 1.0
            return wg.matmul(base, wg.TypeConstructor(wg.t.float_vector(base.type.size))(*unit))
        raise self.module.fail(node, "unsupported indexing", "array[i], vector[i] or matrix[constant]")

    def x_array_constructor(self, node: Tree) -> Any:
        name = str(node.children[0])
        element = TypeRef("value", VALUE_TYPES[name]) if name in VALUE_TYPES else (
            TypeRef("struct", struct=name) if name in self.module.structs else None)
        if element is None:
            raise self.module.fail(node, f"unknown type '{name}'", "a value type or struct")
        args = [self.expression(a) for a in node.children[2].children] if len(node.children) > 2 else []
        return ArrayValue(element, [self.convert(a, element, node) for a in args])

    def x_call(self, node: Tree) -> Any:
        name = str(node.children[0])
        arg_nodes = list(node.children[1].children) if len(node.children) > 1 else []
        if name in self.module.structs:
            args = [self.expression(a) for a in arg_nodes]
            members = self.module.structs[name]
            if len(args) != len(members):
                raise self.module.fail(node, f"struct {name} takes {len(members)} values", str(len(members)),
                                       str(len(args)))
            return StructValue(name, {m: self.convert(a, t, node) for (m, t), a in zip(members, args, strict=True)})
        if name in VALUE_TYPES:
            return self.construct(name, [self.expression(a) for a in arg_nodes], node)
        if name in self.module.functions:
            return self.call_function(self.module.functions[name], arg_nodes, node)
        if name in BUILTIN_FUNCTIONS:
            args = [self.plain(self.expression(a)) for a in arg_nodes]
            if all(not isinstance(a, wg.Value) for a in args) and name in FOLDABLE_BUILTINS:
                folded = BUILTIN_FUNCTIONS[name](*[wg.constant(float(a)) for a in args])
                return folded
            try:
                result = BUILTIN_FUNCTIONS[name](*args)
                return Lit(float(np.float32(result)), "float") if isinstance(result, float | int) else result
            except TypeError:
                raise self.module.fail(node, f"wrong number of arguments for {name}", BUILTIN_ARITY.get(name, "?"),
                                       str(len(args))) from None
        if name in UNSUPPORTED_BUILTINS:
            raise self.module.fail(node, f"builtin '{name}' is not supported", UNSUPPORTED_BUILTINS[name])
        if name in UNSUPPORTED_TYPES:
            raise self.module.fail(node, f"type '{name}' is not supported", ", ".join(VALUE_TYPES))
        raise self.module.fail(node, f"unknown function '{name}'", "a function defined in this source or a builtin")

    def construct(self, name: str, args: list[Any], node: Tree) -> Any:
        target = VALUE_TYPES[name]
        values = [self.plain(a) for a in args]
        if any(isinstance(v, StructValue | ArrayValue) for v in values):
            raise self.module.fail(node, f"{name}() of a struct or array", "scalars and vectors")
        if target.kind == "matrix":
            n = target.size
            if len(values) == 1 and not isinstance(values[0], wg.Value):
                s = float(values[0])
                columns = [[s if r == c else 0.0 for r in range(n)] for c in range(n)]
                return wg.TypeConstructor(target)(*[wg.TypeConstructor(wg.t.float_vector(n))(*col) for col in columns])
            if len(values) == n * n:
                column = wg.TypeConstructor(wg.t.float_vector(n))
                return wg.TypeConstructor(target)(*[column(*values[c * n:(c + 1) * n]) for c in range(n)])
            return wg.TypeConstructor(target)(*values)
        if target.kind == "scalar":
            if len(values) != 1:
                raise self.module.fail(node, f"{name}() takes one value", "1", str(len(values)))
            value = values[0]
            if isinstance(value, wg.Value) and value.type.kind == "vector":
                value = value.x
            if target == BOOL:
                if isinstance(value, wg.Value):
                    return value if value.type == BOOL else value != 0
                return Lit(bool(value), "bool")
            if not isinstance(value, wg.Value):
                if target == INT:
                    return Lit(int(value), "int")
                return Lit(float(np.float32(value)), "float")
            if value.type == BOOL:
                return wg.to_float(value) if target == FLOAT else wg.to_int(wg.to_float(value))
            return wg.TypeConstructor(target)(value)
        if len(values) == 1 and isinstance(values[0], wg.Value) and values[0].type.kind == "vector" and \
                values[0].type.size > target.size:
            values = [getattr(values[0], "xyzw"[: target.size])]
        return wg.TypeConstructor(target)(*values)

    def call_function(self, function: FunctionAst, arg_nodes: list[Tree], node: Tree) -> Any:
        if len(arg_nodes) != len(function.params):
            raise self.module.fail(node, f"function '{function.name}' takes {len(function.params)} arguments",
                                   str(len(function.params)), str(len(arg_nodes)))
        if function.simple:
            args = []
            for (_, _, ptype), arg_node in zip(function.params, arg_nodes, strict=True):
                args.append(self.convert(self.expression(arg_node), ptype, arg_node))
            return self.module.shader_function(function)(*args)
        # Inline: out/inout parameters, structs and arrays.
        callee = Lowering(self.module, function)
        args = []
        for (qualifier, pname, ptype), arg_node in zip(function.params, arg_nodes, strict=True):
            if qualifier == "out":
                if not self.base_name(arg_node):
                    raise self.module.fail(arg_node, f"out argument '{pname}' is not assignable", "a variable")
                args.append(self.zero(ptype))
            else:
                args.append(self.convert(self.expression(arg_node), ptype, arg_node))
        result = callee.run(args)
        for (qualifier, pname, _), arg_node in zip(function.params, arg_nodes, strict=True):
            if qualifier in ("out", "inout"):  # copied back to the caller's lvalue, under its condition
                self.store(arg_node, callee.scopes[0][pname].value, node)
        return result


def _atan(*args: Any) -> Any:
    return wg.atan2(args[0], args[1]) if len(args) == 2 else wg.atan2(args[0], 1.0)


def _trunc(x: Any) -> Any:
    return wg.sign(x) * wg.floor(wg.abs(x))


BUILTIN_FUNCTIONS: dict[str, Callable[..., Any]] = {
    "abs": wg.abs, "sign": wg.sign, "floor": wg.floor, "ceil": wg.ceil, "fract": wg.fract, "mod": wg.mod,
    "min": wg.min, "max": wg.max, "clamp": wg.clamp, "mix": wg.mix, "step": wg.step, "smoothstep": wg.smoothstep,
    "sqrt": wg.sqrt, "inversesqrt": wg.inversesqrt, "pow": wg.pow, "exp": wg.exp, "exp2": wg.exp2, "log": wg.log,
    "log2": wg.log2, "sin": wg.sin, "cos": wg.cos, "tan": wg.tan, "asin": wg.asin, "acos": wg.acos, "atan": _atan,
    "length": wg.length, "distance": wg.distance, "dot": wg.dot, "cross": wg.cross, "normalize": wg.normalize,
    "reflect": wg.reflect, "refract": wg.refract, "transpose": wg.transpose,
    "radians": lambda x: x * (np.pi / 180.0), "degrees": lambda x: x * (180.0 / np.pi), "trunc": _trunc,
    "round": lambda x: wg.floor(x + 0.5),
}
FOLDABLE_BUILTINS = set(BUILTIN_FUNCTIONS) - {"radians", "degrees"}
BUILTIN_ARITY = {"mix": "3", "clamp": "3", "smoothstep": "3", "refract": "3", "step": "2", "pow": "2", "mod": "2"}
UNSUPPORTED_BUILTINS = {
    "texture": "no samplers in imported functions: sample in the graph and pass the value in",
    "texelFetch": "no samplers in imported functions", "textureLod": "no samplers in imported functions",
    "texture2D": "no samplers in imported functions", "lessThan": "scalar comparisons, or step()",
    "greaterThan": "scalar comparisons, or step()", "lessThanEqual": "scalar comparisons, or step()",
    "greaterThanEqual": "scalar comparisons, or step()", "equal": "scalar comparisons",
    "notEqual": "scalar comparisons", "any": "scalar logic", "all": "scalar logic", "not": "!",
    "dFdx": "no derivatives", "dFdy": "no derivatives", "fwidth": "no derivatives",
    "floatBitsToInt": "no bit casts", "intBitsToFloat": "no bit casts", "floatBitsToUint": "no bit casts",
    "uintBitsToFloat": "no bit casts", "packHalf2x16": "no packing builtins", "unpackHalf2x16": "no packing builtins",
    "inverse": "transpose, or pass the inverse in", "determinant": "write it out", "sinh": "exp", "cosh": "exp",
    "tanh": "exp", "isnan": "comparisons", "isinf": "comparisons", "modf": "fract and floor", "fma": "a * b + c",
    "outerProduct": "matrix constructors", "matrixCompMult": "componentwise products of columns",
}
