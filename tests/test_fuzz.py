"""The differential fuzzer in CI: random well-typed graphs must compile, validate and render alike.

A fixed-seed sample (``derandomize=True``: the same graphs on every run) through hypothesis, so a
failure is shrunk to a small graph before it is reported; ``bench/fuzz.py`` runs any number and
writes minimised reproducers. What is checked and the per-pixel conditioning rule are in
``tests/fuzzing/oracles.py``.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import watergraph as wg
from watergraph.harness.render import render
from watergraph.ir import nodes_and_functions
from watergraph.ops import MATERIAL_ONLY_OPS, OPS
from watergraph.passes import OPTIONAL_PASSES, compile_graph

from .conftest import need
from .fuzzing.generator import HypothesisChooser, RandomChooser, generate
from .fuzzing.oracles import BROWSER_BACKENDS, CPU_BACKENDS, build, check, stable_pixels, validate_tsl_batch

CPU_EXAMPLES = 120
MATERIAL_EXAMPLES = 12
MATERIAL_BROWSER_EXAMPLES = 8
BROWSER_EXAMPLES = 16
TSL_SEEDS = 60
_settings = dict(deadline=None, derandomize=True, database=None,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def _report(verdict) -> str:
    lines = [f"{f.stage}: {f.message.strip()[:600]}" for f in verdict.failures]
    return "\n".join(lines) + "\n--- reproducer ---\n" + verdict.source.text


@pytest.fixture(scope="module")
def cpu_backends(gl_context, wgpu_device):
    return CPU_BACKENDS


@pytest.fixture(scope="module")
def browser():
    from watergraph.harness import browser as harness_browser

    return need(harness_browser.session, "headless Chromium")


def test_the_generator_reaches_every_op():
    seen: set[str] = set()
    for seed in range(300):
        graph = build(generate(RandomChooser(seed)))
        nodes, _ = nodes_and_functions([graph.output])
        seen.update(node.op for node in nodes)
    assert sorted(set(OPS) - seen - MATERIAL_ONLY_OPS) == []


def test_generated_graphs_are_reproducible_from_their_choices():
    from .fuzzing.generator import ReplayChooser

    first = generate(RandomChooser(7))
    again = generate(ReplayChooser(first.record), first.budget)
    assert again.text == first.text


def test_compiling_writes_nothing_into_the_graph_passed_in():
    """Random graphs (labels, functions, loops, duplicates) serialise the same before and after
    compiling: no pass writes into the user's nodes (CSE lends labels to copies)."""
    from watergraph.serialize import dumps

    lent = 0
    for seed in range(200):
        graph = build(generate(RandomChooser(seed)))
        before = dumps(graph)
        labelled = sum(1 for n in nodes_and_functions([graph.output])[0] if n.label is not None)
        try:
            program = compile_graph(graph)
        except wg.WatergraphError:  # refused (a constant that is not finite): still nothing written
            program = None
        assert dumps(graph) == before, f"seed {seed}"
        lent += program is not None and program.pass_report["cse"] > 0 and labelled > 0
    assert lent >= 20  # enough graphs where CSE merged something and labels were there to lend


@settings(max_examples=CPU_EXAMPLES, **_settings)
@given(st.data())
def test_random_graphs_agree_on_the_cpu_backends(cpu_backends, data):
    verdict = check(generate(HypothesisChooser(data)), backends=cpu_backends)
    assert verdict.failures == [], _report(verdict)


@settings(max_examples=MATERIAL_EXAMPLES, **_settings)
@given(st.data())
def test_random_materials_agree_on_the_cpu_backends(cpu_backends, data):
    """Materials (both stages): real compilers, vertex probes and the clip-space grid image against
    NumPy on moderngl and wgpu (``tests/fuzzing/materials.py``)."""
    from .fuzzing.materials import check_material, generate_material

    verdict = check_material(generate_material(HypothesisChooser(data)), backends=cpu_backends)
    assert verdict.failures == [], _report(verdict)


