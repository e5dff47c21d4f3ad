"""The Python DSL: graph construction by tracing operator-overloaded values.

Nothing here parses Python source or bytecode. Calling a ``@graph`` function runs it once with
:class:`Value` objects; each operation appends a typed :class:`~watergraph.ir.Node` that records
the user's file and line. Type errors are raised at the user's line, while tracing.

Scopes keep the graph well formed: a ``@function`` body may use its parameters and global inputs
(uniforms, textures, builtins) but no value traced outside it; a value made inside a loop body
leaves the loop only as loop state.
"""

from __future__ import annotations

import builtins as _python
import contextlib
import inspect
import itertools
import keyword
import re
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, overload

import numpy as np

from . import types as t
from .errors import (
    ArityError,
    FunctionError,
    GraphTypeError,
    InputError,
    LoopError,
    SourceLocation,
    SwizzleError,
    WatergraphError,
)
from .ir import Function, Graph, LoopBody, Node, display_path, user_location
from .ops import OPS, Mismatch
from .types import Type

Number = int | float | bool
Operand = "Value | Number"

MAX_LOOP_COUNT = 4096
BUILTINS: dict[str, Type] = {
    "screen_uv": t.VEC2,
    "frag_coord": t.VEC2,
    "resolution": t.VEC2,
    "time": t.FLOAT,
    "view_position": t.VEC3,
    "view_normal": t.VEC3,
    "camera_near": t.FLOAT,
    "camera_far": t.FLOAT,
    "projection": t.MAT4,
    "inverse_projection": t.MAT4,
    "view": t.MAT4,
    "inverse_view": t.MAT4,
    "camera_position": t.VEC3,
}
"""The renderer-provided inputs. ``screen_uv`` has its origin at the bottom-left with y up, in
[0, 1]; ``frag_coord`` is in pixels with the same origin, pixel centres at +0.5."""

_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")
_RESERVED_INPUT_PREFIXES = ("gl_", "wg_", "__")


# --- scopes ---------------------------------------------------------------------------------------


@dataclass(eq=False)
class _Scope:
    kind: str  # "graph", "function", "loop"
    parent: _Scope | None
    name: str
    inputs: dict[str, Node] = field(default_factory=dict)

    def visible(self) -> list[_Scope]:
        """Scopes whose values this scope may use: up to and including the nearest function/graph."""
        chain: list[_Scope] = []
        scope: _Scope | None = self
        while scope is not None:
            chain.append(scope)
            if scope.kind in ("function", "graph"):
                break
            scope = scope.parent
        return chain

    def root(self) -> _Scope:
        scope = self
        while scope.parent is not None:
            scope = scope.parent
        return scope


_scopes: list[_Scope] = []
_tracing_functions: list[ShaderFunction] = []
_loop_ids = itertools.count(1)
_node_counter = [0]


def _current_scope() -> _Scope | None:
    return _scopes[-1] if _scopes else None


@contextlib.contextmanager
def global_values() -> Iterator[None]:
    """Trace values that belong to no graph or function (shared constants, e.g. GLSL consts)."""
    saved = _scopes[:]
    _scopes.clear()
    try:
        yield
    finally:
        _scopes[:] = saved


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

    def __eq__(self, other: Any) -> Value:  # type: ignore[override]
        return _compare("eq", self, other)

    def __ne__(self, other: Any) -> Value:  # type: ignore[override]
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


def _is_matrix(x: Any) -> bool:
    return isinstance(x, Value) and x.type.kind == "matrix"


# --- node construction ----------------------------------------------------------------------------


def _describe_operands(values: Sequence[Value]) -> str:
    parts = []
    for v in values:
        label = f" '{v.node.label}'" if v.node.label else ""
        parts.append(f"{v.type}{label}")
    return ", ".join(parts)


