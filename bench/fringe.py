"""Fringe pixels per backend on the fringe scene (tests/fringe_scene.py): (a) 4x MSAA resolved
before the fog, (b) single-sampled geometry, fog, then FXAA. Figures are printed, never asserted."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.fringe_scene import predicted_msaa_fringe, silhouette
from tests.test_fringe import SIZE, counts
from watergraph.errors import BackendUnavailable
from watergraph.harness.render import BACKENDS


def main() -> None:
    edge, coverage = silhouette(SIZE)
    print(f"{SIZE[0]}x{SIZE[1]}: {int(edge.sum())} silhouette pixels, {int(((coverage > 0) & (coverage < 1)).sum())} "
          f"partially covered; closed-form prediction for (a): {predicted_msaa_fringe(SIZE)}")
    for backend in BACKENDS:
        try:
            with_msaa, with_fxaa = counts(backend)
        except BackendUnavailable as error:
            print(f"  {backend:16s} unavailable: {error}")
            continue
        print(f"  {backend:16s} (a) MSAA then fog: {with_msaa:3d} fringe pixels   (b) fog then FXAA: {with_fxaa}")


if __name__ == "__main__":
    main()
