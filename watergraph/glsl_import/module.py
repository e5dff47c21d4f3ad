"""An imported GLSL source: its declarations by name (structs, overloaded functions, consts,
uniforms, samplers, inputs), overload resolution, and its functions as graph functions."""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from lark import Token, Tree

from .. import dsl as wg
from ..errors import GlslImportError, SourceLocation, WatergraphError
from ..types import FLOAT, Type, float_vector
from .builtins import BUILTIN_FUNCTIONS
from .parse import parse
from .preprocess import Preprocessed, preprocess
from .values import (
    SAMPLER,
    VALUE_TYPES,
    VOID,
    ArrayValue,
    BoolVector,
    FunctionAst,
    Lit,
    MatrixColumns,
    StructValue,
    TypeRef,
    Variable,
)

SAMPLER_TYPES = {"sampler2D"}
BVEC_TYPES = {"bvec2": 2, "bvec3": 3, "bvec4": 4}
_NO_SUCH_TEXTURES = ("watergraph's graphs, targets and harness have 2D colour and depth textures only (no cube, 3D, "
                     "array, integer or comparison texture to bind or to check against)")
UNSUPPORTED_TYPES = {
    **{name: _NO_SUCH_TEXTURES for name in (
        "samplerCube", "sampler3D", "sampler2DShadow", "samplerCubeShadow", "sampler2DArray", "sampler2DArrayShadow",
        "isampler2D", "usampler2D", "isampler3D", "usampler3D", "isamplerCube", "usamplerCube")},
    **{name: "no double precision on the targets (WGSL and WebGL have none)" for name in (
        "double", "dvec2", "dvec3", "dvec4", "dmat2", "dmat3", "dmat4")},
}
"""GLSL types that stay unsupported, with why (the error names the type and gives the reason)."""
INPUT_QUALIFIERS = {"in", "varying", "attribute"}


