"""Conformance of a frame: every backend's chain against the NumPy reference's, pass by pass.

Each backend renders the whole chain on its own (a pass reads what that backend's previous pass
wrote), and each pass's image is compared with the reference's image of the same pass; the last
pass is the final image. A pass is judged by its own graph's tolerance; the final image by the
loosest limits of all passes, because an earlier pass's allowed differences (an SSR hit flipping to
a miss on one GPU) travel down the chain, and anti-aliasing spreads them over a few neighbours.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import BackendUnavailable, WatergraphError
from ..frame import Frame
from ..harness.chain import render_frame
from ..harness.render import Inputs
from ..passes import compile_graph
from .metrics import compare, failures, tolerance_for


@dataclass
class PassResult:
    name: str
    metrics: dict[str, Any]
    problems: list[str]


@dataclass
class FrameBackendResult:
    backend: str
    status: str  # "pass", "fail", "unavailable", "error"
    passes: list[PassResult] = field(default_factory=list)
    final_problems: list[str] = field(default_factory=list)
    note: str = ""


def final_tolerance(frame: Frame, override: dict[str, float] | None = None) -> dict[str, float]:
    """The loosest limit of each kind over the frame's passes."""
    limits = [tolerance_for(p.graph.tolerance, override) for p in frame.passes]
    return {key: max(limit[key] for limit in limits) for key in limits[0]}


def conform_frame(frame: Frame, backends: list[str], size: tuple[int, int], inputs: Inputs = None,
                  tolerance: dict[str, float] | None = None
                  ) -> tuple[list[FrameBackendResult], dict[str, list[np.ndarray]]]:
    """Render the chain on every backend and compare each pass; images by backend ('numpy' included)."""
    programs = [compile_graph(p.graph) for p in frame.passes]
    reference = render_frame(frame, "numpy", inputs, size, programs)
    images = {"numpy": reference}
    results = []
    for backend in backends:
        if backend == "numpy":
            continue
        try:
            chain = render_frame(frame, backend, inputs, size, programs)
        except BackendUnavailable as error:
            results.append(FrameBackendResult(backend, "unavailable", note=str(error)))
            continue
        except WatergraphError as error:
            results.append(FrameBackendResult(backend, "error", note=str(error)))
            continue
        images[backend] = chain
        passes = []
        for frame_pass, expected, image in zip(frame.passes, reference, chain, strict=True):
            comparison = compare(expected, image)
            passes.append(PassResult(frame_pass.graph.name, comparison.to_dict(),
                                     failures(comparison, tolerance_for(frame_pass.graph.tolerance, tolerance))))
        final = failures(compare(reference[-1], chain[-1]), final_tolerance(frame, tolerance))
        failed = bool(final) or any(p.problems for p in passes)
        results.append(FrameBackendResult(backend, "fail" if failed else "pass", passes, final))
    return results, images


__all__ = ["FrameBackendResult", "PassResult", "conform_frame", "final_tolerance"]
