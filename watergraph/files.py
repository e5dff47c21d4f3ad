"""File output: atomic writes (a reader, or a crash, never sees a half-written file) and PNG images."""

from __future__ import annotations

import io
import os
import tempfile

import numpy as np


def write_bytes_atomically(path: str | os.PathLike[str], data: bytes) -> None:
    """Write to a temporary file beside ``path``, then rename it over ``path``."""
    target = os.fspath(path)
    directory = os.path.dirname(os.path.abspath(target))
    os.makedirs(directory, exist_ok=True)
    handle, temporary = tempfile.mkstemp(prefix=".wg-", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
        os.replace(temporary, target)
    except BaseException:
        if os.path.exists(temporary):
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
