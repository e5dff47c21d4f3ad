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


PUNCTUATION = {"SEMICOLON": ";", "RPAR": ")", "COMMA": ",", "RSQB": "]", "RBRACE": "}", "COLON": ":",
               "LPAR": "(", "LBRACE": "{", "LSQB": "[", "QMARK": "?", "DOT": "."}
"""The characters a user types for the grammar's punctuation, in the order they are offered: the
closers a statement or call most often lacks come first."""
OPERATORS = {"ASSIGN_OP": "=", "ADDITIVE_OP": "+ -", "MULTIPLICATIVE_OP": "* / %", "RELATIONAL_OP": "< >",
             "EQUALITY_OP": "==", "SHIFT_OP": "<< >>", "BIT_AND": "&", "BIT_OR": "|", "BIT_XOR": "^",
             "INCREMENT": "++ --", "UNARY_OP": "! ~", "__ANON_0": "||", "__ANON_1": "^^", "__ANON_2": "&&"}
VALUES = {"NAME": "a name", "TYPE_NAME": "a type", "FLOAT": "a number", "INT": "a number", "TRUE": "true",
          "FALSE": "false"}
"""Terminals that start an expression (with LPAR, ADDITIVE_OP and UNARY_OP): offered as "an expression"."""


def _quoted(items: list[str]) -> str:
    quoted = [f"'{item}'" for item in items]
    return quoted[0] if len(quoted) == 1 else f"{', '.join(quoted[:-1])} or {quoted[-1]}"


def expected_in_words(terminals: list[str]) -> str:
    """What the parser would accept, as the user writes it: "a ',' or ')'", "a ';' or an operator
    (+ - * / ...)", "an expression", never lark's terminal names (``RPAR``, ``__ANON_0``)."""
    names = set(terminals)
    parts = []
    expression = "NAME" in names and ("FLOAT" in names or "INT" in names)
    if expression:
        names -= {*VALUES, "LPAR", "ADDITIVE_OP", "UNARY_OP", "INCREMENT"}
    statement = {"RETURN", "IF", "FOR"} <= names
    if statement:
        names -= {name for name in names if name.isupper() and name.isalpha() and name not in PUNCTUATION}
    marks = [PUNCTUATION[name] for name in PUNCTUATION if name in names]
    if marks:
        parts.append("a " + _quoted(marks))
    operators = [OPERATORS[name] for name in OPERATORS if name in names]
    if len(operators) > 3:
        parts.append("an operator (" + " ".join(" ".join(operators).split()[:8]) + " ...)")
    elif operators:
        parts.append("the operator " + _quoted(" ".join(operators).split()))
    if expression:
        parts.append("an expression (a name, a number, a call, ...)")
    if statement:
        parts.append("a statement or declaration")
    words = [f"'{name.lower()}'" for name in sorted(names) if name.isupper() and name.isalpha()
             and name not in PUNCTUATION and name not in OPERATORS and name not in VALUES]
    parts += words[:4] + (["..."] if len(words) > 4 else [])
    shown = [VALUES[name] for name in VALUES if name in names and not expression]
    parts += list(dict.fromkeys(shown))
    return ", or ".join(parts) if len(parts) < 3 else ", ".join(parts[:-1]) + ", or " + parts[-1]


def _missing_semicolon(terminals: list[str], lines: list[str], line: int, column: int) -> int | None:
    """The line that lacks a ';' when the parser wanted one and the unexpected token starts a line
    of its own after a line not ending a statement (``float y = x * 2.0`` then ``return y;``)."""
    if "SEMICOLON" not in terminals or not 0 < line <= len(lines) or lines[line - 1][: column - 1].strip():
        return None
    previous = line - 1
    while previous > 0 and not lines[previous - 1].strip():
        previous -= 1
    if previous == 0 or lines[previous - 1].rstrip().endswith((";", "{", "}")):
        return None
    return previous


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
    context = lines[line - 1].strip() if 0 < line <= len(lines) else ""
    lacking = _missing_semicolon(expected, lines, line, column)
    if lacking is not None:
        where = source.location(lacking, len(lines[lacking - 1].rstrip()) + 1)  # just after its last character
        return GlslImportError(f"GLSL syntax error: a ';' is missing at the end of line {where.line}, "
                               f"`{lines[lacking - 1].strip()}`", location=where,
                               expected="';' after the statement", found=f"{found} on the next line, `{context}`")
    return GlslImportError(f"GLSL syntax error near `{context}`", location=source.location(line, column),
                           expected=expected_in_words(expected) or "a GLSL construct of the supported subset",
                           found=found)
