"""The ``js`` target: a plain, dependency-free ES module of CPU-evaluable ``@wg.function`` s, and its ``.d.ts``.

For a game loop, a physics step or a server: the same functions the shaders use, over numbers.

* **Arithmetic: float64.** Every operation is JavaScript's double arithmetic, ``Math.*`` for the
  transcendental functions; constants are the exact float32 values of the graph, written as
  doubles. So each operation is at least as accurate as the float32 targets' (which round every
  result to 24 bits); the js result differs from a float32 target by that target's rounding, not by
  its own: for the Gerstner height at |x|, |z| <= 2 km and t <= 1 h the difference measured against
  ``watergraph.sample`` is below 1e-4 m (``tests/test_js_target.py``).
* **Integers: 32 bits, as on the GPU.** ``int`` and ``uint`` arithmetic wraps (``(a + b) | 0``,
  ``Math.imul(a, b) >>> 0``), bit operations and shifts are JavaScript's 32-bit ones (``>>>`` for a
  uint's right shift), division truncates toward zero, and ``floatBitsToUint`` reads the bits of the
  value rounded to float32 (a ``Float32Array``), so a GLSL hash gives the same bits here.
* **Calling convention.** ``float``, ``int`` and ``uint`` are numbers, ``bool`` is a boolean, ``vecN`` /
  ``ivecN`` / ``uvecN`` are arrays of N numbers (``[x, y, z]``), ``matN`` an array of N columns, each an array
  of N numbers (GLSL's ``m[col][row]``). Results are new arrays; arguments are never modified.
* Each exported name is the function's identifier from the namer (the same as in the shaders).
* **Types.** The ``.d.ts`` declares each export over tuple types (``Vec3 = [number, number, number]``);
  the module itself passes ``tsc --strict --checkJs``: the same tuples as ``@typedef`` s, a JSDoc type
  on every function, helper and array-valued local (tests/test_checkjs.py).

A function that reads a texture, a uniform or a builtin is refused (:func:`.cpu_sample.cpu_program`).
"""

from __future__ import annotations

import re
from typing import Any, ClassVar

from watergraph.errors import TargetError
from watergraph.ir import Graph, Node, bundle_roots
from watergraph.naming import comment_text
from watergraph.passes import compile_graph
from watergraph.program import Expr, FunctionDef, Program
from watergraph.types import Type
from watergraph.version import __version__

from .clike import BINARY_OPERATORS, CONDITIONAL, PRIMARY, UNARY, CLikeEmitter
from .cpu_sample import CPU_KEEPS_FUNCTIONS, NOT_ON_CPU, TracedFunction, refuse_non_cpu
from .packing_helpers import JS_HALF, JS_HALF_SUPPORT, JS_INVERSE, PACKING_OPS, js_helper

CONVENTIONS = {
    "arithmetic": "float64 (JavaScript numbers); constants are the graph's float32 values",
    "vectors": "arrays [x, y, z]; matrices arrays of columns",
    "mod": "x - y * Math.floor(x / y)",
    "atan2": "Math.atan2(y, x)",
    "select": "cond ? a : b",
}
# Scalar formulas over operand names a, b, c. Those that name an operand twice are helpers (wg_<op>).
SCALAR = {
    "add": "a + b", "sub": "a - b", "mul": "a * b", "div": "a / b", "neg": "-a",
    "abs": "Math.abs(a)", "sign": "Math.sign(a)", "floor": "Math.floor(a)", "ceil": "Math.ceil(a)",
    "fract": "a - Math.floor(a)", "mod": "a - b * Math.floor(a / b)", "min": "Math.min(a, b)",
    "max": "Math.max(a, b)", "clamp": "Math.min(Math.max(a, b), c)", "saturate": "Math.min(Math.max(a, 0), 1)",
    "mix": "a * (1 - c) + b * c", "step": "b < a ? 0 : 1",
    "smoothstep": "((t) => t * t * (3 - 2 * t))(Math.min(Math.max((c - a) / (b - a), 0), 1))",
    "sqrt": "Math.sqrt(a)", "inversesqrt": "1 / Math.sqrt(a)", "pow": "Math.pow(a, b)", "exp": "Math.exp(a)",
    "exp2": "Math.pow(2, a)", "log": "Math.log(a)", "log2": "Math.log2(a)", "sin": "Math.sin(a)",
    "cos": "Math.cos(a)", "tan": "Math.tan(a)", "asin": "Math.asin(a)", "acos": "Math.acos(a)",
    "atan2": "Math.atan2(a, b)",
}
MATH_CALLS = {"abs", "sign", "floor", "ceil", "min", "max", "sqrt", "pow", "exp", "log", "log2", "sin", "cos", "tan",
              "asin", "acos", "atan2"}
