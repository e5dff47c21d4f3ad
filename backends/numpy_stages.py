"""The NumPy reference for a material's vertex stage: its outputs at given mesh vertices.

This is the oracle of the vertex probe: every GPU backend's per-vertex outputs (read back by
transform feedback or a storage write) are diffed against it. Attributes are ``(N, 3)`` positions
and normals and ``(N, 2)`` uvs in object space; the other inputs are the renderer's, as for
:func:`~.numpy_reference.evaluate_program` (matrices row-major, numpy style).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from watergraph.errors import InputError
from watergraph.program import Program

from .clike import VERTEX_ATTRIBUTES
from .numpy_reference import Perturb, _Frame

ATTRIBUTE_WIDTHS = {"vertex_position": 3, "vertex_normal": 3, "vertex_uv": 2}


def evaluate_vertex_stage(program: Program, attributes: Mapping[str, Any], inputs: Mapping[str, Any] | None = None,
                          perturb: Perturb | None = None, depth_range: str = "gl",
                          resolution: tuple[int, int] = (1, 1)) -> dict[str, np.ndarray]:
    """``position``, ``normal`` (object space), ``clip`` and each varying by name, ``(N, C)`` float32.
    ``perturb`` is the evaluator hook of :func:`~.numpy_reference.evaluate_program` (the fuzzer's
    conditioning rule disturbs every op with it). ``depth_range`` is the clip-space convention of the
    backend being matched ("gl" or "zero_one"), which ``view_from_depth`` reads, as for the fragments.
    ``resolution`` is what the stage's ``resolution`` builtin reads: a draw's size in pixels; (1, 1) for
    the harness's vertex probes, which draw nothing (material seed 230201: the stage read the
    evaluator's row count instead)."""
    stage = program.vertex
    if stage is None:
        raise InputError(f"'{program.name}' has no vertex stage", expected="a @wg.material", found="a @wg.graph")
    given = {}
    count = None
    for name in VERTEX_ATTRIBUTES:
        if name not in stage.builtins and name not in attributes:
            continue
        if name not in attributes:
            raise InputError(f"attribute '{name}' was not given", expected=f"an (N, {ATTRIBUTE_WIDTHS[name]}) array",
                             found="nothing")
        array = np.asarray(attributes[name], dtype=np.float32)
        if array.ndim != 2 or array.shape[1] != ATTRIBUTE_WIDTHS[name] or (count is not None and len(array) != count):
            raise InputError(f"attribute '{name}' has the wrong shape",
                             expected=f"({count if count is not None else 'N'}, {ATTRIBUTE_WIDTHS[name]})",
                             found=str(array.shape))
        count = len(array)
        given[name] = array
    if count is None:
        raise InputError("no mesh attributes given", expected="vertex_position (N, 3) at least", found="nothing")
    frame = _Frame(program, dict(inputs or {}), count, 1, depth_range, perturb,
                   [b for b in program.builtins if b not in VERTEX_ATTRIBUTES])
    frame.builtins.update(given)
    frame.builtins["resolution"] = np.array([resolution], dtype=np.float32)
    with np.errstate(all="ignore"):
        frame.run(stage.body)
        normal = stage.normal if stage.normal is not None else None
        outputs = {
            "position": frame.expr(stage.outputs["position"]),
            "normal": frame.expr(normal) if normal is not None else given.get("vertex_normal",
                                                                              np.zeros((count, 3), np.float32)),
            "clip": frame.expr(stage.outputs["clip"]),
        }
        for varying in stage.varyings:
            outputs[varying.name] = frame.expr(varying.value)
    return {name: np.ascontiguousarray(np.broadcast_to(v, (count, v.shape[1])), dtype=np.float32)
            for name, v in outputs.items()}
