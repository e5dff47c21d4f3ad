"""What must hold for every generated graph, and the per-pixel conditioning rule.

Oracles, in order (a graph's first failing stage names its class):

1. **build**: the generated module traces without a watergraph error (it is well typed by construction);
2. **compile** / **emit**: the passes and all four emitters run;
3. **validate**: each file passes its real compiler: glslangValidator (330 core and 300 es), a
   moderngl link, naga plus a wgpu render pipeline, and three.js building the material in Node
   (batched, see :func:`validate_tsl_batch`); Tint and three.js's shader builder run in the browser tier;
4. **render** / **mismatch**: every requested backend renders, and agrees with the NumPy reference
   at the project's default tolerance on the *well-conditioned* pixels;
5. **metamorphic**: switching off the optional passes (fold, cse, inline) changes no value in NumPy, and
   the unoptimised program (its functions kept as functions) passes the compilers and renders the same
   on the same backends; a JSON round trip changes no emitted byte; renaming every label changes only
   identifiers.

The conditioning rule (why a pixel may be left out). A GPU result differs from the float32
reference by rounding: a few ulp per operation, fused multiply-adds on llvmpipe, and the measured
driver errors stated in ``watergraph/conformance/metrics.py`` (SwiftShader's sin/cos/tan up to
about 2e-4, llvmpipe's 8-bit rounding of bilinearly filtered RGBA8 texels, under 1/255). A pixel
is compared only if its reference value is stable under exactly that much error: the reference is
evaluated six more times with every op's result, uniform and builtin disturbed by an error of that
size, each time in another random direction (:data:`DIRECTIONS`): relative ``2**-20`` of the
larger of the result and its operands, i.e. 8 float32 ulp; plus 2e-4 absolute on transcendental
functions and 1.5/255 on filtered colour reads; disturbing the inputs too finds the undefined points
such as ``atan2(0, 0)`` of a zero normal; ``atan2`` with ``y`` zero up to rounding is left out as
well, since the sign of a zero is not portable and SwiftShader returns pi for ``atan2(-0.0, x > 0)``;
and a pixel where any op (but ``select``, which only passes a value on) took a NaN operand is left
out, since NaN semantics are unspecified on GPUs and a NaN can come out finite (``step(x, x)``, a
comparison, ``min``). And at a jump the reference sits on (a comparison of values equal up to
rounding, ``floor`` of an integer up to rounding), which a random direction crosses only half the
time, every direction but the first takes the other side (:func:`other_side_of_a_tie`). The pixel counts only if all six
disturbed images stay within :data:`STABLE` of the undisturbed one on every channel. A ``floor`` at
an integer, a comparison of near-equal values or an ``atan2`` at the origin is thereby excluded where
it happens, and nowhere else; graphs whose pixels are mostly unstable are counted as such, not
compared. The tolerance itself is never loosened.
"""

from __future__ import annotations

import re
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import watergraph as wg
from watergraph.backends.numpy_reference import evaluate_program
from watergraph.backends.registry import emit_all
from watergraph.conformance.metrics import DEFAULT_TOLERANCE, compare, failures
from watergraph.errors import BackendUnavailable, NonFiniteConstantError, WatergraphError
from watergraph.harness.render import DEPTH_CONVENTION, inputs_for, render
from watergraph.passes import OPTIONAL_PASSES, compile_graph
from watergraph.program import Program

from .generator import GraphSource, ReplayChooser, generate

CPU_BACKENDS = ("moderngl", "wgpu")
BROWSER_BACKENDS = ("chromium-webgl2", "chromium-webgpu", "three-webgl2", "three-webgpu")
STABLE = 0.25 / 255.0
ULP_BUDGET = 2.0**-20
TRANSCENDENTAL_ABS = {"sin": 2e-4, "cos": 2e-4, "tan": 2e-4, "asin": 5e-4, "acos": 5e-4, "atan2": 2e-4}
"""Absolute error budgets per op, from ``bench/driver_error.py`` (max over its probe, 4096 samples):
sin/cos/tan 1.90e-4 on SwiftShader; asin/acos 3.90e-4 on Mesa (llvmpipe and lavapipe, whose
approximation is coarsest near |x| = 1; SwiftShader 6.7e-5); atan2 1.8e-5 on SwiftShader."""
TRANSCENDENTAL_REL = {"exp": 2.0**-17, "exp2": 2.0**-17, "log": 2.0**-17, "log2": 2.0**-17, "pow": 2.0**-15,
                      "sqrt": 2.0**-20, "inversesqrt": 2.0**-18}