GEOMETRY = {
    "dot": ("(a, b) => {sum}", "a[{i}] * b[{i}]"),
    "length": ("(a) => Math.sqrt({sum})", "a[{i}] * a[{i}]"),
    "distance": ("(a, b) => Math.sqrt({sum})", "(a[{i}] - b[{i}]) * (a[{i}] - b[{i}])"),
}
TS_TYPES = {"float": "number", "int": "number", "uint": "number", "bool": "boolean", "vec2": "Vec2", "vec3": "Vec3",
            "vec4": "Vec4", "ivec2": "Vec2", "ivec3": "Vec3", "ivec4": "Vec4", "uvec2": "Vec2", "uvec3": "Vec3",
            "uvec4": "Vec4", "mat2": "Mat2", "mat3": "Mat3", "mat4": "Mat4"}
# 32-bit integer formulas (int, uint), where they differ from the float ones: GPU integers wrap.
INTEGER = {
    "int": {"add": "(a + b) | 0", "sub": "(a - b) | 0", "mul": "Math.imul(a, b)", "div": "Math.trunc(a / b) | 0",
            "neg": "-a | 0", "bit_and": "a & b", "bit_or": "a | b", "bit_xor": "a ^ b", "bit_not": "~a",
            "shl": "a << b", "shr": "a >> b"},
    "uint": {"add": "(a + b) >>> 0", "sub": "(a - b) >>> 0", "mul": "Math.imul(a, b) >>> 0",
             "div": "Math.trunc(a / b) >>> 0", "neg": "-a >>> 0", "bit_and": "(a & b) >>> 0",
             "bit_or": "(a | b) >>> 0", "bit_xor": "(a ^ b) >>> 0", "bit_not": "~a >>> 0", "shl": "(a << b) >>> 0",
             "shr": "a >>> b"},
}
CONVERSION = {  # (to, from scalar kind) -> formula over a
    ("int", "float"): "Math.trunc(a) | 0", ("int", "uint"): "a | 0", ("int", "bool"): "a ? 1 : 0",
    ("uint", "float"): "Math.trunc(Math.max(a, 0)) >>> 0", ("uint", "int"): "a >>> 0", ("uint", "bool"): "a ? 1 : 0",
    ("float", "int"): "a", ("float", "uint"): "a", ("float", "bool"): "a ? 1 : 0",
}
BIT_CASTS = {
    "float_bits_to_uint": "(a) => { wg_f32[0] = a; return wg_u32[0]; }",
    "uint_bits_to_float": "(a) => { wg_u32[0] = a; return wg_f32[0]; }",
}
TYPE_ALIASES = [("Vec2", "[number, number]"), ("Vec3", "[number, number, number]"),
                ("Vec4", "[number, number, number, number]"), ("Mat2", "[Vec2, Vec2]"), ("Mat3", "[Vec3, Vec3, Vec3]"),
                ("Mat4", "[Vec4, Vec4, Vec4, Vec4]")]
"""The tuple types of ``vecN`` / ``matN`` values: ``export type`` in the ``.d.ts``, ``@typedef`` in the
module, whose JSDoc types every function, helper and array-valued local (``tsc --checkJs``)."""


def vec(size: int) -> str:
    return f"Vec{size}"


def mat(size: int) -> str:
    return f"Mat{size}"