@pytest.mark.browser
@settings(max_examples=MATERIAL_BROWSER_EXAMPLES, **_settings)
@given(st.data())
def test_random_materials_agree_in_the_browsers(browser, data):
    """Materials drawn and probed on raw WebGL2 / WebGPU and three.js on both backends, against the
    same NumPy references as on the CPU backends (the compilers ran in the CPU tier)."""
    from .fuzzing.materials import check_material, generate_material

    verdict = check_material(generate_material(HypothesisChooser(data)), backends=BROWSER_BACKENDS, validate=False)
    assert verdict.failures == [], _report(verdict)


@pytest.mark.browser
@settings(max_examples=BROWSER_EXAMPLES, **_settings)
@given(st.data())
def test_random_graphs_agree_in_the_browsers(browser, data):
    keep_functions = data.draw(st.booleans())  # inlining removes most functions: render both ways
    verdict = check(generate(HypothesisChooser(data)), backends=BROWSER_BACKENDS, validate=False, metamorphic=False,
                    disable=OPTIONAL_PASSES if keep_functions else frozenset())
    assert verdict.failures == [], _report(verdict)


def test_random_graphs_build_in_three_js():
    verdicts = [check(generate(RandomChooser(seed)), backends=(), validate=False, metamorphic=False,
                      disable=OPTIONAL_PASSES if seed % 2 else frozenset())
                for seed in range(TSL_SEEDS)]
    need(lambda: validate_tsl_batch(verdicts), "Node with three.js")
    failed = [v for v in verdicts if v.failures]
    assert failed == [], _report(failed[0])


def test_the_conditioning_rule_excludes_exactly_the_ill_conditioned_pixels():
    """floor() at an exact integer is unstable under last-bit error, floor() half-way between is not."""

    @wg.graph
    def on_and_between_integers() -> wg.Value:
        x = wg.screen_uv().x * 16.0  # pixel centres: k + 0.5
        on = wg.floor(x - 0.5)  # exactly at the integer k: one ulp decides
        between = wg.floor(x)  # half a unit from any integer: nothing decides
        return wg.vec4(wg.select(wg.screen_uv().y < 0.5, on, between) * 0.05, 0.0, 0.0, 1.0)

    program = compile_graph(on_and_between_integers)
    from watergraph.backends.numpy_reference import evaluate_program

    reference = evaluate_program(program, {}, (16, 4))
    mask, _ = stable_pixels(program, {}, (16, 4), reference)
    top_rows_between, bottom_rows_on = mask[:2], mask[2:]  # images are top row first; uv.y < 0.5 is the bottom
    assert top_rows_between.all()
    assert bottom_rows_on.mean() < 0.5
    assert np.isfinite(reference).all()


def test_the_conditioning_rule_leaves_out_a_comparison_of_values_equal_up_to_rounding():
    """Seed 210036, shrunk: ``uv.y < uv.x`` on a square image. Where the two are equal in exact
    arithmetic (the pixel centres with column + row = size - 1, rows counted from the top), the
    float32 values decide by their last bit, and lavapipe's ``uv`` rounds another way than NumPy's
    at 3 of them; all six random directions had kept them as stable. Those pixels are left out for
    every seed of the directions, and every other pixel (at least 1/12 from a tie) is kept."""
    from watergraph.backends.numpy_reference import evaluate_program

    @wg.graph
    def diagonal() -> wg.Value:
        uv = wg.screen_uv()
        return wg.vec4(wg.select(uv.y < uv.x, 1.0, 0.0), 0.0, 0.0, 1.0)

    program, size = compile_graph(diagonal), (12, 12)
    rows, columns = np.indices((12, 12))
    on_the_tie = rows + columns == 11  # (c + 1/2) / 12 == 1 - (r + 1/2) / 12, exactly
    reference = evaluate_program(program, {}, size)
    for seed in range(8):
        mask, _ = stable_pixels(program, {}, size, reference, seed=seed)
        assert not mask[on_the_tie].any() and mask[~on_the_tie].all(), seed