def _check_scope(values: Sequence[Value], op: str) -> _Scope | None:
    scope = _current_scope()
    if scope is None:
        return None
    visible = scope.visible()
    for v in values:
        if v.scope is None or v.scope in visible:
            continue
        inner = v.scope
        while inner is not None and inner is not scope:
            inner = inner.parent
        if inner is scope:
            raise LoopError(
                "a value computed inside a loop body is used outside the loop",
                op=op,
                label=v.node.label,
                location=user_location(),
                expected="values leave a loop only as loop state (the tuple that wg.loop returns)",
                found=f"{v.node.op} from the body of {v.scope.name}",
            )
        function_scope = visible[-1]
        raise FunctionError(
            f"function '{function_scope.name}' uses a value traced outside it",
            op=op,
            label=v.node.label,
            location=user_location(),
            expected="a parameter of the function, a uniform, a texture or a builtin",
            found=f"{v.node.op} value{' ' + repr(v.node.label) if v.node.label else ''} from '{v.scope.name}'",
            hint="pass the value in as a parameter",
        )
    return scope


def _new_node(op: str, args: tuple[Node, ...], attrs: tuple[Any, ...], type_: Type) -> Node:
    return _counted(Node(op, args, attrs, type_, None, user_location()))


def _counted(node: Node) -> Node:
    """Every traced node passes here, so dead-code elimination can report what it dropped."""
    _node_counter[0] += 1
    return node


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
        result_type = spec.infer(tuple(v.type for v in values), attrs)
    except Mismatch as mismatch:
        raise GraphTypeError(
            f"type mismatch in {op}",
            op=op,
            location=user_location(),
            expected=mismatch.expected,
            found=_describe_operands(values),
        ) from None
    return Value(_new_node(op, tuple(v.node for v in values), attrs, result_type), scope)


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
    if type_.scalar == "int":
        if not all(-(2**31) <= x <= 2**31 - 1 for x in raw):  # every target's int is 32 bits
            raise GraphTypeError("integer literal out of range", location=user_location(),
                                 expected="-2147483648..2147483647 (32-bit int)", found=str(value))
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
    graph_types = [v.type for v in values if isinstance(v, Value)]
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
        if v.type != target and t.splat_result(v.type, target) == target:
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


# --- type constructors (also the annotations of @function parameters) ------------------------------


class TypeConstructor:
    """``wg.vec3`` is both the vec3 type (for annotations and uniforms) and its constructor."""

    def __init__(self, type_: Type) -> None:
        self.type = type_

    def __repr__(self) -> str:
        return f"watergraph.{self.type.name}"

    def __call__(self, *parts: Any) -> Value:
        target = self.type
        if target.kind == "matrix":
            return _matrix(target, parts)
        if target.kind == "scalar":
            return _scalar_conversion(target, parts)
        if len(parts) == 1 and isinstance(parts[0], Value) and parts[0].type.kind == "vector":
            source = parts[0]
            if source.type.size == target.size and source.type.scalar != target.scalar:
                return _make("to_float" if target.scalar == "float" else "to_int", (source,))
        if len(parts) == 1:
            part = parts[0]
            if isinstance(part, Value):
                if part.type == target:
                    return part
                if part.type == t.FLOAT and target.scalar == "float":
                    return _splat(part, target)
            elif not isinstance(part, list | tuple):
                return _literal_like(part, target)
        if all(not isinstance(p, Value) for p in parts):
            return constant([float(p) if target.scalar == "float" else p for p in parts], target)
        scalar = t.vector_of(target.scalar, 1)
        values = [_literal_like(p, scalar) for p in parts]
        return _make("construct", values, (target.name,))


def _scalar_conversion(target: Type, parts: tuple[Any, ...]) -> Value:
    if len(parts) != 1:
        raise ArityError(f"{target}() takes one value", location=user_location(), expected="1", found=str(len(parts)))
    (part,) = parts
    if not isinstance(part, Value):
        return _literal_like(part, target)
    if part.type == target:
        return part
    if target == t.FLOAT:
        return _make("to_float", (part,))
    if target == t.INT:
        return _make("to_int", (part,))
    raise GraphTypeError(f"cannot convert {part.type} to {target}", location=user_location(),
                         expected="float or int", found=str(part.type))


def _matrix(target: Type, columns: tuple[Any, ...]) -> Value:
    column_type = t.float_vector(target.size)
    values = [_literal_like(c, column_type) for c in columns]
    return _make("matrix", values, (target.size,))


