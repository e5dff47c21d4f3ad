"""Expressions: literals, names, operators with GLSL's rules (constant folding in float32, int
``/`` and ``%`` truncating, matrix products), swizzles and indexing, and assignment to every kind
of lvalue (variables, fields, swizzles, array elements, matrix columns and elements)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from lark import Token, Tree

from .. import dsl as wg
from ..dsl import bits
from ..errors import GlslImportError
from ..types import BOOL, INT, INTEGER_TYPES
from .calls import CallLowering
from .values import ArrayValue, BoolVector, Lit, MatrixColumns, StructValue, TypeRef

if TYPE_CHECKING:
    from .host import LoweringHost as _Base
else:
    _Base = object

BIT_OPERATORS = {"&", "|", "^", "<<", ">>"}
ARITHMETIC = {"+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b, "/": lambda a, b: a / b}
COMPARE = {"<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b,
           "==": lambda a, b: a == b, "!=": lambda a, b: a != b}


class ExpressionLowering(CallLowering, _Base):
    def expression(self, node: Any) -> Any:
        if isinstance(node, Token) or node is None:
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
        unsigned = text[-1] in "uU"
        digits = text.rstrip("uU")
        value = int(digits, 16) if digits.lower().startswith("0x") else int(digits, 8) if len(digits) > 1 and \
            digits.startswith("0") else int(digits)
        if value >= 2**32 or (not unsigned and value >= 2**31 and not digits.lower().startswith("0x")):
            raise self.module.fail(node, "integer literal out of range", "a 32-bit int or uint", text)
        if not unsigned and value >= 2**31:  # 0xFFFFFFFF: the bits of a negative int, as GLSL reads it
            value -= 2**32
        return Lit(value, "uint" if unsigned else "int")

    def x_bool_literal(self, node: Tree) -> Lit:
        return Lit(str(node.children[0]) == "true", "bool")

    def x_variable(self, node: Tree) -> Any:
        return self.lookup(str(node.children[0]), node).value

    def x_comma(self, node: Tree) -> Any:
        self.expression(node.children[0])  # evaluated for its assignments, as GLSL does
        return self.expression(node.children[1])

    def x_bitwise(self, node: Tree) -> Any:
        left, op, right = node.children
        return self.operate(self.expression(left), str(op), self.expression(right), node)

    def bitwise(self, a: Any, op: str, b: Any, node: Tree) -> Any:
        """& | ^ << >> on int or uint (a literal takes the other side's type)."""
        if isinstance(a, Lit) and isinstance(b, Lit):
            return self.fold(a, op, b, node)
        for side in (a, b):
            if (isinstance(side, Lit) and side.kind not in ("int", "uint")) or (isinstance(side, wg.Value) and \
                    side.type not in INTEGER_TYPES):
                raise self.module.fail(node, f"'{op}' needs ints or uints", "int, uint, ivecN or uvecN operands",
                                       str(self.type_of_value(side)))
        shift = op in ("<<", ">>")
        a = self.as_integer(a, None if shift else b)  # a shifted literal keeps its own kind, as in GLSL
        b = self.as_integer(b, a)
        if shift:  # any integer amount: a scalar one shifts every component
            same_kind = b.type.kind == "scalar" or a.type.size == b.type.size
        else:
            same_kind = a.type.scalar == b.type.scalar and (a.type.kind == "scalar" or b.type.kind == "scalar" or
                                                            a.type == b.type)
        if not same_kind:
            raise self.module.fail(node, f"'{op}' between an {a.type} and a {b.type}", "two operands of one "
                                   "integer kind (a scalar beside a vector is splatted)", f"{a.type}, {b.type}")
        return {"&": bits.bit_and, "|": bits.bit_or, "^": bits.bit_xor, "<<": bits.shift_left,
                ">>": bits.shift_right}[op](a, b)

    def as_integer(self, value: Any, other: Any) -> Any:
        if not isinstance(value, Lit):
            return value
        if value.kind == "uint" or (isinstance(other, wg.Value) and other.type.scalar == "uint" and value.value >= 0):
            return bits.uint(int(value.value) % 2**32)
        return wg.constant(int(value.value), INT)

    def x_ternary(self, node: Tree) -> Any:
        condition = self.expression(node.children[0])
        a = self.expression(node.children[1])
        b = self.expression(node.children[2])
        if isinstance(condition, Lit):
            return a if condition.value else b
        if isinstance(a, StructValue | ArrayValue | BoolVector | MatrixColumns):
            return self.merge(b, a, condition)
        if isinstance(a, Lit) and isinstance(b, Lit) and a.kind != b.kind:
            raise self.module.fail(node, "the two sides of '?:' have different types", a.kind, b.kind)
        return wg.select(condition, self.plain(a), self.plain(b))

    def plain(self, value: Any) -> Any:
        """A value the DSL accepts as an operand: literals become Python numbers."""
        if isinstance(value, Lit):
            return value.value
        if isinstance(value, StructValue | ArrayValue | BoolVector):
            kind = value.type_name if isinstance(value, StructValue) else "an array" if isinstance(
                value, ArrayValue) else "a bvec"
            raise GlslImportError("a struct, array or bvec cannot be used in arithmetic", expected="a scalar, vector "
                                  "or matrix", found=kind)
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
        return self.operate(self.expression(left), str(op), self.expression(right), node)

    def operate(self, a: Any, op: str, b: Any, node: Tree) -> Any:
        if op in BIT_OPERATORS:
            return self.bitwise(a, op, b, node)
        if isinstance(a, Lit) and isinstance(b, Lit):
            return self.fold(a, op, b, node)
        if isinstance(a, MatrixColumns) or isinstance(b, MatrixColumns) or (op in ("+", "-", "/") and all(
                isinstance(v, wg.Value) and v.type.kind == "matrix" for v in (a, b))):  # columnwise
            return self.matrix_operate(a, op, b, node)
        if op == "%":
            return self.integer_remainder(a, b, node)
        a, b = self.plain(a), self.plain(b)
        if op in ("==", "!=") and any(isinstance(v, wg.Value) and v.type.kind != "scalar" for v in (a, b)):
            return self.aggregate_equality(a, op, b, node)
        if op == "*" and isinstance(a, wg.Value) and isinstance(b, wg.Value) and "matrix" in (
                a.type.kind, b.type.kind) and "scalar" not in (a.type.kind, b.type.kind):
            return wg.matmul(a, b)  # mat * mat, mat * vec, vec * mat
        if op == "/" and isinstance(a, wg.Value) and a.type.kind == "matrix":
            return self.matrix_columns(a, lambda column: column / b)
        if op in ("*", "+", "-") and any(isinstance(v, wg.Value) and v.type.kind == "matrix" for v in (a, b)) \
                and not all(isinstance(v, wg.Value) and v.type.kind == "matrix" for v in (a, b)):
            matrix, other = (a, b) if isinstance(a, wg.Value) and a.type.kind == "matrix" else (b, a)
            return self.matrix_columns(matrix, lambda column: ARITHMETIC[op](column, other) if matrix is a else
                                       ARITHMETIC[op](other, column))
        return {**ARITHMETIC, **COMPARE}[op](a, b)

    def matrix_columns(self, matrix: Any, each: Any) -> Any:
        """A matrix rebuilt column by column (scalar * matrix and friends)."""
        columns = [each(self.column(matrix, k)) for k in range(matrix.type.size)]
        return wg.TypeConstructor(matrix.type)(*columns)

    def column(self, matrix: Any, k: int) -> Any:
        unit = [0.0] * matrix.type.size
        unit[k] = 1.0
        return wg.matmul(matrix, wg.TypeConstructor(wg.t.float_vector(matrix.type.size))(*unit))

    def aggregate_equality(self, a: Any, op: str, b: Any, node: Tree) -> Any:
        """``==`` on vectors: every component equal (``!=``: any differs)."""
        if not (isinstance(a, wg.Value) and isinstance(b, wg.Value) and a.type == b.type and a.type.kind == "vector"):
            raise self.module.fail(node, "== between these is not supported", "two vectors of one type",
                                   f"{self.type_of_value(a)} and {self.type_of_value(b)}")
        result = None
        for k in range(a.type.size):
            same = getattr(a, "xyzw"[k]) == getattr(b, "xyzw"[k])
            result = same if result is None else result & same
        assert result is not None  # a vector has components
        return result if op == "==" else ~result

    def integer_remainder(self, a: Any, b: Any, node: Tree) -> Any:
        """``a % b`` on ints: a - b * (a / b) with truncating division (GLSL leaves negative operands
        undefined; this is C's answer)."""
        a, b = self.plain(a), self.plain(b)
        graph_kinds = {v.type.scalar for v in (a, b) if isinstance(v, wg.Value)}
        if any(isinstance(v, float) for v in (a, b)) or graph_kinds not in ({"int"}, {"uint"}):
            raise self.module.fail(node, "'%' needs ints", "int % int (mod(x, y) for floats)",
                                   f"{self.type_of_value(a) if isinstance(a, wg.Value) else type(a).__name__}")
        return a - b * (a / b)

    def fold(self, a: Lit, op: str, b: Lit, node: Tree) -> Lit:
        """Constant arithmetic, with GLSL's rules: int/int truncates, floats round to float32."""
        if op in COMPARE:
            return Lit(COMPARE[op](a.value, b.value), "bool")
        if "bool" in (a.kind, b.kind):
            raise self.module.fail(node, "arithmetic on bools", "numbers")
        if a.kind in ("int", "uint") and b.kind in ("int", "uint"):
            kind = "uint" if ("uint" in (a.kind, b.kind) and op not in ("<<", ">>")) or a.kind == "uint" else "int"
            x, y = int(a.value), int(b.value)
            if op in ("/", "%") and y == 0:
                raise self.module.fail(node, "integer division by zero", "a non-zero divisor")
            quotient = int(x / y) if y else 0
            result = {"+": x + y, "-": x - y, "*": x * y, "/": quotient, "%": x - y * quotient, "&": x & y,
                      "|": x | y, "^": x ^ y, "<<": x << (y & 31), ">>": x >> (y & 31)}[op]
            result %= 2**32  # 32-bit wrap-around, as the GPU computes
            if kind == "int" and result >= 2**31:
                result -= 2**32
            return Lit(result, kind)
        if op in BIT_OPERATORS:
            raise self.module.fail(node, f"'{op}' needs ints or uints", "int or uint operands")
        if op == "%":
            raise self.module.fail(node, "'%' needs ints", "int % int (mod(x, y) for floats)")
        fx, fy = np.float32(a.value), np.float32(b.value)
        with np.errstate(all="ignore"):
            rounded = ARITHMETIC[op](fx, fy)
        return Lit(float(np.float32(rounded)), "float")

    def x_unary(self, node: Tree) -> Any:
        op, operand = str(node.children[0]), self.expression(node.children[1])
        if op == "~":
            if isinstance(operand, Lit) and operand.kind in ("int", "uint"):
                inverted = ~int(operand.value) % 2**32
                return Lit(inverted if operand.kind == "uint" else inverted - 2**32 * (inverted >= 2**31), operand.kind)
            if not (isinstance(operand, wg.Value) and operand.type in INTEGER_TYPES):
                raise self.module.fail(node, "'~' needs an int or a uint", "int or uint",
                                       str(self.type_of_value(operand)))
            return bits.bit_not(operand)
        if isinstance(operand, Lit):
            if op == "-":
                return Lit(-operand.value if operand.kind == "int" else float(np.float32(-operand.value)),
                           operand.kind)
            if op == "!":
                return Lit(not operand.value, "bool")
            return operand
        if op == "-":
            if isinstance(operand, MatrixColumns):
                return MatrixColumns([-column for column in operand.columns])
            if isinstance(operand, wg.Value) and operand.type.kind == "matrix":
                return self.matrix_columns(operand, lambda column: -column)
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
        scalar = value.scalar if (value := self.type_of_value(old).value) is not None else "float"
        one = Lit(1, scalar) if scalar in ("int", "uint") else Lit(1.0, "float")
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
            value = self.operate(self.expression(target), arithmetic, value, node)
        self.store(target, value, node)
        return value

    def store(self, target: Any, value: Any, node: Tree) -> None:
        """Assign to an lvalue: a variable, a field or swizzle of one, an element of one."""
        if isinstance(target, Tree) and target.data == "variable":
            name = str(target.children[0])
            variable = self.lookup(name, target)
            if variable.const:
                raise self.module.fail(target, f"assignment to const or uniform '{name}'", "a non-const variable")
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
        if isinstance(base, MatrixColumns):
            return self.matrix_index_write(base, index, value, node)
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
        if isinstance(base, wg.Value) and base.type.kind == "matrix" and isinstance(index, Lit):
            column_type = wg.t.float_vector(base.type.size)
            columns = [self.column(base, k) for k in range(base.type.size)]
            columns[int(index.value)] = self.convert(value, TypeRef("value", column_type), node)
            return wg.TypeConstructor(base.type)(*columns)
        raise self.module.fail(node, "unsupported element write", "array[i] = ..., vector[constant] = ..., "
                               "matrix[constant] = column")

    def x_field(self, node: Tree) -> Any:
        base = self.expression(node.children[0])
        name = str(node.children[1])
        if isinstance(base, StructValue):
            if name not in base.fields:
                raise self.module.fail(node, f"struct {base.type_name} has no field '{name}'", ", ".join(base.fields))
            return base.fields[name]
        if isinstance(base, BoolVector):
            sets = [s for s in ("xyzw", "rgba", "stpq") if all(c in s for c in name)]
            if not sets or any(sets[0].index(c) >= len(base.items) for c in name):
                raise self.module.fail(node, f"bad swizzle '.{name}' of a bvec{len(base.items)}", "xyzw components")
            picked = [base.items[sets[0].index(c)] for c in name]
            return picked[0] if len(picked) == 1 else BoolVector(picked)
        if isinstance(base, Lit):
            base = self.as_value(base)
        translated = name.translate(str.maketrans("stpq", "xyzw"))
        return getattr(base, translated)

    def x_method(self, node: Tree) -> Any:
        base = self.expression(node.children[0])
        if str(node.children[1]) == "length" and isinstance(base, ArrayValue):
            return Lit(len(base.items), "int")
        if str(node.children[1]) == "length" and isinstance(base, MatrixColumns):
            return Lit(len(base.columns), "int")
        if str(node.children[1]) == "length" and isinstance(base, wg.Value) and base.type.kind in ("vector", "matrix"):
            return Lit(base.type.size, "int")
        raise self.module.fail(node, f"method '.{node.children[1]}()' is not supported", ".length() of an array")

    def x_index(self, node: Tree) -> Any:
        base = self.expression(node.children[0])
        index = self.expression(node.children[1])
        if (isinstance(index, wg.Value) and index.type != INT) or (isinstance(index, Lit) and index.kind != "int"):
            raise self.module.fail(node, "an index must be an int", "int", str(self.type_of_value(index)))
        if isinstance(base, MatrixColumns):
            return self.matrix_index(base, index)
        if isinstance(base, ArrayValue | BoolVector):
            items = base.items
            if isinstance(index, Lit):
                if not 0 <= int(index.value) < len(items):
                    raise self.module.fail(node, "array index out of range", f"0..{len(items) - 1}",
                                           str(index.value))
                return items[int(index.value)]
            result = items[-1]
            for k in range(len(items) - 2, -1, -1):
                result = self.merge(result, items[k], index == k)
            return result
        if isinstance(base, wg.Value) and base.type.kind == "vector":
            if isinstance(index, Lit):
                return getattr(base, "xyzw"[int(index.value)])
            result = getattr(base, "xyzw"[base.type.size - 1])
            for k in range(base.type.size - 2, -1, -1):
                result = wg.select(index == k, getattr(base, "xyzw"[k]), result)
            return result
        if isinstance(base, wg.Value) and base.type.kind == "matrix":
            if isinstance(index, Lit):
                return self.column(base, int(index.value))
            result = self.column(base, base.type.size - 1)
            for k in range(base.type.size - 2, -1, -1):
                result = wg.select(index == k, self.column(base, k), result)
            return result
        raise self.module.fail(node, "unsupported indexing", "array[i], vector[i] or matrix[i]")