def test_the_other_side_of_a_tie_is_the_op_just_across_it():
    """What the rule takes at a tie equals the op evaluated a few ulp across the jump (float64, away
    from the reference's side), for floor/ceil/fract/to_int at integers and mod at multiples."""
    from watergraph.ops import evaluate_op
    from watergraph.types import FLOAT

    from .fuzzing.oracles import other_side_of_a_tie

    x = np.array([[-3.0], [-1.0], [0.0], [2.0], [5.0], [np.nextafter(np.float32(4.0), 0)], [7.25]], np.float32)
    for op in ("floor", "ceil", "fract", "to_int"):
        result = evaluate_op(op, [x], (), (FLOAT,))
        other = other_side_of_a_tie(op, result, [x])
        nearest = np.round(x.astype(np.float64))
        below, above = nearest - 1e-3, nearest + 1e-3  # either side of the integer
        if op == "ceil":  # the side where the value differs from the reference's
            across = np.where(x <= nearest, above, below)
        elif op == "to_int":  # toward zero
            across = np.where(x >= 0, np.where(x >= nearest, below, above), np.where(x <= nearest, above, below))
        else:
            across = np.where(x >= nearest, below, above)
        expected = evaluate_op(op, [across.astype(np.float32)], (), (FLOAT,))
        expected[-1] = result[-1]  # 7.25 is no tie
        if op == "to_int":
            expected[2] = result[2]  # truncation has no jump at 0
        if op == "fract":  # the other side's fract is 1e-3 from the jump's end: compare the ends
            expected = np.where(np.abs(x - nearest) < 1e-3, np.round(expected), expected)
        assert np.allclose(other, expected, atol=1e-6), (op, other.ravel(), expected.ravel())  # fract: an ulp
    y = np.array([[2.0]], np.float32).repeat(len(x), 0)
    result = evaluate_op("mod", [x, y], (), (FLOAT, FLOAT))
    other = other_side_of_a_tie("mod", result, [x, y])
    at_multiple = np.abs(x / 2 - np.round(x / 2)) < 1e-6
    from_above = (x / 2 >= np.round(x / 2))[at_multiple]  # mod near 0: the other side is near y, and back
    assert np.allclose(other[at_multiple], np.where(from_above, result[at_multiple] + 2.0,
                                                    result[at_multiple] - 2.0), atol=1e-6)
    assert np.array_equal(other[~at_multiple], result[~at_multiple])


def test_the_conditioning_rule_leaves_out_atan2_of_a_signed_zero():
    """SwiftShader returns pi for atan2(-0.0, x > 0) (the fuzzer's seed 10296, all four browser backends),
    where IEEE and the other backends give -0.0: such pixels are not compared, the others are."""

    @wg.graph
    def angle_of_a_negative_zero() -> wg.Value:
        uv = wg.screen_uv()
        y = wg.select(uv.x < 0.5, -0.5 * (uv.y - uv.y), uv.y)  # -0.0 on the left half
        return wg.vec4(wg.atan2(y, 16.0 * uv.x + 1.0), 0.0, 0.0, 1.0)

    program = compile_graph(angle_of_a_negative_zero)
    from watergraph.backends.numpy_reference import evaluate_program

    reference = evaluate_program(program, {}, (16, 4))
    mask, _ = stable_pixels(program, {}, (16, 4), reference)
    assert not mask[:, :8].any() and mask[:, 8:].all()


def test_the_conditioning_rule_leaves_out_atan2_at_the_origin_up_to_rounding():
    """Material seed 250052: atan2(d, d) of a dot product that cancels to 0 (the reference's atan2 is
    0 there, a GPU's is undefined); the disturbed d is noise of the unit-scale operands, in both of
    atan2's operands at once, so the test "y zero up to rounding relative to x" never fired, and a
    colour that did not tell the disturbed angles apart kept the pixel. Where d cancels (the left
    half) the pixels are left out; where it does not, they are kept."""
    from watergraph.backends.numpy_reference import evaluate_program

    @wg.graph
    def angle_of_a_cancelled_dot() -> wg.Value:
        uv = wg.screen_uv()
        p = wg.vec3(uv, 1.0)
        d = wg.select(uv.x < 0.5, wg.dot(p, wg.vec3(uv.y, -uv.x, 0.0)), uv.y)  # 0 exactly on the left
        return wg.vec4(wg.step(10.0, wg.atan2(d, d)), 0.0, 0.0, 1.0)  # 0 for every angle

    program = compile_graph(angle_of_a_cancelled_dot)
    reference = evaluate_program(program, {}, (16, 4))
    mask, _ = stable_pixels(program, {}, (16, 4), reference)
    assert not mask[:, :8].any() and mask[:, 8:].all()


