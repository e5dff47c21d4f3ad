"""The renderer-provided inputs (``screen_uv``, ``time``, the camera matrices...): their types and stages.

A fact of the graph, not of the DSL: the DSL builds ``builtin`` nodes from this table, the passes
check and stage them by it and every backend declares them from it, so it sits below all three
(``watergraph.dsl.BUILTINS`` re-exports it for users).
"""

from __future__ import annotations

from . import types as t
from .types import Type

BUILTINS: dict[str, Type] = {
    "screen_uv": t.VEC2,
    "frag_coord": t.VEC2,
    "resolution": t.VEC2,
    "time": t.FLOAT,
    "view_position": t.VEC3,
    "view_normal": t.VEC3,
    "world_position": t.VEC3,
    "camera_near": t.FLOAT,
    "camera_far": t.FLOAT,
    "projection": t.MAT4,
    "inverse_projection": t.MAT4,
    "view": t.MAT4,
    "inverse_view": t.MAT4,
    "camera_position": t.VEC3,
    "vertex_position": t.VEC3,
    "vertex_normal": t.VEC3,
    "vertex_uv": t.VEC2,
    "model_matrix": t.MAT4,
}
"""The renderer-provided inputs. ``screen_uv`` has its origin at the bottom-left with y up, in
[0, 1]; ``frag_coord`` is in pixels with the same origin, pixel centres at +0.5."""

BUILTIN_STAGES: dict[str, str] = {
    "screen_uv": "fragment",
    "frag_coord": "fragment",
    "view_position": "surface",
    "view_normal": "surface",
    "world_position": "surface",
    "vertex_position": "vertex",
    "vertex_normal": "vertex",
    "vertex_uv": "vertex",
}
"""The stage each builtin can be read in (absent: any stage, a per-draw value). ``vertex`` inputs
are mesh attributes, read per vertex; ``fragment`` inputs exist per pixel. ``surface`` builtins
(the view-space position and normal, and the world-space position, of the shaded surface) are
G-buffer reads in a full-screen graph and, in a material, the transforms of its own ``position``
and ``normal`` (see :mod:`watergraph.passes.stages`)."""