ATAN2_ORIGIN = 4 * 2.0**-20
"""How near 0 both of atan2's operands count as its (undefined) origin: the error of arithmetic on
operands of unit scale, which the fuzzer's values have, four times over."""
FILTERED_READ_ABS = 1.5 / 255.0  # llvmpipe: 1.00/255 on bench/driver_error.py, 1.14/255 seen by the fuzzer
MIN_STABLE_FRACTION = 0.5
DIRECTIONS = 6
"""Random error directions tried per pixel (one disturbed evaluation each). One direction can miss a
discontinuity (``step``, a comparison, ``atan2``'s branch cut) where the error cancels on the way:
seed 21304, ``normalize`` of a filtered read, removes the part of the read's error along the read.
Measured on that seed's edge pixel (6.4e-5 from the edge) over 200 direction seeds, the share that
kept it as stable: 6% with 2 independent directions (the rule before), 0% with 4 and with 6; pairs
of a direction and its opposite did worse for the same evaluations (14.5% with 1 pair, 0.5% with 3)."""


@dataclass
class Failure:
    stage: str  # build, compile, emit, validate:<tool>, render:<backend>, mismatch:<backend>, metamorphic:<check>
    message: str

    def key(self) -> str:
        """A failure class: the stage and the message with numbers and names blurred."""
        first = self.message.strip().splitlines()[0] if self.message.strip() else ""
        blurred = re.sub(r"'[^']*'|\"[^\"]*\"", "'…'", first)
        blurred = re.sub(r"\d+(\.\d+)?(e-?\d+)?", "N", blurred)
        return f"{self.stage}: {blurred[:140]}"


@dataclass
class Verdict:
    source: GraphSource
    failures: list[Failure] = field(default_factory=list)
    stable_fraction: float = 1.0
    program: Program | None = None
    texts: dict[str, str] = field(default_factory=dict)
    seed: int | None = None  # set by a driver that generates from seeds

    @property
    def ill_conditioned(self) -> bool:
        return self.stable_fraction < MIN_STABLE_FRACTION


# --- inputs ---------------------------------------------------------------------------------------


def texture_data(name: str, kind: str) -> np.ndarray:
    """A smooth, deterministic image for a texture name (its size and pattern come from the name)."""
    seed = zlib.crc32(f"{name}/{kind}".encode())
    rng = np.random.default_rng(seed)
    width, height = int(rng.integers(3, 17)), int(rng.integers(2, 13))
    x, y = np.meshgrid((np.arange(width) + 0.5) / width, (np.arange(height) + 0.5) / height)
    channels = []
    for _ in range(4 if kind == "color" else 1):
        fx, fy, phase = rng.uniform(0.5, 3.0), rng.uniform(0.5, 3.0), rng.uniform(0, 6.28)
        channels.append(0.5 + 0.45 * np.sin(fx * 6.28 * x + phase) * np.cos(fy * 6.28 * y))
    data = np.stack(channels, axis=-1).astype(np.float32)
    if kind == "depth":
        return (0.2 + 0.6 * data[..., 0]).astype(np.float32)
    return data


def fuzz_inputs(program: Program, size: tuple[int, int], convention: str) -> dict[str, Any]:
    """The standard scene's builtins, and the generated textures (the same data on every backend)."""
    from watergraph.harness.fixtures import scene_inputs

    inputs = scene_inputs(program, size, convention)
    for texture in program.textures:
        inputs[texture.name] = texture_data(texture.name, texture.kind)
    return inputs


# --- the conditioning rule ------------------------------------------------------------------------