def test_the_conditioning_rule_tries_enough_error_directions():
    """Seed 21304, shrunk: ``step(edge, uv.x)`` with ``edge`` a component of ``refract`` of a
    normalised repeat-wrapped colour read. At two pixels the reference's edge lies 7e-5 from ``uv.x``
    and llvmpipe's filtered read (0.7/255 off) moves it across; the error a read can make along
    itself is removed by ``normalize``, and the two random directions the rule tried both missed the
    crossing. For each of 12 seeds of the directions, the pixels within the read's error of the edge
    are left out and those far from it are kept (see ``DIRECTIONS`` for the measured miss rates)."""
    from watergraph.backends.numpy_reference import evaluate_program
    from watergraph.harness.render import inputs_for

    from .fuzzing.oracles import fuzz_inputs

    @wg.graph
    def step_at_a_normalised_read() -> wg.Value:
        uv = wg.screen_uv()
        color = wg.texture("albedo_sampler", "color", wrap="repeat").sample(uv)
        normal = wg.normalize(wg.tan(wg.vec4(-0.625, -0.5, 0.4375, 0.4375)))
        edge = wg.refract(wg.normalize(color), normal, 0.5).z + 0.9375
        return wg.vec4(wg.step(edge, uv.x), 0.0, 0.0, 1.0)

    size = (31, 17)
    program = compile_graph(step_at_a_normalised_read)
    inputs = inputs_for(program, "numpy", size, fuzz_inputs)  # the texels as every backend gets them
    reference = evaluate_program(program, inputs, size)
    masks = [stable_pixels(program, inputs, size, reference, seed=seed)[0] for seed in range(12)]
    # the edge's distance from uv.x, in float64 from the same texels (bilinear, repeat), independently
    texels = inputs["albedo_sampler"].astype(np.float64)
    th, tw = texels.shape[:2]
    cols, rows = np.meshgrid(np.arange(size[0]) + 0.5, np.arange(size[1]) + 0.5)
    u, v = cols / size[0], 1.0 - rows / size[1]  # images are top row first; screen_uv.y points up
    x, y = u * tw - 0.5, v * th - 0.5
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]

    def texel(i, j):  # texture rows are stored top row first too
        return texels[th - 1 - j % th, i % tw]

    color = ((texel(x0, y0) * (1 - fx) + texel(x0 + 1, y0) * fx) * (1 - fy)
             + (texel(x0, y0 + 1) * (1 - fx) + texel(x0 + 1, y0 + 1) * fx) * fy)
    incident = color / np.linalg.norm(color, axis=-1, keepdims=True)
    normal = np.tan([-0.625, -0.5, 0.4375, 0.4375])
    normal /= np.linalg.norm(normal)
    cosine = incident @ normal
    k = 1.0 - 0.25 * (1.0 - cosine**2)
    refracted = 0.5 * incident - (0.5 * cosine + np.sqrt(k))[..., None] * normal
    margin = np.abs(refracted[..., 2] + 0.9375 - u)
    assert (margin < 1e-4).any(), "the scene must put the edge within a read's error of a pixel"
    for mask in masks:  # whatever the random directions
        assert not mask[margin < 1e-4].any()
        assert mask[margin > 0.02].all()