bool_ = TypeConstructor(t.BOOL)
int_ = TypeConstructor(t.INT)
float_ = TypeConstructor(t.FLOAT)
vec2 = TypeConstructor(t.VEC2)
vec3 = TypeConstructor(t.VEC3)
vec4 = TypeConstructor(t.VEC4)
ivec2 = TypeConstructor(t.IVEC2)
mat3 = TypeConstructor(t.MAT3)
mat4 = TypeConstructor(t.MAT4)
color2d = t.COLOR_TEXTURE
depth2d = t.DEPTH_TEXTURE


def _as_type(x: Any) -> Type:
    if isinstance(x, TypeConstructor):
        return x.type
    if isinstance(x, Type):
        return x
    raise GraphTypeError("not a watergraph type", location=user_location(),
                         expected="wg.float, wg.vec3, ... or wg.color2d / wg.depth2d", found=repr(x))


# --- builtin functions ----------------------------------------------------------------------------


def _elementwise(op: str, *xs: Any, splat: bool = False) -> Value:
    return _make(op, _promoted(list(xs), splat, op))


def abs(x: Any) -> Value:
    return _elementwise("abs", x)


def sign(x: Any) -> Value:
    return _elementwise("sign", x)


def floor(x: Any) -> Value:
    return _elementwise("floor", x)


def ceil(x: Any) -> Value:
    return _elementwise("ceil", x)


def fract(x: Any) -> Value:
    return _elementwise("fract", x)


def mod(x: Any, y: Any) -> Value:
    """GLSL mod, x - y * floor(x / y), on every target (WGSL's % is emitted differently)."""
    return _elementwise("mod", x, y, splat=True)


def min(a: Any, b: Any) -> Value:
    return _elementwise("min", a, b, splat=True)


def max(a: Any, b: Any) -> Value:
    return _elementwise("max", a, b, splat=True)


def clamp(x: Any, lo: Any, hi: Any) -> Value:
    return _elementwise("clamp", x, lo, hi, splat=True)


def saturate(x: Any) -> Value:
    return _elementwise("saturate", x)


def mix(a: Any, b: Any, factor: Any) -> Value:
    """a*(1-factor) + b*factor; a float factor with vector ends stays a float (all targets allow it)."""
    ends = _promoted([a, b], True, "mix")
    factor_value = _literal_like(factor, t.FLOAT if not isinstance(factor, Value) else factor.type)
    if factor_value.type != t.FLOAT and factor_value.type != ends[0].type:
        ends = _promoted([ends[0], ends[1], factor_value], True, "mix")[:2]
        factor_value = _splat(factor_value, ends[0].type) if factor_value.type == t.FLOAT else factor_value
    return _make("mix", (ends[0], ends[1], factor_value))


def step(edge: Any, x: Any) -> Value:
    return _elementwise("step", edge, x, splat=True)


def smoothstep(edge0: Any, edge1: Any, x: Any) -> Value:
    return _elementwise("smoothstep", edge0, edge1, x, splat=True)


def sqrt(x: Any) -> Value:
    return _elementwise("sqrt", x)


def inversesqrt(x: Any) -> Value:
    return _elementwise("inversesqrt", x)


def pow(x: Any, y: Any) -> Value:
    return _elementwise("pow", x, y)


def exp(x: Any) -> Value:
    return _elementwise("exp", x)


def exp2(x: Any) -> Value:
    return _elementwise("exp2", x)


def log(x: Any) -> Value:
    return _elementwise("log", x)


def log2(x: Any) -> Value:
    return _elementwise("log2", x)


def sin(x: Any) -> Value:
    return _elementwise("sin", x)


def cos(x: Any) -> Value:
    return _elementwise("cos", x)


def tan(x: Any) -> Value:
    return _elementwise("tan", x)


def asin(x: Any) -> Value:
    return _elementwise("asin", x)


def acos(x: Any) -> Value:
    return _elementwise("acos", x)


def atan2(y: Any, x: Any) -> Value:
    """The angle of (x, y), in (-pi, pi]. Note the order: y first, as GLSL's atan(y, x)."""
    return _elementwise("atan2", y, x)


