"""Generator rules for the bit operations, the integer vector types, the packing builtins and uniform
arrays, kept apart from generator.py so each stays a readable size: each returns (expression, op)
like the rules there."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .generator import Generator, _Scope


def _integer_vectors(a: str, g: Generator, scope: _Scope, depth: int) -> tuple[str, str]:
    """An int through the integer vector types (s13): a wrapping uvecN / ivecN hash of ``a`` and a drawn
    int, masked to 8 bits. Integer arithmetic is exact on every target, so any value is well-conditioned."""
    b = g.value("int", scope, depth)
    size = g.c.pick((2, 3, 4))
    unsigned = g.c.chance(0.5)
    lanes = f"wg.{'u' if unsigned else 'i'}vec{size}(wg.ivec{size}({a}, {b}{', 7' * (size - 2)}))"
    step = g.c.pick(("mul", "shr", "xor", "bits_of"))
    if step == "mul":
        lanes = f"{lanes} * {g.c.integer(3, 2**20)} + {g.c.integer(0, 2**20)}"
    elif step == "shr":
        lanes = f"bits.shift_right({lanes}, {g.c.integer(0, 7)})"
    elif step == "xor":
        lanes = f"bits.bit_xor({lanes}, bits.shift_left({lanes}, {g.c.integer(1, 9)}))"
    else:  # the bits of small floats: exact, as every target stores float32 alike
        lanes = f"bits.float_bits_to_uint(wg.vec{size}({lanes}))"
    lane = g.c.pick("xyzw"[:size])
    return f"bits.bit_and(wg.int(({lanes}).{lane}), 255)", "bit_and"


def _packing(type_: str, g: Generator, scope: _Scope, depth: int) -> tuple[str, str]:
    """A vec2 through a packing builtin and back (s13): packed from [-1, 1], xor'd with other bits at
    times (any word unpacks to a finite value; a half's word is masked to |h| < 1 first)."""
    layout = g.c.pick(("unorm2x16", "snorm2x16", "half2x16", "unorm4x8", "snorm4x8"))
    wide = layout.endswith("4x8")
    word = f"bits.pack_{layout}(wg.clamp({g.value('vec4' if wide else 'vec2', scope, depth)}, -1.0, 1.0))"
    if g.c.chance(0.5):
        word = f"bits.bit_xor({word}, bits.uint({g.value('int', scope, depth)}))"
    if layout == "half2x16":
        word = f"bits.bit_and({word}, 0x3BFF3BFF)"
    unpacked = f"bits.unpack_{layout}({word})"
    return (f"{unpacked}.{g.c.pick(('xy', 'zw', 'yx'))}" if wide else unpacked), f"unpack_{layout}"


def _bits(type_: str, g: Generator, scope: _Scope, depth: int) -> tuple[str, str]:
    """The bit operations (watergraph.bits) on values that stay well-conditioned: int bit logic and
    shifts by 0..7, and uint through a float's mantissa and back (exact on every target)."""
    a = g.value("int", scope, depth)
    kind = g.c.pick(("and", "or", "xor", "not", "shifts", "casts", "vectors"))
    if kind == "vectors":
        text, kind = _integer_vectors(a, g, scope, depth)
    elif kind == "casts":  # 7 bits of a into a float's mantissa and back, via uint
        mantissa = f"bits.shift_left(bits.bit_and(bits.uint({a}), 127), 16)"
        as_float = f"bits.uint_bits_to_float(bits.bit_or({mantissa}, 0x3F800000))"
        text = f"wg.int(bits.shift_right(bits.float_bits_to_uint({as_float}), 16))"
    elif kind == "not":
        text = f"bits.bit_not({a})"
    else:
        b = g.value("int", scope, depth)
        text = f"bits.shift_right(bits.shift_left({a}, bits.bit_and({b}, 7)), 2)" if kind == "shifts" else \
            f"bits.bit_{kind}({a}, {b})"
    if type_ == "ivec2":
        return f"wg.ivec2({text}, {g.value('int', scope, depth)})", "construct"
    return text, {"casts": "to_int", "shifts": "shr"}.get(kind, f"bit_{kind}")


def _array_read(type_: str, g: Generator, scope: _Scope, depth: int) -> tuple[str, str]:
    """An element of a uniform array (one per element type, ``table_<type>``) at an int value, which
    may be out of range (the index clamps on every target), or at a constant index in range."""
    length = {"float": 3, "vec2": 4, "vec3": 2, "vec4": 5}[type_]
    name = f"table_{type_}"
    defaults = g.uniforms.get(name, ("", ""))[1]
    if not defaults:  # one row per element; a float array is a flat list
        from .generator import SIZE  # (generator imports this module)

        rows = [[g.c.number(-1, 1) for _ in range(SIZE[type_])] for _ in range(length)]
        defaults = repr([row[0] for row in rows] if type_ == "float" else rows)
    g.uniforms[name] = (f"array_{type_}", defaults)
    g.ops.add("uniform")
    table = f"wg.uniform({name!r}, wg.array(wg.{type_}, {length}), {defaults})"
    if g.c.chance(0.3):
        return f"{table}[{g.c.integer(0, length - 1)}]", "index"
    return f"{table}[{g.value('int', scope, depth)}]", "index"
