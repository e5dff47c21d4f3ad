"""Uniforms named like three.js's own shader identifiers still render right on both three.js backends.

three.js names each uniform after the graph (``.setName``) but does not rename a uniform that
collides with its own output variable (``fragColor`` in the WebGL2 backend's GLSL); the ``wg_``
prefix keeps the two apart. The expected colour follows from the uniforms' values:
``vec4(v * 0.5 / (|v| + 1) + 0.5, 0.25, 1)`` at v = (-1, 3) is (0.25, 0.875, 0.25, 1).
"""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg

from .conftest import need


@wg.graph
def three_named_uniforms() -> wg.Value:
    """Uniforms called like three.js's fragment output and generated variables."""
    v = wg.vec2(wg.uniform("fragColor", wg.float, -1.0), wg.uniform("nodeVar0", wg.float, 3.0))
    return wg.vec4(v * 0.5 / (wg.abs(v) + 1.0) + 0.5, 0.25, 1.0)


@pytest.mark.parametrize("backend", ["three-webgl2", "three-webgpu"])
def test_uniforms_named_like_three_identifiers(backend):
    from watergraph.harness.render import render

    image = need(lambda: render(wg.compile_graph(three_named_uniforms), backend, None, (8, 8)), backend)
    # Float32 targets: the values are exact binary fractions, so the only error is the shader's
    # float arithmetic; 1e-5 is far below one 8-bit step.
    assert np.abs(image - np.array([0.25, 0.875, 0.25, 1.0])).max() <= 1e-5
