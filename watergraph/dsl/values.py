"""Traced values and their operators: node construction, literals, the promotion rule, swizzles.

Nothing here parses Python source or bytecode. Calling a ``@graph`` function runs it once with
:class:`Value` objects; each operation appends a typed :class:`~watergraph.ir.Node` that records
the user's file and line. Type errors are raised at the user's line, while tracing.
"""

from __future__ import annotations

import builtins as _python
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import types as t
from ..conversion_hints import mixed_numbers_hint, mixed_numbers_summary
from ..errors import ArityError, GraphTypeError, SwizzleError, WatergraphError
from ..ir import Node, user_location
from ..op_signatures import Mismatch
from ..ops import OPS
from ..types import Type
from .python_numbers import python_number_error
from .scopes import _check_scope, _counted, _Scope

Number = int | float | bool
Operand = "Value | Number"


# --- values ---------------------------------------------------------------------------------------


class Value:
    """A traced graph value. Arithmetic, comparisons and swizzles build nodes."""

    __slots__ = ("node", "scope")
    __array_priority__ = 1000  # numpy scalars on the left defer to our reflected operators

    def __init__(self, node: Node, scope: _Scope | None) -> None:
        self.node = node
        self.scope = scope

    @property
    def type(self) -> Type:
        return self.node.type

    def named(self, label: str) -> Value:
        """Give this value a label: it names the temporary in emitted code and appears in errors."""
        if not isinstance(label, str) or not label:
            raise WatergraphError("a label must be a non-empty string", found=repr(label), location=user_location())
        self.node.label = label
        return self

    def __repr__(self) -> str:
        label = f" '{self.node.label}'" if self.node.label else ""
        return f"<watergraph {self.node.op}{label}: {self.type}>"

    def __bool__(self) -> bool:
        raise GraphTypeError(
            "a graph value has no Python truth value",
            op=self.node.op,
            label=self.node.label,
            location=user_location(),
            expected="wg.select(cond, a, b) or a loop's until=",
            found="if/while/and/or/not on a traced value",
        )

    __hash__ = object.__hash__

    # a Python number: math.sin(v), float(v), int(v), round(v) would need the value while tracing
    def __float__(self) -> float:
        raise python_number_error(self, "float")

    def __int__(self) -> int:
        raise python_number_error(self, "int")

    def __index__(self) -> int:
        raise python_number_error(self, "int")

    def __complex__(self) -> complex:
        raise python_number_error(self, "complex")

    def __round__(self, digits: Any = None) -> Value:
        raise python_number_error(self, "round")

    # arithmetic
    def __add__(self, other: Any) -> Value:
        return _arithmetic("add", self, other)

    def __radd__(self, other: Any) -> Value:
        return _arithmetic("add", other, self)

    def __sub__(self, other: Any) -> Value:
        return _arithmetic("sub", self, other)

    def __rsub__(self, other: Any) -> Value:
        return _arithmetic("sub", other, self)

    def __mul__(self, other: Any) -> Value:
        if _is_matrix(self) or _is_matrix(other):
            return matmul(self, other)
        return _arithmetic("mul", self, other)

    def __rmul__(self, other: Any) -> Value:
        if _is_matrix(self) or _is_matrix(other):
            return matmul(other, self)
        return _arithmetic("mul", other, self)

    def __truediv__(self, other: Any) -> Value:
        return _arithmetic("div", self, other)

    def __rtruediv__(self, other: Any) -> Value:
        return _arithmetic("div", other, self)

    def __mod__(self, other: Any) -> Value:
        return mod(self, other)

    def __rmod__(self, other: Any) -> Value:
        return mod(other, self)

    def __pow__(self, other: Any) -> Value:
        return pow(self, other)

    def __neg__(self) -> Value:
        return _make("neg", (self,))

    def __matmul__(self, other: Any) -> Value:
        return matmul(self, other)

    def __rmatmul__(self, other: Any) -> Value:
        return matmul(other, self)

    # comparisons (scalars only; vectors compare through step())
    def __lt__(self, other: Any) -> Value:
        return _compare("lt", self, other)

    def __le__(self, other: Any) -> Value:
        return _compare("le", self, other)

    def __gt__(self, other: Any) -> Value:
        return _compare("gt", self, other)

    def __ge__(self, other: Any) -> Value:
        return _compare("ge", self, other)

    def __eq__(self, other: Any) -> Value:  # type: ignore[override]  # == traces a node (as numpy's makes an array)
        return _compare("eq", self, other)

    def __ne__(self, other: Any) -> Value:  # type: ignore[override]  # as __eq__
        return _compare("ne", self, other)

    # logic on bool
    def __and__(self, other: Any) -> Value:
        return _make("and", (self, _literal_like(other, t.BOOL)))

    def __rand__(self, other: Any) -> Value:
        return _make("and", (_literal_like(other, t.BOOL), self))

    def __or__(self, other: Any) -> Value:
        return _make("or", (self, _literal_like(other, t.BOOL)))

    def __ror__(self, other: Any) -> Value:
        return _make("or", (_literal_like(other, t.BOOL), self))

    def __invert__(self) -> Value:
        return _make("not", (self,))

    # swizzles
    def __getattr__(self, name: str) -> Value:
        if name.startswith("_"):
            raise AttributeError(name)
        return _swizzle(self, name)


