"""Constants in the NumPy evaluator's array layout: (1, C) per value, (1, cols, rows) for a matrix,
(1, length, C) for a uniform array. The evaluator, the folder and the emitters that evaluate
literals at emit time all convert through these two functions."""

from __future__ import annotations

from typing import Any

import numpy as np

from .types import Type


def constant_array(type_: Type, components: tuple[Any, ...]) -> np.ndarray:
    """A constant in the evaluator's layout: (1, C), or (1, cols, rows) for a matrix."""
    dtype = {"float": np.float32, "int": np.int32, "uint": np.uint32, "bool": np.bool_}[type_.scalar]
    flat: np.ndarray = np.asarray(components, dtype=dtype)
    if type_.kind == "array":
        assert type_.element is not None
        return flat.reshape(1, type_.size, type_.element.components)
    if type_.kind == "matrix":
        return flat.reshape(1, type_.size, type_.size)
    return flat.reshape(1, type_.components)


def array_components(type_: Type, array: np.ndarray) -> tuple[Any, ...]:
    """The inverse of :func:`constant_array` for a (1, ...) array."""
    flat = np.asarray(array).reshape(-1)
    if type_.scalar == "bool":
        return tuple(bool(x) for x in flat)
    if type_.scalar in ("int", "uint"):
        return tuple(int(x) for x in flat)
    return tuple(float(np.float32(x)) for x in flat)