def disturbance(rng: np.random.Generator, across_ties: bool = False
                ) -> Callable[[str, np.ndarray, list[np.ndarray]], np.ndarray]:
    """The evaluator hook that adds an error of the size a GPU may make to every op's result, in a
    random direction drawn from ``rng`` in evaluation order (so a seed gives the same directions);
    ``across_ties``: and takes the other side of every jump an op sits on (:func:`other_side_of_a_tie`)."""

    def per_pixel_magnitude(array: np.ndarray, rows: int) -> np.ndarray:
        flat = np.abs(np.nan_to_num(array.astype(np.float64), nan=0.0, posinf=1e30, neginf=1e30))
        flat = flat.reshape(flat.shape[0], -1).max(axis=1)
        return np.broadcast_to(flat, (rows,)) if flat.shape[0] in (1, rows) else np.full(rows, flat.max())

    poisoned: list[np.ndarray] = []  # per-row masks of the values an op computed from a NaN operand

    def perturb(op: str, result: np.ndarray, args: list[np.ndarray]) -> np.ndarray:
        if op != "select":  # select only passes a NaN on (a chosen NaN stays NaN); other ops may hide it
            for arg in args:
                if arg.dtype.kind == "f" and arg.size:
                    undefined = np.isnan(arg.reshape(arg.shape[0], -1)).any(axis=1)
                    if undefined.any():
                        poisoned.append(undefined)
        if across_ties:
            result = other_side_of_a_tie(op, result, args)
        if result.dtype != np.float32:
            return result
        rows = result.shape[0]
        scale = per_pixel_magnitude(result, rows).copy()
        for arg in args:
            if arg.dtype == np.float32:
                scale = np.maximum(scale, per_pixel_magnitude(arg, max(rows, arg.shape[0]))[:rows])
        relative = TRANSCENDENTAL_REL.get(op, 0.0) + ULP_BUDGET
        absolute = TRANSCENDENTAL_ABS.get(op, 0.0) + (FILTERED_READ_ABS if op in ("sample", "sample_level") else 0.0)
        bound = (relative * scale + absolute + 1e-30).reshape((rows,) + (1,) * (result.ndim - 1))
        noise = rng.choice((-1.0, 1.0), result.shape) * bound  # the full bound, in a random direction
        disturbed = (result + noise).astype(np.float32)
        if op == "atan2" and len(args) == 2:
            # the sign of a zero is not portable, and SwiftShader returns pi for atan2(-0.0, x > 0): a
            # pixel whose y is zero up to rounding (here already disturbed) is left out (NaN: unstable);
            # so is the origin up to rounding, both operands within ATAN2_ORIGIN of 0 (GLSL leaves
            # atan(0, 0) undefined; material seed 250052: a dot product that cancels to 0, whose
            # disturbed value is noise of unit-scale operands in both of atan2's operands at once)
            y, x = (np.abs(a.astype(np.float64)) for a in args)
            near_zero = (y <= 2.0**-16 * x + 1e-28) | ((y <= ATAN2_ORIGIN) & (x <= ATAN2_ORIGIN))
            disturbed = np.where(np.broadcast_to(near_zero, disturbed.shape), np.float32(np.nan), disturbed)
        return disturbed

    perturb.poisoned = poisoned  # type: ignore[attr-defined]
    return perturb


COMPARING = frozenset({"lt", "le", "gt", "ge", "eq", "ne", "step"})
AT_INTEGERS = frozenset({"floor", "ceil", "fract", "to_int"})
TIE = 4 * ULP_BUDGET
"""How near a jump counts as on it: two operands each off by :data:`ULP_BUDGET`, doubled."""