def length(v: Any) -> Value:
    return _elementwise("length", v)


def distance(a: Any, b: Any) -> Value:
    return _elementwise("distance", a, b)


def dot(a: Any, b: Any) -> Value:
    return _elementwise("dot", a, b)


def cross(a: Any, b: Any) -> Value:
    return _elementwise("cross", a, b)


def normalize(v: Any) -> Value:
    return _elementwise("normalize", v)


def reflect(incident: Any, normal: Any) -> Value:
    return _elementwise("reflect", incident, normal)


def refract(incident: Any, normal: Any, eta: Any) -> Value:
    i, n = _promoted([incident, normal], False, "refract")
    return _make("refract", (i, n, _literal_like(eta, t.FLOAT)))


def select(condition: Any, if_true: Any, if_false: Any) -> Value:
    """``if_true`` where ``condition`` holds, else ``if_false``; both sides are evaluated."""
    a, b = _promoted([if_true, if_false], True, "select")
    return _make("select", (_literal_like(condition, t.BOOL), a, b))


def transpose(m: Any) -> Value:
    return _make("transpose", (m,))


def matmul(a: Any, b: Any) -> Value:
    if not isinstance(a, Value) or not isinstance(b, Value):
        raise GraphTypeError("a matrix product needs two graph values", op="matmul", location=user_location(),
                             expected="matN and vecN/matN values", found=f"{type(a).__name__}, {type(b).__name__}")
    return _make("matmul", (a, b))


def to_float(x: Any) -> Value:
    """int -> float, ivec2 -> vec2, bool -> 0.0/1.0: the one explicit way across the int/float wall."""
    return _make("to_float", (x,))


def to_int(x: Any) -> Value:
    """float -> int, vec2 -> ivec2, truncating toward zero."""
    return _make("to_int", (x,))


def view_from_depth(uv: Any, depth: Any, inverse_projection_matrix: Any) -> Value:
    """The view-space position seen at ``uv`` with window depth ``depth`` (in [0, 1]).

    Each target applies its own clip-space depth convention (GL: NDC z in [-1, 1]; WebGPU: [0, 1]),
    so the same graph reconstructs the same position everywhere from that target's depth buffer.
    """
    return _make(
        "view_from_depth",
        (_literal_like(uv, t.VEC2), _literal_like(depth, t.FLOAT), inverse_projection_matrix),
    )


# --- inputs ---------------------------------------------------------------------------------------


def _check_input_name(name: Any, what: str) -> None:
    if not isinstance(name, str) or not _IDENTIFIER.match(name) or keyword.iskeyword(name) or name.startswith(
        _RESERVED_INPUT_PREFIXES
    ):
        raise InputError(
            f"bad {what} name",
            location=user_location(),
            expected="an ASCII identifier (letter first, then letters, digits, _), not starting with gl_, wg_ or __",
            found=repr(name),
        )
    from .naming import RESERVED_WORDS

    if name in BUILTINS:
        # inputs are given to renderers by name, so a uniform "projection" would shadow the builtin
        raise InputError(f"{what} name is the name of a builtin input", location=user_location(),
                         expected=f"a name other than {', '.join(BUILTINS)}", found=repr(name))
    if name in RESERVED_WORDS:
        raise InputError(f"{what} name is a reserved word in a target language", location=user_location(),
                         expected="a name free in GLSL, WGSL and JavaScript", found=repr(name))


def _settings(node: Node) -> str:
    if node.op == "uniform":
        return f"default {node.attrs[1]} range {node.attrs[3]}"
    return f"wrap {node.attrs[2]}" if node.op == "texture" else ""


def _register_input(name: str, node: Node, what: str) -> Value:
    scope = _current_scope()
    if scope is not None:
        registry = scope.root().inputs
        existing = registry.get(name)
        if existing is not None:
            # The doc string may differ between declarations (the first one is kept); the rest may not.
            same_kind = existing.op == node.op and existing.type == node.type
            settings_differ = same_kind and ((existing.op == "uniform" and (existing.attrs[1], existing.attrs[3]) != (
                node.attrs[1], node.attrs[3])) or (existing.op == "texture" and existing.attrs[2] != node.attrs[2]))
            if not same_kind or settings_differ:
                raise InputError(
                    f"input '{name}' is declared twice with different settings",
                    op=node.op,
                    location=node.loc,
                    expected=f"{existing.op} {existing.type} {_settings(existing)}",
                    found=f"{node.op} {node.type} {_settings(node)}",
                )
            node = existing
        registry[name] = node
    return (TextureValue if node.type.kind == "texture" else Value)(node, None)


