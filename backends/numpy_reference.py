"""The NumPy reference evaluator: the oracle every backend is diffed against.

It interprets a :class:`~watergraph.program.Program` for all pixels at once, in float32, with the
op table's semantics. Loops run for every pixel together; a per-pixel ``active`` mask freezes the
state of pixels whose loop has exited (early exit), and the loop ends when no pixel is active.

Image convention (the same for inputs and the output): arrays are ``(H, W, C)`` with the *top* row
first, as image files store them. ``screen_uv`` and texture coordinates have their origin at the
bottom-left (y up), texel centres at ``(i + 0.5) / N``; colour textures are sampled bilinearly and
depth textures at the nearest texel, both clamped to the edge.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from watergraph.builtins import BUILTINS
from watergraph.constants import constant_array
from watergraph.errors import InputError
from watergraph.ops import VIEW_FROM_DEPTH, evaluate_op
from watergraph.program import Expr, FunctionDef, Let, LoopStmt, Program, Stmt
from watergraph.types import Type

F32 = np.float32
PER_PIXEL_BUILTINS = ("view_position", "view_normal", "world_position")
BUILTIN_DEFAULTS: dict[str, Any] = {
    "time": 0.0,
    "camera_near": 0.1,
    "camera_far": 100.0,
    "projection": np.eye(4),
    "inverse_projection": np.eye(4),
    "view": np.eye(4),
    "inverse_view": np.eye(4),
    "model_matrix": np.eye(4),
    "camera_position": (0.0, 0.0, 0.0),
    "view_position": (0.0, 0.0, -1.0),
    "view_normal": (0.0, 0.0, 1.0),
    "world_position": (0.0, 0.0, -1.0),  # view_position's default seen through the identity inverse_view
}
Perturb = Callable[[str, np.ndarray, list[np.ndarray]], np.ndarray]
"""``(op, result, operands) -> result``: a hook that may disturb every op's result (the fuzzer's
conditioning rule uses it to find pixels whose value depends on last-bit rounding)."""
CONVENTIONS = {"depth_range": "gl"}
"""The reference's clip-space depth convention: NDC z in [-1, 1] (OpenGL), as the harness feeds it."""


def _uniform_array(type_: Type, value: Any, name: str) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64)
    if type_.kind == "array":  # one row per element: (length, C), or (length,) for float elements
        assert type_.element is not None
        shape = (type_.size, type_.element.components)
        if array.shape not in (shape, shape[:1] if shape[1] == 1 else shape):
            raise InputError(f"uniform array '{name}' has the wrong shape", expected=str(shape), found=str(array.shape))
        return array.reshape(1, *shape).astype(np.float32)
    if type_.kind == "matrix":
        if array.shape != (type_.size, type_.size):
            raise InputError(f"uniform '{name}' has the wrong shape", expected=f"({type_.size}, {type_.size})",
                             found=str(array.shape))
        return array.T.reshape(1, type_.size, type_.size).astype(np.float32)  # m[row][col] -> m[col][row]
    if array.size == 1 and type_.components > 1:
        array = np.repeat(array.reshape(1), type_.components)
    if array.size != type_.components:
        raise InputError(f"uniform '{name}' has the wrong number of components", expected=str(type_.components),
                         found=str(array.size))
    dtype = {"int": np.int32, "uint": np.uint32}.get(type_.scalar, np.float32)
    return array.reshape(1, type_.components).astype(np.int64 if dtype != np.float32 else dtype).astype(dtype)


