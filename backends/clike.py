"""The expression and statement printer that GLSL and WGSL share; dialects override only what differs.

Parentheses come from one precedence table, so output has the fewest that keep the evaluation
order exactly as the graph says (floating-point ``a + (b + c)`` is never re-associated).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np

from watergraph.constants import constant_array
from watergraph.errors import TargetError
from watergraph.naming import comment_text
from watergraph.ops import OPS, evaluate_op
from watergraph.program import Expr, FunctionDef, Let, LoopStmt, Program, Temp, expr_nodes, make_stage
from watergraph.types import FLOAT, Type, vector_of
from watergraph.version import __version__

from .printer import StatementPrinter

PRIMARY = 16
UNARY = 15
MULTIPLICATIVE = 13
ADDITIVE = 12
RELATIONAL = 10
EQUALITY = 9
LOGICAL_AND = 5
LOGICAL_OR = 4
BITWISE = 3  # below everything: a bitwise operation inside another is always parenthesised (WGSL needs it)
CONDITIONAL = 2

BINARY_OPERATORS: dict[str, tuple[str, int]] = {
    "add": ("+", ADDITIVE),
    "sub": ("-", ADDITIVE),
    "mul": ("*", MULTIPLICATIVE),
    "div": ("/", MULTIPLICATIVE),
    "matmul": ("*", MULTIPLICATIVE),
    "lt": ("<", RELATIONAL),
    "le": ("<=", RELATIONAL),
    "gt": (">", RELATIONAL),
    "ge": (">=", RELATIONAL),
    "eq": ("==", EQUALITY),
    "ne": ("!=", EQUALITY),
    "and": ("&&", LOGICAL_AND),
    "or": ("||", LOGICAL_OR),
    "bit_and": ("&", BITWISE),
    "bit_or": ("|", BITWISE),
    "bit_xor": ("^", BITWISE),
    "shl": ("<<", BITWISE),
    "shr": (">>", BITWISE),
}
BIT_OPERATORS = frozenset({"bit_and", "bit_or", "bit_xor", "shl", "shr"})
ARITHMETIC = frozenset({"add", "sub", "mul", "div"})
VERTEX_ATTRIBUTES = ("vertex_position", "vertex_normal", "vertex_uv")
"""Builtins that are mesh attributes (vertex shader inputs), never uniforms."""
GBUFFER_BUILTINS = ("view_position", "view_normal", "world_position")
"""The surface builtins (``BUILTIN_STAGES`` "surface"): a full-screen pass reads each per pixel from
an RGBA32F G-buffer texture ``wg_<name>_map`` (xyz) that the renderer provides."""
SAME_NAME_CALLS = (
    "abs sign floor ceil fract min max clamp mix step smoothstep sqrt pow exp exp2 log log2 sin cos tan asin acos "
    "length distance dot cross normalize reflect refract transpose"
).split()


PER_PIXEL_BUILTINS = ("screen_uv", "frag_coord", *GBUFFER_BUILTINS)
"""Builtins a fragment shader computes per pixel (from its position, or a G-buffer), never uniforms."""


def per_pixel_builtins(program: Program) -> list[str]:
    return [b for b in program.builtins if b in PER_PIXEL_BUILTINS]


def uniform_builtins(program: Program) -> list[str]:
    """Builtins passed as uniforms; resolution is always present (screen_uv needs it)."""
    names = {b for b in program.builtins if b not in PER_PIXEL_BUILTINS and b not in VERTEX_ATTRIBUTES}
    names.add("resolution")
    return sorted(names)


def format_float(value: float) -> str:
    """The shortest decimal that reads back as the same float32, always with a '.' or exponent."""
    f = np.float32(value)
    if abs(f) != 0 and (abs(f) >= 1e7 or abs(f) < 1e-4):
        text = np.format_float_scientific(f, unique=True, trim="0", exp_digits=1)
        mantissa, exponent = text.split("e")
        if mantissa.endswith("."):
            mantissa += "0"
        return f"{mantissa}e{exponent}"
    text = np.format_float_positional(f, unique=True, trim="0")
    return text + "0" if text.endswith(".") else text


def arithmetic_operand(operand: Expr, other: Expr) -> Expr:
    """A splat next to a vector prints as its scalar: ``v * 2.0`` rather than ``v * vec3(2.0)`` (and
    ``u * 5u`` for integer vectors; bit operations keep their vectors, as WGSL requires).

    Every target accepts vector-scalar arithmetic (GLSL, WGSL and TSL alike), so this is spelling only.
    """
    if other.type.kind != "vector" or operand.type.scalar not in ("float", "int", "uint"):
        return operand
    if operand.op == "splat":
        return operand.args[0]
    if operand.op == "const" and operand.type.kind == "vector" and len(set(operand.attrs[0])) == 1:
        return Expr("const", (), ((operand.attrs[0][0],),), vector_of(operand.type.scalar, 1))
    return operand


def int_literal_text(value: int, target: str) -> str:
    """A 32-bit int literal; a larger constant is refused here rather than by the target's compiler."""
    number = int(value)
    if not -(2**31) <= number <= 2**31 - 1:
        raise TargetError(f"integer constant out of range for {target}", op="const",
                          expected="-2147483648..2147483647 (32-bit int)",
                          found=str(number) if len(str(number)) <= 40 else f"{len(str(number))} digits")
    if number == -(2**31):
        return "(-2147483647 - 1)"  # the literal 2147483648 itself does not fit
    return str(number)