class GlslModule:
    """Imported GLSL: its functions by name, callable from the DSL like ``@wg.function`` s.

    ``uniforms`` gives uniform defaults by name (GLSL's own default is 0); ``inputs`` maps
    ``in`` / ``varying`` globals, or uniforms, to callables returning their graph value
    (``{"vUv": wg.screen_uv, "time": wg.time}``);
    ``include_paths`` / ``includes`` / ``defines`` go to the preprocessor.
    """

    def __init__(self, source: str, filename: str = "<glsl>", *, include_paths: Sequence[str] = (),
                 includes: Mapping[str, str] | None = None, defines: Mapping[str, object] | None = None,
                 uniforms: Mapping[str, Any] | None = None,
                 inputs: Mapping[str, Callable[[], Any]] | None = None, loop_limit: int | None = None) -> None:
        self.filename = filename
        self.source = source
        self.preprocessed: Preprocessed = preprocess(source, filename, include_paths=include_paths,
                                                     includes=includes, defines=defines)
        self.lines = self.preprocessed.text.splitlines()
        tree = parse(self.preprocessed)
        self.uniform_defaults = dict(uniforms or {})
        self.default_loop_limit = loop_limit
        self.input_values = dict(inputs or {"gl_FragCoord": wg.frag_coord})
        self.structs: dict[str, list[tuple[str, TypeRef]]] = {}
        self.functions: dict[str, list[FunctionAst]] = {}
        self.broken: dict[str, GlslImportError] = {}  # functions whose declaration is unsupported
        self.constants: dict[str, Variable] = {}
        self.globals: dict[str, tuple[str, TypeRef, Tree]] = {}  # name -> (qualifier, type, declaration)
        self._lowered: dict[str, wg.ShaderFunction] = {}
        self._stack: list[str] = []
        self._pending_constants: dict[str, tuple[Tree, TypeRef, Any]] = {}
        self.mutables: dict[str, tuple[Tree, TypeRef]] = {}  # non-const globals: (declarator, type)
        for item in tree.children:
            self._declare(item)
        self._name_overloads()
        self._mark_global_readers()

    # -- errors ----------------------------------------------------------------------------------

    def location(self, node: Tree | Token | None) -> SourceLocation:
        if isinstance(node, Token):
            line, column = node.line, node.column
        else:
            meta = getattr(node, "meta", None)
            line = getattr(meta, "line", None) if meta is not None and not meta.empty else None
            column = getattr(meta, "column", None) if line is not None else None
        return self.preprocessed.location(line or 0, column)

    def text(self, node: Tree | Token | None) -> str:
        if isinstance(node, Token):
            return str(node)
        meta = getattr(node, "meta", None)
        if meta is None or getattr(meta, "empty", True):
            return ""
        if meta.line == meta.end_line:
            return self.lines[meta.line - 1][meta.column - 1 : meta.end_column - 1].strip()
        return self.lines[meta.line - 1][meta.column - 1 :].strip() + " ..."

    def fail(self, node: Tree | Token | None, summary: str, expected: str | None,
             found: str | None = None) -> GlslImportError:
        return GlslImportError(summary, location=self.location(node), expected=expected,
                               found=found if found is not None else repr(self.text(node)))

    # -- declarations ------------------------------------------------------------------------------

    def _declare(self, item: Tree) -> None:
        kind = item.data
        if kind in ("precision_statement", "function_prototype", "empty_declaration"):
            return
        if kind == "struct_declaration":
            specifier = item.children[0]
            name = str(specifier.children[0])
            members = []
            for member in specifier.children[1:]:
                parts = [c for c in member.children if isinstance(c, Tree)]
                type_ref = self.type_of(next(p for p in parts if p.data == "type_specifier"))
                for declarator in (p for p in parts if p.data == "declarator_name"):
                    size = declarator.children[1] if len(declarator.children) > 1 else None
                    members.append((str(declarator.children[0]), self.with_array(type_ref, size)))
            self.structs[name] = members
            return
        if kind == "global_declaration":
            qualifiers, type_node = self.qualifiers(item.children[0])
            type_ref = self.type_of(type_node)
            storage = next((q for q in qualifiers if q in ("const", "uniform", *INPUT_QUALIFIERS, "out",
                                                           "buffer", "shared")), "")
            for declarator in item.children[1:]:
                name, size, _ = self.declarator(declarator)
                declared = self.with_array(type_ref, size)
                if storage == "":  # a variable: threaded through the functions that use it (lowering.py)
                    self.mutables[name] = (declarator, declared)
                elif storage == "const":
                    self._pending_constants[name] = (declarator, declared, item)
                elif storage in ("out", "buffer", "shared"):
                    continue  # shader outputs and storage: no function reads them as inputs
                else:
                    if declared.kind == "sampler" and storage != "uniform":
                        raise self.fail(declarator, "a sampler must be a uniform", "uniform sampler2D NAME;")
                    self.globals[name] = (storage, declared, declarator)
            return
        if kind == "function_definition":
            try:
                self._declare_function(item)
            except GlslImportError as error:  # reported where the function is used, so the others still work
                self.broken.setdefault(str(item.children[0].children[1]), error)
            return
        raise self.fail(item, f"unsupported declaration ({kind})", "functions, structs, consts and uniforms")

    def _declare_function(self, item: Tree) -> None:
        header, body = item.children
        _qualifiers, type_node = self.qualifiers(header.children[0])
        return_type = self.type_of(type_node, allow_void=True)
        name = str(header.children[1])
        params: list[tuple[str, str, TypeRef]] = []
        if len(header.children) > 2 and header.children[2] is not None:
            for parameter in header.children[2].children:
                params.extend(self.parameter(parameter))
        if name in VALUE_TYPES or name in BUILTIN_FUNCTIONS:
            raise self.fail(item, f"function '{name}' redefines a builtin", "a new name")
        function = FunctionAst(name, return_type, params, body, self.location(item), emitted_name=name)
        overloads = self.functions.setdefault(name, [])
        if any(o.signature == function.signature for o in overloads):
            raise self.fail(item, f"function '{name}({', '.join(map(str, function.signature))})' is defined "
                            "twice", "one definition per signature (overloads differ in parameter types)")
        overloads.append(function)

    def parameter(self, node: Tree) -> list[tuple[str, str, TypeRef]]:
        words = [str(c) for c in node.children if isinstance(c, Token)]
        trees = [c for c in node.children if isinstance(c, Tree)]
        type_node = next(t for t in trees if t.data == "type_specifier")
        names = [c for c in node.children if isinstance(c, Token) and c.type == "NAME"]
        if str(type_node.children[0]) == "void" and not names:
            return []  # f(void)
        qualifier = "inout" if "inout" in words else "out" if "out" in words else "in"
        type_ref = self.type_of(type_node)
        sizes = [t for t in trees if t.data == "array_size"]
        if sizes:
            type_ref = self.with_array(type_ref, sizes[-1])
        if not names:
            raise self.fail(node, "a parameter without a name", "TYPE NAME")
        return [(qualifier, str(names[0]), type_ref)]

    def declarator(self, node: Tree) -> tuple[str, Tree | None, Tree | None]:
        """(name, array size, initial value) of an ``init_declarator``."""
        size = value = None
        for child in node.children[1:]:
            if isinstance(child, Token):
                if str(child) != "=":
                    raise self.fail(child, f"'{child}' in a declaration", "NAME = value")
            elif isinstance(child, Tree) and child.data == "array_size":
                size = child
            elif child is not None:
                value = child
        return str(node.children[0]), size, value

    @staticmethod
    def qualifiers(node: Tree) -> tuple[list[str], Tree]:
        words = [str(c) for c in node.children if isinstance(c, Token)]
        type_node = next(c for c in node.children if isinstance(c, Tree) and c.data == "type_specifier")
        return words, type_node

    def type_of(self, node: Tree, allow_void: bool = False) -> TypeRef:
        name = str(node.children[0])
        if name == "void":
            if not allow_void:
                raise self.fail(node, "void is not a value type", "a value type")
            return VOID
        shape = re.fullmatch(r"mat([234])x([234])", name)
        if shape and shape.group(1) != shape.group(2):  # non-square: its columns (matrices.py)
            type_ref = TypeRef("columns", value=float_vector(int(shape.group(2))), length=int(shape.group(1)))
        elif shape or name in VALUE_TYPES:
            type_ref = TypeRef("value", VALUE_TYPES[f"mat{shape.group(1)}" if shape else name])
        elif name in self.structs:
            type_ref = TypeRef("struct", struct=name)
        elif name in BVEC_TYPES:
            type_ref = TypeRef("bvec", length=BVEC_TYPES[name])
        elif name in SAMPLER_TYPES:
            type_ref = SAMPLER
        else:
            reason = f": {UNSUPPORTED_TYPES[name]}" if name in UNSUPPORTED_TYPES else ""
            raise self.fail(node, f"type '{name}' is not supported{reason}", ", ".join([*VALUE_TYPES, *BVEC_TYPES]) +
                            ", sampler2D, structs, arrays")
        size = node.children[1] if len(node.children) > 1 else None
        return self.with_array(type_ref, size)

    def with_array(self, type_ref: TypeRef, size: Tree | None) -> TypeRef:
        if size is None:
            return type_ref
        if not size.children or size.children[0] is None:
            raise self.fail(size, "an array needs a constant size", "[N] with N a constant int")
        from .lowering import Lowering

        length = Lowering(self, None).constant_int(size.children[0])
        if not 1 <= length <= 1024:
            raise self.fail(size, "array size out of range", "1..1024", str(length))
        return TypeRef("array", element=type_ref, length=length)

    def _name_overloads(self) -> None:
        for name, overloads in self.functions.items():
            if len(overloads) > 1:
                for function in overloads:
                    suffix = "_".join(t.suffix for t in function.signature) or "void"
                    function.emitted_name = f"{name}_{suffix}"

    def _mark_global_readers(self) -> None:
        """Functions that read uniforms, samplers or global variables (directly or through calls) are
        inlined; each also learns which global variables it may write (for loops around its calls)."""
        direct: dict[int, bool] = {}
        writes: dict[int, set[str]] = {}
        calls: dict[int, set[str]] = {}
        all_functions = [f for overloads in self.functions.values() for f in overloads]
        for function in all_functions:
            names = {str(n.children[0]) for n in function.body.find_data("variable")}
            locals_ = {p for _, p, _ in function.params} | {
                str(d.children[0]) for decl in function.body.find_data("declaration")
                for d in decl.children if isinstance(d, Tree) and d.data == "init_declarator"}
            direct[id(function)] = any((n in self.globals or n in self.mutables) and n not in locals_ for n in names)
            writes[id(function)] = {n for n in _assigned_bases(function.body) if n in self.mutables and
                                    n not in locals_}
            calls[id(function)] = {str(n.children[0]) for n in function.body.find_data("call")}
        changed = True
        while changed:
            changed = False
            for function in all_functions:
                callees = [o for name in calls[id(function)] for o in self.functions.get(name, [])]
                reached = set().union(writes[id(function)], *(writes[id(o)] for o in callees))
                if reached != writes[id(function)]:
                    writes[id(function)] = reached
                    changed = True
                if not direct[id(function)] and any(direct[id(o)] for o in callees):
                    direct[id(function)] = changed = True
        for function in all_functions:
            function.reads_globals = direct[id(function)]
            function.writes_globals = frozenset(writes[id(function)])

    def loop_limit(self, line: int) -> int | None:
        """The iteration cap for a loop at this line of the main file: the last
        ``#pragma watergraph loop_limit`` before it, else the ``loop_limit`` option."""
        pragmas = [n for file, at, n in self.preprocessed.loop_limits if file == self.filename and at <= line]
        return pragmas[-1] if pragmas else self.default_loop_limit

    # -- globals -------------------------------------------------------------------------------------

    def constant(self, name: str) -> Variable | None:
        """A global const, evaluated on first use, outside any function's scope (it is shared by
        every function that reads it); a uniform, sampler or input, made in the graph being traced."""
        if name in self.constants:
            return self.constants[name]
        if name in self.globals:
            return self.global_input(name)
        if name not in self._pending_constants:
            return None
        from .lowering import Lowering

        with wg.global_values():
            declarator, type_ref, item = self._pending_constants.pop(name)
            _, _, value_node = self.declarator(declarator)
            if value_node is None:
                raise self.fail(item, f"const '{name}' has no value", "const TYPE NAME = value;")
            lowering = Lowering(self, None)
            value = lowering.keep_literal(lowering.expression(value_node), type_ref, declarator)
            self.constants[name] = Variable(type_ref, value, const=True)
            return self.constants[name]

    def initial_value(self, name: str) -> tuple[TypeRef, Any]:
        """A global variable's type and initial value (its initializer, else zero), made outside any
        loop: each call from Python starts from it, as each shader invocation does."""
        from .lowering import Lowering

        declarator, type_ref = self.mutables[name]
        _, _, value_node = self.declarator(declarator)
        with wg.global_values():
            lowering = Lowering(self, None)
            if value_node is None:
                return type_ref, lowering.zero(type_ref)
            with lowering.at(declarator):
                return type_ref, lowering.convert(lowering.expression(value_node), type_ref, declarator)

    def global_input(self, name: str) -> Variable:
        storage, type_ref, declarator = self.globals[name]
        if name in self.input_values:  # the caller says what this global is in the graph
            value = self.input_values[name]()
            return Variable(type_ref, value if isinstance(value, wg.Value) else wg.constant(value), const=True)
        if storage in INPUT_QUALIFIERS:
            if name not in self.input_values:
                raise self.fail(declarator, f"'{storage}' global '{name}' has no value in an imported function",
                                f"map it to a graph value: wg.glsl(..., inputs={{'{name}': wg.screen_uv}}), or "
                                "pass it as a parameter", repr(name))
            return Variable(type_ref, self.input_values[name](), const=True)
        return Variable(type_ref, self.uniform_value(name, type_ref, self.uniform_defaults.get(name), declarator),
                        const=True)

    def uniform_value(self, name: str, type_ref: TypeRef, default: Any, node: Tree) -> Any:
        """A graph uniform (a texture for a sampler); structs and arrays become one uniform per
        member / element, named ``name_member`` / ``name_0``."""
        try:
            if type_ref.kind == "sampler":
                return wg.texture(name, "color", wrap=default if default in ("clamp", "repeat") else "clamp")
            if type_ref.kind == "value" and type_ref.value is not None and type_ref.value.scalar != "bool":
                return wg.uniform(name, wg.TypeConstructor(type_ref.value), 0.0 if default is None else default,
                                  doc="GLSL uniform")
            if type_ref.kind == "columns" and type_ref.value is not None:  # a non-square matrix: one per column
                defaults = list(default) if isinstance(default, list | tuple) else []
                column = wg.TypeConstructor(type_ref.value)
                return MatrixColumns([wg.uniform(f"{name}_{k}", column, defaults[k] if k < len(defaults) else 0.0,
                                                 doc=f"GLSL uniform: column {k} of {name}")
                                      for k in range(type_ref.length)])
            if type_ref.kind == "struct":
                members = default if isinstance(default, Mapping) else {}
                return StructValue(str(type_ref.struct), {
                    member: self.uniform_value(f"{name}_{member}", member_type, members.get(member), node)
                    for member, member_type in self.structs[str(type_ref.struct)]})
            if type_ref.kind == "array" and type_ref.element is not None:
                defaults = list(default) if isinstance(default, list | tuple) else []
                return ArrayValue(type_ref.element, [
                    self.uniform_value(f"{name}_{k}", type_ref.element, defaults[k] if k < len(defaults) else None,
                                       node) for k in range(type_ref.length)])
        except GlslImportError:
            raise
        except WatergraphError as error:
            raise self.fail(node, f"uniform '{name}': {error.summary}", error.expected, error.found) from None
        raise self.fail(node, f"uniform '{name}' of type {type_ref} is not supported",
                        "int, uint, float, vecN, ivecN, uvecN, matN, structs and arrays of them, sampler2D")

    # -- overloads -----------------------------------------------------------------------------------

    def resolve(self, name: str, arguments: list[Any], node: Tree | Token | None) -> FunctionAst:
        """The overload of ``name`` whose parameter types the arguments have (an int literal also
        matches a float parameter, as GLSL converts it)."""
        from .lowering import type_of_value

        overloads = self.functions[name]
        found = [type_of_value(a) for a in arguments]
        candidates = [f for f in overloads if len(f.params) == len(arguments)]
        exact = [f for f in candidates if list(f.signature) == found]
        if len(exact) == 1:
            return exact[0]

        def converts(arg: Any, wanted: TypeRef) -> bool:
            if type_of_value(arg) == wanted:
                return True
            return isinstance(arg, Lit) and arg.kind == "int" and wanted.kind == "value" and wanted.value == FLOAT

        loose = [f for f in candidates if all(converts(a, t) for a, t in zip(arguments, f.signature, strict=True))]
        if len(loose) == 1:
            return loose[0]
        shown = " | ".join(f"{name}({', '.join(map(str, f.signature))})" for f in overloads)
        if len(overloads) == 1 and not candidates:
            raise self.fail(node, f"function '{name}' takes {len(overloads[0].params)} arguments",
                            str(len(overloads[0].params)), str(len(arguments)))
        raise self.fail(node, f"no overload of '{name}' takes ({', '.join(map(str, found))})", shown,
                        f"{name}({', '.join(map(str, found))})")

    # -- functions as graph functions --------------------------------------------------------------

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        return self[name]

    def __getitem__(self, name: str) -> Any:
        if name in self.broken and name not in self.functions:
            raise self.broken[name]
        if name not in self.functions:
            raise GlslImportError(f"no function '{name}' in {self.filename}", expected=", ".join(self.functions)
                                  or "a function", found=repr(name))
        overloads = self.functions[name]
        for function in overloads:
            if not function.simple and not function.reads_globals:
                raise GlslImportError(f"function '{name}' cannot be called from Python", location=function.location,
                                      expected="only 'in' parameters and value types, returning a value",
                                      found="out/inout parameters, a struct or array, or void")
        if len(overloads) == 1 and overloads[0].simple:
            return self.shader_function(overloads[0])
        return Overloads(self, name)

    def names(self) -> list[str]:
        """The functions callable from Python, in source order."""
        return [name for name, overloads in self.functions.items()
                if all(f.simple or (f.reads_globals and f.return_type.kind == "value") for f in overloads)]

    def shader_function(self, function: FunctionAst) -> wg.ShaderFunction:
        key = function.emitted_name
        if key in self._lowered:
            return self._lowered[key]
        module = self
        from .lowering import Lowering

        def body(*args: Any) -> Any:
            return Lowering(module, function).run(list(args))

        parameters = [inspect.Parameter(name, inspect.Parameter.POSITIONAL_OR_KEYWORD) for _, name, _ in
                      function.params]
        body.__signature__ = inspect.Signature(parameters)  # type: ignore[attr-defined]  # inspect reads it; typeshed lacks it
        body.__annotations__ = {name: wg.TypeConstructor(_value_type(t)) for _, name, t in function.params}
        body.__annotations__["return"] = wg.TypeConstructor(_value_type(function.return_type))
        body.__name__ = key
        shader_function = wg.ShaderFunction(body, key)
        shader_function.loc = function.location
        shader_function.doc = "imported from GLSL"
        self._lowered[key] = shader_function
        return shader_function


