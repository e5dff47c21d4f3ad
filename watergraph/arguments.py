"""Checks for paths and options that come from a command line (or any caller naming files).

Each check raises an :class:`~watergraph.errors.InputError` that names the argument, the path
and what is wrong with it, before any work starts: so a command either runs or says, in one line,
why it cannot; it never fails halfway with an ``OSError`` traceback or leaves a partial file.
The CLI calls these at its argument boundary; nothing here imports the CLI.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from .errors import InputError


def existing_file(path: str | os.PathLike[str], what: str) -> str:
    """``path`` names a readable regular file (not a directory, not missing)."""
    text = os.fspath(path)
    if not os.path.exists(text):
        raise InputError(f"{what} {text} does not exist", expected="an existing file", found="nothing at that path")
    if os.path.isdir(text):
        raise InputError(f"{what} {text} is a directory", expected="a file", found="a directory")
    if not os.path.isfile(text):
        raise InputError(f"{what} {text} is not a regular file", expected="a file", found="a special file")
    if not os.access(text, os.R_OK):
        raise InputError(f"{what} {text} cannot be read", expected="a readable file", found="no read permission")
    return text


def existing_directory(path: str | os.PathLike[str], what: str) -> str:
    """``path`` names an existing directory."""
    text = os.fspath(path)
    if not os.path.exists(text):
        raise InputError(f"{what} {text} does not exist", expected="an existing directory",
                         found="nothing at that path")
    if not os.path.isdir(text):
        raise InputError(f"{what} {text} is not a directory", expected="a directory", found="a file")
    return text


def _blocking_ancestor(path: str) -> str | None:
    """The first existing ancestor of ``path`` that is not a directory (a file in the way), if any."""
    current = os.path.dirname(os.path.abspath(path))
    while True:
        if os.path.exists(current):
            return None if os.path.isdir(current) else current
        parent = os.path.dirname(current)
        if parent == current:
            return None
        current = parent


def _nearest_existing(path: str) -> str:
    current = os.path.abspath(path)
    while not os.path.exists(current):
        current = os.path.dirname(current)
    return current


def output_directory(path: str | os.PathLike[str], what: str = "--out") -> str:
    """``path`` is a directory, or can be created as one (nothing written yet)."""
    text = os.fspath(path)
    if not text:
        raise InputError(f"{what} is empty", expected="a directory path", found="''")
    if os.path.exists(text) and not os.path.isdir(text):
        raise InputError(f"{what} {text} is an existing file", expected="a directory (or a path to create one)",
                         found="a file")
    blocker = _blocking_ancestor(text)
    if blocker is not None:
        raise InputError(f"{what} {text} lies under a file", expected="a path whose parents are directories",
                         found=f"{blocker} is a file")
    if not os.access(_nearest_existing(text), os.W_OK):
        raise InputError(f"{what} {text} cannot be created", expected="a writable location",
                         found=f"no write permission in {_nearest_existing(text)}")
    return text


def output_file(path: str | os.PathLike[str], what: str = "--out") -> str:
    """``path`` is a file that can be written (atomically) or created: not a directory, no file above it."""
    text = os.fspath(path)
    if not text:
        raise InputError(f"{what} is empty", expected="a file path", found="''")
    if os.path.isdir(text) or text.endswith(("/", os.sep)):
        raise InputError(f"{what} {text} is a directory", expected="a file path", found="a directory")
    blocker = _blocking_ancestor(text)
    if blocker is not None:
        raise InputError(f"{what} {text} lies under a file", expected="a path whose parents are directories",
                         found=f"{blocker} is a file")
    if not os.access(_nearest_existing(os.path.dirname(os.path.abspath(text))), os.W_OK):
        raise InputError(f"{what} {text} cannot be created", expected="a writable location",
                         found="no write permission")
    return text


def read_input_bytes(path: str | os.PathLike[str], what: str, limit: int) -> bytes:
    """The bytes of an input file, refusing a missing path, a directory, or more than ``limit`` bytes."""
    text = existing_file(path, what)
    size = os.path.getsize(text)
    if size > limit:
        raise InputError(f"{what} {text} is too large", expected=f"<= {limit} bytes", found=f"{size} bytes")
    try:
        with open(text, "rb") as handle:
            return handle.read(limit + 1)
    except OSError as error:
        raise InputError(f"{what} {text} cannot be read", expected="a readable file",
                         found=error.strerror or type(error).__name__) from None


def single_option(argv: Sequence[str], option: str) -> None:
    """Refuse an option given more than once (argparse would silently keep the last one)."""
    given = [a for a in argv if a == option or a.startswith(option + "=")]
    if len(given) > 1:
        raise InputError(f"{option} is given {len(given)} times", expected=f"{option} at most once",
                         found=", ".join(given))