def arithmetic_operands(left: Expr, right: Expr) -> tuple[Expr, Expr]:
    """Both operands of a vector operation, at most one of them spelled as a scalar.

    ``vec2(-2.0) + vec2(-2.0)`` must not print as ``-2.0 + -2.0``: that is a float, and the value
    would change type. The right operand is shortened only if the left is still a vector."""
    new_left = arithmetic_operand(left, right)
    return new_left, arithmetic_operand(right, new_left)



def literals_only(e: Expr) -> bool:
    """Whether ``e`` is made of literals and value ops only (no call, read or input): what WGSL (and
    a driver after it, or three) evaluates early, and :func:`literal_value` can."""
    return all(_evaluable(node) for node in expr_nodes(e))


def _evaluable(node: Expr) -> bool:
    if not node.args:
        return node.op == "const"
    spec = OPS.get(node.op)
    return node.op != "call" and spec is not None and spec.numpy is not None


def literal_value(e: Expr) -> np.ndarray:
    """The value of an expression of :func:`literals_only`, by the op table's NumPy semantics (the
    reference's), in the evaluator's layout."""
    if e.op == "const":
        return constant_array(e.type, e.attrs[0])
    return evaluate_op(e.op, [literal_value(a) for a in e.args], e.attrs, tuple(a.type for a in e.args))

WRAPPING_INTEGER_OPS = frozenset({"add", "sub", "mul", "neg", "shl", "shr"})


def wrapped_integer_literal(e: Expr) -> tuple[Any, ...] | None:
    """The value of an integer add, sub, mul, negation or shift of literals only, by the reference's
    semantics (two's complement, as every GPU computes at run time); None for anything else. WGSL
    evaluates such an expression when the shader is created and refuses one that overflows, where a
    run-time value would wrap: ``vec3u(vec3i(-5, -4, 7)) << vec3u(3u)`` shifts out set bits ("<<
    operation overflowed", fuzz seed 601556 with the passes off); three's WGSL for TSL spells it alike."""
    if e.op not in WRAPPING_INTEGER_OPS or e.type.scalar not in ("int", "uint") or not literals_only(e):
        return None
    return tuple(v.item() for v in literal_value(e).reshape(-1))