def test_the_asin_and_acos_budgets_cover_the_cpu_drivers(gl_context, wgpu_device):
    """``TRANSCENDENTAL_ABS`` states what a GPU's asin and acos may be off by: Mesa's approximation
    (llvmpipe, lavapipe) is 3.9e-4 off near |x| = 1 (``bench/driver_error.py``), which the first
    budget, 2e-4, did not cover. Measured here against float64 over (-1, 1), 2048 texel centres."""
    from .fuzzing.oracles import TRANSCENDENTAL_ABS

    @wg.graph
    def inverse_sines() -> wg.Value:
        x = wg.screen_uv().x * 2.0 - 1.0
        return wg.vec4(wg.asin(x), wg.acos(x), 0.0, 1.0)

    x = (np.arange(2048) + 0.5) / 2048 * 2.0 - 1.0
    for backend in CPU_BACKENDS:
        image = render(inverse_sines, backend, size=(2048, 1)).astype(np.float64)[0]
        assert np.abs(image[:, 0] - np.arcsin(x)).max() <= TRANSCENDENTAL_ABS["asin"], backend
        assert np.abs(image[:, 1] - np.arccos(x)).max() <= TRANSCENDENTAL_ABS["acos"], backend


def test_the_program_with_the_passes_off_is_compared_where_its_own_error_leaves_it_stable(cpu_backends):
    """Seed 700006, by hand: with the passes off, the backend computes the asin of a constant that
    fold computed exactly, and six rounds of reflect and refract take Mesa's 3.9e-4 to 58/255 at a
    few pixels. The optimised program has no asin left to disturb, so the pixels that program's
    error leaves stable were not those the program without the passes can be compared on."""
    from .fuzzing.generator import GraphSource

    text = """import watergraph as wg

@wg.graph(name="fuzz")
def fuzz():
    uv = wg.screen_uv().xyxy
    def body(i, s):
        bent = wg.reflect(wg.asin(wg.clamp(wg.vec4(-0.9375, 1.8125, 1.5, 1.25), -1.0, 1.0)), s)
        return (wg.refract(wg.normalize(bent), wg.normalize(uv), 1.375),)
    (out,) = wg.loop(6, (uv,), body)
    return out * 0.5 / (wg.abs(out) + 1.0) + 0.5
"""
    verdict = check(GraphSource(text, set(), (24, 16), {}, [], 0), backends=cpu_backends)
    assert verdict.stable_fraction > 0.95  # almost every pixel is still compared
    # (the labels check regenerates a graph from the generator's choices, which this one has none of)
    assert [f for f in verdict.failures if f.stage != "metamorphic:labels"] == []


def test_the_material_tier_compares_most_materials(gl_context, wgpu_device):
    """The material oracles must not pass by leaving everything out: most generated materials are
    well-conditioned (their images compared), and a clean one is compared on all its pixels."""
    from .fuzzing.materials import check_material, generate_material

    verdicts = [check_material(generate_material(RandomChooser(seed)), validate=False) for seed in range(6)]
    assert sum(not v.ill_conditioned for v in verdicts) >= 4
    assert max(v.stable_fraction for v in verdicts) == 1.0


def test_the_conditioning_rule_leaves_out_what_was_made_from_a_nan():
    """Seed 71480 of the final long run: step(x, x) of an x that is NaN at some pixels is 1 in NumPy
    and 0 on llvmpipe (NaN semantics are unspecified in GLSL and WGSL), yet finite, so the pixel was
    compared. A value an op makes from a NaN operand is undefined wherever it ends up."""
    from watergraph.backends.numpy_reference import evaluate_program

    @wg.graph
    def step_of_a_nan() -> wg.Value:
        x = wg.sqrt(wg.screen_uv().x - 0.5)  # NaN on the left half
        return wg.vec4(wg.vec3(wg.step(x, x)), 1.0)

    program = compile_graph(step_of_a_nan)
    reference = evaluate_program(program, {}, (8, 2))
    assert np.isfinite(reference).all()  # the NaN does not reach the image
    mask, _ = stable_pixels(program, {}, (8, 2), reference)
    assert not mask[:, :4].any() and mask[:, 4:].all()


