"""The row flip folded into texture coordinates (backends/texture_rows.py): the same float32 value as
the flip it replaces, for every shape of coordinate it folds, evaluated with the op table's own NumPy
semantics on random operands.

The comparison is ``==`` (NaNs equal), not bitwise: a folded sum may give +0 where the negation of
the unfolded one gives -0, and both read the same texel.
"""

from __future__ import annotations

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.registry import emit_all
from watergraph.backends.texture_rows import row_flipped
from watergraph.constants import constant_array
from watergraph.ops import evaluate_op
from watergraph.program import Expr, expr_nodes, walk_exprs

from .op_graphs import family_texture
from .watermesh_like import watermesh_like

PIXELS = 4096


def _leaf_values(e: Expr, rng: np.random.Generator, leaves: dict) -> np.ndarray:
    """Random float32 operands, one set per leaf (a temporary, uniform or builtin), shared by every
    expression that reads it: magnitudes from 1e-3 to 1e3 of both signs, and some exact halves."""
    key = id(e.temp) if e.op == "ref" else (e.op, e.attrs[0])
    if key not in leaves:
        shape = (PIXELS, e.type.components)
        magnitude = 10.0 ** rng.uniform(-3, 3, shape)
        values = rng.choice([-1.0, 1.0], shape) * magnitude
        values[: PIXELS // 8] = rng.integers(-4, 5, (PIXELS // 8, e.type.components)) * 0.5
        leaves[key] = values.astype(np.float32)
    return leaves[key]


def evaluate(e: Expr, rng: np.random.Generator, leaves: dict) -> np.ndarray:
    if e.op in ("ref", "uniform", "builtin"):
        return _leaf_values(e, rng, leaves)
    if e.op == "const":
        return np.broadcast_to(constant_array(e.type, e.attrs[0]), (PIXELS, e.type.components))
    args = [evaluate(a, rng, leaves) for a in e.args]
    return evaluate_op(e.op, args, e.attrs, tuple(a.type for a in e.args))


def color_reads(program: wg.Program) -> list[Expr]:
    return [node for root in [*walk_exprs(program.fragment.body), program.fragment.result] for node in expr_nodes(root)
            if node.op in ("sample", "sample_level") and node.args[0].type.name != "depth2d"]


def coordinate_shapes(wrap: str) -> wg.Graph:
    """One read per shape of coordinate the folding handles, of one texture (one graph per wrap mode:
    in one graph, the two textures' coordinates would be shared temporaries)."""

    def shade() -> wg.Value:
        uv = wg.screen_uv()
        t = wg.time()
        scale = wg.uniform("scale", wg.vec2, (2.0, 3.0))
        shapes = [
            uv * wg.vec2(0.25, -0.5) + wg.vec2(0.01, 0.03) * t,  # the WaterMesh taps
            uv * 2.5 - 0.3,
            wg.vec2(0.75, 0.125) - uv / wg.vec2(4.0, 8.0),
            -(uv * wg.vec2(2.0, 3.0)) + wg.vec2(0.5, 0.5),
            wg.vec2(1.0 - uv.x + 0.1 * t, uv.y - 0.2 * t),  # the reflector's distortion
            wg.vec2(uv.x, -uv.y * 2.0),
            wg.vec2(uv.x, 0.5 - uv.y),
            wg.vec2(uv.x, wg.sin(uv.y)),
            (uv + scale) * wg.vec2(0.5, 2.0),
        ]
        tiles = wg.texture("tiles", "color", wrap=wrap)
        total = tiles.sample(shapes[0])
        for uv_shape in shapes[1:]:
            total = total + tiles.sample(uv_shape)
        return total.rgb

    return wg.trace_graph(shade, name=f"coordinate_shapes_{wrap}")


SHAPES = [coordinate_shapes("clamp"), coordinate_shapes("repeat")]


@pytest.mark.parametrize("graph", [*SHAPES, watermesh_like, family_texture], ids=lambda g: g.name)
def test_a_folded_flip_is_the_flip_it_replaces(graph):
    """REPEAT: the folded coordinate is (u, -v), the texel that (u, 1 - v) reads, exactly; clamped:
    it is (u, 1 - v) as the helper computes it in float32. Every read of a repeating texture folds."""
    rng = np.random.default_rng(15)
    leaves: dict = {}
    folded_count = 0
    for read in color_reads(wg.compile_graph(graph)):
        texture, uv = read.args[0], read.args[1]
        wrap = texture.attrs[2]
        flipped = row_flipped(uv, wrap)
        if flipped is None:
            assert wrap == "clamp"
            continue
        folded_count += 1
        assert flipped.type == uv.type
        before = evaluate(uv, rng, leaves)
        after = evaluate(flipped, rng, leaves)
        v = -before[:, 1] if wrap == "repeat" else np.float32(1.0) - before[:, 1]
        expected = np.stack([before[:, 0], v], axis=1)
        assert np.array_equal(after, expected, equal_nan=True), (wrap, uv)
    assert folded_count > 0


@pytest.mark.parametrize("graph", SHAPES, ids=lambda g: g.name)
def test_every_coordinate_shape_folds_and_an_opaque_one_keeps_the_helper(graph):
    reads = color_reads(wg.compile_graph(graph))
    assert len(reads) == 9
    # a vec2(u, v) construct folds whatever its v is: none of these is left to the helper
    assert [r for r in reads if row_flipped(r.args[1], r.args[0].attrs[2]) is None] == []
    opaque = wg.compile_graph(wg.trace_graph(
        lambda: wg.texture("t", "color").sample(wg.screen_uv()).rgb, name="opaque"))
    texts = emit_all(opaque)
    assert "wg_texture_uv(wg_screen_uv)" in texts["wgsl"] and "wgTextureUv( screenUv )" in texts["tsl"]


def test_the_watermesh_taps_print_no_flip_and_carry_watermesh_s_signs():
    """The fixture negates its taps' v to read WaterMesh's texels through the flip: folded, the
    constants are WaterMesh's own again (first tap: 1/103 and velocity (1/17, 1/29)) and no read
    is wrapped in the helper."""
    texts = emit_all(wg.compile_graph(watermesh_like))
    for target, helper in (("tsl", "wgTextureUv"), ("wgsl", "wg_texture_uv")):
        assert helper not in texts[target]
    assert "sample( add( mul( tmp, float( 0.009708738 ) ), mul( vec2( 0.05882353, 0.03448276 ), tmp_2 ) ) )" \
        in texts["tsl"]