class TextureValue(Value):
    """A texture input. Sampling is in screen orientation: uv (0, 0) is the bottom-left texel corner."""

    __slots__ = ()

    def sample(self, uv: Any) -> Value:
        """Bilinear (colour) or nearest (depth) sample, clamped to the edge; vec4 or float."""
        return _make("sample", (self, _literal_like(uv, t.VEC2)))

    def sample_level(self, uv: Any, lod: Any) -> Value:
        """Sample at an explicit mip level (safe in loops and branches on every target)."""
        return _make("sample_level", (self, _literal_like(uv, t.VEC2), _literal_like(lod, t.FLOAT)))

    def size(self) -> Value:
        """The texture size in texels, as a vec2."""
        return _make("texture_size", (self,))

    def load(self, texel: Any) -> Value:
        """The texel at integer coordinates (ivec2, origin bottom-left), clamped to the edge."""
        return _make("load", (self, _literal_like(texel, t.IVEC2)))

    def __getattr__(self, name: str) -> Value:
        raise AttributeError(f"a texture has no attribute '{name}' (use .sample, .sample_level, .size, .load)")


class ArrayValue(Value):
    """A uniform array (``wg.uniform(name, wg.array(wg.vec4, 16))``): read it by index.

    ``path[i]`` with an int graph value (a loop index) is clamped to ``0..len(path) - 1`` on every
    target; ``path[3]`` with a Python int must be in range (it is checked while tracing, as Python
    would). ``len(path)`` is the fixed length, and ``for sample in path`` unrolls over it.
    """

    __slots__ = ()

    def __len__(self) -> int:
        return self.type.size

    def __getitem__(self, index: Any) -> Value:
        if isinstance(index, Value):
            return _make("index", (self, index))
        if isinstance(index, bool) or not isinstance(index, int | np.integer):
            raise GraphTypeError("a uniform array is indexed by an int", op="index", label=self.node.label,
                                 location=user_location(), expected="a Python int or an int graph value",
                                 found=f"{type(index).__name__} {index!r}")
        if not 0 <= int(index) < self.type.size:
            raise GraphTypeError("uniform array index out of range", op="index", label=self.node.label,
                                 location=user_location(), expected=f"0..{self.type.size - 1}", found=str(index))
        return _make("index", (self, constant(int(index), t.INT)))

    def __iter__(self) -> Any:
        return (self[k] for k in range(self.type.size))

    def __getattr__(self, name: str) -> Value:
        if name.startswith("_"):
            raise AttributeError(name)
        raise GraphTypeError(f"a uniform array has no component '{name}'", label=self.node.label,
                             location=user_location(), expected="an element first: array[i]." + name,
                             found=f"{self.type}.{name}")


def _is_matrix(x: Any) -> bool:
    return isinstance(x, Value) and x.type.kind == "matrix"