def other_side_of_a_tie(op: str, result: np.ndarray, args: list[np.ndarray]) -> np.ndarray:
    """``result`` with the value from the other side of the jump where an op that jumps (a comparison,
    ``step``, ``floor``/``ceil``/``fract``/``to_int`` at an integer, ``mod`` at a multiple) takes
    operands within :data:`TIE` of it; ``result`` itself for any other op.

    The random directions find a jump the error crosses, but not reliably one the reference sits
    on: at an exact tie each direction crosses it only half the time, and the errors of an operand
    and of the op reading it can cancel (seed 210036: ``uv.y < uv.x`` on the diagonal of a square
    image, equal at pixel centres, kept as stable by all six directions, and lavapipe's ``uv``
    rounds the other way). So every direction but the first takes the other side of every tie: the
    pixel is left out where, and only where, the tie decides its colour (through ``select`` or not).
    Operands that are one and the same value (``step(x, x)``) are no tie: every backend gets them
    equal; operands the same at every pixel (uniforms, constants) are computed alike everywhere."""
    floats = [a.astype(np.float64) for a in args if a.dtype == np.float32]
    if (len(floats) != len(args) or not floats or max(a.shape[0] for a in floats) == 1
            or (len(args) == 2 and args[0] is args[1])):
        return result
    with np.errstate(all="ignore"):
        if op in COMPARING and len(floats) == 2:
            a, b = np.broadcast_arrays(*floats)
            near = np.abs(a - b) <= TIE * np.maximum(np.abs(a), np.abs(b)) + 1e-30
            other = ~result if result.dtype == np.bool_ else 1 - result  # step is 0 or 1
        elif op in AT_INTEGERS or (op == "mod" and len(floats) == 2):
            x = floats[0] / floats[1] if op == "mod" else floats[0]
            nearest = np.round(x)
            near = np.abs(x - nearest) <= TIE * np.abs(x) + 1e-30
            above = x >= nearest  # the reference is on the integer's upper side: the other side is below
            if op == "ceil":
                step = np.where(x <= nearest, 1, -1)
            elif op == "to_int":  # toward zero: below a positive integer one less, above a negative one more
                step = np.where(x >= 0, np.where(above, -1, 1), np.where(x <= nearest, 1, -1))
                near &= nearest != 0  # no jump at 0
            elif op == "mod":  # x - y * floor(x / y): one y more or less
                step = np.where(above, 1, -1) * floats[1]
            else:  # floor one less, fract one more (0 -> 1)
                step = np.where(above, -1, 1) * (1 if op == "floor" else -1)
            other = result + np.broadcast_to(step, np.broadcast_shapes(np.shape(step), result.shape)).astype(
                result.dtype)
        else:
            return result
        if not near.any():
            return result
    return np.where(np.broadcast_to(near, result.shape), other, result).astype(result.dtype)


def undefined_rows(poisoned: list[np.ndarray], rows: int) -> np.ndarray:
    """(rows,) bool: the pixels whose value was computed from a NaN somewhere (a uniform's NaN, one
    row, reaches every pixel; a mask of another length is taken as reaching every pixel too)."""
    found = np.zeros(rows, bool)
    for mask in poisoned:
        found |= mask if mask.shape == (rows,) else np.full(rows, bool(mask.any()))
    return found