def test_the_material_tier_leaves_out_vertices_made_from_a_nan(gl_context, wgpu_device):
    """Material seed 110147: normalize of a vector that is zero at some vertices fed step(), whose
    NaN-made result is 1 in NumPy and 0 on llvmpipe; those vertices are left out (as pixels are)."""
    from .fuzzing.materials import check_material, generate_material

    verdict = check_material(generate_material(RandomChooser(110147)), validate=False)
    assert verdict.failures == [], _report(verdict)


# --- the frame tier (tests/fuzzing/frames.py) -------------------------------------------------------

FRAME_EXAMPLES = 6
FRAME_BROWSER_EXAMPLES = 2
FRAME_SEEDS = 8


@settings(max_examples=FRAME_EXAMPLES, **_settings)
@given(st.data())
def test_random_frames_agree_on_the_cpu_backends(cpu_backends, data):
    """Random 2-4 pass frames: the description, the real compilers on every pass's shaders, and each
    pass of the moderngl and wgpu chains against the reference fed that backend's previous image."""
    from .fuzzing.frames import check_frame, generate_frame

    verdict = check_frame(generate_frame(HypothesisChooser(data)), backends=cpu_backends)
    assert verdict.failures == [], _report(verdict)


@pytest.mark.browser
@settings(max_examples=FRAME_BROWSER_EXAMPLES, **_settings)
@given(st.data())
def test_random_frames_agree_in_the_browsers(browser, data):
    """The same chains on raw WebGL2 / WebGPU and three.js on both (the compilers ran in the CPU tier)."""
    from .fuzzing.frames import check_frame, generate_frame

    verdict = check_frame(generate_frame(HypothesisChooser(data)), backends=BROWSER_BACKENDS, validate=False)
    assert verdict.failures == [], _report(verdict)


@pytest.fixture(scope="module")
def seeded_frames(gl_context):
    """Frames of seeds 0..FRAME_SEEDS-1 on moderngl (no validators: the hypothesis sample runs them)."""
    from .fuzzing.frames import check_frame, generate_frame

    return [check_frame(generate_frame(RandomChooser(seed)), backends=("moderngl",), validate=False)
            for seed in range(FRAME_SEEDS)]


def test_random_frames_build_in_three_js(seeded_frames):
    """Every pass's TSL module, and the .frame.tsl.js from every start, with the pinned three.js in Node."""
    from .fuzzing.frames import validate_frame_tsl_batch
    from .fuzzing.oracles import Verdict

    verdicts = [Verdict(v.source, texts=v.texts) for v in seeded_frames]
    assert all(v.texts for v in verdicts)
    need(lambda: validate_frame_tsl_batch(verdicts), "Node with three.js")
    failed = [v for v in verdicts if v.failures]
    assert failed == [], _report(failed[0])


def test_the_frame_tier_compares_most_frames(seeded_frames):
    """The frame oracles must not pass by leaving everything out: most frames have most of their
    passes' pixels compared (on moderngl here; the rule is the same on every backend)."""
    failed = [v for v in seeded_frames if v.failures]
    assert failed == [], _report(failed[0])
    assert sum(v.stable_fraction >= 0.5 for v in seeded_frames) >= 6
    assert max(v.stable_fraction for v in seeded_frames) == 1.0


def test_the_frame_generator_reads_the_previous_pass_every_way():
    """Later passes read frame_color by every read and both wraps, the first pass never; application
    targets and uniforms are shared between passes; some pass is named like a generated target."""
    from watergraph.ir import nodes_and_functions

    from .fuzzing.frames import build_frame, generate_frame

    reads: set[tuple[str, str]] = set()
    shared_targets = shared_uniforms = 0
    for seed in range(60):
        frame = build_frame(generate_frame(RandomChooser(seed)))
        declared: list[set[str]] = []
        for index, frame_pass in enumerate(frame.passes):
            nodes, _ = nodes_and_functions([frame_pass.graph.output])
            for node in nodes:
                if node.op in ("sample", "sample_level", "load", "texture_size") and \
                        node.args[0].attrs[0] == "frame_color":
                    assert index > 0
                    reads.add((node.op, node.args[0].attrs[2]))
            declared.append({(n.op, n.attrs[0]) for n in nodes if n.op in ("texture", "uniform")})
        inputs = [name for names in declared for name in names]
        shared_targets += any(inputs.count(("texture", t)) > 1 for t in ("scene_color", "scene_depth"))
        shared_uniforms += any(op == "uniform" and inputs.count((op, name)) > 1 for op, name in inputs)
    assert reads == {(op, wrap) for op in ("sample", "sample_level", "load", "texture_size")
                     for wrap in ("clamp", "repeat")}
    assert shared_targets >= 8 and shared_uniforms >= 6  # 13 and 10 of these 60 frames


