"""What the nodes' docstrings say about their parameters and inputs, each written once.

Every public node states each parameter (``Args:``) and each input it reads (``Uniforms:``,
``Textures:``, ``Builtins:``) in its docstring, which ``tests/test_docs.py`` checks and pdoc renders
(``docs/build.py``). Many nodes take the same parameters and read the same inputs, so those entries
are written once: the library-wide ones below, a module's own (the water's uniforms, the sky's) in
that module, and :func:`documented` writes them into a node's docstring when its module is imported.
pdoc, ``help()`` and ``inspect.getdoc`` read the finished docstring; the source states what is
particular to the node (its summary, the entries that differ, ``Returns:``).
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Callable, Mapping
from typing import Any, TypeVar

Entries = Mapping[str, str]
"""Entry name -> its text, as it follows ``name:`` in the docstring (continuation lines after a newline)."""

ARGS: dict[str, str] = {
    "amplitude_scale": "factor on every wave's amplitude, 0 = still water (unitless).",
    "time": "time since the start (s).",
    "view_point": "the water surface point in view space (m).",
    "world_normal": "the wave normal in world space (unit vector).",
}
TEXTURES: dict[str, str] = {
    "foam_texture": "tiling foam pattern, foam cover in red, in [0, 1] (wrap repeat, required).",
    "reflection": "mirrored-camera render of the world above the water (linear RGB).",
    "scene_color": "the scene rendered without water (linear RGB).",
    "scene_depth": "window depth of the scene without water (depth, [0, 1]).",
}
BUILTINS: dict[str, str] = {
    "inverse_projection": "clip space to view space.",
    "inverse_view": "view space to world space.",
    "projection": "view space to clip space.",
    "view": "world space to view space.",
}


def pick(glossary: Entries, *names: str) -> dict[str, str]:
    """The entries ``names`` of ``glossary`` (a KeyError names one it lacks)."""
    return {name: glossary[name] for name in names}


_F = TypeVar("_F")
_SECTION = re.compile(r"^(Args|Returns|Uniforms|Textures|Builtins):$")


def documented(*, args: Entries | None = None, uniforms: Entries | None = None, textures: Entries | None = None,
               builtins: Entries | None = None) -> Callable[[_F], _F]:
    """Complete a node's docstring from shared entries; for a plain function or a ``@wg.function``.

    ``Args:`` gets one entry per parameter in signature order: the docstring's own where it states
    one, else the entry of ``args``. ``Uniforms:`` (in the order given), ``Textures:`` and
    ``Builtins:`` (alphabetical) follow ``Returns:``. A parameter described nowhere, or a section
    the docstring already writes, is an error at import: the docs are never silently incomplete."""

    def decorate(node: _F) -> _F:
        fn: Any = getattr(node, "fn", node)  # a ShaderFunction keeps the Python function as .fn
        parts = _split(inspect.cleandoc(fn.__doc__ or ""))
        given = {"Uniforms": dict(uniforms or {}), "Textures": dict(sorted((textures or {}).items())),
                 "Builtins": dict(sorted((builtins or {}).items()))}
        for title, entries in given.items():
            if entries and title in parts:
                raise ValueError(f"{fn.__qualname__}: the docstring writes {title}: itself and is given it too")
        own_args = _entries(parts.get("Args", ""))
        described = {**(args or {}), **own_args}
        missing = [name for name in inspect.signature(fn).parameters if name not in described]
        if missing:
            raise ValueError(f"{fn.__qualname__}: no Args entry for {', '.join(missing)}")
        sections = [parts[""]]
        if inspect.signature(fn).parameters:
            sections.append(_section("Args", {name: described[name] for name in inspect.signature(fn).parameters}))
        sections += [parts[title] for title in ("Returns", "Uniforms", "Textures", "Builtins") if title in parts]
        sections += [_section(title, entries) for title, entries in given.items() if entries]
        doc = "\n\n".join(section for section in sections if section)
        fn.__doc__ = doc
        if fn is not node:  # the ShaderFunction copied the docstring when it was made
            node.__doc__, node.doc = doc, doc  # type: ignore[attr-defined]  # a ShaderFunction; _F is any callable
        return node

    return decorate


def _split(doc: str) -> dict[str, str]:
    """The docstring's prose (key ``""``) and each Google-style section's text, header included."""
    parts: dict[str, list[str]] = {"": []}
    current = ""
    for line in doc.splitlines():
        header = _SECTION.match(line)
        if header:
            current = header.group(1)
            parts[current] = []
            continue
        if current and not line.strip() and parts[current]:
            current = ""  # a blank line ends a section; prose after it is the docstring's again
            continue
        parts[current].append(line)
    texts = {key: "\n".join(lines).strip("\n") for key, lines in parts.items()}
    return {key: (f"{key}:\n{text}" if key else text) for key, text in texts.items()}


def _entries(section: str) -> dict[str, str]:
    """``name: text`` entries of a section's text (continuation lines joined by newlines)."""
    entries: dict[str, str] = {}
    name = ""
    for line in section.splitlines()[1:]:
        entry = re.match(r"    (\w+): (.*)", line)
        if entry and not line.startswith("        "):
            name = entry.group(1)
            entries[name] = entry.group(2)
        elif name:
            entries[name] += "\n" + line.strip()
    return entries


def _section(title: str, entries: Entries) -> str:
    lines = [f"{title}:"]
    for name, text in entries.items():
        first, *rest = text.splitlines()
        lines.append(f"    {name}: {first}")
        lines += [f"        {line}" for line in rest]
    return "\n".join(lines)