def uniform(
    name: str,
    type: Any,
    default: Any = 0.0,
    *,
    doc: str = "",
    range: tuple[float, float] | None = None,
) -> Value:
    """A named uniform. Its default is used when a renderer is given no value for it."""
    _check_input_name(name, "uniform")
    value_type = _as_type(type)
    if value_type.kind not in ("scalar", "vector", "matrix") or value_type.scalar == "bool":
        raise InputError("unsupported uniform type", location=user_location(),
                         expected="int, float, vecN or matN", found=str(value_type))
    if default is None:
        default = 0.0
    if value_type.kind == "matrix" and np.ndim(default) == 0:
        default = np.eye(value_type.size) * float(default)
    default_components = _components_for(np.asarray(default, dtype=np.float64).T.reshape(-1), value_type) \
        if value_type.kind == "matrix" else _components_for(default, value_type)
    value_range = None if range is None else (float(range[0]), float(range[1]))
    node = _counted(Node("uniform", (), (name, default_components, str(doc), value_range), value_type, name,
                         user_location()))
    return _register_input(name, node, "uniform")


def texture(name: str, kind: Any = "color", *, doc: str = "", wrap: str = "clamp") -> TextureValue:
    """A texture input: ``"color"`` (RGBA, bilinear) or ``"depth"`` (window depth in [0, 1], nearest).

    ``wrap`` is how ``sample`` treats coordinates outside [0, 1]: ``"clamp"`` to the edge, or
    ``"repeat"`` (colour textures only; a tiling normal map, say). ``load`` always clamps.
    """
    _check_input_name(name, "texture")
    if wrap not in ("clamp", "repeat") or (wrap == "repeat" and kind in ("depth", t.DEPTH_TEXTURE)):
        raise InputError("unsupported texture wrap mode", location=user_location(),
                         expected="'clamp', or 'repeat' for a colour texture", found=f"{wrap!r} on a {kind} texture")
    if kind in ("color", t.COLOR_TEXTURE):
        texture_type = t.COLOR_TEXTURE
    elif kind in ("depth", t.DEPTH_TEXTURE):
        texture_type = t.DEPTH_TEXTURE
    else:
        raise InputError("unknown texture kind", location=user_location(), expected="'color' or 'depth'",
                         found=repr(kind))
    node = _counted(Node("texture", (), (name, str(doc), wrap), texture_type, name, user_location()))
    value = _register_input(name, node, "texture")
    assert isinstance(value, TextureValue)
    return value


def builtin(name: str) -> Value:
    """A renderer-provided input, by name (see :data:`BUILTINS`)."""
    if name not in BUILTINS:
        raise InputError("unknown builtin", location=user_location(), expected=", ".join(BUILTINS), found=repr(name))
    node = _counted(Node("builtin", (), (name,), BUILTINS[name], name, user_location()))
    return Value(node, None)


def screen_uv() -> Value:
    """Screen position in [0, 1]^2, origin bottom-left, y up (as gl_FragCoord / resolution)."""
    return builtin("screen_uv")


def frag_coord() -> Value:
    """Pixel position, origin bottom-left, y up, pixel centres at +0.5."""
    return builtin("frag_coord")


def resolution() -> Value:
    return builtin("resolution")


def time() -> Value:
    """Seconds, as the renderer says (the harness pins it for reproducible images)."""
    return builtin("time")


def view_position() -> Value:
    """View-space position of the shaded surface point (camera at the origin, looking down -z)."""
    return builtin("view_position")


def view_normal() -> Value:
    """View-space unit normal of the shaded surface (before any wave perturbation)."""
    return builtin("view_normal")


