"""Calls: user functions (overloads resolved by argument types; simple ones emitted once, the
rest inlined), constructors (vectors, matrices, structs, arrays, bvecs), and the builtins that are
more than one DSL call: integer ``min`` / ``max`` / ``clamp``, the bool-vector family, ``modf``
and the sampler functions."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from lark import Token, Tree

from .. import dsl as wg
from ..dsl import bits
from ..types import BOOL, FLOAT, INT, MAT2, MAT3, MAT4, UINT, vector_of
from .builtins import (
    BUILTIN_ARITY,
    BUILTIN_FUNCTIONS,
    COMPARISONS,
    FOLDABLE_BUILTINS,
    SPECIAL_BUILTINS,
    UNSUPPORTED_BUILTINS,
)
from .values import VALUE_TYPES, ArrayValue, BoolVector, FunctionAst, Lit, MatrixColumns, StructValue

if TYPE_CHECKING:
    from .host import LoweringHost as _Base
else:
    _Base = object

INTEGER_FORMS = {"min", "max", "clamp"}
MATRIX_BUILTINS = {"outerProduct", "matrixCompMult", "determinant"}
VALUE_MATRICES = {2: MAT2, 3: MAT3, 4: MAT4}


class CallLowering(_Base):
    def arguments(self, node: Tree, position: int) -> list[Tree]:
        if len(node.children) > position and node.children[position] is not None:
            return list(node.children[position].children)
        return []

    def x_constructor(self, node: Tree) -> Any:
        type_node = node.children[0]
        arg_nodes = self.arguments(node, 1)
        name = str(type_node.children[0])
        if len(type_node.children) > 1:  # float[3](...), Wave[2](...)
            element = self.module.type_of(Tree("type_specifier", [type_node.children[0]], meta=type_node.meta))
            args = [self.expression(a) for a in arg_nodes]
            return ArrayValue(element, [self.convert(a, element, node) for a in args])
        if name in self.module.structs:
            args = [self.expression(a) for a in arg_nodes]
            members = self.module.structs[name]
            if len(args) != len(members):
                raise self.module.fail(node, f"struct {name} takes {len(members)} values", str(len(members)),
                                       str(len(args)))
            return StructValue(name, {m: self.convert(a, t, node) for (m, t), a in zip(members, args, strict=True)})
        type_ref = self.module.type_of(type_node)
        args = [self.expression(a) for a in arg_nodes]
        if type_ref.kind == "bvec":
            return self.bool_vector(type_ref.length, args, node)
        assert type_ref.value is not None
        if type_ref.kind == "columns" or (type_ref.value.kind == "matrix" and any(
                isinstance(a, MatrixColumns) for a in args)):
            rows = type_ref.value.size
            return self.construct_matrix(type_ref.length if type_ref.kind == "columns" else rows, rows, args, node)
        return self.construct(type_ref.value.name, args, node)

    def bool_vector(self, size: int, args: list[Any], node: Tree) -> BoolVector:
        parts: list[Any] = []
        for arg in args:
            if isinstance(arg, BoolVector):
                parts.extend(arg.items)
            elif isinstance(arg, Lit):
                parts.append(wg.constant(bool(arg.value)))
            elif isinstance(arg, wg.Value) and arg.type.kind == "vector":
                parts.extend(getattr(arg, "xyzw"[k]) != 0 for k in range(arg.type.size))
            else:
                parts.append(arg if arg.type == BOOL else arg != 0)
        if len(parts) == 1:
            parts = parts * size
        if len(parts) < size:
            raise self.module.fail(node, f"bvec{size}() needs {size} components", str(size), str(len(parts)))
        return BoolVector(parts[:size])

    def construct(self, name: str, args: list[Any], node: Tree | Token | None) -> Any:
        target = VALUE_TYPES[name]
        if len(args) == 1 and isinstance(args[0], BoolVector) and target.kind == "vector":
            scalar = wg.TypeConstructor(vector_of(target.scalar, 1))
            return wg.TypeConstructor(target)(*[scalar(b) for b in args[0].items[: target.size]])
        values = [self.plain(a) for a in args]
        if target.kind == "matrix":
            n = target.size
            column = wg.TypeConstructor(wg.t.float_vector(n))
            if len(values) == 1 and not isinstance(values[0], wg.Value):
                s = float(values[0])
                return wg.TypeConstructor(target)(*[column(*[s if r == c else 0.0 for r in range(n)])
                                                    for c in range(n)])
            if len(values) == 1 and values[0].type == FLOAT:  # mat3(s): s on the diagonal
                return wg.TypeConstructor(target)(*[column(*[values[0] if r == c else 0.0 for r in range(n)])
                                                    for c in range(n)])
            if len(values) == 1 and values[0].type.kind == "matrix":  # mat3(mat4): the upper-left block
                source = values[0]
                size = source.type.size
                columns = []
                for c in range(n):
                    if c < size:
                        picked = getattr(self.column(source, c), "xyzw"[:n]) if size > n else self.column(source, c)
                        columns.append(picked if size >= n else wg.TypeConstructor(wg.t.float_vector(n))(
                            picked, *[1.0 if r == c else 0.0 for r in range(size, n)]))
                    else:
                        columns.append(column(*[1.0 if r == c else 0.0 for r in range(n)]))
                return wg.TypeConstructor(target)(*columns)
            if len(values) == n * n:
                return wg.TypeConstructor(target)(*[column(*values[c * n:(c + 1) * n]) for c in range(n)])
            return wg.TypeConstructor(target)(*values)
        if target == UINT:
            if len(values) != 1:
                raise self.module.fail(node, "uint() takes one value", "1", str(len(values)))
            value = values[0]
            if not isinstance(value, wg.Value):
                return Lit(int(value) % 2**32 if not isinstance(value, float) else int(max(value, 0.0)), "uint")
            if value.type.kind == "vector":
                value = value.x
            return bits.uint(value)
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
                if target == INT:  # int(4294967295u) is -1: the bits are kept
                    whole = int(value) % 2**32
                    return Lit(whole - 2**32 if whole >= 2**31 else whole, "int")
                return Lit(float(np.float32(value)), "float")
            if value.type == BOOL:
                return wg.to_float(value) if target == FLOAT else wg.to_int(wg.to_float(value))
            return wg.TypeConstructor(target)(value)
        if len(values) == 1 and isinstance(values[0], wg.Value) and values[0].type.kind == "vector" and \
                values[0].type.size > target.size:
            values = [getattr(values[0], "xyzw"[: target.size])]
        return wg.TypeConstructor(target)(*[self.vector_part(v, target.scalar) for v in values])

    def vector_part(self, value: Any, scalar: str) -> Any:
        """One argument of a vector constructor in the vector's scalar kind: GLSL converts each
        (``uvec3(ivec2, 1)``, ``vec3(u)``); a literal converts as GLSL does (``uvec3(-1)`` is all ones,
        ``ivec2(1.5)`` truncates)."""
        if isinstance(value, wg.Value):
            if value.type.scalar == scalar:
                return value
            return wg.TypeConstructor(vector_of(scalar, value.type.size))(value)
        if scalar == "float":
            return float(value)
        whole = int(value)  # bools and floats truncate toward 0
        return whole % 2**32 if scalar == "uint" else whole

    def x_call(self, node: Tree) -> Any:
        name = str(node.children[0])
        arg_nodes = self.arguments(node, 1)
        if name in self.module.functions:
            return self.call_function(name, arg_nodes, node)
        if name in self.module.broken:
            raise self.module.broken[name]
        if name in SPECIAL_BUILTINS:
            return self.special_builtin(name, arg_nodes, node)
        if name in BUILTIN_FUNCTIONS:
            args = [self.expression(a) for a in arg_nodes]
            if any(isinstance(a, BoolVector) for a in args):
                return self.bool_vector_builtin(name, args, node)
            if any(isinstance(a, MatrixColumns) for a in args):
                return self.matrix_builtin_columns(name, args, node)
            args = [self.plain(a) for a in args]
            if name in INTEGER_FORMS and any(isinstance(a, wg.Value) and a.type.scalar in ("int", "uint")
                                             for a in args):
                return self.integer_builtin(name, args, node)
            if all(not isinstance(a, wg.Value) for a in args) and name in FOLDABLE_BUILTINS:
                if name in ("abs", "sign", *INTEGER_FORMS) and all(isinstance(a, int) for a in args):
                    return Lit(self.integer_builtin(name, args, node), "int")
                return BUILTIN_FUNCTIONS[name](*[wg.constant(float(a)) for a in args])
            try:
                result = BUILTIN_FUNCTIONS[name](*args)
                return Lit(float(np.float32(result)), "float") if isinstance(result, float | int) else result
            except TypeError:
                raise self.module.fail(node, f"wrong number of arguments for {name}", BUILTIN_ARITY.get(name, "?"),
                                       str(len(args))) from None
        if name in UNSUPPORTED_BUILTINS:
            raise self.module.fail(node, f"builtin '{name}' is not supported", UNSUPPORTED_BUILTINS[name])
        raise self.module.fail(node, f"unknown function '{name}'", "a function defined in this source or a builtin")

    def integer_builtin(self, name: str, args: list[Any], node: Tree) -> Any:
        """abs / sign / min / max / clamp on ints: folded on constants, else comparisons and
        selects (the op table's min, max and clamp are float-only)."""
        if all(isinstance(a, int) for a in args):
            folds: dict[str, Callable[..., int]] = {
                "abs": lambda x: abs(x), "sign": lambda x: int(np.sign(x)), "min": min, "max": max,
                "clamp": lambda x, lo, hi: min(max(x, lo), hi)}
            return folds[name](*args)
        kinds = {a.type.scalar for a in args if isinstance(a, wg.Value)}
        widths = {a.type.size for a in args if isinstance(a, wg.Value)}
        if len(kinds) != 1 or any(isinstance(a, float) for a in args) or not widths <= {1, max(widths)}:
            raise self.module.fail(node, f"{name}() mixes ints with other types", "operands of one integer kind "
                                   "(scalars beside a vector are splatted)", ", ".join(
                                       str(self.type_of_value(a)) if isinstance(a, wg.Value) else type(a).__name__
                                       for a in args))
        like = vector_of(kinds.pop(), max(widths))
        if like.kind == "vector":  # componentwise, each a scalar select
            parts = [self.integer_builtin(name, [getattr(a, "xyzw"[k]) if isinstance(a, wg.Value) and
                                                 a.type.kind == "vector" else a for a in args], node)
                     for k in range(like.size)]
            return wg.TypeConstructor(like)(*parts)
        values = [a if isinstance(a, wg.Value) else wg.constant(int(a) % 2**32 if like == UINT else int(a), like)
                  for a in args]
        if name == "min":
            return wg.select(values[0] < values[1], values[0], values[1])
        if name == "max":
            return wg.select(values[0] > values[1], values[0], values[1])
        raised = wg.select(values[0] > values[1], values[0], values[1])
        return wg.select(raised < values[2], raised, values[2])

    def bool_vector_builtin(self, name: str, args: list[Any], node: Tree) -> Any:
        if name == "mix" and len(args) == 3 and isinstance(args[2], BoolVector):  # mix(a, b, bvec): a select
            a, b = self.plain(args[0]), self.plain(args[1])
            size = len(args[2].items)
            parts = [wg.select(args[2].items[k], getattr(b, "xyzw"[k]) if isinstance(b, wg.Value) else b,
                               getattr(a, "xyzw"[k]) if isinstance(a, wg.Value) else a) for k in range(size)]
            return wg.TypeConstructor(wg.t.float_vector(size))(*parts)
        raise self.module.fail(node, f"{name}() of a bvec is not supported", "mix(a, b, bvec), any, all, not")

    def special_builtin(self, name: str, arg_nodes: list[Tree], node: Tree) -> Any:
        if name == "modf":
            return self.modf(arg_nodes, node)
        if name in MATRIX_BUILTINS:
            args = [self.expression(a) for a in arg_nodes]
            if any(isinstance(a, MatrixColumns) for a in args) or (name == "outerProduct" and len(args) == 2 and all(
                    isinstance(a, wg.Value) for a in args) and args[0].type != args[1].type):
                return self.matrix_builtin_columns(name, args, node)
            return self.matrix_builtin(name, [self.plain(a) for a in args], node)
        if name in ("floatBitsToInt", "intBitsToFloat"):
            if len(arg_nodes) != 1:
                raise self.module.fail(node, f"{name} takes one value", "1", str(len(arg_nodes)))
            value = self.plain(self.expression(arg_nodes[0]))
            if name == "floatBitsToInt":
                return wg.to_int(bits.float_bits_to_uint(value if isinstance(value, wg.Value) else
                                                         wg.constant(float(value))))
            return bits.uint_bits_to_float(bits.uint(value if isinstance(value, wg.Value) else
                                                     wg.constant(int(value), INT)))
        if name in ("isnan", "isinf"):  # on the float's bits (bits.is_nan says why); a vector componentwise
            if len(arg_nodes) != 1:
                raise self.module.fail(node, f"{name} takes one value", "1", str(len(arg_nodes)))
            value = self.plain(self.expression(arg_nodes[0]))
            test = bits.is_nan if name == "isnan" else bits.is_inf
            if not isinstance(value, wg.Value):
                return Lit(False, "bool")  # a literal is always finite
            if value.type.kind == "vector":
                return BoolVector([test(getattr(value, "xyzw"[k])) for k in range(value.type.size)])
            return test(value)
        if name in ("floatBitsToUint", "uintBitsToFloat"):
            if len(arg_nodes) != 1:
                raise self.module.fail(node, f"{name} takes one value", "1", str(len(arg_nodes)))
            value = self.plain(self.expression(arg_nodes[0]))
            if name == "floatBitsToUint":
                return bits.float_bits_to_uint(value if isinstance(value, wg.Value) else wg.constant(float(value)))
            return bits.uint_bits_to_float(value)
        args = [self.expression(a) for a in arg_nodes]
        if name in COMPARISONS:
            if len(args) != 2:
                raise self.module.fail(node, f"{name} takes 2 vectors", "2", str(len(args)))
            a, b = self.plain(args[0]), self.plain(args[1])
            if not (isinstance(a, wg.Value) and isinstance(b, wg.Value) and a.type == b.type and a.type.kind ==
                    "vector"):
                raise self.module.fail(node, f"{name} compares two vectors of one type", "vecN, vecN",
                                       f"{self.type_of_value(args[0])}, {self.type_of_value(args[1])}")
            op = COMPARISONS[name]
            return BoolVector([self.operate(getattr(a, "xyzw"[k]), op, getattr(b, "xyzw"[k]), node)
                               for k in range(a.type.size)])
        if name in ("any", "all", "not"):
            if len(args) != 1 or not isinstance(args[0], BoolVector):
                raise self.module.fail(node, f"{name}() takes a bvec", "bvec2, bvec3 or bvec4",
                                       str(self.type_of_value(args[0])) if args else "nothing")
            items = args[0].items
            if name == "not":
                return BoolVector([~b for b in items])
            result = items[0]
            for item in items[1:]:
                result = result | item if name == "any" else result & item
            return result
        return self.sampler_builtin(name, args, node)

    def matrix_builtin(self, name: str, args: list[Any], node: Tree) -> Any:
        """outerProduct, matrixCompMult and determinant, written out column by column."""
        if name == "outerProduct":
            column, row = args
            if not (isinstance(column, wg.Value) and isinstance(row, wg.Value) and column.type == row.type and
                    column.type.kind == "vector"):
                raise self.module.fail(node, "outerProduct of two vectors of one size", "vecN, vecN (square)",
                                       f"{self.type_of_value(column)}, {self.type_of_value(row)}")
            size = column.type.size
            return wg.TypeConstructor(VALUE_MATRICES[size])(*[column * getattr(row, "xyzw"[k]) for k in range(size)])
        matrices = [a for a in args if isinstance(a, wg.Value) and a.type.kind == "matrix"]
        if len(matrices) != len(args):
            raise self.module.fail(node, f"{name} takes matrices", "matN", ", ".join(
                str(self.type_of_value(a)) for a in args))
        if name == "matrixCompMult":
            a, b = args
            if a.type != b.type:
                raise self.module.fail(node, "matrixCompMult of two matrices of one size", str(a.type), str(b.type))
            return wg.TypeConstructor(a.type)(*[self.column(a, k) * self.column(b, k) for k in range(a.type.size)])
        (m,) = args
        c = [self.column(m, k) for k in range(m.type.size)]
        if m.type.size == 2:
            return c[0].x * c[1].y - c[1].x * c[0].y
        if m.type.size == 3:
            return wg.dot(c[0], wg.cross(c[1], c[2]))
        a, b, e, f = c  # mat4: Laplace expansion over the 2x2 minors of the first two columns
        minor = [x * y - z * w for x, y, z, w in (
            (a.x, b.y, b.x, a.y), (a.x, b.z, b.x, a.z), (a.x, b.w, b.x, a.w),
            (a.y, b.z, b.y, a.z), (a.y, b.w, b.y, a.w), (a.z, b.w, b.z, a.w))]
        cofactor = [x * y - z * w for x, y, z, w in (
            (e.z, f.w, f.z, e.w), (e.y, f.w, f.y, e.w), (e.y, f.z, f.y, e.z),
            (e.x, f.w, f.x, e.w), (e.x, f.z, f.x, e.z), (e.x, f.y, f.x, e.y))]
        return (minor[0] * cofactor[0] - minor[1] * cofactor[1] + minor[2] * cofactor[2] + minor[3] * cofactor[3]
                - minor[4] * cofactor[4] + minor[5] * cofactor[5])

    def modf(self, arg_nodes: list[Tree], node: Tree) -> Any:
        """``modf(x, out i)``: i = trunc(x), returns x - trunc(x) (both with x's sign)."""
        if len(arg_nodes) != 2:
            raise self.module.fail(node, "modf takes 2 arguments", "modf(x, out whole)", str(len(arg_nodes)))
        x = self.plain(self.expression(arg_nodes[0]))
        if not isinstance(x, wg.Value):
            x = wg.constant(float(x))
        whole = BUILTIN_FUNCTIONS["trunc"](x)
        self.store(arg_nodes[1], whole, node)
        return x - whole

    def sampler_builtin(self, name: str, args: list[Any], node: Tree) -> Any:
        if not args or not isinstance(args[0], wg.TextureValue):
            raise self.module.fail(node, f"{name}() needs a sampler2D uniform first", f"{name}(sampler, ...)")
        sampler, rest = args[0], [self.plain(a) for a in args[1:]]
        if name in ("texture", "texture2D") and len(rest) == 1:
            return sampler.sample(rest[0])
        if name in ("textureLod", "texture2DLodEXT") and len(rest) == 2:
            return sampler.sample_level(rest[0], float(rest[1]) if not isinstance(rest[1], wg.Value) else rest[1])
        if name == "texelFetch" and len(rest) == 2:
            if rest[1] not in (0,):
                raise self.module.fail(node, "texelFetch from a mip level other than 0 is not supported", "lod 0",
                                       str(rest[1]))
            return sampler.load(rest[0])
        if name == "textureSize" and len(rest) == 1:
            if rest[0] not in (0,):
                raise self.module.fail(node, "textureSize of a mip level other than 0 is not supported", "lod 0",
                                       str(rest[0]))
            return wg.to_int(sampler.size())
        expected = {"texture": "texture(s, uv) (no bias)", "texture2D": "texture2D(s, uv)",
                    "textureLod": "textureLod(s, uv, lod)", "texelFetch": "texelFetch(s, ivec2, 0)",
                    "textureSize": "textureSize(s, 0)"}.get(name, name)
        raise self.module.fail(node, f"unsupported form of {name}()", expected, f"{len(args)} arguments")

    def call_function(self, name: str, arg_nodes: list[Tree], node: Tree) -> Any:
        args = [self.expression(a) for a in arg_nodes]  # out arguments too: reading a variable is harmless
        function = self.module.resolve(name, args, node)
        if function.simple:
            converted = [self.convert(a, t, n) for a, (_, _, t), n in zip(args, function.params, arg_nodes,
                                                                            strict=True)]
            return self.module.shader_function(function)(*converted)
        return self.inline(function, args, arg_nodes, node)

    def inline(self, function: FunctionAst, args: list[Any], arg_nodes: list[Tree], node: Tree) -> Any:
        """out/inout parameters, structs, arrays and uniform readers: run the body in place (with a
        lowering of the same class as this one, which composes this mixin: no import of it needed)."""
        callee = type(self)(self.module, function)
        callee.global_state = self.global_state  # global variables: one state through every inlined call
        for name in function.writes_globals:
            self.lookup(name, node)  # made now, so that a write in the callee merges with the value before it
        before = {name: variable.value for name, variable in self.global_state.items()}
        values = []
        for (qualifier, pname, ptype), arg, arg_node in zip(function.params, args, arg_nodes, strict=True):
            if qualifier == "out":
                if not self.base_name(arg_node):
                    raise self.module.fail(arg_node, f"out argument '{pname}' is not assignable", "a variable")
                values.append(self.zero(ptype))
            else:
                values.append(self.convert(arg, ptype, arg_node))
        result = callee.run(values)
        condition = self.condition()
        for name, variable in self.global_state.items():  # the callee's writes hold where this call runs
            if name in before and variable.value is not before[name]:
                variable.value = self.merge(before[name], variable.value, condition)
        for (qualifier, pname, _), arg_node in zip(function.params, arg_nodes, strict=True):
            if qualifier in ("out", "inout"):  # copied back to the caller's lvalue, under its condition
                self.store(arg_node, callee.scopes[0][pname].value, node)
        return result
