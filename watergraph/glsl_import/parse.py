"""Parsing preprocessed GLSL into a lark tree with an LALR(1) parser (``glsl_subset.lark``).

C-family grammars are LALR only if the lexer knows which names are types (``vec3 x`` declares,
``x * y`` multiplies): the lexer callback here retypes a NAME as TYPE_NAME when it is a builtin
type or a struct declared in the source, which are found by a scan before parsing (GLSL declares
a struct before its use, so no name can be both). Errors become :class:`GlslImportError` at the
user's file and line through the preprocessor's line map.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path

from lark import Lark, Token, Tree, UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from ..errors import GlslImportError
from .preprocess import Preprocessed

GRAMMAR = Path(__file__).with_name("glsl_subset.lark")
BUILTIN_TYPE_NAMES = frozenset(
    ["void", "bool", "int", "uint", "float", "double", "atomic_uint"]
    + [f"{prefix}vec{n}" for prefix in ("", "i", "u", "b", "d") for n in (2, 3, 4)]
    + [f"{prefix}mat{n}" for prefix in ("", "d") for n in (2, 3, 4)]
    + [f"{prefix}mat{c}x{r}" for prefix in ("", "d") for c in (2, 3, 4) for r in (2, 3, 4)]
    + [f"{prefix}sampler{kind}" for prefix in ("", "i", "u") for kind in
       ("1D", "2D", "3D", "Cube", "2DArray", "2DMS", "Buffer", "CubeArray", "2DRect", "1DArray")]
    + ["sampler2DShadow", "samplerCubeShadow", "sampler2DArrayShadow", "sampler1DShadow", "samplerExternalOES"]
    + [f"{prefix}image{kind}" for prefix in ("", "i", "u") for kind in ("2D", "3D", "Cube", "2DArray")]
)
STRUCT_NAME = re.compile(r"\bstruct\s+([A-Za-z_]\w*)")


class _TypeNames:
    """The type names of the source being parsed (set before each parse; parsing is not reentrant)."""

    names: frozenset[str] = BUILTIN_TYPE_NAMES


_CURRENT = _TypeNames()


def _retype(token: Token) -> Token:
    if token.value in _CURRENT.names:
        return Token.new_borrow_pos("TYPE_NAME", token.value, token)
    return token


@functools.cache
def parser() -> Lark:
    return Lark(GRAMMAR.read_text(), start="translation_unit", parser="lalr", lexer="basic", propagate_positions=True,
                lexer_callbacks={"NAME": _retype}, maybe_placeholders=True)


def parse(source: Preprocessed) -> Tree:
    """The syntax tree of preprocessed GLSL (positions are lines of ``source.text``)."""
    _CURRENT.names = BUILTIN_TYPE_NAMES | frozenset(STRUCT_NAME.findall(source.text))
    try:
        return parser().parse(source.text)
    except UnexpectedInput as error:
        raise syntax_error(error, source) from None
    finally:
        _CURRENT.names = BUILTIN_TYPE_NAMES


def syntax_error(error: UnexpectedInput, source: Preprocessed) -> GlslImportError:
    line = getattr(error, "line", 0) or 0
    column = getattr(error, "column", 0) or 0
    lines = source.text.splitlines()
    if isinstance(error, UnexpectedToken):
        found = repr(str(error.token)) if error.token.type != "$END" else "the end of the source"
        expected = sorted(error.expected)
    elif isinstance(error, UnexpectedCharacters):
        found = repr(lines[line - 1][column - 1 : column + 9]) if 0 < line <= len(lines) else "?"
        expected = sorted(error.allowed or [])
    elif isinstance(error, UnexpectedEOF):
        found, expected = "the end of the source", sorted(error.expected)
    else:
        found, expected = str(error), []
    shown = ", ".join(expected[:8]) + (" ..." if len(expected) > 8 else "")
    context = lines[line - 1].strip() if 0 < line <= len(lines) else ""
    return GlslImportError(f"GLSL syntax error near `{context}`", location=source.location(line, column),
                           expected=shown or "a GLSL construct of the supported subset", found=found)
