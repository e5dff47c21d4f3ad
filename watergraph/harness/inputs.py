"""Render inputs, checked once and converted to one canonical form that every backend receives.

:func:`check_render_inputs` runs before any renderer (NumPy, moderngl, wgpu, the browsers), so a
bad input is one clear :class:`~watergraph.errors.InputError` on every backend alike, and every
backend sees the very same numbers. The rules:

* ``inputs`` is a mapping from input names (the graph's uniforms and textures, and the builtins)
  to values; any other key is refused. ``size`` is ``(width, height)``, integers in
  1..:data:`MAX_TEXTURE_SIDE`.
* **Colour textures**: ``(H, W)``, ``(H, W, 1)``, ``(H, W, 3)`` or ``(H, W, 4)``, top row first.
  Accepted dtypes: float16/32/64 (values taken as they are; the renderers clamp to [0, 1] when
  they quantise to RGBA8) and **uint8, normalised everywhere** by 1/255 (200 reads as 200/255 on
  every backend). Other integer dtypes, bool, complex, strings and objects are refused (their
  scale is ambiguous). Grey and RGB get A = 1. Values must be finite.
* **Depth textures**: ``(H, W)`` or ``(H, W, 1)`` floats, finite, in [0, 1] (window depth). An RGB
  or RGBA array is refused: it is a colour image, not a depth map.
* Either kind: 1 <= H, W <= :data:`MAX_TEXTURE_SIDE` and at most :data:`MAX_TEXELS` texels.
* **Uniforms and uniform-like builtins**: real numbers (bool/complex/strings refused), finite. A
  scalar is one number; ``vecN``/``ivecN``/``uvecN`` take N numbers or one number (splatted); ``matN`` an
  ``(N, N)`` array (row-major, numpy style). Integer uniforms must hold integers in the 32-bit range.
  A uniform array ``T[L]`` takes exactly an ``(L, C)`` array (``(L,)`` for float elements), one
  row per element, no broadcasting.
* **Per-pixel builtins** (``view_position``, ``view_normal``, ``world_position``): an ``(H, W, 3)`` array at the render
  size, or one vec3 used for every pixel; finite.

Cost: :func:`estimated_cost` counts the work of one frame (pixels x operations, loop bodies
times their iteration count); a frame above :data:`EVALUATION_BUDGET` is refused before any
backend starts, so a graph cannot make a renderer (or the NumPy reference) run for hours.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import InputError
from ..program import Expr, Let, Program, Stmt, expr_nodes
from ..types import INTEGER_RANGES, Type

MAX_TEXTURE_SIDE = 8192  # the smallest maximum texture size among the GPU backends (WebGL2's common limit)
MAX_TEXELS = 4096 * 4096  # per texture: 256 MiB as float32 RGBA, the most a renderer is asked to upload
# Pixel-operations per frame. The NumPy reference runs roughly 3e7 (mirror_lake) to 2e8 (ssr_pond) of them a
# second on one core of the development machine, so the budget is one to ten minutes of it; ssr_pond
# (6,350 operations a pixel) fits up to about 1600x1600. Measured by bench/evaluation_cost.py.
EVALUATION_BUDGET = 1.6e10
FLOAT_KINDS = "f"
_PER_PIXEL = ("view_position", "view_normal", "world_position")
_DERIVED = ("screen_uv", "frag_coord", "resolution")  # computed by every renderer, never given
HOW_TO_GIVE = ("give it: --texture {name}=IMAGE (PNG or NPY) or --inputs FILE.npz to watergraph eval / conformance, "
               "CONFORMANCE_INPUTS = {{'{name}': ...}} in the graph file, or inputs={{'{name}': array}} in Python")
"""How a texture is given, in the error about a missing one (``{name}``: the texture)."""


def _describe(value: Any) -> str:
    if isinstance(value, np.ndarray):
        return f"array {value.shape} {value.dtype}"
    text = repr(value)
    return f"{type(value).__name__} {text if len(text) <= 60 else text[:57] + '...'}"


def _numeric(value: Any, what: str, expected: str) -> np.ndarray:
    """``value`` as a real numeric ndarray, or a clear error (strings, None, objects, complex, bool)."""
    if value is None or isinstance(value, str | bytes):
        raise InputError(f"{what} is not numeric", expected=expected, found=_describe(value))
    try:
        array = np.asarray(value)
    except (ValueError, TypeError) as error:  # ragged nested lists
        raise InputError(f"{what} is not a regular array", expected=expected,
                         found=f"{type(value).__name__}: {str(error).splitlines()[0][:80]}") from None
    if array.dtype.kind not in "fiu" or array.dtype == np.bool_:
        raise InputError(f"{what} has an unsupported dtype", expected=expected, found=_describe(array))
    return array


def _finite(array: np.ndarray, what: str, expected: str) -> None:
    if array.dtype.kind == "f" and not np.isfinite(array).all():
        bad = array[~np.isfinite(array)].reshape(-1)[0]
        raise InputError(f"{what} holds a non-finite value", expected=expected, found=f"{bad} (NaN or infinity)")


def _texture(name: str, kind: str, value: Any) -> np.ndarray:
    what = f"{kind} texture '{name}'"
    if kind == "depth":
        expected = "an (H, W) float array of window depths in [0, 1]"
    else:
        expected = "an (H, W), (H, W, 3) or (H, W, 4) float array, or uint8 (normalised by 1/255)"
    array = _numeric(value, what, expected)
    if array.ndim == 2:
        array = array[:, :, None]
    if array.ndim != 3 or array.shape[2] not in ((1,) if kind == "depth" else (1, 3, 4)):
        if kind == "depth" and array.ndim == 3 and array.shape[2] in (3, 4):
            raise InputError(f"{what} is given a colour image", expected=expected,
                             found=f"{array.shape[2]} channels {array.shape}: a depth texture has one")
        raise InputError(f"{what} has the wrong shape", expected=expected, found=_describe(array))
    height, width = array.shape[:2]
    if not (1 <= height <= MAX_TEXTURE_SIDE and 1 <= width <= MAX_TEXTURE_SIDE) or height * width > MAX_TEXELS:
        raise InputError(f"{what} has an unsupported size", expected=f"1..{MAX_TEXTURE_SIDE} texels a side, at most "
                         f"{MAX_TEXELS} texels", found=f"{width}x{height}")
    if array.dtype == np.uint8 and kind == "color":
        array = array.astype(np.float32) / np.float32(255.0)
    elif array.dtype.kind != "f":
        raise InputError(f"{what} has an unsupported dtype", expected=expected, found=_describe(array))
    _finite(array, what, "finite values")
    array = array.astype(np.float32)
    if kind == "depth":
        if array.min() < 0.0 or array.max() > 1.0:
            raise InputError(f"{what} holds depths outside [0, 1]", expected="window depth in [0, 1]",
                             found=f"{float(array.min()):g}..{float(array.max()):g}")
        return np.ascontiguousarray(array[:, :, 0])
    if array.shape[2] == 1:
        array = np.repeat(array, 3, axis=2)
    if array.shape[2] == 3:
        array = np.concatenate([array, np.ones((height, width, 1), np.float32)], axis=2)
    return np.ascontiguousarray(array)


def _array_uniform(label: str, type_: Type, value: Any) -> np.ndarray:
    """A uniform array's value: exactly one row per element, ``(length, C)`` (``(length,)`` for float
    elements); no broadcasting, since a wrong count of path samples is a bug worth hearing about."""
    assert type_.element is not None
    shape = (type_.size, type_.element.components)
    shapes = [shape, shape[:1]] if shape[1] == 1 else [shape]
    expected = " or ".join(f"an array of shape {s}" for s in shapes) + " of numbers"
    array = _numeric(value, label, expected)
    if array.shape not in shapes:
        raise InputError(f"{label} has the wrong shape", expected=expected, found=_describe(array))
    _finite(array, label, expected)
    if np.abs(array).max(initial=0.0) > 3.4e38:
        raise InputError(f"{label} does not fit in float32", expected="|x| < 3.4e38", found=_describe(array))
    return array.astype(np.float64).reshape(shape)


def _uniform(name: str, type_: Type, value: Any, what: str = "uniform") -> np.ndarray:
    label = f"{what} '{name}' ({type_})"
    if type_.kind == "array":
        return _array_uniform(label, type_, value)
    if type_.kind == "matrix":
        expected = f"a ({type_.size}, {type_.size}) array of numbers"
    elif type_.components == 1:
        expected = "one number" + {"int": " (an integer)", "uint": " (an integer >= 0)"}.get(type_.scalar, "")
    else:
        expected = f"{type_.components} numbers or one" + {"int": " (integers)", "uint": " (integers >= 0)"}.get(
            type_.scalar, "")
    array = _numeric(value, label, expected)
    _finite(array, label, expected)
    if type_.kind == "matrix":
        if array.shape != (type_.size, type_.size):
            raise InputError(f"{label} has the wrong shape", expected=expected, found=_describe(array))
        return array.astype(np.float64)
    flat = array.reshape(-1)
    if flat.size == 1 and type_.components > 1:
        flat = np.repeat(flat, type_.components)
    if flat.size != type_.components:
        raise InputError(f"{label} has the wrong number of components", expected=expected, found=_describe(array))
    if type_.scalar in ("int", "uint"):
        low, high = INTEGER_RANGES[type_.scalar]
        if not np.array_equal(flat, np.trunc(flat)) or flat.min() < low or flat.max() > high:
            raise InputError(f"{label} needs integers", expected=f"integers in {low}..{high}",
                             found=_describe(array))
        flat = flat.astype(np.int64)
    else:
        flat = flat.astype(np.float64)
        if np.abs(flat).max() > 3.4e38:
            raise InputError(f"{label} is out of float32 range", expected="|value| < 3.4e38", found=_describe(array))
    return flat[0] if type_.components == 1 else flat


def _per_pixel(name: str, value: Any, width: int, height: int) -> np.ndarray:
    label = f"builtin '{name}'"
    expected = f"a ({height}, {width}, 3) array (the render size) or one vec3"
    array = _numeric(value, label, expected)
    _finite(array, label, expected)
    if array.size == 3:
        return np.ascontiguousarray(np.broadcast_to(array.reshape(1, 1, 3).astype(np.float32), (height, width, 3)))
    if array.shape != (height, width, 3):
        raise InputError(f"{label} has the wrong shape", expected=expected, found=_describe(array))
    return np.ascontiguousarray(array.astype(np.float32))


def check_size(size: Any) -> tuple[int, int]:
    """``(width, height)`` as two ints in 1..MAX_TEXTURE_SIDE."""
    try:
        width, height = size
    except (TypeError, ValueError):
        raise InputError("render size is not (width, height)", expected="two integers",
                         found=_describe(size)) from None
    for side in (width, height):
        if isinstance(side, bool) or not isinstance(side, int | np.integer) or not 1 <= side <= MAX_TEXTURE_SIDE:
            raise InputError("render size out of range", expected=f"integers in 1..{MAX_TEXTURE_SIDE}",
                             found=_describe(size))
    return int(width), int(height)


def estimated_cost(program: Program, size: tuple[int, int]) -> float:
    """Pixel-operations of one frame: each expression node once per pixel, loop bodies per iteration,
    function bodies per call (an upper bound: early exits are not credited)."""
    function_cost: dict[int, float] = {}

    def expr_cost(expr: Expr) -> float:
        total = 0.0
        for node in expr_nodes(expr):
            total += 1.0
            if node.op == "call":
                total += function_cost.get(id(node.attrs[0]), 0.0)
        return total

    def block_cost(stmts: list[Stmt]) -> float:
        total = 0.0
        for stmt in stmts:
            if isinstance(stmt, Let):
                total += expr_cost(stmt.value)
            else:
                per_iteration = block_cost(stmt.body) + sum(expr_cost(u) for u in stmt.updates)
                per_iteration += expr_cost(stmt.stop) if stmt.stop is not None else 0.0
                total += sum(expr_cost(i) for i in stmt.inits) + stmt.count * per_iteration
        return total

    for function in program.functions:  # callees come before callers
        function_cost[id(function)] = block_cost(function.body) + expr_cost(function.result)
    return (block_cost(program.fragment.body) + expr_cost(program.fragment.result)) * size[0] * size[1]


def require_textures(program: Program, inputs: Mapping[str, Any]) -> None:
    """Every texture ``program`` reads is in ``inputs``, or one :class:`InputError` naming it and the graph.

    No renderer substitutes anything for a missing texture (a black or stand-in image renders
    something plausible and wrong); the renderers that skip :func:`check_render_inputs` (the mesh
    draws) call this first. A texture declared ``required=True`` is missing the same way, and
    the test scene (``fixtures.scene_inputs``) refuses to stand in for it as well.
    """
    for texture in program.textures:
        if texture.name not in inputs or inputs[texture.name] is None:
            what = "required " if texture.required else ""
            raise InputError(f"{what}texture '{texture.name}' was not given to graph '{program.name}'"
                             + (f" ({texture.kind}: {texture.doc})" if texture.doc else f" ({texture.kind})"),
                             expected=("an (H, W, 4) or (H, W) array" if texture.kind == "color" else
                                       "an (H, W) array of window depths") +
                             (" (a required texture has no stand-in, not even in the test scene)"
                              if texture.required else "") + "; " + HOW_TO_GIVE.format(name=texture.name),
                             found="nothing")


def check_render_inputs(program: Program, inputs: Mapping[str, Any] | None, size: Any) -> dict[str, Any]:
    """Validate ``inputs`` for ``program`` at ``size`` and return them in canonical form (module doc)."""
    from ..builtins import BUILTINS

    width, height = check_size(size)
    cost = estimated_cost(program, (width, height))
    if cost > EVALUATION_BUDGET:
        raise InputError(f"graph '{program.name}' is too expensive to render at {width}x{height}",
                         expected=f"at most {EVALUATION_BUDGET:.0e} pixel-operations per frame (loops count "
                         "once per iteration)", found=f"{cost:.2e}")
    if inputs is None:
        inputs = {}
    if not isinstance(inputs, Mapping):
        raise InputError("render inputs are not a mapping", expected="a dict from input names to values",
                         found=_describe(inputs))
    uniforms = {u.name: u for u in program.uniforms}
    textures = {t.name: t for t in program.textures}
    known = set(uniforms) | set(textures) | (set(BUILTINS) - set(_DERIVED))
    unknown = sorted(str(k) for k in inputs if not isinstance(k, str) or k not in known)
    if unknown:
        raise InputError(f"unknown input(s) for graph '{program.name}'", expected=", ".join(sorted(known)) or "none",
                         found=", ".join(unknown)[:200])
    result: dict[str, Any] = {}
    for name, value in inputs.items():
        if name in textures:
            result[name] = _texture(name, textures[name].kind, value)
        elif name in uniforms:
            result[name] = _uniform(name, uniforms[name].type, value)
        elif name in _PER_PIXEL:
            result[name] = _per_pixel(name, value, width, height)
        else:
            result[name] = _uniform(name, BUILTINS[name], value, "builtin")
    require_textures(program, result)
    from ..backends.numpy_reference import BUILTIN_DEFAULTS

    for name in _PER_PIXEL:  # every renderer needs the G-buffer map; a missing one is the reference's default
        if name in program.builtins and name not in result:
            result[name] = _per_pixel(name, BUILTIN_DEFAULTS[name], width, height)
    return result
