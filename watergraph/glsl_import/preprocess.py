"""The GLSL preprocessor: pcpp (a C99 preprocessor in pure Python), with GLSL's directives and
a line map back to the user's files.

What it does: object- and function-like ``#define``, ``#undef``, ``#if`` / ``#ifdef`` /
``#ifndef`` / ``#elif`` / ``#else`` / ``#endif`` with ``defined()``, ``#include "name"`` through
the caller's search path (``include_paths``) or mapping (``includes``: name -> text; tried first),
include guards, ``__LINE__``; ``#error`` is an error. ``GL_ES`` (1) and ``__VERSION__`` (300)
are predefined: the importer reads GLSL ES 3.00. ``#version``, ``#extension`` and ``#pragma``
(glslify's ``#pragma glslify: export(...)`` too) are accepted and ignored: they say nothing about
what a function computes. An identifier in ``#if`` that is not a macro is 0, as in C.

Every output line remembers the file and line its first token came from, so errors from parsing
and lowering point at the user's own file and line through includes and macro expansion.
"""

from __future__ import annotations

import io
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from pcpp import Preprocessor

from ..dsl import MAX_LOOP_COUNT as MAX_LOOP_LIMIT
from ..errors import GlslImportError, SourceLocation
from ..ir import display_path

IGNORED_DIRECTIVES = ("version", "extension", "pragma", "line")
PREDEFINED = {"GL_ES": "1", "__VERSION__": "300"}
_MAPPING_ROOT = os.path.abspath(os.sep + "<watergraph-includes>")


@dataclass(frozen=True)
class Preprocessed:
    """Preprocessed text and, per output line, the (file, line) it came from."""

    text: str
    origins: tuple[tuple[str, int], ...]
    loop_limits: tuple[tuple[str, int, int], ...] = ()  # (file, line, N) of '#pragma watergraph loop_limit N'

    def location(self, line: int, column: int | None = None) -> SourceLocation:
        if 0 < line <= len(self.origins):
            filename, original = self.origins[line - 1]
            return SourceLocation(filename, original, column)
        filename = self.origins[-1][0] if self.origins else "<glsl>"
        return SourceLocation(filename, line, column)


def _shown(source: str | None, filename: str) -> str:
    """How a token's file is named in errors: the mapping's own name, or the path as found."""
    if not source or source == filename:
        return filename
    absolute = os.path.abspath(source)
    if absolute.startswith(_MAPPING_ROOT + os.sep):
        return os.path.relpath(absolute, _MAPPING_ROOT).replace(os.sep, "/")
    return display_path(source)


