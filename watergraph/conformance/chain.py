"""Conformance of a frame: every pass, and the final image, against the NumPy reference.

* Each pass alone: the backend renders it from the *reference's* image of the previous pass, and is
  judged by that pass's own graph tolerance -- a pass's own differences, not its inputs'. The
  reference is the NumPy chain in the backend's own depth convention (as for single graphs).
* The final image: the backend renders the whole chain on its own (each pass reads what that
  backend's previous pass wrote) and is judged by :func:`final_tolerance`: the loosest limits of
  all passes, with at most :data:`CHAIN_FRACTION_OVER` of the pixels over 1/255. An intermediate
  target is 8 bits: a value that differs from the reference's in its last float bit rounds to the
  other 8-bit step where it lies on a rounding boundary, and every later pass then sees a 1/255
  difference there (on the lake frame: 1.8% of the pixels on llvmpipe at 64x48, none on SwiftShader);
  an earlier pass's allowed differences (an SSR hit flipping to a miss) travel down the chain too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import BackendUnavailable, WatergraphError
from ..frame import Frame
from ..harness.chain import render_frame, render_pass
from ..harness.render import DEPTH_CONVENTION, Inputs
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
    final_metrics: dict[str, Any] = field(default_factory=dict)


CHAIN_FRACTION_OVER = 0.05


def final_tolerance(frame: Frame, override: dict[str, float] | None = None) -> dict[str, float]:
    """The loosest limit of each kind over the frame's passes, and the chain's share of 1/255 steps."""
    limits = [tolerance_for(p.graph.tolerance, override) for p in frame.passes]
    loosest = {key: max(limit[key] for limit in limits) for key in limits[0]}
    loosest["max_fraction_over"] = max(loosest["max_fraction_over"], CHAIN_FRACTION_OVER)
    return loosest


def conform_frame(frame: Frame, backends: list[str], size: tuple[int, int], inputs: Inputs = None,
                  tolerance: dict[str, float] | None = None
                  ) -> tuple[list[FrameBackendResult], dict[str, list[np.ndarray]]]:
    """Render the chain on every backend and compare each pass; images by backend ('numpy' included)."""
    programs = [compile_graph(p.graph) for p in frame.passes]
    conventions = {"gl"} | {DEPTH_CONVENTION[b] for b in backends if b in DEPTH_CONVENTION}
    references = {c: render_frame(frame, f"numpy@{c}", inputs, size, programs) for c in sorted(conventions)}
    images = {"numpy": references["gl"]} | {f"numpy@{c}": references[c] for c in references if c != "gl"}
    results = []
    for backend in backends:
        if backend == "numpy":
            continue
        try:
            chain = render_frame(frame, backend, inputs, size, programs)
            # (the per-pass renders below reuse the same backend: unavailable is decided here)
        except BackendUnavailable as error:
            results.append(FrameBackendResult(backend, "unavailable", note=str(error)))
            continue
        except WatergraphError as error:
            results.append(FrameBackendResult(backend, "error", note=str(error)))
            continue
        images[backend] = chain
        reference = references[DEPTH_CONVENTION[backend]]
        passes = []
        for index, (frame_pass, program) in enumerate(zip(frame.passes, programs, strict=True)):
            previous = reference[index - 1] if index else None
            image = chain[0] if index == 0 else render_pass(program, backend, previous, inputs, size)
            comparison = compare(reference[index], image)
            passes.append(PassResult(frame_pass.graph.name, comparison.to_dict(),
                                     failures(comparison, tolerance_for(frame_pass.graph.tolerance, tolerance))))
        final_comparison = compare(reference[-1], chain[-1])
        final = failures(final_comparison, final_tolerance(frame, tolerance))
        failed = bool(final) or any(p.problems for p in passes)
        results.append(FrameBackendResult(backend, "fail" if failed else "pass", passes, final,
                                          final_metrics=final_comparison.to_dict()))
    return results, images


__all__ = ["FrameBackendResult", "PassResult", "conform_frame", "final_tolerance"]
