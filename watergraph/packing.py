"""NumPy semantics of the packing builtins and of the matrix inverse (the op table's "packing" and
"matrix" rows read them; nothing here knows a backend).

The packing ops follow WGSL's definitions, which fix what GLSL leaves to the implementation:

* ``pack_unorm2x16(v)``: each component ``floor(0.5 + 65535 * clamp(v, 0, 1))``, x in the low 16 bits;
  ``pack_snorm2x16``: ``floor(0.5 + 32767 * clamp(v, -1, 1))`` as two's complement 16-bit halves;
  the 4x8 forms the same with 255 / 127 and x in the low byte.
* ``unpack_unorm2x16(p)``: ``half / 65535``; ``unpack_snorm2x16``: ``clamp(signed half / 32767, -1, 1)``.
* ``pack_half2x16`` / ``unpack_half2x16``: IEEE binary16, rounded to nearest even (``numpy.float16``).

GLSL's ``round`` may break ties either way, and WGSL lets a non-representable f32 -> f16 conversion
round up or down, so on a tie (``v * 65535`` exactly ``k + 0.5``) or an inexact half a GPU target may
differ from this reference by one in the last packed unit; everywhere else they are bit-identical.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

F32 = np.float32
ArrayFunction = Callable[[np.ndarray], np.ndarray]


def _pack_fixed(v: np.ndarray, scale: float, low: float, bits: int) -> np.ndarray:
    clamped = np.clip(v.astype(np.float32), F32(low), F32(1))
    fixed = np.floor(clamped * F32(scale) + F32(0.5)).astype(np.int64) & ((1 << bits) - 1)
    packed = np.zeros((v.shape[0], 1), np.int64)
    for k in range(v.shape[1]):
        packed |= fixed[:, k:k + 1] << (bits * k)
    return packed.astype(np.uint32)


def _fields(p: np.ndarray, bits: int, count: int, signed: bool) -> np.ndarray:
    parts = [(p.astype(np.int64) >> (bits * k)) & ((1 << bits) - 1) for k in range(count)]
    fields = np.concatenate(parts, axis=1)
    if signed:
        fields = np.where(fields >= 1 << (bits - 1), fields - (1 << bits), fields)
    return fields


def pack_unorm(bits: int) -> ArrayFunction:
    return lambda v: _pack_fixed(v, (1 << bits) - 1, 0.0, bits)


def pack_snorm(bits: int) -> ArrayFunction:
    return lambda v: _pack_fixed(v, (1 << (bits - 1)) - 1, -1.0, bits)


def unpack_unorm(bits: int, count: int) -> ArrayFunction:
    return lambda p: (_fields(p, bits, count, False).astype(np.float32) / F32((1 << bits) - 1)).astype(np.float32)


def unpack_snorm(bits: int, count: int) -> ArrayFunction:
    scale = F32((1 << (bits - 1)) - 1)
    return lambda p: np.clip(_fields(p, bits, count, True).astype(np.float32) / scale, F32(-1), F32(1))


def pack_half2x16(v: np.ndarray) -> np.ndarray:
    halves = np.ascontiguousarray(v.astype(np.float32).astype(np.float16)).view(np.uint16).astype(np.uint32)
    return (halves[:, 0:1] | (halves[:, 1:2] << 16)).astype(np.uint32)


def unpack_half2x16(p: np.ndarray) -> np.ndarray:
    halves = np.concatenate([p & 0xFFFF, p >> 16], axis=1).astype(np.uint16)
    return np.ascontiguousarray(halves).view(np.float16).astype(np.float32)


def inverse(m: np.ndarray) -> np.ndarray:
    """The inverse of each matrix, computed in float64 and rounded once to float32 (the layout is
    (N, column, row); the inverse of the transpose is the transpose of the inverse, so it needs no
    reordering). A singular matrix gives NaN, as a GPU's division by a zero determinant does."""
    wide = m.astype(np.float64)
    singular = np.linalg.det(wide) == 0.0
    safe = np.where(singular[:, None, None], np.eye(m.shape[1]), wide)
    result = np.linalg.inv(safe)
    return np.where(singular[:, None, None], np.nan, result).astype(np.float32)