class _GlslPreprocessor(Preprocessor):
    """pcpp with GLSL's rules; the first problem is kept and raised after the run."""

    def __init__(self, filename: str, source: str, includes: Mapping[str, str]) -> None:
        super().__init__()
        self.filename = filename
        self.includes = dict(includes)
        self.texts = {**self.includes, filename: source}
        self.problem: GlslImportError | None = None
        self.line_directive = None
        self.loop_limits: list[tuple[str, int, int]] = []

    def fail(self, source: str | None, line: int, summary: str, expected: str, found: str) -> None:
        if self.problem is None:
            name = _shown(source, self.filename)
            lines = self.texts.get(name, "").splitlines()
            text = lines[line - 1] if 0 < line <= len(lines) else ""
            column = text.index("#") + 1 if "#" in text else 1  # directives are reported at their '#'
            self.problem = GlslImportError(summary, location=SourceLocation(name, line, column), expected=expected,
                                           found=found)

    def on_error(self, file: str, line: int, msg: str) -> None:
        self.return_code += 1
        if "not found" in msg:
            return  # reported by on_include_not_found with the search path
        self.fail(file, line, f"preprocessor: {msg}", "a valid preprocessor directive", msg)

    def on_file_open(self, is_system_include: bool, includepath: str) -> io.TextIOBase:
        if includepath.startswith(_MAPPING_ROOT + os.sep):
            name = os.path.relpath(includepath, _MAPPING_ROOT).replace(os.sep, "/")
            if name in self.includes:
                return io.StringIO(self.includes[name])
            raise OSError(includepath)
        return super().on_file_open(is_system_include, includepath)

    def on_include_not_found(self, is_malformed: bool, is_system_include: bool, curdir: str,
                             includepath: str) -> str:
        directive = self.lastdirective
        searched = [p for p in self.path if p != _MAPPING_ROOT]
        where = ", ".join(searched) if searched else "no include_paths given"
        mapped = ", ".join(sorted(self.includes)) if self.includes else "no includes mapping"
        self.fail(directive.source, directive.lineno, f"#include file '{includepath}' not found",
                  f"a name in the includes mapping ({mapped}) or a file under the include paths ({where})",
                  repr(includepath))
        from pcpp.preprocessor import Action, OutputDirective

        raise OutputDirective(Action.IgnoreAndRemove)

    def on_directive_unknown(self, directive: Any, toks: list[Any], ifpassthru: bool, precedingtoks: list[Any]) -> bool:
        text = "".join(t.value for t in toks).strip()
        if directive.value == "pragma" and text.split()[:2] == ["watergraph", "loop_limit"]:
            words = text.split()
            if len(words) != 3 or not words[2].isdigit() or not 1 <= int(words[2]) <= MAX_LOOP_LIMIT:
                self.fail(directive.source, directive.lineno, "bad #pragma watergraph loop_limit",
                          f"#pragma watergraph loop_limit N, N in 1..{MAX_LOOP_LIMIT}", text)
            else:
                self.loop_limits.append((_shown(directive.source, self.filename), directive.lineno, int(words[2])))
            return True
        if directive.value in IGNORED_DIRECTIVES:
            return True
        if directive.value == "error":
            self.fail(directive.source, directive.lineno, f"#error {text}", "no #error on this path", text)
            return True
        self.fail(directive.source, directive.lineno, f"unsupported preprocessor directive #{directive.value}",
                  "#define, #undef, #if/#ifdef/#ifndef/#elif/#else/#endif, #include, #version, #extension, "
                  "#pragma", f"#{directive.value} {text}".strip())
        return True

    def on_unknown_macro_in_expr(self, ident: Any) -> int:
        return 0

    def on_unknown_macro_in_defined_expr(self, tok: Any) -> bool:
        return False

    def on_unknown_macro_function_in_expr(self, ident: Any) -> Callable[..., int]:
        return lambda *args: 0

    def on_comment(self, tok: Any) -> bool:
        return True


def preprocess(source: str, filename: str = "<glsl>", *, include_paths: Sequence[str] = (),
               includes: Mapping[str, str] | None = None, defines: Mapping[str, object] | None = None
               ) -> Preprocessed:
    """Run the preprocessor; raises :class:`GlslImportError` at the user's file and line."""
    if "#" not in source and "__LINE__" not in source:  # nothing to do: skip the tokenizer
        return Preprocessed(source, tuple((filename, n) for n in range(1, source.count("\n") + 2)))
    processor = _GlslPreprocessor(filename, source, includes or {})
    for name, value in {**PREDEFINED, **{k: _define_text(v) for k, v in (defines or {}).items()}}.items():
        processor.define(f"{name} {value}")
    processor.add_path(_MAPPING_ROOT)
    for path in include_paths:
        processor.add_path(str(path))
    processor.parse(source, filename)
    lines: list[str] = []
    origins: list[tuple[str, int]] = []
    current: list[str] = []
    origin: tuple[str, int] | None = None
    while (token := processor.token()) is not None:
        if processor.problem is not None:
            break
        value = token.value
        source = _shown(token.source, filename)
        if origin is None and value.strip():
            origin = (source, token.lineno)
        pieces = value.split("\n")
        current.append(pieces[0])
        for offset, piece in enumerate(pieces[1:], 1):  # newlines, also inside block comments
            lines.append("".join(current))
            origins.append(origin or (source, token.lineno + offset - 1))
            current, origin = [piece], None
            if piece.strip():
                origin = (source, token.lineno + offset)
    if current and "".join(current).strip():
        lines.append("".join(current))
        origins.append(origin or (filename, len(lines)))
    if processor.problem is not None:
        raise processor.problem
    return Preprocessed("\n".join(lines), tuple(origins), tuple(processor.loop_limits))


def _define_text(value: object) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    return str(value)
