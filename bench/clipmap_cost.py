"""Cost of the clipmap surface (nodes/clipmap.py): per-vertex texture reads and loop iterations (counted
on the program as bench/shader_cost.py counts a fragment), emitted size per target, SPIR-V size of
the vertex shader, and the vertex and triangle counts of the clipmap mesh per level.

Two materials: the node alone (the rest position, flat colour) and the node feeding the Gerstner
waves (what an ocean draws). Figures are printed, never asserted.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from shader_cost import add, block_cost, expr_cost, function_cost

import watergraph as wg
from watergraph.backends.glsl_stages import emit_glsl_vertex
from watergraph.backends.registry import material_files
from watergraph.nodes.clipmap import clipmap_world_xz
from watergraph.nodes.clipmap_geometry import clipmap_geometry
from watergraph.nodes.waves import gerstner_offset
from watergraph.program import Program


def clipmap_only():
    """The clipmap's rest positions, flat colour."""
    centre = wg.uniform("clipmap_centre", wg.vec2, (0.0, 0.0), doc="the world (x, z) the clipmap follows (m)")
    rest = clipmap_world_xz(wg.vertex_position(), wg.vertex_uv(), centre).xy
    return {"position": wg.vec3(rest.x, 0.0, rest.y), "color": wg.vec3(0.1, 0.3, 0.4)}


def clipmap_gerstner():
    """The clipmap feeding the Gerstner waves."""
    centre = wg.uniform("clipmap_centre", wg.vec2, (0.0, 0.0), doc="the world (x, z) the clipmap follows (m)")
    rest = clipmap_world_xz(wg.vertex_position(), wg.vertex_uv(), centre).xy
    offset = gerstner_offset(rest, wg.time(), 1.0)
    return {"position": wg.vec3(rest.x, 0.0, rest.y) + offset, "color": wg.vec3(0.1, 0.3, 0.4) + offset.y * 0.1}


def vertex_cost(program: Program) -> tuple[int, int, int]:
    """(depth reads, colour reads, loop iterations) per vertex, at most."""
    stage = program.vertex
    assert stage is not None
    functions: dict[int, tuple[int, int, int]] = {}
    for function in stage.functions:  # callees come first
        functions[id(function)] = function_cost(function, functions)
    total = block_cost(stage.body, functions)
    for result in stage.roots():
        total = add(total, expr_cost(result, functions))
    return total


def spirv_vertex_instructions(program: Program) -> int | None:
    """Instructions of glslang's SPIR-V for the GLSL 330 vertex shader, or None without glslang."""
    with tempfile.TemporaryDirectory() as scratch:
        source = Path(scratch) / "shader.vert"
        source.write_text(emit_glsl_vertex(program))
        binary = Path(scratch) / "shader.spv"
        try:
            subprocess.run(["glslangValidator", "-G", "--auto-map-locations", "--auto-map-bindings", "-S", "vert",
                            str(source), "-o", str(binary)], check=True, capture_output=True)
            text = subprocess.run(["spirv-dis", str(binary)], check=True, capture_output=True, text=True).stdout
        except (OSError, subprocess.CalledProcessError):
            return None
    return sum(1 for line in text.splitlines() if line.strip() and not line.lstrip().startswith(";"))


def main() -> None:
    for material in (clipmap_only, clipmap_gerstner):
        program = wg.compile_graph(wg.material(material))
        depth, colour, iterations = vertex_cost(program)
        print(f"{material.__name__}:")
        print(f"  per vertex at most: {depth} depth reads, {colour} colour reads, {iterations} loop iterations")
        sizes = ", ".join(f"{suffix} {len(text.encode())} B" for suffix, text in material_files(program).items())
        print(f"  emitted: {sizes}")
        print(f"  SPIR-V instructions of the GLSL 330 vertex shader (glslang): {spirv_vertex_instructions(program)}")
    for levels, half_cells, spacing in ((7, 32, 0.5), (4, 12, 0.25)):
        geometry = clipmap_geometry(levels, half_cells, spacing)
        per_level = [b - a for a, b in zip(geometry.level_starts, geometry.level_starts[1:], strict=False)]
        reach = half_cells * spacing * 2 ** (levels - 1)
        print(f"clipmap_geometry(levels={levels}, half_cells={half_cells}, spacing={spacing}): vertices per level "
              f"{per_level}, {len(geometry.vertices)} in all, {len(geometry.indices) // 3} triangles, "
              f"{len(geometry.vertices) * 32 + len(geometry.indices) * 4} bytes; reaches {reach:g} m")


if __name__ == "__main__":
    main()
