"""Render a frame (a chain of passes) on any backend: each pass's output is the next pass's input.

Every pass is rendered by :func:`~watergraph.harness.render.render` like any graph; what this adds is
the wiring the frame's description states: a pass's ``frame_color`` input is the image the previous
pass returned on the *same* backend (so a backend is judged on its own chain, errors and all), as
its RGBA8 target stores it (:func:`stored_rgba8`: a NaN is 0), and
the application targets (``scene_color``, ``scene_depth``, G-buffer builtins, ...) come from the
inputs given, or the standard fixture scene. The image travels through 8 bits, as the description's
``rgba8unorm`` intermediate targets say (:func:`~watergraph.harness.render.inputs_for` quantises
every colour texture the same way for every backend, the reference included).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..frame import PREVIOUS_COLOR, Frame
from ..passes import compile_graph
from ..program import Program
from .render import Inputs, reference_image, render


def pass_inputs(inputs: Inputs, previous: np.ndarray | None) -> Any:
    """The inputs of one pass as :func:`render` takes them: the application's (each pass keeps the
    ones it declares), with ``previous`` as its ``frame_color`` -- what a backend and a reference
    fed the same previous image both receive."""
    def provide(program: Program, size: tuple[int, int], convention: str) -> dict[str, Any]:
        if inputs is None:
            from .fixtures import scene_inputs

            given = scene_inputs(program, size, convention)
        else:
            offered = inputs(program, size, convention) if callable(inputs) else inputs
            known = {t.name for t in program.textures} | set(program.builtins) | {u.name for u in program.uniforms}
            given = {name: value for name, value in offered.items() if name in known}
        if previous is not None and any(t.name == PREVIOUS_COLOR for t in program.textures):
            given[PREVIOUS_COLOR] = stored_rgba8(previous)
        return given

    return provide


def stored_rgba8(image: np.ndarray) -> np.ndarray:
    """What an ``rgba8unorm`` target holds of a pass's image, as floats: clamped to [0, 1] and rounded
    to 8 bits, a NaN stored as 0 (D3D's and Vulkan's rule; GL leaves it undefined, and the harness
    stores every backend's image, the reference's included, the same way)."""
    finite = np.nan_to_num(np.asarray(image, dtype=np.float64), nan=0.0, posinf=1.0, neginf=0.0)
    return (np.clip(np.rint(finite * 255.0), 0, 255) / 255.0).astype(np.float32)


def render_frame(frame: Frame, backend: str, inputs: Inputs = None, size: tuple[int, int] = (256, 256),
                 programs: list[Program] | None = None) -> list[np.ndarray]:
    """Every pass's image on ``backend``, in order; the last one is the frame.

    ``inputs`` is as for :func:`render` (a dict, a callable, or None for the fixture scene) and feeds
    every pass its application targets; it may hold the inputs of all passes together (each pass
    takes the ones it declares).
    """
    programs = programs or [compile_graph(p.graph) for p in frame.passes]
    images: list[np.ndarray] = []
    previous = None
    for program in programs:
        previous = render_pass(program, backend, previous, inputs, size)
        images.append(previous)
    return images


def render_pass(program: Program, backend: str, previous: np.ndarray | None, inputs: Inputs = None,
                size: tuple[int, int] = (256, 256)) -> np.ndarray:
    """One pass on ``backend``, reading ``previous`` as its ``frame_color`` (any backend's image).

    ``backend`` may also be ``"numpy@gl"`` or ``"numpy@zero_one"``: the reference as a backend of that
    depth convention renders it (:func:`~watergraph.harness.render.reference_image`)."""
    if backend.startswith("numpy@"):
        return reference_image(program, backend.split("@", 1)[1], pass_inputs(inputs, previous), size)
    return render(program, backend, pass_inputs(inputs, previous), size)


__all__ = ["pass_inputs", "render_frame", "render_pass", "stored_rgba8"]
