"""Generator rules for the integer vector types and the packing builtins (s13), kept apart from
generator.py so that file stays the lead's: each returns (expression, op) like the rules there."""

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
