"""SSR accuracy near silhouettes on the analytic edge scenes of ``tests/ssr_edge_scenes.py``:
hits, misses and false hits (all water pixels, and those within 3 pixels of a change in the truth),
evaluated by the NumPy reference. Figures are printed, never asserted."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import watergraph as wg  # noqa: E402
from tests.ssr_edge_scenes import SCENES, near_edges, render, tally  # noqa: E402
from watergraph.nodes.ssr import screen_reflection  # noqa: E402


def ssr_graph(thickness: float) -> wg.Graph:
    def body() -> wg.Value:
        traced = screen_reflection(wg.view_position(), wg.normalize(wg.view_normal()), wg.vec3(0.0, 1.0, 0.0),
                                   40.0, 1.0, thickness, 0.02)
        return traced

    return wg.trace_graph(body)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--size", type=int, default=256)
    parser.add_argument("--thickness", type=float, nargs="*", default=[3.0])
    args = parser.parse_args()
    for thickness in args.thickness:
        graph = ssr_graph(thickness)
        for name, scene in SCENES.items():
            inputs, truth = render(scene, args.size)
            out = wg.evaluate(graph, inputs, (args.size, args.size))
            water = truth["water"]
            edges = near_edges(truth)
            print(f"{name} (thickness {thickness:g} px, {args.size}x{args.size}, {int(water.sum())} water pixels "
                  f"whose ray rises, {int(edges.sum())} near edges)")
            print(f"  all water:  {tally(truth, out, water)}")
            print(f"  near edges: {tally(truth, out, edges)}")


if __name__ == "__main__":
    main()
