"""Shrink a failing graph to a small reproducer with the same failure class.

The generator reads a stream of choices where 0 is always the simplest option, so shrinking works on
that stream, as hypothesis does on its own: delete runs of choices, then lower single choices to 0,
keeping each step only if the graph still fails the same way (same :meth:`Failure.key`).
"""

from __future__ import annotations

from collections.abc import Callable

from .generator import GraphSource, ReplayChooser, generate
from .oracles import CPU_BACKENDS, Failure, check


def _oracle_for(stage: str) -> Callable[[GraphSource], list[Failure]]:
    """Only the oracle that failed, so each shrink step is cheap."""
    passes_off = stage.endswith(" (passes off)")  # found on the unoptimised program, a metamorphic check
    stage = stage.removesuffix(" (passes off)")
    backend = stage.split(":", 1)[1] if stage.startswith(("render:", "mismatch:")) else None
    validate = stage.startswith("validate:")
    metamorphic = stage.startswith("metamorphic:") or passes_off
    backends = (backend,) if backend and backend != "numpy" else ()

    def run(source: GraphSource) -> list[Failure]:
        return check(source, backends=backends or (), validate=validate, metamorphic=metamorphic).failures

    return run


def _frame_oracle(stage: str) -> Callable[[GraphSource], list[Failure]]:
    """Only the frame oracle that failed (``frames.py``): its backend, its validators."""
    from .frames import check_frame, validate_frame_tsl_batch

    backend = stage.split(":", 1)[1] if stage.startswith(("render:", "mismatch:")) else None
    backends = (backend,) if backend and backend != "numpy" else ()

    def run(source: GraphSource) -> list[Failure]:
        verdict = check_frame(source, backends=backends, validate=stage.startswith("validate:"))
        if stage.startswith("validate:node-three"):
            validate_frame_tsl_batch([verdict])
        return verdict.failures

    return run


def _material_oracle(source: GraphSource) -> list[Failure]:
    from .materials import check_material

    return check_material(source).failures


def minimize(source: GraphSource, failure: Failure, budget_checks: int = 400, material: bool = False,
             frame: bool = False) -> GraphSource:
    """The smallest source found (by choice count, then text length) that still fails with ``failure.key()``;
    ``material``: the source came from :func:`.materials.generate_material` (all its oracles rerun);
    ``frame``: from :func:`.frames.generate_frame`."""
    from .frames import generate_frame
    from .materials import generate_material

    target = failure.key()
    oracle = _material_oracle if material else _frame_oracle(failure.stage) if frame else _oracle_for(failure.stage)
    regenerate = generate_material if material else generate_frame if frame else generate
    checks = 0

    def still_fails(choices: list[int]) -> GraphSource | None:
        nonlocal checks
        checks += 1
        candidate = regenerate(ReplayChooser(choices), source.budget)
        if any(f.key() == target for f in oracle(candidate)):
            return candidate
        return None

    best = source
    choices = list(source.record)
    chunk = max(1, len(choices) // 4)
    while chunk >= 1 and checks < budget_checks:
        start = 0
        while start < len(choices) and checks < budget_checks:
            trial = choices[:start] + choices[start + chunk:]
            found = still_fails(trial)
            if found is not None:
                choices, best = trial, found
            else:
                start += chunk
        chunk //= 2
    for index in range(len(choices)):
        if checks >= budget_checks:
            break
        if choices[index] == 0:
            continue
        trial = [*choices[:index], 0, *choices[index + 1:]]
        found = still_fails(trial)
        if found is not None:
            choices, best = trial, found
    return best


__all__ = ["CPU_BACKENDS", "minimize"]