class JsEmitter(CLikeEmitter):
    """Prints the functions of a CPU Program as JavaScript over numbers and arrays."""

    target: ClassVar[str] = "js"
    file_suffix: ClassVar[str] = ".js"
    conventions: ClassVar[dict[str, str]] = CONVENTIONS
    calls: ClassVar[dict[str, str]] = {}

    def __init__(self, program: Program) -> None:
        super().__init__(program)
        for op in ("abs", "sign", "floor", "ceil", "fract", "min", "max", "clamp", "mix", "step", "smoothstep",
                   "sqrt", "pow", "exp", "exp2", "log", "log2", "sin", "cos", "tan", "asin", "acos", "length",
                   "distance", "dot", "cross", "normalize", "reflect", "refract", "transpose"):
            self.special[op] = self.print_call
        for op in ("splat", "construct", "matrix"):
            self.special[op] = self.print_array
        self.special["matmul"] = self.print_matmul
        for op in NOT_ON_CPU:
            self.special[op] = self.print_refused
        for op in ("bit_not", "float_bits_to_uint", "uint_bits_to_float"):
            self.special[op] = self.print_integer
        for op in (*PACKING_OPS, "inverse"):
            self.special[op] = self.print_packing

    def type_name(self, type_: Type) -> str:
        return TS_TYPES[type_.name]

    # --- statements --------------------------------------------------------------------------------

    def typed(self, type_: Type) -> str:
        """A JSDoc type for an array-valued local (an array literal alone would be ``number[]``)."""
        name = TS_TYPES.get(type_.name) if type_.kind in ("vector", "matrix") else None
        return f"/** @type {{{name}}} */ " if name else ""

    def let_statement(self, name: str, type_: Type, value: str) -> str:
        return f"{self.typed(type_)}const {name} = {value};"

    def var_statement(self, name: str, type_: Type, value: str) -> str:
        return f"{self.typed(type_)}let {name} = {value};"

    def loop_header(self, index: str, count: int) -> str:
        return f"for (let {index} = 0; {index} < {count}; ++{index}) {{"

    # --- helpers -----------------------------------------------------------------------------------

    def helper(self, name: str, text: str, signature: str) -> str:
        """``const name = text;``, typed by ``signature`` (a TypeScript function type) for ``--checkJs``."""
        self.helpers.setdefault(name, f"/** @type {{{signature}}} */\nconst {name} = {text};")
        return name

    def elementwise(self, op: str, args: tuple[Expr, ...], result: Type, formula: str = "") -> str:
        """``op`` applied per component (scalar operands repeat), as a helper call."""
        integer = INTEGER.get(result.scalar, {}).get(op)
        formula = formula or integer or SCALAR[op]
        if integer or op not in SCALAR:
            op = f"{result.scalar}_{op}"  # the helper's name says which semantics it has
        if result.kind != "vector" and integer:  # each integer formula names each operand once: inline it
            return f"({_substitute(formula, [self.expr(a, PRIMARY) for a in args] + ['', ''])})"
        if result.kind != "vector":
            if op in MATH_CALLS:
                return f"Math.{op}({', '.join(self.expr(a) for a in args)})"
            params = ", ".join(f"{'abc'[i]}: number" for i in range(len(args)))
            name = self.helper(f"wg_{op}", f"({', '.join('abc'[: len(args)])}) => {formula}", f"({params}) => number")
            return f"{name}({', '.join(self.expr(a) for a in args)})"
        kinds = "".join("v" if a.type.kind == "vector" else "s" for a in args)
        components = []
        for i in range(result.size):
            names = [f"{'abc'[k]}[{i}]" if kind == "v" else "abc"[k] for k, kind in enumerate(kinds)]
            components.append(_substitute(formula, names))
        params = ", ".join(f"{'abc'[i]}: {vec(result.size) if kind == 'v' else 'number'}"
                           for i, kind in enumerate(kinds))
        name = self.helper(f"wg_{op}{result.size}_{kinds}",
                           f"({', '.join('abc'[: len(args)])}) => [{', '.join(components)}]",
                           f"({params}) => {vec(result.size)}")
        return f"{name}({', '.join(self.expr(a) for a in args)})"

    # --- expressions -------------------------------------------------------------------------------

    def print_refused(self, e: Expr) -> tuple[str, int]:
        raise TargetError(f"'{e.op}' cannot run on the CPU (js)", op=e.op, label=e.label, location=e.loc,
                          expected="math on function parameters", found=NOT_ON_CPU[e.op])

    def print_integer(self, e: Expr) -> tuple[str, int]:
        """bit_not and the bit casts (their own helpers; the casts share one Float32Array)."""
        if e.op not in BIT_CASTS:
            return self.elementwise(e.op, e.args, e.type), PRIMARY
        self.helpers.setdefault("wg_f32", "const wg_f32 = new Float32Array(1);")
        self.helpers.setdefault("wg_u32", "const wg_u32 = new Uint32Array(wg_f32.buffer);")
        cast = self.helper(f"wg_{e.op}", BIT_CASTS[e.op], "(a: number) => number")
        if e.type.kind == "vector":
            n = e.type.size
            name = self.helper(f"wg_{e.op}{n}", f"(v) => [{', '.join(f'{cast}(v[{i}])' for i in range(n))}]",
                               f"(v: {vec(n)}) => {vec(n)}")
            return f"{name}({self.expr(e.args[0])})", PRIMARY
        return f"{cast}({self.expr(e.args[0])})", PRIMARY

    def print_packing(self, e: Expr) -> tuple[str, int]:
        """The packing builtins and the matrix inverse, as helpers (packing_helpers.py)."""
        if e.op == "inverse":
            n = e.type.size
            general = self.helper("wg_inverse", JS_INVERSE, "(m: number[][]) => number[][]")
            # the general helper's number[][] is the matN tuple it was given the shape of
            name = self.helper(f"wg_inverse{n}", f"(m) => /** @type {{{mat(n)}}} */ (/** @type {{unknown}} */ "
                               f"({general}(m)))", f"(m: {mat(n)}) => {mat(n)}")
        else:
            if e.op in JS_HALF:
                self.helpers.setdefault("wg_f32", "const wg_f32 = new Float32Array(1);")
                self.helpers.setdefault("wg_u32", "const wg_u32 = new Uint32Array(wg_f32.buffer);")
                for support, text in JS_HALF_SUPPORT.items():
                    self.helper(support, text, "(a: number) => number")
            argument = e.args[0].type
            given = vec(argument.size) if argument.kind == "vector" else "number"
            returned = vec(e.type.size) if e.type.kind == "vector" else "number"
            name = self.helper(f"wg_{e.op}", js_helper(e.op), f"(a: {given}) => {returned}")
        return f"{name}({self.expr(e.args[0])})", PRIMARY

    def print_index(self, e: Expr) -> tuple[str, int]:
        """``array[i]`` clamped like every target. Only a uniform holds an array, and the CPU refuses
        uniforms, so in practice this runs when a future array parameter reaches the CPU."""
        array, index = e.args
        last = array.type.size - 1
        if index.op == "const":
            position = str(min(max(int(index.attrs[0][0]), 0), last))
        else:
            position = f"Math.min(Math.max({self.expr(index)}, 0), {last})"
        return f"{self.expr(array, PRIMARY)}[{position}]", PRIMARY

    def print_binary(self, e: Expr) -> tuple[str, int]:
        if e.type.scalar in INTEGER and e.op in INTEGER[e.type.scalar]:
            return self.elementwise(e.op, e.args, e.type), PRIMARY
        if e.op in ("add", "sub", "mul", "div") and (e.type.kind == "vector"):
            return self.elementwise(e.op, e.args, e.type), PRIMARY
        if e.op == "div" and e.type.scalar == "int":
            return f"Math.trunc({self.expr(e.args[0])} / {self.expr(e.args[1])})", PRIMARY
        if e.op in ("eq", "ne"):
            symbol = "===" if e.op == "eq" else "!=="
            _, precedence = BINARY_OPERATORS[e.op]
            return f"{self.expr(e.args[0], precedence)} {symbol} {self.expr(e.args[1], precedence + 1)}", precedence
        return super().print_binary(e)

    def print_neg(self, e: Expr) -> tuple[str, int]:
        if e.type.kind == "vector" or e.type.scalar in INTEGER:
            return self.elementwise("neg", e.args, e.type), PRIMARY
        return f"-{self.expr(e.args[0], PRIMARY)}", UNARY

    def print_call(self, e: Expr) -> tuple[str, int]:
        op = e.op
        size = e.args[0].type.size
        if op in GEOMETRY:
            template, term = GEOMETRY[op]
            total = " + ".join(term.format(i=i) for i in range(size))
            params = ", ".join(f"{n}: {vec(size)}" for n in "ab"[: len(e.args)])
            name = self.helper(f"wg_{op}{size}", template.format(sum=total), f"({params}) => number")
            return f"{name}({', '.join(self.expr(a) for a in e.args)})", PRIMARY
        if op == "normalize":
            length = self.helper(f"wg_length{size}", GEOMETRY["length"][0].format(
                sum=" + ".join(GEOMETRY["length"][1].format(i=i) for i in range(size))), f"(a: {vec(size)}) => number")
            parts = ", ".join(f"a[{i}] / n" for i in range(size))
            name = self.helper(f"wg_normalize{size}", f"(a) => {{ const n = {length}(a); return [{parts}]; }}",
                               f"(a: {vec(size)}) => {vec(size)}")
            return f"{name}({self.expr(e.args[0])})", PRIMARY
        if op == "cross":
            name = self.helper("wg_cross", "(a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], "
                                           "a[0] * b[1] - a[1] * b[0]]", "(a: Vec3, b: Vec3) => Vec3")
            return f"{name}({self.expr(e.args[0])}, {self.expr(e.args[1])})", PRIMARY
        if op == "reflect":
            dot = self._dot(size)
            parts = ", ".join(f"i[{k}] - 2 * d * n[{k}]" for k in range(size))
            name = self.helper(f"wg_reflect{size}", f"(i, n) => {{ const d = {dot}(n, i); return [{parts}]; }}",
                               f"(i: {vec(size)}, n: {vec(size)}) => {vec(size)}")
            return f"{name}({self.expr(e.args[0])}, {self.expr(e.args[1])})", PRIMARY
        if op == "refract":
            dot = self._dot(size)
            parts = ", ".join(f"k < 0 ? 0 : eta * i[{j}] - (eta * c + Math.sqrt(k)) * n[{j}]" for j in range(size))
            name = self.helper(f"wg_refract{size}", f"(i, n, eta) => {{ const c = {dot}(n, i); "
                                                    f"const k = 1 - eta * eta * (1 - c * c); return [{parts}]; }}",
                               f"(i: {vec(size)}, n: {vec(size)}, eta: number) => {vec(size)}")
            return f"{name}({', '.join(self.expr(a) for a in e.args)})", PRIMARY
        if op == "transpose":
            n = e.type.size
            columns = ", ".join("[" + ", ".join(f"m[{r}][{c}]" for r in range(n)) + "]" for c in range(n))
            name = self.helper(f"wg_transpose{n}", f"(m) => [{columns}]", f"(m: {mat(n)}) => {mat(n)}")
            return f"{name}({self.expr(e.args[0])})", PRIMARY
        return self.elementwise(op, e.args, e.type), PRIMARY

    def _dot(self, size: int) -> str:
        return self.helper(f"wg_dot{size}", GEOMETRY["dot"][0].format(
            sum=" + ".join(GEOMETRY["dot"][1].format(i=i) for i in range(size))),
            f"(a: {vec(size)}, b: {vec(size)}) => number")

    def print_matmul(self, e: Expr) -> tuple[str, int]:
        a, b = e.args
        if a.type.kind == "matrix" and b.type.kind == "matrix":
            n = a.type.size
            columns = ", ".join("[" + ", ".join(" + ".join(f"a[{k}][{r}] * b[{c}][{k}]" for k in range(n))
                                                for r in range(n)) + "]" for c in range(n))
            name = self.helper(f"wg_matmul{n}_mm", f"(a, b) => [{columns}]", f"(a: {mat(n)}, b: {mat(n)}) => {mat(n)}")
        elif a.type.kind == "matrix":
            n = a.type.size
            rows = ", ".join(" + ".join(f"m[{c}][{r}] * v[{c}]" for c in range(n)) for r in range(n))
            name = self.helper(f"wg_matmul{n}_mv", f"(m, v) => [{rows}]", f"(m: {mat(n)}, v: {vec(n)}) => {vec(n)}")
        else:
            n = b.type.size
            columns = ", ".join(" + ".join(f"v[{r}] * m[{c}][{r}]" for r in range(n)) for c in range(n))
            name = self.helper(f"wg_matmul{n}_vm", f"(v, m) => [{columns}]", f"(v: {vec(n)}, m: {mat(n)}) => {vec(n)}")
        return f"{name}({self.expr(a)}, {self.expr(b)})", PRIMARY

    def print_array(self, e: Expr) -> tuple[str, int]:
        if e.op == "splat":
            value = self.expr(e.args[0])
            name = self.helper(f"wg_splat{e.type.size}", f"(a) => [{', '.join(['a'] * e.type.size)}]",
                               f"(a: number) => {vec(e.type.size)}")
            return f"{name}({value})", PRIMARY
        parts = [self.expr(a) if a.type.kind != "vector" or e.op == "matrix" else f"...{self.spread(a)}"
                 for a in e.args]
        return f"[{', '.join(parts)}]", PRIMARY

    def spread(self, operand: Expr) -> str:
        """A vector operand spread into a constructor. A choice between array literals is passed through
        a typed identity (``wg_tuple3``): spread as it is, TypeScript would type its literals
        ``number[]`` and the constructed value would not be a ``Vec4`` (``--checkJs``)."""
        if operand.op != "select":
            return self.expr(operand, PRIMARY)
        size = operand.type.size
        name = self.helper(f"wg_tuple{size}", "(a) => a", f"(a: {vec(size)}) => {vec(size)}")
        return f"{name}({self.expr(operand)})"

    def print_swizzle(self, e: Expr) -> tuple[str, int]:
        indices = e.attrs[0]
        source = self.expr(e.args[0], PRIMARY)
        if len(indices) == 1:
            return f"{source}[{indices[0]}]", PRIMARY
        letters = "".join("xyzw"[i] for i in indices)
        name = self.helper(f"wg_swizzle_{letters}", f"(v) => [{', '.join(f'v[{i}]' for i in indices)}]",
                           f"(v: number[]) => {vec(len(indices))}")  # any source size: one helper per letters
        return f"{name}({self.expr(e.args[0])})", PRIMARY

    def print_select(self, e: Expr) -> tuple[str, int]:
        condition, if_true, if_false = e.args
        return (f"{self.expr(condition, CONDITIONAL + 1)} ? {self.expr(if_true, CONDITIONAL + 1)} : "
                f"{self.expr(if_false, CONDITIONAL)}"), CONDITIONAL

    def print_mod(self, e: Expr) -> tuple[str, int]:
        return self.elementwise("mod", e.args, e.type), PRIMARY

    def print_atan2(self, e: Expr) -> tuple[str, int]:
        return self.elementwise("atan2", e.args, e.type), PRIMARY

    def print_saturate(self, e: Expr) -> tuple[str, int]:
        return self.elementwise("saturate", e.args, e.type), PRIMARY

    def print_inversesqrt(self, e: Expr) -> tuple[str, int]:
        return self.elementwise("inversesqrt", e.args, e.type), PRIMARY

    def print_conversion(self, e: Expr) -> tuple[str, int]:
        source = e.args[0]
        formula = CONVERSION[(e.type.scalar, source.type.scalar)]
        if formula == "a":
            return self.expr(source, PRIMARY), PRIMARY
        if e.type.kind == "vector":
            n = e.type.size
            parts = ", ".join(_substitute(formula, [f"v[{i}]", "", ""]) for i in range(n))
            name = self.helper(f"wg_{e.type.scalar}_from_{source.type.scalar}{n}", f"(v) => [{parts}]",
                               f"(v: {vec(n)}) => {vec(n)}")
            return f"{name}({self.expr(source)})", PRIMARY
        return f"({_substitute(formula, [self.expr(source, PRIMARY), '', ''])})", PRIMARY

    def scalar_literal(self, type_: Type, value: Any) -> tuple[str, int]:
        if type_.scalar == "float":
            text = repr(float(value))  # the exact double of the float32 constant
            text = text[:-2] if text.endswith(".0") else text
            return text, (UNARY if text.startswith("-") else PRIMARY)
        if type_.scalar == "uint":
            return str(int(value)), PRIMARY  # a plain number: JavaScript has no 'u' suffix
        return super().scalar_literal(type_, value)

    def print_const(self, e: Expr) -> tuple[str, int]:
        values = e.attrs[0]
        if e.type.kind == "scalar":
            return self.scalar_literal(e.type, values[0])
        scalar = Type(e.type.scalar, "scalar", e.type.scalar, 1)
        parts = [self.scalar_literal(scalar, v)[0] for v in values]
        if e.type.kind == "matrix":
            n = e.type.size
            return "[" + ", ".join("[" + ", ".join(parts[c * n:(c + 1) * n]) + "]" for c in range(n)) + "]", PRIMARY
        return f"[{', '.join(parts)}]", PRIMARY


