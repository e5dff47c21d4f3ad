"""Checks for paths and options that come from a command line (or any caller naming files).

Each check raises an :class:`~watergraph.errors.InputError` that names the argument, the path
and what is wrong with it, before any work starts: so a command either runs or says, in one line,
why it cannot; it never fails halfway with an ``OSError`` traceback or leaves a partial file.
The CLI calls these at its argument boundary; nothing here imports the CLI.
"""

from __future__ import annotations

import argparse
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
    # argparse also takes unambiguous abbreviations (--tar for --target), so count those as well.
    given = [a for a in argv if a.startswith("--") and len(a.split("=")[0]) > 3 and option.startswith(a.split("=")[0])]
    if len(given) > 1:
        raise InputError(f"{option} is given {len(given)} times", expected=f"{option} at most once",
                         found=", ".join(given))


def read_text_input(path: str | os.PathLike[str], what: str, limit: int = 16 * 1024 * 1024) -> str:
    """A UTF-8 text input file (GLSL source, say), with the byte offset of a bad byte in the error."""
    from .errors import SourceLocation

    raw = read_input_bytes(path, what, limit)
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as error:
        line = raw.count(b"\n", 0, error.start) + 1
        raise InputError(f"{what} {os.fspath(path)} is not UTF-8 text", location=SourceLocation(os.fspath(path), line),
                         expected="UTF-8", found=f"byte 0x{raw[error.start]:02x} at offset {error.start}") from None


def load_npz_inputs(path: str | os.PathLike[str], limit: int = 1024 * 1024 * 1024) -> dict[str, object]:
    """The arrays of an ``--inputs`` .npz file by name (no pickles); a bad file is one clear error."""
    import zipfile

    import numpy as np

    text = existing_file(path, "--inputs")
    if os.path.getsize(text) > limit:
        raise InputError(f"--inputs {text} is too large", expected=f"<= {limit} bytes",
                         found=f"{os.path.getsize(text)} bytes")
    try:
        data = np.load(text, allow_pickle=False)
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as error:
        raise InputError(f"--inputs {text} is not a NumPy .npz file", expected="an .npz archive of arrays "
                         "(numpy.savez)", found=str(error).splitlines()[0][:120] or type(error).__name__) from None
    if not isinstance(data, np.lib.npyio.NpzFile):
        raise InputError(f"--inputs {text} is a single array, not an .npz archive",
                         expected="an .npz archive of arrays by input name (numpy.savez)", found="an .npy array")
    try:
        with data:
            return {key: data[key] for key in data.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as error:
        raise InputError(f"--inputs {text} holds an array that cannot be read", expected="plain numeric arrays",
                         found=str(error).splitlines()[0][:120] or type(error).__name__) from None


_INPUT_FILES = {"list": "graph file", "eval": "graph file", "compile": "graph file", "conformance": "graph file",
                "transpile": "GLSL file"}
_OUTPUT_DIRECTORIES = ("compile", "conformance", "demo")
_OUTPUT_FILES = ("eval", "transpile")


def check_arguments(command: str, args: argparse.Namespace, argv: Sequence[str]) -> None:
    """Every path and repeated option of a parsed command line, checked before the command runs."""
    if command in ("compile", "transpile"):
        single_option(argv, "--target")
    for option in ("--out", "--graph", "--inputs", "--size", "--only", "--skip"):
        single_option(argv, option)
    file = getattr(args, "file", None)
    if command in _INPUT_FILES and file is not None:
        existing_file(file, _INPUT_FILES[command])
    if command == "validate":
        existing_directory(args.dir, "directory")
    if command == "serve" and args.dir is not None:  # (None: the shipped examples)
        existing_directory(args.dir, "directory")
    if command == "serve" and args.site is not None:
        output_directory(args.site, "--site")
    inputs = getattr(args, "inputs", None)
    if inputs:
        existing_file(inputs, "--inputs")
    out = getattr(args, "out", None)
    if out is not None:
        if command in _OUTPUT_DIRECTORIES:
            output_directory(out)
        elif command in _OUTPUT_FILES:
            output_file(out)