def _assigned_bases(body: Tree) -> set[str]:
    """The variables a body assigns (the base name of each lvalue: ``v`` of ``v.x += 1``)."""
    names = set()
    for node in body.iter_subtrees():
        target = node.children[1] if node.data == "pre_increment" else node.children[0] if node.data in (
            "assign", "post_increment") else None
        while isinstance(target, Tree) and target.data in ("field", "index"):
            target = target.children[0]
        if isinstance(target, Tree) and target.data == "variable":
            names.add(str(target.children[0]))
    return names


class Overloads:
    """An overloaded GLSL function called from Python: the overload is chosen by argument types."""

    def __init__(self, module: GlslModule, name: str) -> None:
        self.module = module
        self.name = name

    def __call__(self, *args: Any) -> Any:
        from .lowering import Lowering

        values = [Lit(a, "int") if isinstance(a, int) and not isinstance(a, bool) else
                  Lit(float(a), "float") if isinstance(a, float) else a for a in args]
        function = self.module.resolve(self.name, values, None)
        if function.simple:
            lowering = Lowering(self.module, None)
            return self.module.shader_function(function)(*[lowering.convert(v, t, None) for v, (_, _, t) in
                                                           zip(values, function.params, strict=True)])
        return Lowering(self.module, function).run([Lowering(self.module, None).convert(v, t, None) for v, (_, _, t)
                                                    in zip(values, function.params, strict=True)])


def _value_type(type_ref: TypeRef) -> Type:
    """The Type of a parameter or result of a simple function (callers check ``simple``: all are values)."""
    assert type_ref.value is not None, type_ref
    return type_ref.value


def import_glsl(source: str, filename: str = "<glsl>", **options: Any) -> GlslModule:
    """Parse GLSL source and return its functions as graph functions (see the package docs)."""
    return GlslModule(source, filename, **options)


__all__ = ["BoolVector", "GlslModule", "Overloads", "import_glsl"]
