"""What GLSL values are while they are lowered: DSL ``Value`` s, plus the compile-time and
composite values the IR has no type for (literals, structs, arrays, bool vectors), and GLSL
types (:class:`TypeRef`) over all of them."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from lark import Tree

from ..errors import SourceLocation
from ..types import BOOL, FLOAT, INT, INTEGER_TYPES, MAT2, MAT3, MAT4, UINT, VEC2, VEC3, VEC4, Type

VALUE_TYPES: dict[str, Type] = {"bool": BOOL, "int": INT, "uint": UINT, "float": FLOAT, "vec2": VEC2, "vec3": VEC3,
                                "vec4": VEC4, "mat2": MAT2, "mat3": MAT3, "mat4": MAT4,
                                **{t.name: t for t in INTEGER_TYPES if t.kind == "vector"}}
"""GLSL value type names and their watergraph types (here, below every room that needs them)."""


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


@dataclass
class BoolVector:
    """A ``bvec2..4``: one bool graph value per component. The IR has no bool vectors; the GLSL
    functions that make and read them (``lessThan`` ... ``any``, ``all``, ``not``, ``mix`` with a
    bvec, ``vecN(bvec)``) work componentwise, which is what they mean."""

    items: list[Any]


@dataclass
class MatrixColumns:
    """A ``matCxR`` with C != R (``mat2x3`` ...): its C column vectors (vecR graph values). The IR has
    square matrices only; these are lowered column by column (``matrices.py``), which is what their
    products, transposes and column reads mean, so they reach every target as vector code."""

    columns: list[Any]

    @property
    def rows(self) -> int:
        return int(self.columns[0].type.size)


@dataclass(frozen=True)
class TypeRef:
    """A GLSL type: a value type, a struct (by name), an array of a TypeRef, a bvec, a sampler."""

    kind: str  # "value", "struct", "array", "bvec", "columns" (matCxR: value = the column type), "sampler", "void"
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
        if self.kind == "bvec":
            return f"bvec{self.length}"
        if self.kind == "columns":
            return f"mat{self.length}x{self.value.size if self.value else 0}"
        if self.kind == "sampler":
            return "sampler2D"
        return "void"

    @property
    def suffix(self) -> str:
        """A name fragment for overloaded functions (``mod289_vec3``)."""
        return str(self).replace("[", "_").replace("]", "")


VOID = TypeRef("void")
SAMPLER = TypeRef("sampler")


@dataclass
class Variable:
    type: TypeRef
    value: Any
    const: bool = False


@dataclass
class LoopContext:
    broken: Any = None  # bool Value, or None: not broken
    continued: Any = None
    switch: bool = False  # a switch's context: break ends it, continue belongs to the loop around it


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
    emitted_name: str = ""  # distinct per overload
    reads_globals: bool = False  # uniforms, samplers or global variables: inlined, so they belong to the graph
    writes_globals: frozenset[str] = frozenset()  # the global variables it (or a callee) may assign

    @property
    def signature(self) -> tuple[TypeRef, ...]:
        return tuple(t for _, _, t in self.params)

    @property
    def simple(self) -> bool:
        """Emitted as a graph function (else inlined at each call)."""
        return (self.return_type.kind == "value" and not self.reads_globals
                and all(q == "in" and t.kind == "value" for q, _, t in self.params))


def both(a: Any, b: Any) -> Any:
    """a and b, where None means 'always'."""
    if a is None:
        return b
    if b is None:
        return a
    return a & b


def either(a: Any, b: Any) -> Any:
    """a or b, where None means 'never'."""
    if a is None:
        return b
    if b is None:
        return a
    return a | b


def negated(a: Any) -> Any:
    return None if a is None else ~a