def _loading_frame(name: str) -> wg.Frame:
    """Two passes: a pattern, then a pass that loads it exactly (every pixel compared) and halves it."""

    @wg.graph(name="first")
    def first() -> wg.Value:
        return wg.vec4(wg.fract(wg.screen_uv() * 3.0), 0.25, 1.0)

    @wg.graph(name="second")
    def second() -> wg.Value:
        return wg.texture("frame_color").load(wg.ivec2(wg.frag_coord())) * 0.5 + 0.25

    return wg.frame(name, first, second)


def test_each_pass_is_judged_on_the_image_its_own_backend_wrote(gl_context):
    """The rule across passes: pass 2 is compared with the reference fed moderngl's own pass-1 image.
    Fed another image (the same one, one texel brighter by 4/255, 2/255 after the pass halves it: what
    a pass that read the reference's chain, or a stale target, could see), that pixel fails."""
    from watergraph.harness.chain import render_frame

    from .fuzzing.frames import _reference
    from .fuzzing.oracles import compare_images, fuzz_inputs

    size = (8, 4)
    frame = _loading_frame("judged")
    programs = [compile_graph(p.graph) for p in frame.passes]
    chain = render_frame(frame, "moderngl", fuzz_inputs, size, programs)
    own = _reference(programs[1], chain[0], size, "gl")
    assert own[1].all()  # a load is exact: every pixel compared
    found: list = []
    compare_images("mismatch:moderngl", chain[1], own[0], own[1], own[2], found)
    assert found == []
    other = chain[0].copy()
    other[1, 2, 0] += 4.0 / 255.0
    wrong = _reference(programs[1], other, size, "gl")
    compare_images("mismatch:moderngl", chain[1], wrong[0], wrong[1], wrong[2], found)
    assert len(found) == 1 and "row 1 col 2" in found[0].message


@pytest.mark.browser
def test_the_chain_module_oracle_catches_a_module_that_hands_on_another_image(browser, monkeypatch):
    """Oracle 5 on three.js WebGPU: the .frame.tsl.js renders the chain, and a module whose intermediate
    target holds anything but what the pass wrote (here its colour halved, as a wrong target or a
    stale one could) fails at the pixels the next pass reads exactly."""
    from watergraph.harness import three_frame

    from .fuzzing.frames import _render_and_compare
    from .fuzzing.oracles import Verdict

    frame = _loading_frame("wired")
    programs = [compile_graph(p.graph) for p in frame.passes]
    verdict = Verdict(source=None)  # type: ignore[arg-type]
    _render_and_compare(frame, programs, (8, 4), ("three-webgpu",), verdict)
    assert verdict.failures == [] and verdict.stable_fraction == 1.0
    emit = three_frame.emit_frame

    def halved(frame):
        files = emit(frame)
        name = next(n for n in files if n.endswith(".frame.tsl.js"))
        wired = "convertToTexture( result.colorNode,"
        files[name] = files[name].replace(wired, "convertToTexture( result.colorNode.mul( 0.5 ),")
        assert "mul( 0.5 )" in files[name]
        return files

    monkeypatch.setattr(three_frame, "emit_frame", halved)
    verdict = Verdict(source=None)  # type: ignore[arg-type]
    _render_and_compare(frame, programs, (8, 4), ("three-webgpu",), verdict)
    assert [f.stage for f in verdict.failures] == ["module:three-webgpu"]
    assert "chain module from pass 0" in verdict.failures[0].message
