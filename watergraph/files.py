"""File output: atomic writes (a reader, or a crash, never sees a half-written file) and PNG images."""

from __future__ import annotations

import io
import os
import secrets

import numpy as np

from .errors import InputError

NEW_FILE_MODE = 0o666
"""The mode a new file is asked for; the kernel takes the umask off it (0644 under umask 022), as
for any file a shell or ``npm`` writes, so emitted shaders can be packed and served by others.
``tempfile.mkstemp`` would give 0600 whatever the umask."""


def _temporary_beside(directory: str) -> tuple[int, str]:
    """A new file in ``directory`` (created, never an existing one), opened for writing."""
    while True:
        temporary = os.path.join(directory, f".wg-{secrets.token_hex(8)}.tmp")
        try:
            return os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0),
                           NEW_FILE_MODE), temporary
        except FileExistsError:
            continue


def write_bytes_atomically(path: str | os.PathLike[str], data: bytes) -> None:
    """Write to a temporary file beside ``path``, then rename it over ``path``; the file gets the
    umask's mode (:data:`NEW_FILE_MODE`). A place that cannot be written (a read-only or virtual file
    system, no permission) is an :class:`~watergraph.errors.InputError` naming it, not an OSError."""
    target = os.fspath(path)
    directory = os.path.dirname(os.path.abspath(target))
    temporary = None
    try:
        os.makedirs(directory, exist_ok=True)
        handle, temporary = _temporary_beside(directory)
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
        os.replace(temporary, target)
    except OSError as error:
        if temporary is not None and os.path.exists(temporary):
            os.unlink(temporary)
        raise InputError(f"cannot write {target}", expected="a folder this user can create and write files in",
                         found=f"{error.strerror or type(error).__name__}"
                         + (f": {error.filename}" if error.filename else "")) from None
    except BaseException:
        if temporary is not None and os.path.exists(temporary):
            os.unlink(temporary)
        raise


def write_text_atomically(path: str | os.PathLike[str], text: str) -> None:
    write_bytes_atomically(path, text.encode("utf-8"))


def png_bytes(image: np.ndarray) -> bytes:
    """RGBA float image (top row first) to PNG bytes, clamped to [0, 1] and rounded to 8 bits."""
    from PIL import Image

    rgba = np.clip(np.rint(np.nan_to_num(image, nan=0.0) * 255.0), 0, 255).astype(np.uint8)
    buffer = io.BytesIO()
    Image.fromarray(rgba, "RGBA").save(buffer, format="PNG", optimize=False)
    return buffer.getvalue()