class _Frame:
    """The per-pixel environment of one evaluation."""

    def __init__(self, program: Program, inputs: Mapping[str, Any], width: int, height: int, depth_range: str,
                 perturb: Perturb | None = None, builtins: list[str] | None = None) -> None:
        """``builtins`` are those to compute (default: every builtin the program reads)."""
        self.program = program
        self.perturb = perturb
        self.width = width
        self.height = height
        self.depth_range = depth_range
        self.values: dict[int, np.ndarray] = {}
        self.varyings: list[np.ndarray] = []  # a material's fragment stage: the interpolated varyings
        known = {u.name for u in program.uniforms} | {t.name for t in program.textures} | set(BUILTINS)
        unknown = sorted(set(inputs) - known)
        if unknown:
            raise InputError(f"unknown input(s) for graph '{program.name}'", expected=", ".join(sorted(known)),
                             found=", ".join(unknown))
        self.uniforms = {
            u.name: _uniform_array(u.type, inputs[u.name], u.name) if u.name in inputs
            else constant_array(u.type, u.default)
            for u in program.uniforms
        }
        self.textures: dict[str, np.ndarray] = {}
        for texture in program.textures:
            if texture.name not in inputs:
                raise InputError(f"texture '{texture.name}' was not given", expected="an (H, W, 4) or (H, W) array",
                                 found="nothing")
            data = np.asarray(inputs[texture.name], dtype=np.float32)
            if data.ndim == 2:
                data = data[:, :, None]
            if data.ndim != 3 or data.shape[2] not in (1, 3, 4):
                raise InputError(f"texture '{texture.name}' has the wrong shape", expected="(H, W), (H, W, 3|4)",
                                 found=str(data.shape))
            if texture.kind == "color" and data.shape[2] != 4:
                data = np.concatenate([np.repeat(data, 3, axis=2) if data.shape[2] == 1 else data,
                                       np.ones((*data.shape[:2], 1), np.float32)], axis=2)
            if texture.kind == "depth":
                data = data[:, :, :1]
            self.textures[texture.name] = np.ascontiguousarray(data)
        self.builtins = self._builtins(inputs, program.builtins if builtins is None else builtins)

    def _builtins(self, inputs: Mapping[str, Any], names: list[str]) -> dict[str, np.ndarray]:
        w, h = self.width, self.height
        cols, rows = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
        frag = np.stack([cols + F32(0.5), (F32(h) - rows) - F32(0.5)], axis=-1).reshape(-1, 2)
        resolution = np.array([[w, h]], dtype=np.float32)
        values = {"frag_coord": frag, "resolution": resolution, "screen_uv": frag / resolution}
        for name in names:
            if name in values:
                continue
            raw = inputs.get(name, BUILTIN_DEFAULTS[name])
            type_ = BUILTINS[name]
            if name in PER_PIXEL_BUILTINS and np.ndim(raw) == 3:
                array = np.asarray(raw, dtype=np.float32)
                if array.shape != (h, w, 3):
                    raise InputError(f"builtin '{name}' has the wrong shape", expected=f"({h}, {w}, 3)",
                                     found=str(array.shape))
                values[name] = array.reshape(-1, 3)
            else:
                values[name] = _uniform_array(type_, raw, name)
        return values

    # --- expressions -----------------------------------------------------------------------------

    def expr(self, e: Expr) -> np.ndarray:
        op = e.op
        if op == "ref":
            assert e.temp is not None
            return self.values[id(e.temp)]
        if op == "const":
            return constant_array(e.type, e.attrs[0])
        if op == "uniform":
            return self.disturbed(op, self.uniforms[e.attrs[0]], [])
        if op == "builtin":
            return self.disturbed(op, self.builtins[e.attrs[0]], [])
        if op == "varying":
            return self.varyings[e.attrs[0]]
        if op == "texture":
            raise AssertionError("textures are only read through sample/load")
        if op == "call":
            return self.call(e.attrs[0], [self.expr(a) for a in e.args])
        if op in ("sample", "sample_level"):
            return self.disturbed(op, self.sample(e.args[0], self.expr(e.args[1])), [])
        if op == "load":
            return self.load(e.args[0], self.expr(e.args[1]))
        if op == "texture_size":
            data = self.textures[e.args[0].attrs[0]]
            return np.array([[data.shape[1], data.shape[0]]], dtype=np.float32)
        if op == "view_from_depth":
            uv, depth, inverse = (self.expr(a) for a in e.args)
            return self.disturbed(op, VIEW_FROM_DEPTH(uv, depth, inverse, self.depth_range), [uv, depth])
        args = [self.expr(a) for a in e.args]
        return self.disturbed(op, evaluate_op(op, args, e.attrs, tuple(a.type for a in e.args)), args)

    def disturbed(self, op: str, result: np.ndarray, args: list[np.ndarray]) -> np.ndarray:
        return result if self.perturb is None else self.perturb(op, result, args)

    def _texture(self, texture: Expr) -> tuple[np.ndarray, str]:
        name = texture.attrs[0]
        return self.textures[name], ("depth" if texture.type.name == "depth2d" else "color")

    @staticmethod
    def _wrap(index: np.ndarray, size: int, mode: str) -> np.ndarray:
        return np.mod(index, size) if mode == "repeat" else np.clip(index, 0, size - 1)

    def sample(self, texture: Expr, uv: np.ndarray) -> np.ndarray:
        """The filtered (colour) or nearest (depth) read at ``uv``. A NaN coordinate reads an
        undefined texel on a GPU, so its result is NaN here: an undefined value stays undefined
        (the fuzzer's conditioning rule leaves such pixels out) instead of passing as texel 0."""
        read = self._sample(texture, np.nan_to_num(uv, nan=0.0, posinf=2.0, neginf=-1.0))
        undefined = np.isnan(uv).any(axis=-1)
        if undefined.any():
            read = np.where(np.broadcast_to(undefined, read.shape[:1])[:, None], np.float32(np.nan), read)
        return read

    def _sample(self, texture: Expr, uv: np.ndarray) -> np.ndarray:
        data, kind = self._texture(texture)
        h, w = data.shape[:2]
        u = uv[:, 0]
        v = uv[:, 1]
        if kind == "depth":
            x = np.clip(np.floor(u * F32(w)), 0, w - 1).astype(np.int64)
            y = np.clip(np.floor(v * F32(h)), 0, h - 1).astype(np.int64)
            return data[h - 1 - y, x, :1]
        tx = u * F32(w) - F32(0.5)
        ty = v * F32(h) - F32(0.5)
        x0 = np.floor(tx)
        y0 = np.floor(ty)
        fx = (tx - x0)[:, None]
        fy = (ty - y0)[:, None]
        x0i = x0.astype(np.int64)
        y0i = y0.astype(np.int64)
        wrap = texture.attrs[2]
        xa = self._wrap(x0i, w, wrap)
        xb = self._wrap(x0i + 1, w, wrap)
        ya = h - 1 - self._wrap(y0i, h, wrap)
        yb = h - 1 - self._wrap(y0i + 1, h, wrap)
        top = data[yb, xa] * (F32(1) - fx) + data[yb, xb] * fx
        bottom = data[ya, xa] * (F32(1) - fx) + data[ya, xb] * fx
        return (bottom * (F32(1) - fy) + top * fy).astype(np.float32)

    def load(self, texture: Expr, texel: np.ndarray) -> np.ndarray:
        data, kind = self._texture(texture)
        h, w = data.shape[:2]
        x = np.clip(texel[:, 0], 0, w - 1)
        y = np.clip(texel[:, 1], 0, h - 1)
        out = data[h - 1 - y, x]
        return out[:, :1] if kind == "depth" else out

    # --- statements ------------------------------------------------------------------------------

    def call(self, function: FunctionDef, args: list[np.ndarray]) -> np.ndarray:
        saved = {id(p): self.values.get(id(p)) for p in function.params}
        for param, value in zip(function.params, args, strict=True):
            self.values[id(param)] = value
        self.run(function.body)
        result = self.expr(function.result)
        for key, previous in saved.items():
            if previous is not None:
                self.values[key] = previous
        return result

    def run(self, stmts: list[Stmt]) -> None:
        for stmt in stmts:
            if isinstance(stmt, Let):
                self.values[id(stmt.temp)] = self.expr(stmt.value)
            else:
                self.loop(stmt)

    def loop(self, stmt: LoopStmt) -> None:
        states: list[np.ndarray] = [self.expr(init) for init in stmt.inits]
        count = self.width * self.height
        active = np.ones((count, 1), dtype=bool)
        for state, value in zip(stmt.states, states, strict=True):
            self.values[id(state)] = value
        for i in range(stmt.count):
            self.values[id(stmt.index)] = np.full((1, 1), i, dtype=np.int32)
            self.run(stmt.body)
            updated = [self.expr(u) for u in stmt.updates]
            stop = self.expr(stmt.stop) if stmt.stop is not None else None
            for state, value in zip(stmt.states, updated, strict=True):
                current = self.values[id(state)]
                mask = active if max(current.ndim, value.ndim) == 2 else active[:, :, None]
                self.values[id(state)] = np.where(mask, value, current)
            if stop is not None:
                active = active & ~np.broadcast_to(stop, active.shape)
                if not active.any():
                    break

    def output(self) -> np.ndarray:
        self.run(self.program.fragment.body)
        color = np.broadcast_to(self.expr(self.program.fragment.result), (self.width * self.height, 4))
        # a copy, always: a per-pixel result is a read-only broadcast view that ascontiguousarray would return as is
        return np.array(color.reshape(self.height, self.width, 4), dtype=np.float32)


def evaluate_program(
    program: Program, inputs: Mapping[str, Any] | None = None, size: tuple[int, int] = (64, 64),
    depth_range: str = CONVENTIONS["depth_range"], perturb: Perturb | None = None,
) -> np.ndarray:
    """Render ``program`` at ``size = (width, height)``; returns ``(H, W, 4)`` float32, top row first."""
    if program.vertex is not None:
        raise InputError(f"'{program.name}' is a material: its image needs a mesh", expected="a full-screen "
                         "@wg.graph", found="a @wg.material",
                         hint="render it with watergraph.harness.mesh, or evaluate its vertex stage with "
                              "watergraph.backends.numpy_stages.evaluate_vertex_stage")
    width, height = size
    frame = _Frame(program, dict(inputs or {}), int(width), int(height), depth_range, perturb)
    with np.errstate(all="ignore"):
        return frame.output()

