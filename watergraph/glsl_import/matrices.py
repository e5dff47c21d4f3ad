"""Non-square matrices (``mat2x3``, ``mat3x2``, ``mat2x4``, ``mat4x2``, ``mat3x4``, ``mat4x3``) while
lowering: a :class:`MatrixColumns` of C column vectors, and what GLSL does with them (constructors,
products with vectors and matrices, ``transpose``, ``outerProduct``, ``matrixCompMult``, column
access and arithmetic) written out on the columns. A product or transpose that comes out square is
an IR matrix again. So they reach every target as vector code, TSL included (which has no
non-square matrix type); a function that takes or returns one is inlined, like a struct."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from lark import Tree

from .. import dsl as wg
from ..types import FLOAT, MAT2, MAT3, MAT4, float_vector
from .values import Lit, MatrixColumns

if TYPE_CHECKING:
    from .host import LoweringHost as _Base
else:
    _Base = object

SQUARE = {2: MAT2, 3: MAT3, 4: MAT4}


def is_matrix(value: Any) -> bool:
    return isinstance(value, MatrixColumns) or (isinstance(value, wg.Value) and value.type.kind == "matrix")


def component(vector: Any, k: int) -> Any:
    return getattr(vector, "xyzw"[k])


class MatrixLowering(_Base):
    def columns_of(self, value: Any) -> list[Any]:
        """A matrix's columns, square (an IR matrix) or not."""
        if isinstance(value, MatrixColumns):
            return list(value.columns)
        return [self.column(value, k) for k in range(value.type.size)]

    @staticmethod
    def from_columns(columns: list[Any]) -> Any:
        """Columns as a matrix: an IR matrix when square."""
        rows = columns[0].type.size
        if len(columns) == rows:
            return wg.TypeConstructor(SQUARE[rows])(*columns)
        return MatrixColumns(columns)

    def construct_matrix(self, columns: int, rows: int, args: list[Any], node: Tree) -> Any:
        """``matCxR(...)``: from a matrix (its upper-left block, the identity elsewhere), one scalar
        (on the diagonal) or C * R components in column order, taken from scalars and vectors."""
        vector = wg.TypeConstructor(float_vector(rows))
        if len(args) == 1 and is_matrix(args[0]):
            source = self.columns_of(args[0])
            built = []
            for c in range(columns):
                present = c < len(source)
                built.append(vector(*[component(source[c], r) if present and r < source[0].type.size else
                                      (1.0 if r == c else 0.0) for r in range(rows)]))
            return self.from_columns(built)
        values = [self.plain(a) for a in args]
        if len(values) == 1 and (not isinstance(values[0], wg.Value) or values[0].type.kind == "scalar"):
            s = values[0] if isinstance(values[0], wg.Value) else float(values[0])
            s = wg.to_float(s) if isinstance(s, wg.Value) and s.type != FLOAT else s
            return self.from_columns([vector(*[s if r == c else 0.0 for r in range(rows)]) for c in range(columns)])
        flat: list[Any] = []
        for value in values:
            if isinstance(value, wg.Value) and value.type.kind == "vector":
                flat.extend(self.vector_part(component(value, k), "float") for k in range(value.type.size))
            elif isinstance(value, wg.Value):
                flat.append(self.vector_part(value, "float"))
            else:
                flat.append(float(value))
        if len(flat) != columns * rows:
            raise self.module.fail(node, f"mat{columns}x{rows}() needs {columns * rows} components",
                                   f"{columns * rows}, one scalar or a matrix", str(len(flat)))
        return self.from_columns([vector(*flat[c * rows:(c + 1) * rows]) for c in range(columns)])

    def matrix_operate(self, a: Any, op: str, b: Any, node: Tree) -> Any:
        """``op`` where a non-square matrix is an operand (operate() sends those here)."""
        a, b = self.plain_matrix(a), self.plain_matrix(b)
        if op == "*" and is_matrix(a) and is_matrix(b):
            left, right = self.columns_of(a), self.columns_of(b)
            if len(left) != right[0].type.size:
                raise self.module.fail(node, "matrix product of mismatched shapes", f"a matCxR times a matKxC "
                                       f"(C = {len(left)})", f"{self.type_of_value(a)} * {self.type_of_value(b)}")
            return self.from_columns([self.times_vector(left, column) for column in right])
        if op == "*" and is_matrix(a) and isinstance(b, wg.Value) and b.type.kind == "vector":
            return self.times_vector(self.columns_of(a), b, node)
        if op == "*" and is_matrix(b) and isinstance(a, wg.Value) and a.type.kind == "vector":
            columns = self.columns_of(b)
            if a.type.size != columns[0].type.size:
                raise self.module.fail(node, "vector times matrix of mismatched sizes", f"a vec{columns[0].type.size}",
                                       str(a.type))
            return wg.TypeConstructor(float_vector(len(columns)))(*[wg.dot(a, column) for column in columns])
        if op in ("==", "!="):
            same = None
            if not (is_matrix(a) and is_matrix(b) and self.type_of_value(a) == self.type_of_value(b)):
                raise self.module.fail(node, f"{op} between these is not supported", "two matrices of one shape",
                                       f"{self.type_of_value(a)}, {self.type_of_value(b)}")
            for left, right in zip(self.columns_of(a), self.columns_of(b), strict=True):
                equal = self.operate(left, "==", right, node)
                same = equal if same is None else same & equal
            assert same is not None  # a matrix has columns
            return same if op == "==" else ~same
        if op in ("+", "-", "*", "/"):
            if is_matrix(a) and is_matrix(b):
                if self.type_of_value(a) != self.type_of_value(b):
                    raise self.module.fail(node, f"'{op}' between matrices of different shapes", "one shape",
                                           f"{self.type_of_value(a)}, {self.type_of_value(b)}")
                return self.from_columns([self.operate(x, op, y, node) for x, y in zip(
                    self.columns_of(a), self.columns_of(b), strict=True)])
            if is_matrix(a):
                return self.from_columns([self.operate(x, op, b, node) for x in self.columns_of(a)])
            return self.from_columns([self.operate(a, op, y, node) for y in self.columns_of(b)])
        raise self.module.fail(node, f"'{op}' on a non-square matrix is not supported", "+ - * / == !=")

    def plain_matrix(self, value: Any) -> Any:
        return value if isinstance(value, MatrixColumns) else self.plain(value)

    def times_vector(self, columns: list[Any], vector: Any, node: Tree | None = None) -> Any:
        """M v = sum over k of column k times v[k], added in order (as the IR's matmul sums)."""
        if not isinstance(vector, wg.Value) or vector.type.size != len(columns):
            raise self.module.fail(node, "matrix times vector of mismatched sizes", f"a vec{len(columns)}",
                                   str(self.type_of_value(vector)))
        total = columns[0] * component(vector, 0)
        for k in range(1, len(columns)):
            total = total + columns[k] * component(vector, k)
        return total

    def matrix_builtin_columns(self, name: str, args: list[Any], node: Tree) -> Any:
        """transpose, outerProduct and matrixCompMult where a non-square matrix is involved."""
        if name == "transpose" and len(args) == 1 and is_matrix(args[0]):
            columns = self.columns_of(args[0])
            rows = columns[0].type.size
            vector = wg.TypeConstructor(float_vector(len(columns)))
            return self.from_columns([vector(*[component(c, r) for c in columns]) for r in range(rows)])
        if name == "outerProduct" and len(args) == 2:
            column, row = (self.plain(a) for a in args)
            return self.from_columns([column * component(row, k) for k in range(row.type.size)])
        if name == "matrixCompMult" and len(args) == 2 and all(is_matrix(a) for a in args):
            return self.matrix_operate_columns(args[0], args[1], node)
        raise self.module.fail(node, f"{name}() of a non-square matrix is not supported",
                               "transpose, outerProduct, matrixCompMult", f"{len(args)} arguments")

    def matrix_operate_columns(self, a: Any, b: Any, node: Tree) -> Any:
        if self.type_of_value(a) != self.type_of_value(b):
            raise self.module.fail(node, "matrixCompMult of two matrices of different shapes", "one shape",
                                   f"{self.type_of_value(a)}, {self.type_of_value(b)}")
        return self.from_columns([x * y for x, y in zip(self.columns_of(a), self.columns_of(b), strict=True)])

    def matrix_index(self, matrix: MatrixColumns, index: Any) -> Any:
        """m[i]: a column (a select over the columns for an index known only per pixel)."""
        if isinstance(index, Lit):
            return matrix.columns[int(index.value)]
        result = matrix.columns[-1]
        for k in range(len(matrix.columns) - 2, -1, -1):
            result = wg.select(index == k, matrix.columns[k], result)
        return result

    def matrix_index_write(self, matrix: MatrixColumns, index: Any, value: Any, node: Tree) -> MatrixColumns:
        column_type = matrix.columns[0].type
        from .values import TypeRef

        new = self.convert(value, TypeRef("value", column_type), node)
        if isinstance(index, Lit):
            columns = list(matrix.columns)
            columns[int(index.value)] = new
            return MatrixColumns(columns)
        return MatrixColumns([wg.select(index == k, new, c) for k, c in enumerate(matrix.columns)])