def _substitute(formula: str, operands: list[str]) -> str:
    """Replace the operand names a, b, c of a scalar formula (whole words) by ``a[i]``-style operands."""
    return re.sub(r"(?<![\w.])[abc](?![\w(])", lambda m: operands["abc".index(m.group(0))], formula)


def cpu_module_program(functions: list[Any], module: str) -> tuple[Program, list[FunctionDef]]:
    """One Program holding every exported function (a shared callee is emitted once)."""
    calls = []
    for function in functions:
        if not isinstance(function, TracedFunction):
            raise TargetError("only @wg.function s can be exported to js", expected="a @wg.function",
                              found=type(function).__name__)
        traced = function.traced()
        args = tuple(Node("uniform", (), (f"cpu_argument_{i}", (0,) * p.type.components, "", None), p.type, None, None)
                     for i, p in enumerate(traced.params))
        calls.append(Node("call", args, (traced,), traced.return_type, None, traced.loc))
    program = compile_graph(Graph(module, bundle_roots(calls, "wg_exports", "r"), None, None), CPU_KEEPS_FUNCTIONS)
    exported_calls = program.fragment.result.args
    if len(exported_calls) != len(functions) or any(c.op != "call" for c in exported_calls):
        raise TargetError("an exported function folded to a constant", expected="functions of their parameters",
                          found=", ".join(f.name for f in functions))
    carrier = program.fragment.result.attrs[0]
    program.functions = [f for f in program.functions if f is not carrier]
    refuse_non_cpu(program, "js")
    return program, [c.attrs[0] for c in exported_calls]


