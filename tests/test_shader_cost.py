"""bench/shader_cost.py's SPIR-V accounting: what it counts as glslang's encoding (merged loads of
read-only memory, constant vectors built at run time, Fma contractions) apart from redundancy, on a
shader whose every count follows from how glslang encodes GLSL (one load per use of a name, a
scalar literal in vector arithmetic as OpCompositeConstruct of constants)."""

from __future__ import annotations

import shutil
import sys

import pytest

from watergraph.errors import BackendUnavailable

from .conftest import ROOT, need

sys.path.insert(0, str(ROOT / "bench"))
import shader_cost

SOURCE = """#version 330 core
uniform vec2 scale;
uniform float shift;
out vec4 color;
void main() {
    vec2 a = gl_FragCoord.xy * scale;         // scale: load 1; gl_FragCoord: load 1
    vec2 b = a * scale + shift;               // scale: load 2 (a multiply then an add: one Fma per lane)
    vec2 c = b - 1.0;                         // a constant vec2(1.0) built at run time
    color = vec4(c * scale, a + b);           // scale: load 3
}
"""
REDUNDANT = SOURCE.replace("color = vec4(c * scale, a + b);",
                           "color = vec4(c * scale, a + b) + vec4(c * scale, a + b);")


def _spirv_tools() -> None:
    missing = [tool for tool in ("glslangValidator", "spirv-opt", "spirv-dis") if shutil.which(tool) is None]
    if missing:
        raise BackendUnavailable("SPIR-V tools missing", expected="glslang-tools and spirv-tools", found=str(missing))


@pytest.fixture(scope="module")
def tools() -> None:
    need(_spirv_tools, "glslangValidator, spirv-opt and spirv-dis")


def test_the_encoding_is_counted_apart_from_redundancy(tools):
    counts = shader_cost.spirv_counts(SOURCE)
    assert counts.loads_removed == 2  # three loads of `scale` become one; the rest are loaded once
    assert counts.splats_folded == 1  # vec2(1.0) of `b - 1.0`
    assert counts.fma_created >= 1  # a * scale + shift
    assert counts.redundant <= 0  # nothing is computed twice


def test_a_repeated_expression_counts_as_redundancy(tools):
    plain, doubled = shader_cost.spirv_counts(SOURCE), shader_cost.spirv_counts(REDUNDANT)
    assert doubled.redundant - plain.redundant >= 3  # c * scale, a + b, vec4(...) a second time, merged by -O