class CLikeEmitter(StatementPrinter):
    """Prints one Program as a C-like shading language. Subclasses set the dialect tables."""

    target: ClassVar[str] = ""
    file_suffix: ClassVar[str] = ""
    conventions: ClassVar[dict[str, str]] = {}
    type_names: ClassVar[dict[str, str]] = {}
    calls: ClassVar[dict[str, str]] = {}

    def __init__(self, program: Program) -> None:
        self.program = program
        self.helpers: dict[str, str] = {}
        self.special: dict[str, Callable[[Expr], tuple[str, int]]] = {
            "const": self.print_const,
            "uniform": lambda e: (self.uniform_ref(e.attrs[0]), PRIMARY),
            "builtin": lambda e: (self.builtin_ref(e.attrs[0]), PRIMARY),
            "texture": lambda e: (self.texture_ref(e), PRIMARY),
            "ref": lambda e: (e.temp.name if e.temp else "?", PRIMARY),
            "call": lambda e: (f"{e.attrs[0].name}({', '.join(self.expr(a) for a in e.args)})", PRIMARY),
            "swizzle": self.print_swizzle,
            "splat": lambda e: (f"{self.type_name(e.type)}({self.expr(e.args[0])})", PRIMARY),
            "construct": lambda e: (f"{self.type_name(e.type)}({', '.join(self.expr(a) for a in e.args)})", PRIMARY),
            "matrix": lambda e: (f"{self.type_name(e.type)}({', '.join(self.expr(a) for a in e.args)})", PRIMARY),
            "neg": self.print_neg,
            "not": lambda e: (f"!{self.expr(e.args[0], UNARY)}", UNARY),
            "bit_not": lambda e: (f"~{self.expr(e.args[0], UNARY)}", UNARY),
            "to_uint": self.print_conversion,
            "float_bits_to_uint": self.print_bitcast,
            "uint_bits_to_float": self.print_bitcast,
            "select": self.print_select,
            "mod": self.print_mod,
            "atan2": self.print_atan2,
            "saturate": self.print_saturate,
            "inversesqrt": self.print_inversesqrt,
            "to_float": self.print_conversion,
            "to_int": self.print_conversion,
            "sample": self.print_sample,
            "sample_level": self.print_sample,
            "load": self.print_load,
            "texture_size": self.print_texture_size,
            "view_from_depth": self.print_view_from_depth,
            "varying": lambda e: (self.varying_ref(e.attrs[0]), PRIMARY),
            "index": self.print_index,
        }

    # --- the coverage contract (tests/test_backend_coverage.py) -----------------------------------

    @classmethod
    def implemented_ops(cls) -> set[str]:
        """Every op this emitter can print (the coverage test compares it with the op table)."""
        color = Expr("const", (), ((1.0,),), FLOAT)
        probe = cls(Program("probe", [make_stage("fragment", [], {"color": color}, [])], [], [], [], None, None))
        return set(BINARY_OPERATORS) | set(cls.calls) | set(probe.special) | {
            "param", "loop_index", "loop_state", "loop", "loop_out"}

    # --- dialect hooks -----------------------------------------------------------------------------

    def type_name(self, type_: Type) -> str:
        if type_.kind == "array":
            return self.array_type_name(type_)
        try:
            return self.type_names[type_.name]
        except KeyError:
            raise TargetError(f"type {type_} has no {self.target} spelling", expected="a value type",
                              found=str(type_)) from None

    def array_type_name(self, type_: Type) -> str:
        """A uniform array's declared type (GLSL ``vec4[16]``)."""
        assert type_.element is not None
        return f"{self.type_name(type_.element)}[{type_.size}]"

    def array_element_suffix(self, type_: Type) -> str:
        """What follows ``array[i]`` to read the element (WGSL reads padded vec4 slots)."""
        return ""

    def print_index(self, e: Expr) -> tuple[str, int]:
        """``array[i]`` with i clamped to the array: a constant is clamped here, a value by ``clamp``."""
        array, index = e.args
        last = array.type.size - 1
        if index.op == "const":
            position = self.int_literal(min(max(int(index.attrs[0][0]), 0), last))
        else:
            position = f"clamp({self.expr(index)}, 0, {last})"
        return f"{self.expr(array, PRIMARY)}[{position}]{self.array_element_suffix(array.type)}", PRIMARY

    def float_literal(self, value: float) -> str:
        return format_float(value)

    def int_literal(self, value: int) -> str:
        return int_literal_text(value, self.target)

    def uniform_ref(self, name: str) -> str:
        return name

    def texture_ref(self, texture: Expr) -> str:
        """The variable of a texture input (GLSL: its name, which renderers bind by)."""
        return texture.attrs[0]

    def builtin_ref(self, name: str) -> str:
        return f"wg_{name}"

    def varying_ref(self, index: int) -> str:
        """A varying read in the fragment stage (its name is global, from the namer)."""
        assert self.program.vertex is not None
        return self.program.vertex.varyings[index].name

    def let_statement(self, name: str, type_: Type, value: str) -> str:
        raise NotImplementedError

    def var_statement(self, name: str, type_: Type, value: str) -> str:
        raise NotImplementedError

    def loop_header(self, index: str, count: int) -> str:
        raise NotImplementedError

    def print_select(self, e: Expr) -> tuple[str, int]:
        raise NotImplementedError

    def print_mod(self, e: Expr) -> tuple[str, int]:
        raise NotImplementedError

    def print_atan2(self, e: Expr) -> tuple[str, int]:
        raise NotImplementedError

    def print_saturate(self, e: Expr) -> tuple[str, int]:
        raise NotImplementedError

    def print_inversesqrt(self, e: Expr) -> tuple[str, int]:
        raise NotImplementedError

    def print_conversion(self, e: Expr) -> tuple[str, int]:
        return f"{self.type_name(e.type)}({self.expr(e.args[0])})", PRIMARY

    def print_sample(self, e: Expr) -> tuple[str, int]:
        raise NotImplementedError

    def print_load(self, e: Expr) -> tuple[str, int]:
        raise NotImplementedError

    def print_texture_size(self, e: Expr) -> tuple[str, int]:
        raise NotImplementedError

    def print_view_from_depth(self, e: Expr) -> tuple[str, int]:
        raise NotImplementedError

    # --- expressions -------------------------------------------------------------------------------

    def expr(self, e: Expr, context: int = 0) -> str:
        text, precedence = self.print_expr(e)
        return f"({text})" if precedence < context else text

    def print_expr(self, e: Expr) -> tuple[str, int]:
        handler = self.special.get(e.op)
        if handler is not None:
            return handler(e)
        if e.op in BINARY_OPERATORS:
            return self.print_binary(e)
        name = self.calls.get(e.op)
        if name is None:
            raise TargetError(f"op '{e.op}' cannot be expressed in {self.target}", op=e.op, label=e.label,
                              location=e.loc, expected=f"an op {self.target} implements",
                              found=OPS[e.op].doc if e.op in OPS else e.op)
        return f"{name}({', '.join(self.expr(a) for a in e.args)})", PRIMARY

    def print_binary(self, e: Expr) -> tuple[str, int]:
        symbol, precedence = BINARY_OPERATORS[e.op]
        left, right = e.args
        if e.op in ARITHMETIC:
            left, right = arithmetic_operands(left, right)
        if e.op in BIT_OPERATORS:  # operands are unary expressions in WGSL's grammar: parenthesise the rest
            right_text = self.shift_amount(right) if e.op in ("shl", "shr") else self.expr(right, UNARY)
            return f"{self.expr(left, UNARY)} {symbol} {right_text}", precedence
        return f"{self.expr(left, precedence)} {symbol} {self.expr(right, precedence + 1)}", precedence

    def shift_amount(self, amount: Expr) -> str:
        return self.expr(amount, UNARY)

    def print_bitcast(self, e: Expr) -> tuple[str, int]:
        name = "floatBitsToUint" if e.op == "float_bits_to_uint" else "uintBitsToFloat"
        return f"{name}({self.expr(e.args[0])})", PRIMARY

    def print_neg(self, e: Expr) -> tuple[str, int]:
        inner = self.expr(e.args[0], PRIMARY)
        return f"-{inner}", UNARY

    def print_swizzle(self, e: Expr) -> tuple[str, int]:
        letters = "".join("xyzw"[i] for i in e.attrs[0])
        return f"{self.expr(e.args[0], PRIMARY)}.{letters}", PRIMARY

    def print_const(self, e: Expr) -> tuple[str, int]:
        values = e.attrs[0]
        type_ = e.type
        for v in values:
            if isinstance(v, float) and not np.isfinite(v):
                raise TargetError(f"a non-finite constant ({v}) cannot be written in {self.target}",
                                  op="const", label=e.label, location=e.loc,
                                  expected="a finite float", found=str(v))
        if type_.kind == "scalar":
            return self.scalar_literal(type_, values[0])
        scalar = vector_of(type_.scalar, 1)
        parts = [self.scalar_literal(scalar, v)[0] for v in values]
        if type_.kind == "vector" and len(set(values)) == 1:
            parts = parts[:1]
        return f"{self.type_name(type_)}({', '.join(parts)})", PRIMARY

    def scalar_literal(self, type_: Type, value: Any) -> tuple[str, int]:
        if type_.scalar == "bool":
            return ("true" if value else "false"), PRIMARY
        if type_.scalar == "int":
            text = self.int_literal(int(value))
        elif type_.scalar == "uint":
            text = f"{int(value)}u"
        else:
            text = self.float_literal(float(value))
        return text, (UNARY if text.startswith("-") else PRIMARY)

    # --- statements --------------------------------------------------------------------------------

    def let_line(self, stmt: Let) -> str:
        return self.let_statement(stmt.temp.name, stmt.temp.type, self.expr(stmt.value))

    def state_declaration(self, state: Temp, init: Expr) -> str:
        return self.var_statement(state.name, state.type, self.expr(init))

    def loop_open(self, stmt: LoopStmt) -> str:
        return self.loop_header(stmt.index.name, stmt.count)

    def state_update(self, state: Temp, update: Expr) -> str:
        return f"{state.name} = {self.expr(update)};"

    def loop_exit(self, stop: Expr) -> list[tuple[int, str]]:
        return [(0, f"if ({self.expr(stop)}) {{"), (1, "break;"), (0, "}")]

    def loop_close(self) -> str:
        return "}"

    def function_lines(self, function: FunctionDef) -> list[str]:
        body = self.block(function.body, 1)
        return [*body, f"{self.indent_unit}return {self.expr(function.result)};"]

    # --- shared facts for templates ----------------------------------------------------------------

    def header_lines(self) -> list[str]:
        program = self.program
        origin = f" from {program.loc}" if program.loc else ""
        lines = [
            f"watergraph {__version__}: graph '{program.name}'{origin}",
            f"target: {self.target}. Generated code: edit the Python graph, not this file.",
        ]
        if program.doc:
            lines.append(program.doc.strip().splitlines()[0])
        return [comment_text(line) for line in lines]
