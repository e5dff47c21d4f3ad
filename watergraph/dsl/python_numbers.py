"""The error for a graph value used as a Python number (``math.sin(v)``, ``float(v)``, ``int(v)``).

A traced value has no number until the shader runs, so Python's own conversions cannot work; the
message names the watergraph function that builds the same node. The Python call is read from the
caller's instruction position (``co_positions``), so ``math.sin(v)`` is named as written, not
guessed from the conversion Python asked for (every ``math`` function asks for ``__float__``).
"""

from __future__ import annotations

import linecache
import re
import sys
from types import FrameType
from typing import Any

from ..errors import GraphTypeError
from ..ir import user_location
from ..ops import OPS

CALLEE = re.compile(r"\s*([A-Za-z_][\w.]*)\s*\(")
CONVERSIONS = {"float": "wg.to_float(v)", "int": "wg.to_int(v)", "round": "wg.floor(v + 0.5)",
               "complex": "a wg.vec2 of the real and imaginary parts", "range": "wg.loop(...) with a constant count"}
"""The watergraph spelling of a Python builtin that needs a number; ``int`` truncates, as wg.to_int does."""



def _call_text(frame: FrameType | None) -> str | None:
    """The source text of the call the frame is executing (``math.sin(v)``), if Python recorded it."""
    if frame is None:
        return None
    code = frame.f_code
    positions = list(code.co_positions())
    index = frame.f_lasti // 2
    if not 0 <= index < len(positions):
        return None
    line, end_line, column, end_column = positions[index]
    if line is None or line != end_line or column is None or end_column is None:
        return None
    text = linecache.getline(code.co_filename, line).encode()  # columns count UTF-8 bytes
    return text[column:end_column].decode(errors="replace") or None


def _callee(frame: FrameType | None) -> str | None:
    text = _call_text(frame)
    match = CALLEE.match(text) if text else None
    return match.group(1) if match else None


def _watergraph_spelling(callee: str | None, conversion: str) -> str:
    """``wg.sin(v)`` for ``math.sin`` (an op of the table, which wg exports under its name), else the
    builtin's spelling."""
    name = (callee or "").rsplit(".", 1)[-1]
    if callee and callee != name and name in OPS:
        return f"wg.{name}(v)"
    return CONVERSIONS.get(name, CONVERSIONS[conversion])


def python_number_error(value: Any, conversion: str) -> GraphTypeError:
    """The error for ``value`` (a graph value) converted by Python to ``conversion``."""
    callee = _callee(sys._getframe(2))  # 0: here, 1: the Value method Python called, 2: the caller
    spelling = _watergraph_spelling(callee, conversion)
    written = f"{callee}()" if callee else f"{conversion}()"
    return GraphTypeError(
        f"{written} cannot take a graph value: use {spelling}",
        op=value.node.op, label=value.node.label, location=user_location(),
        expected=f"{spelling}, which adds the operation to the graph ({written} runs once, in Python, "
                 "while the graph is traced, and needs a number the value has only on the GPU)",
        found=f"{written} of a {value.type} graph value",
    )