def camera_near() -> Value:
    return builtin("camera_near")


def camera_far() -> Value:
    return builtin("camera_far")


def projection() -> Value:
    return builtin("projection")


def inverse_projection() -> Value:
    return builtin("inverse_projection")


def view_matrix() -> Value:
    return builtin("view")


def inverse_view() -> Value:
    return builtin("inverse_view")


def camera_position() -> Value:
    return builtin("camera_position")


# --- functions ------------------------------------------------------------------------------------


class ShaderFunction:
    """A ``@watergraph.function``: traced once from its annotations, emitted once per target."""

    def __init__(self, fn: Callable[..., Any], name: str | None = None) -> None:
        self.fn = fn
        self.name = name or fn.__name__
        self.doc = inspect.getdoc(fn)
        code = fn.__code__
        self.loc = SourceLocation(display_path(code.co_filename), code.co_firstlineno)
        self._traced: Function | None = None
        self.__doc__ = fn.__doc__
        self.__name__ = fn.__name__
        self.__wrapped__ = fn

    def _signature(self) -> tuple[list[str], list[Type], Type]:
        try:
            annotations = inspect.get_annotations(self.fn, eval_str=True)
        except Exception as error:
            raise FunctionError(f"cannot read the annotations of function '{self.name}'", location=self.loc,
                                expected="wg types as annotations", found=f"{type(error).__name__}: {error}") from None
        names = list(inspect.signature(self.fn).parameters)
        param_types = []
        for pname in names:
            if pname not in annotations:
                raise FunctionError(f"parameter '{pname}' of function '{self.name}' has no type annotation",
                                    location=self.loc, expected=f"{pname}: wg.float (or another wg type)",
                                    found="no annotation")
            param_types.append(_annotation_type(annotations[pname], f"parameter '{pname}'", self))
        if "return" not in annotations:
            raise FunctionError(f"function '{self.name}' has no return annotation", location=self.loc,
                                expected="-> wg.vec3 (or another wg type)", found="no annotation")
        return names, param_types, _annotation_type(annotations["return"], "the return annotation", self)

    def traced(self) -> Function:
        """The traced body, traced on first use; recursion is reported, not looped on."""
        if self._traced is not None:
            return self._traced
        if self in _tracing_functions:
            chain = " -> ".join(f.name for f in [*_tracing_functions[_tracing_functions.index(self):], self])
            raise FunctionError(
                f"recursion in function '{self.name}'",
                location=user_location(),
                expected="no function calling itself (shaders cannot recurse)",
                found=chain,
            )
        names, param_types, return_type = self._signature()
        scope = _Scope("function", _current_scope(), self.name)
        params = tuple(
            _counted(Node("param", (), (index, pname), ptype, pname, self.loc))
            for index, (pname, ptype) in enumerate(zip(names, param_types, strict=True))
        )
        _tracing_functions.append(self)
        _scopes.append(scope)
        try:
            result = self.fn(*(Value(p, scope) for p in params))
        finally:
            _scopes.pop()
            _tracing_functions.pop()
        if not isinstance(result, Value):
            try:
                result = _literal_like(result, return_type)
            except WatergraphError:
                raise FunctionError(f"function '{self.name}' returned something that is not a graph value",
                                    location=self.loc, expected=str(return_type),
                                    found=type(result).__name__) from None
        if result.type != return_type:
            raise FunctionError(f"function '{self.name}' returns the wrong type", op=result.node.op,
                                label=result.node.label, location=result.node.loc, expected=str(return_type),
                                found=str(result.type))
        if result.scope is not None and result.scope is not scope:
            raise FunctionError(f"function '{self.name}' returns a value traced outside it", location=self.loc,
                                expected="a value computed from its parameters", found=result.node.op)
        self._traced = Function(self.name, params, tuple(names), result.node, self.loc, self.doc)
        return self._traced

    def __call__(self, *args: Any) -> Value:
        function = self.traced()
        if len(args) != len(function.params):
            raise ArityError(f"function '{self.name}' called with the wrong number of arguments", op="call",
                             location=user_location(), expected=str(len(function.params)), found=str(len(args)))
        values = []
        for pname, param, arg in zip(function.param_names, function.params, args, strict=True):
            value = _literal_like(arg, param.type)
            if value.type != param.type:
                raise GraphTypeError(
                    f"argument '{pname}' of function '{self.name}' has the wrong type",
                    op="call",
                    label=value.node.label,
                    location=user_location(),
                    expected=str(param.type),
                    found=str(value.type),
                )
            values.append(value)
        scope = _check_scope(values, "call")
        node = _new_node("call", tuple(v.node for v in values), (function,), function.return_type)
        return Value(node, scope)