def stable_pixels(program: Program, inputs: dict[str, Any], size: tuple[int, int], reference: np.ndarray,
                  depth_range: str = "gl", seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(H, W) bool: the pixels whose reference value survives GPU-sized errors (see the module doc);
    and one disturbed image, whose FLIP against the reference is what that error alone costs."""
    mask = np.isfinite(reference).all(axis=-1)
    images = []
    for direction in range(DIRECTIONS):
        hook = disturbance(np.random.default_rng([seed, direction]), across_ties=direction > 0)
        disturbed = evaluate_program(program, inputs, size, depth_range=depth_range, perturb=hook)
        images.append(disturbed)
        with np.errstate(invalid="ignore"):
            mask &= (np.abs(disturbed.astype(np.float64) - reference) <= STABLE).all(axis=-1)
        # NaN semantics are unspecified on GPUs (GLSL, WGSL): whatever an op made of a NaN is undefined,
        # even where it comes out finite (step, a comparison, min, a texture read's coordinate)
        mask &= ~undefined_rows(hook.poisoned, mask.size).reshape(mask.shape)
    return mask, images[0]


def tolerance_for_driver_error(reference: np.ndarray, disturbed: np.ndarray, mask: np.ndarray) -> dict[str, float]:
    """The default tolerance, with the FLIP limit raised to what the stated driver error alone produces.

    FLIP's HyAB colour term grows like a power of the difference: a uniform offset of only 0.1/255
    already scores about 0.0058, over the default 0.005, so a near-constant image that a GPU computes
    a tenth of 1/255 off fails FLIP while every pixel is well within 1/255. The limit is therefore
    twice the FLIP of the reference against (a) its disturbed evaluation and (b) itself shifted by
    :data:`STABLE`, the most a compared pixel may move; the per-pixel limits are kept as they are.
    """
    from watergraph.conformance.metrics import flip_mean

    zero = np.zeros(4)
    base = _masked(reference, mask, zero)
    shifted = _masked(reference + STABLE, mask, zero)
    driver_flip = max(flip_mean(base, _masked(disturbed, mask, zero)) or 0.0, flip_mean(base, shifted) or 0.0)
    return {**DEFAULT_TOLERANCE, "flip_mean": max(DEFAULT_TOLERANCE["flip_mean"], 2.0 * driver_flip)}


# --- the oracles ----------------------------------------------------------------------------------


def build(source: GraphSource) -> wg.Graph:
    namespace: dict[str, Any] = {}
    exec(compile(source.text, "fuzz_case.py", "exec"), namespace)  # the generated module, as a user would run it
    return namespace["fuzz"]


def _masked(image: np.ndarray, mask: np.ndarray, fill: np.ndarray) -> np.ndarray:
    return np.where(mask[..., None], image, fill)


def _tokens(text: str) -> list[str]:
    text = re.sub(r"//[^\n]*|/\*.*?\*/", "", text, flags=re.S)
    return re.findall(r"\.?[A-Za-z_]\w*|\d[\w.]*|\S", text)


def same_up_to_names(original: str, renamed: str) -> bool:
    """Whether two emitted files differ only in identifiers (comments ignored): the same tokens, except
    that an identifier may be another identifier. Which name is chosen where is scope-dependent (a
    loop index is ``i`` in one body and ``i_2`` where a label took ``i``), so consistency of the
    renaming is left to the real compilers and to the renamed graph rendering the same image."""
    a, b = _tokens(original), _tokens(renamed)
    if len(a) != len(b):
        return False
    for x, y in zip(a, b, strict=True):
        if x[:1].isalpha() or x[:1] == "_":
            if not (y[:1].isalpha() or y[:1] == "_"):
                return False
        elif x != y:
            return False
    return True


def check(source: GraphSource, backends: tuple[str, ...] = CPU_BACKENDS, validate: bool = True,
          metamorphic: bool = True, disable: frozenset[str] = frozenset()) -> Verdict:
    """Run every oracle on one generated graph; collects all failures (a backend's failure does not
    hide another's). ``disable`` switches optional passes off for the main program (the browser tier
    uses it to keep functions as functions, which inlining would otherwise remove)."""
    verdict = Verdict(source)
    fail = verdict.failures
    try:
        graph = build(source)
    except WatergraphError as error:
        fail.append(Failure("build", str(error)))
        return verdict
    except Exception as error:  # a traceback from the DSL is a bug, whatever the input
        fail.append(Failure("build", f"{type(error).__name__}: {error}"))
        return verdict
    try:
        program = compile_graph(graph, disable=disable)
    except NonFiniteConstantError:  # normalize(vec3(0)): an undefined graph, rightly refused, not a bug
        verdict.stable_fraction = 0.0
        return verdict
    except Exception as error:  # any exception here is a compiler bug: report it, do not crash the run
        fail.append(Failure("compile", f"{type(error).__name__}: {error}"))
        return verdict
    verdict.program = program
    try:
        verdict.texts = emit_all(program)
    except Exception as error:
        fail.append(Failure("emit", f"{type(error).__name__}: {error}"))
        return verdict
    if validate:
        _validate(verdict.texts, fail)
    size = source.size
    # One reference per clip-space depth convention: a backend's builtins (projection, depth) come in
    # its own convention, so a graph that uses them numerically is compared with NumPy fed the same.
    references: dict[str, tuple[np.ndarray, np.ndarray, dict[str, float], dict[str, Any]]] = {}
    conventions = ["gl"] + (["zero_one"] if any(DEPTH_CONVENTION[b] == "zero_one" for b in backends) else [])
    for convention in conventions:
        like = "numpy" if convention == "gl" else "wgpu"
        try:
            inputs = inputs_for(program, like, size, fuzz_inputs)
            reference = evaluate_program(program, inputs, size, depth_range=convention)
            mask, disturbed = stable_pixels(program, inputs, size, reference, convention)
        except Exception as error:
            fail.append(Failure("render:numpy", f"{type(error).__name__}: {error}"))
            return verdict
        references[convention] = (reference, mask, tolerance_for_driver_error(reference, disturbed, mask), inputs)
    verdict.stable_fraction = min(float(m.mean()) for _, m, _, _ in references.values())
    if not verdict.ill_conditioned:
        for backend in backends:
            reference, mask, tolerance, _ = references[DEPTH_CONVENTION[backend]]
            _render_and_compare(program, backend, size, reference, mask, tolerance, fail)
    if metamorphic and not verdict.ill_conditioned:
        # the same graph with every optional pass off (so its functions stay functions) on the same backends
        try:
            plain = compile_graph(graph, disable=OPTIONAL_PASSES)
        except NonFiniteConstantError:  # a NaN constant DCE had removed as dead code, refused without it
            pass
        except Exception as error:
            fail.append(Failure("metamorphic:passes", f"{type(error).__name__}: {error}"))
        else:
            # Without the passes, a backend computes at run time what fold computed exactly (an asin of
            # a constant, seed 700006: Mesa's asin is 3.9e-4 off, and a loop of reflect and refract
            # took that to 9/255), so the error of this program's own ops is modelled as well.
            plain_masks: dict[str, tuple[np.ndarray, dict[str, float]]] = {}
            for convention, (reference, mask, _, _) in references.items():
                like = "numpy" if convention == "gl" else "wgpu"
                plain_mask, disturbed = stable_pixels(plain, inputs_for(plain, like, size, fuzz_inputs), size,
                                                      reference, convention)
                both = mask & plain_mask
                plain_masks[convention] = (both, tolerance_for_driver_error(reference, disturbed, both))
            for backend in backends:
                reference = references[DEPTH_CONVENTION[backend]][0]
                mask, tolerance = plain_masks[DEPTH_CONVENTION[backend]]
                before = len(fail)
                _render_and_compare(plain, backend, size, reference, mask, tolerance, fail)
                for failure in fail[before:]:
                    failure.stage = f"{failure.stage} (passes off)"
    reference, mask, _, reference_inputs = references["gl"]
    if metamorphic:
        _metamorphic(source, graph, verdict.texts, reference_inputs, reference, mask, fail, disable)
    return verdict


def _validate(texts: dict[str, str], fail: list[Failure]) -> None:
    from watergraph.backends.validate import validate_sources

    try:
        results = validate_sources({k: v for k, v in texts.items() if k != "tsl"})
    except BackendUnavailable as error:
        fail.append(Failure("validate:unavailable", str(error)))
        return
    for result in results:
        if not result.ok:
            fail.append(Failure(f"validate:{result.validator}", result.message))


def validate_tsl_batch(verdicts: list[Verdict]) -> None:
    """three.js builds every generated module's material in one Node process (a start per graph is slow)."""
    import tempfile
    from pathlib import Path

    from watergraph.backends.validate import node_tsl

    with tempfile.TemporaryDirectory(prefix="wg-fuzz-tsl-") as scratch:
        paths = {}
        for k, verdict in enumerate(verdicts):
            if "tsl" in verdict.texts:
                path = Path(scratch) / f"case{k}.tsl.js"
                path.write_text(verdict.texts["tsl"])
                paths[str(path)] = verdict
        if not paths:
            return
        for result in node_tsl(list(paths)):
            if not result.ok:
                paths[result.path].failures.append(Failure("validate:node-three", result.message))


def _render_and_compare(program: Program, backend: str, size: tuple[int, int], reference: np.ndarray,
                        mask: np.ndarray, tolerance: dict[str, float], fail: list[Failure]) -> None:
    image = guarded(f"render:{backend}", fail, lambda: render(program, backend, fuzz_inputs, size))
    if image is None:
        return
    compare_images(f"mismatch:{backend}", image, reference, mask, tolerance, fail)


def compare_images(stage: str, image: np.ndarray, reference: np.ndarray, mask: np.ndarray,
                   tolerance: dict[str, float], fail: list[Failure]) -> None:
    """A failure of ``stage`` if the compared (``mask``) pixels break ``tolerance``, naming the worst."""
    comparison = compare(_masked(reference, mask, np.zeros(4)), _masked(image, mask, np.zeros(4)))
    problems = failures(comparison, tolerance)
    if problems:
        worst = np.abs(np.nan_to_num(image - reference, nan=9.0)).max(axis=-1)
        worst = np.where(mask, worst, 0.0)
        row, col = np.unravel_index(int(np.argmax(worst)), worst.shape)
        fail.append(Failure(stage, "; ".join(problems) + f" (worst pixel row {row} col {col}: "
                            f"{image[row, col].tolist()} vs {reference[row, col].tolist()})"))


def guarded(stage: str, fail: list[Failure], run: Callable[[], Any]) -> Any:
    """``run()``, or None with a failure of ``stage`` (an unavailable backend says so)."""
    try:
        return run()
    except BackendUnavailable as error:
        fail.append(Failure(stage, f"unavailable: {error}"))
    except Exception as error:  # any exception from a backend is a failure of the graph, reported
        fail.append(Failure(stage, f"{type(error).__name__}: {error}"))
    return None


def _metamorphic(source: GraphSource, graph: wg.Graph, texts: dict[str, str], inputs: dict[str, Any],
                 reference: np.ndarray, mask: np.ndarray, fail: list[Failure], disable: frozenset[str]) -> None:
    """The checks that need no reference backend; ``texts`` were compiled with ``disable``, and so is
    every program compared with them."""
    size = source.size
    # 1. the optional passes change no value
    try:
        plain = compile_graph(graph, disable=OPTIONAL_PASSES)
        unoptimised = evaluate_program(plain, inputs_for(plain, "numpy", size, fuzz_inputs), size)
        same = (unoptimised == reference) | (np.isnan(unoptimised) & np.isnan(reference))
        if not same[mask].all():
            diff = np.nanmax(np.abs(unoptimised - reference)[mask])
            fail.append(Failure("metamorphic:passes", f"fold/cse/inline off changes values by up to {diff:.3g}"))
        _validate(emit_all(plain, ["glsl", "glsl-es", "wgsl"]), fail)
    except NonFiniteConstantError:  # as above: dead with the passes on, refused with them off
        pass
    except Exception as error:
        fail.append(Failure("metamorphic:passes", f"{type(error).__name__}: {error}"))
    # 2. a JSON round trip emits the same bytes
    try:
        from watergraph import serialize

        again = emit_all(compile_graph(serialize.loads(serialize.dumps(graph)), disable=disable))
        for target, text in texts.items():
            if again[target] != text:
                fail.append(Failure("metamorphic:json", f"{target} differs after a JSON round trip"))
    except Exception as error:
        fail.append(Failure("metamorphic:json", f"{type(error).__name__}: {error}"))
    # 3. renaming every label changes only names
    try:
        renamed_source = generate(ReplayChooser(list(source.record)), source.budget,
                                  label=lambda text: f"renamed {text} label")
        renamed_program = compile_graph(build(renamed_source), disable=disable)
        renamed = emit_all(renamed_program)
        for target, text in texts.items():
            if not same_up_to_names(text, renamed[target]):
                fail.append(Failure("metamorphic:labels", f"{target}: renaming labels changed more than names"))
        _validate({k: v for k, v in renamed.items() if k in ("glsl", "wgsl")}, fail)
        image = evaluate_program(renamed_program, inputs_for(renamed_program, "numpy", size, fuzz_inputs), size)
        if not ((image == reference) | (np.isnan(image) & np.isnan(reference))).all():
            fail.append(Failure("metamorphic:labels", "renaming labels changed the reference image"))
    except Exception as error:
        fail.append(Failure("metamorphic:labels", f"{type(error).__name__}: {error}"))