# --- node construction ----------------------------------------------------------------------------


def _describe_operands(values: Sequence[Value]) -> str:
    parts = []
    for v in values:
        label = f" '{v.node.label}'" if v.node.label else ""
        parts.append(f"{v.type}{label}")
    return ", ".join(parts)

def _new_node(op: str, args: tuple[Node, ...], attrs: tuple[Any, ...], type_: Type) -> Node:
    return _counted(Node(op, args, attrs, type_, None, user_location()))


def _make(op: str, values: Sequence[Value], attrs: tuple[Any, ...] = ()) -> Value:
    """Append one node after checking its operands against the op table's signature rule."""
    spec = OPS[op]
    if spec.arity is not None and len(values) != spec.arity:
        raise ArityError(
            f"wrong number of operands for {op}",
            op=op,
            location=user_location(),
            expected=str(spec.arity),
            found=str(len(values)),
        )
    scope = _check_scope(values, op)
    try:
        result_type = spec.infer(tuple([v.node.type for v in values]), attrs)
    except Mismatch as mismatch:
        types, labels = [v.node.type for v in values], [v.node.label for v in values]
        raise GraphTypeError(
            mixed_numbers_summary(op, types, labels),
            op=op,
            location=user_location(),
            expected=mismatch.expected,
            found=_describe_operands(values),
            hint=mixed_numbers_hint(op, types, labels),
        ) from None
    return Value(_new_node(op, tuple([v.node for v in values]), attrs, result_type), scope)


def constant(value: Any, type_: Type | None = None) -> Value:
    """A literal. Without a type, Python floats become float, ints int, bools bool."""
    if isinstance(value, Value):
        return value
    if type_ is None:
        if isinstance(value, bool):
            type_ = t.BOOL
        elif isinstance(value, int):
            type_ = t.INT
        elif isinstance(value, float):
            type_ = t.FLOAT
        else:
            type_ = t.float_vector(len(value))
    components = _components_for(value, type_)
    return Value(_new_node("const", (), (components,), type_), None)


def _components_for(value: Any, type_: Type) -> tuple[Any, ...]:
    raw = np.asarray(value, dtype=np.float64).reshape(-1)
    if raw.size == 1:
        raw = np.repeat(raw, type_.components)
    if raw.size != type_.components:
        raise GraphTypeError(
            "literal has the wrong number of components",
            location=user_location(),
            expected=f"{type_.components} for {type_}",
            found=str(raw.size),
        )
    if type_.scalar == "bool":
        return tuple(bool(x) for x in raw)
    if type_.scalar in t.INTEGER_RANGES:
        low, high = t.INTEGER_RANGES[type_.scalar]
        if not all(low <= x <= high for x in raw):
            what = "integer" if type_.scalar == "int" else "uint"
            raise GraphTypeError(f"{what} literal out of range", location=user_location(),
                                 expected=f"{low}..{high} (32-bit {type_.scalar})", found=str(value))
        return tuple(int(x) for x in raw)
    return tuple(float(np.float32(x)) for x in raw)


def _literal_like(x: Any, like: Type) -> Value:
    """Convert a Python number (or sequence) where a ``like`` value is expected, per the promotion table."""
    if isinstance(x, Value):
        return x
    if isinstance(x, bool):
        if like != t.BOOL:
            raise GraphTypeError("a Python bool where a number is expected", location=user_location(),
                                 expected=str(like), found=repr(x))
        return constant(x, t.BOOL)
    if isinstance(x, int | float | np.floating | np.integer):
        if like.scalar == "int" and not float(x).is_integer():
            raise GraphTypeError("a Python float where an int is expected", location=user_location(),
                                 expected=str(like), found=repr(x))
        if like.scalar == "int" and isinstance(x, float | np.floating):
            raise GraphTypeError("a Python float where an int is expected", location=user_location(),
                                 expected=str(like), found=repr(x))
        if like.scalar == "bool":
            raise GraphTypeError("a number where a bool is expected", location=user_location(),
                                 expected="bool", found=repr(x))
        if like.kind == "matrix":
            raise GraphTypeError("a number where a matrix is expected", location=user_location(),
                                 expected=str(like), found=repr(x))
        return constant(x, like)
    if isinstance(x, list | tuple):
        return constant(x, like)
    raise GraphTypeError("not a graph value or a number", location=user_location(),
                         expected=str(like), found=type(x).__name__)