def _annotation_type(annotation: Any, what: str, fn: ShaderFunction) -> Type:
    if isinstance(annotation, TypeConstructor):
        return annotation.type
    if isinstance(annotation, Type) and annotation.kind != "texture":
        return annotation
    raise FunctionError(f"{what} of function '{fn.name}' is not a watergraph value type", location=fn.loc,
                        expected="wg.bool, wg.int, wg.float, wg.vec2/3/4, wg.ivec2, wg.mat3/4", found=repr(annotation))


@overload
def function(fn: Callable[..., Any]) -> ShaderFunction: ...
@overload
def function(*, name: str | None = None) -> Callable[[Callable[..., Any]], ShaderFunction]: ...
def function(fn: Callable[..., Any] | None = None, *, name: str | None = None) -> Any:
    """Decorate a Python function with wg-typed annotations to make it a reusable shader function."""
    if fn is None:
        return lambda f: ShaderFunction(f, name)
    return ShaderFunction(fn, name)


# --- loops ----------------------------------------------------------------------------------------


def loop(
    count: int,
    init: Any,
    body: Callable[..., Any],
    *,
    until: Callable[..., Any] | None = None,
    name: str = "loop",
    labels: Sequence[str] | None = None,
) -> Any:
    """A bounded loop carrying state, with optional early exit.

    ``body(i, *state)`` returns the next state (same types); ``until(i, *next_state)``, if given,
    returns a bool that ends the loop after that iteration. ``count`` must be a Python int: an
    unbounded loop cannot be expressed. Returns the final state (a tuple, or one value). ``labels``
    names the state values (default: the body's parameter names).
    """
    location = user_location()
    if isinstance(count, Value) or not isinstance(count, int) or isinstance(count, bool):
        raise LoopError("loop bound is not a compile-time constant", op="loop", label=name, location=location,
                        expected=f"a Python int in 1..{MAX_LOOP_COUNT}",
                        found=f"a graph value ({count.type})" if isinstance(count, Value) else repr(count))
    if not 1 <= count <= MAX_LOOP_COUNT:
        raise LoopError("loop bound out of range", op="loop", label=name, location=location,
                        expected=f"1..{MAX_LOOP_COUNT}", found=str(count))
    single = not isinstance(init, tuple | list)
    init_values = [init] if single else list(init)
    if not init_values:
        raise LoopError("a loop needs at least one state value", op="loop", label=name, location=location,
                        expected="init=(value, ...)", found="()")
    initial = []
    for v in init_values:
        if isinstance(v, bool):
            initial.append(constant(v, t.BOOL))
        elif isinstance(v, Value):
            initial.append(v)
        else:
            initial.append(_literal_like(v, t.FLOAT if not isinstance(v, list | tuple) else t.float_vector(len(v))))
    labels = list(labels) if labels is not None else _state_labels(body, len(initial), name)
    if len(labels) != len(initial):
        raise LoopError("loop labels do not match its state", op="loop", label=name, location=location,
                        expected=f"{len(initial)} labels", found=str(len(labels)))
    outer = _current_scope()
    _check_scope(initial, "loop")
    loop_id = next(_loop_ids)
    scope = _Scope("loop", outer, name)
    index = _counted(Node("loop_index", (), (loop_id,), t.INT, "i", location))
    states = tuple(
        _counted(Node("loop_state", (), (loop_id, k), v.type, labels[k], location)) for k, v in enumerate(initial)
    )
    _scopes.append(scope)
    try:
        result = body(Value(index, scope), *(Value(s, scope) for s in states))
        next_values = [result] if single and not isinstance(result, tuple | list) else list(result)
        if len(next_values) != len(states):
            raise LoopError("loop body returns the wrong number of state values", op="loop", label=name,
                            location=location, expected=str(len(states)), found=str(len(next_values)))
        next_nodes = []
        for k, (value, state) in enumerate(zip(next_values, states, strict=True)):
            value = _literal_like(value, state.type)
            if value.type != state.type:
                raise LoopError(f"loop state '{labels[k]}' changes type in the body", op="loop", label=name,
                                location=location, expected=str(state.type), found=str(value.type))
            _check_scope([value], "loop")
            next_nodes.append(value)
        stop_node = None
        if until is not None:
            stop = _literal_like(until(Value(index, scope), *next_nodes), t.BOOL)
            if stop.type != t.BOOL:
                raise LoopError("loop until= must return a bool", op="loop", label=name, location=location,
                                expected="bool", found=str(stop.type))
            _check_scope([stop], "loop")
            stop_node = stop.node
    finally:
        _scopes.pop()
    loop_body = LoopBody(loop_id, index, states, tuple(v.node for v in next_nodes), stop_node, tuple(labels))
    loop_node = _counted(Node("loop", tuple(v.node for v in initial), (count, loop_body), t.LOOP, name, location))
    outputs = tuple(
        Value(_counted(Node("loop_out", (loop_node,), (k,), s.type, labels[k], location)), outer)
        for k, s in enumerate(states)
    )
    return outputs[0] if single else outputs