def emit_js_module(functions: list[Any], module: str = "watergraph_functions") -> tuple[str, str]:
    """The ES module and its ``.d.ts`` for ``functions`` (``@wg.function`` s, CPU-evaluable)."""
    program, exported = cpu_module_program(functions, module)
    emitter = JsEmitter(program)
    blocks = []
    for definition in program.functions:
        params = ", ".join(p.name for p in definition.params)
        lines = "\n".join(emitter.function_lines(definition))
        keyword = "export function" if definition in exported else "function"
        comment = emitter.function_comment(definition)
        tags = [f" * @param {{{TS_TYPES[p.type.name]}}} {p.name}" for p in definition.params]
        tags.append(f" * @returns {{{TS_TYPES[definition.return_type.name]}}}")
        doc = "\n".join(["/**", f" * {comment}", *tags, " */"])
        blocks.append(f"{doc}\n{keyword} {definition.name}({params}) {{\n{lines}\n}}")
    header = "\n".join(f"// {comment_text(line)}" for line in (
        f"watergraph {__version__}: js module '{module}'",
        "target: js, a plain ES module (no dependency). Generated code: edit the Python graph, not this file.",
        "float64 arithmetic; vecN = [x, y, ...]; matN = array of columns (see watergraph/backends/js.py).",
    ))
    helpers = "\n".join(emitter.helpers[k] for k in sorted(emitter.helpers))
    typedefs = "\n".join(f"/** @typedef {{{shape}}} {name} */" for name, shape in TYPE_ALIASES)
    js = f"{header}\n\n{typedefs}\n\n{helpers}\n\n" + "\n\n".join(blocks) + "\n"
    dts_lines = [header, "", *(f"export type {name} = {shape};" for name, shape in TYPE_ALIASES), ""]
    for definition in exported:
        params = ", ".join(f"{p.name}: {TS_TYPES[p.type.name]}" for p in definition.params)
        dts_lines.append(f"/** {emitter.function_comment(definition)} */")
        dts_lines.append(f"export declare function {definition.name}({params}): "
                         f"{TS_TYPES[definition.return_type.name]};")
    return js, "\n".join(dts_lines) + "\n"


def write_js_module(functions: list[Any], path: str, module: str | None = None) -> list[str]:
    """Write ``path`` (``NAME.js``) and ``NAME.d.ts`` beside it, atomically, after both are made."""
    import os

    from watergraph.files import write_text_atomically

    stem = os.path.basename(path)[: -len(".js")] if path.endswith(".js") else os.path.basename(path)
    js, dts = emit_js_module(functions, module or stem)
    base = path[: -len(".js")] if path.endswith(".js") else path
    write_text_atomically(base + ".js", js)
    write_text_atomically(base + ".d.ts", dts)
    return [base + ".js", base + ".d.ts"]

