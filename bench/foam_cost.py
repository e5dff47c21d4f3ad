"""Per-fragment cost and emitted size of the foam nodes (issue 16): texture reads and loop iterations
(counted from the program, as ``bench/shader_cost.py`` counts them), SPIR-V instruction counts of the
GLSL 330 output (glslang, then ``spirv-opt -O``) where the tools are installed, and the characters
and non-blank lines emitted per target.

Each node is wrapped in the smallest full-screen graph that feeds it from the G-buffer builtins
(the water point in view space and world xz), as a water material would. Figures are printed,
never asserted.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

import shader_cost  # noqa: E402

import watergraph as wg  # noqa: E402
from watergraph.backends.glsl import emit_glsl  # noqa: E402
from watergraph.backends.registry import TARGETS, emit_all  # noqa: E402
from watergraph.nodes.foam import crest_foam, shore_foam, surface_foam  # noqa: E402
from watergraph.nodes.projection import view_to_world_point  # noqa: E402
from watergraph.nodes.waves import gerstner_jacobian  # noqa: E402


def _world() -> tuple[wg.Value, wg.Value]:
    surface = wg.view_position()
    return surface, view_to_world_point(surface)


def jacobian_only() -> wg.Value:
    _, world = _world()
    return wg.vec3(gerstner_jacobian(world.xz, wg.time(), 1.0))


def crest_only() -> wg.Value:
    _, world = _world()
    return wg.vec3(crest_foam(world.xz, world.xz, wg.time(), 1.0, 0.9, 0.15, 4.0))


def shore_only() -> wg.Value:
    surface, world = _world()
    return wg.vec3(shore_foam(surface, world.xz, 0.6, 4.0))


def both() -> wg.Value:
    surface, world = _world()
    return wg.vec3(surface_foam(world.xz, surface, world.xz, 1.0))


GRAPHS = [wg.trace_graph(fn, name=name) for fn, name in (
    (jacobian_only, "gerstner_jacobian"), (crest_only, "crest_foam"), (shore_only, "shore_foam"),
    (both, "surface_foam"))]


def main() -> None:
    spirv = shutil.which("glslangValidator") and shutil.which("spirv-opt") and shutil.which("spirv-dis")
    for graph in GRAPHS:
        program = wg.compile_graph(graph)
        (depth, colour, iterations), _ = shader_cost.costs(program)
        print(f"{graph.name}:")
        print(f"  per fragment at most: {depth} depth reads, {colour} colour reads, {iterations} loop iterations")
        if spirv:
            counts = shader_cost.spirv_counts(emit_glsl(program))
            print(f"  SPIR-V instructions: glslang {counts.glslang}, canonicalised {counts.canonical}, "
                  f"spirv-opt -O {counts.optimised}")
        sizes = []
        for target, text in emit_all(program, list(TARGETS)).items():
            lines = sum(1 for line in text.splitlines() if line.strip())
            sizes.append(f"{target} {len(text)} chars / {lines} lines")
        print("  emitted: " + ", ".join(sizes))


if __name__ == "__main__":
    main()