def _state_labels(body: Callable[..., Any], count: int, name: str) -> list[str]:
    try:
        params = list(inspect.signature(body).parameters)
    except (TypeError, ValueError):
        params = []
    labels = params[1 : 1 + count]
    while len(labels) < count:
        labels.append(f"{name}_state{len(labels)}")
    return labels


# --- graphs ---------------------------------------------------------------------------------------


def trace_graph(
    fn: Callable[[], Any], name: str | None = None, tolerance: dict[str, float] | None = None
) -> Graph:
    """Run a zero-argument Python function with tracing on; its return value is the output colour."""
    graph_name = name or fn.__name__
    code = fn.__code__
    loc = SourceLocation(display_path(code.co_filename), code.co_firstlineno)
    if code.co_argcount:
        raise WatergraphError(f"graph '{graph_name}' takes parameters", location=loc,
                              expected="a function of no arguments (inputs come from wg.uniform/texture/builtins)",
                              found=f"{code.co_argcount} parameter(s)")
    scope = _Scope("graph", None, graph_name)
    start = _node_counter[0]
    _scopes.append(scope)
    try:
        result = fn()
    finally:
        _scopes.pop()
    if not isinstance(result, Value):
        raise WatergraphError(f"graph '{graph_name}' did not return a graph value", location=loc,
                              expected="a float, vec2, vec3 or vec4 value", found=type(result).__name__)
    out = result.type
    if out not in (t.FLOAT, t.VEC2, t.VEC3, t.VEC4):
        raise GraphTypeError(f"graph '{graph_name}' returns a {out}", op=result.node.op, label=result.node.label,
                             location=result.node.loc, expected="float, vec2, vec3 or vec4 (padded to RGBA)",
                             found=str(out))
    _scopes.append(scope)
    try:
        if out == t.FLOAT:
            result = _make("construct", [result, result, result, constant(1.0)], ("vec4",))
        elif out == t.VEC2:
            result = _make("construct", [result, constant(0.0), constant(1.0)], ("vec4",))
        elif out == t.VEC3:
            result = _make("construct", [result, constant(1.0)], ("vec4",))
    finally:
        _scopes.pop()
    return Graph(graph_name, result.node, inspect.getdoc(fn), loc, _node_counter[0] - start, dict(tolerance or {}))


def graph(fn: Callable[[], Any] | None = None, *, name: str | None = None,
          tolerance: dict[str, float] | None = None) -> Any:
    """Decorate a zero-argument function to trace it into a :class:`~watergraph.ir.Graph` right away."""
    if fn is None:
        return lambda f: trace_graph(f, name, tolerance)
    return trace_graph(fn, name, tolerance)