def _splat(value: Value, target: Type) -> Value:
    if value.type == target:
        return value
    return _make("splat", (value,), (target.size,))


def _widest(values: Sequence[Any]) -> Type:
    """The type Python literals in an operand list adopt: the first non-scalar graph type, else the first."""
    graph_types = [v.node.type for v in values if isinstance(v, Value)]
    for candidate in graph_types:
        if candidate.kind == "vector":
            return candidate
    return graph_types[0] if graph_types else t.FLOAT


def _promoted(values: Sequence[Any], splat_floats: bool, op: str) -> list[Value]:
    target = _widest(values)
    converted = [_literal_like(v, target) for v in values]
    if not splat_floats:
        return converted
    result = []
    for v in converted:
        if v.node.type != target and t.splat_result(v.node.type, target) == target:
            v = _splat(v, target)
        result.append(v)
    return result


def _arithmetic(op: str, a: Any, b: Any) -> Value:
    return _make(op, _promoted([a, b], True, op))


def _compare(op: str, a: Any, b: Any) -> Value:
    target = _widest([a, b])
    return _make(op, (_literal_like(a, target), _literal_like(b, target)))


_SWIZZLE_SETS = ("xyzw", "rgba")


def _swizzle(value: Value, pattern: str) -> Value:
    source = value.type
    sets = [s for s in _SWIZZLE_SETS if all(ch in s for ch in pattern)]
    location = user_location()
    if source.kind != "vector":
        raise SwizzleError(f"'.{pattern}' on a {source}", op=value.node.op, label=value.node.label,
                           location=location, expected="a vector", found=str(source))
    if not sets:
        mixed = all(any(ch in s for s in _SWIZZLE_SETS) for ch in pattern)
        raise SwizzleError(
            f"bad swizzle '.{pattern}'",
            op=value.node.op,
            label=value.node.label,
            location=location,
            expected="letters from one set: xyzw or rgba",
            found="a mix of xyzw and rgba" if mixed else f"'{pattern}'",
        )
    if len(pattern) > 4:
        raise SwizzleError(f"swizzle '.{pattern}' is too long", op=value.node.op, label=value.node.label,
                           location=location, expected="1 to 4 components", found=str(len(pattern)))
    indices = tuple(sets[0].index(ch) for ch in pattern)
    if _python.max(indices) >= source.size:
        raise SwizzleError(
            f"swizzle '.{pattern}' reads past the end of a {source}",
            op=value.node.op,
            label=value.node.label,
            location=location,
            expected=f"components among '{sets[0][: source.size]}'",
            found=f"'{pattern}'",
        )
    return _make("swizzle", (value,), (indices,))


# --- operators that are also functions (Value's `%`, `**`, `@`) ----------------------------------


def _elementwise(op: str, *xs: Any, splat: bool = False) -> Value:
    return _make(op, _promoted(list(xs), splat, op))


def mod(x: Any, y: Any) -> Value:
    """GLSL mod, x - y * floor(x / y), on every target (WGSL's % is emitted differently)."""
    return _elementwise("mod", x, y, splat=True)


def pow(x: Any, y: Any) -> Value:
    """x to the power y, componentwise (``x ** y``); GPUs leave it undefined for x < 0."""
    return _elementwise("pow", x, y)


def matmul(a: Any, b: Any) -> Value:
    """The matrix product ``a @ b``: matN by matN, matN by vecN (a column) or vecN by matN (a row)."""
    if not isinstance(a, Value) or not isinstance(b, Value):
        raise GraphTypeError("a matrix product needs two graph values", op="matmul", location=user_location(),
                             expected="matN and vecN/matN values", found=f"{type(a).__name__}, {type(b).__name__}")
    return _make("matmul", (a, b))
