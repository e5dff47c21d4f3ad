"""What to write when an op's operands mix integer and float numbers (``cells * scale``).

GLSL and WGSL convert neither way implicitly, so neither does the graph: the operands need one
explicit conversion, and the message says which call makes it, with the operands' own labels.
Shared by tracing (``dsl.values``) and the type check of a loaded graph (``passes.typecheck``).
"""

from __future__ import annotations

from collections.abc import Sequence

from .types import Type

SYMBOLS = {"add": "+", "sub": "-", "mul": "*", "div": "/"}
INTEGER_SCALARS = frozenset({"int", "uint"})


def _name(type_: Type, label: str | None) -> str:
    return label or f"<{type_}>"


def mixed_numbers_fix(op: str, types: Sequence[Type], labels: Sequence[str | None]) -> str | None:
    """The expression to write instead (``wg.to_float(cells) * scale``), or None if the operands do not
    mix an integer with a float kind (a size mismatch has no conversion to suggest)."""
    kinds = [t.scalar if t.kind in ("scalar", "vector") else None for t in types]
    if len(types) < 2 or None in kinds:
        return None
    if "float" in kinds and INTEGER_SCALARS & set(kinds):
        parts = [f"wg.to_float({_name(t, label)})" if kind != "float" else _name(t, label)
                 for t, kind, label in zip(types, kinds, labels, strict=True)]
    elif {"int", "uint"} <= set(kinds):
        parts = [f"wg.to_int({_name(t, label)})" if kind == "uint" else _name(t, label)
                 for t, kind, label in zip(types, kinds, labels, strict=True)]
    else:
        return None
    symbol = SYMBOLS.get(op)
    return f" {symbol} ".join(parts) if symbol and len(parts) == 2 else f"{op}({', '.join(parts)})"


def mixed_numbers_summary(op: str, types: Sequence[Type], labels: Sequence[str | None]) -> str:
    """The first line of a type mismatch in ``op``: with the fix when the operands mix number kinds."""
    fix = mixed_numbers_fix(op, types, labels)
    if fix is None:
        return f"type mismatch in {op}"
    return f"type mismatch in {op}: integer and float operands do not mix; write {fix}"


MIXED_NUMBERS_HINT = ("as in GLSL and WGSL, an int never becomes a float by itself: convert one operand "
                      "(wg.to_float for float arithmetic, wg.to_int to stay in integers)")


def mixed_numbers_hint(op: str, types: Sequence[Type], labels: Sequence[str | None]) -> str | None:
    """The hint line for such a mismatch (None for any other)."""
    return MIXED_NUMBERS_HINT if mixed_numbers_fix(op, types, labels) is not None else None
