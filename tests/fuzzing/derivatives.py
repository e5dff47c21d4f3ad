"""The derivative tier of the fuzzer: random differentiable graphs, their derivative checked twice.

The graphs are :mod:`.generator`'s, restricted to what has a derivative (no texture reads, packing,
array reads, depth unprojection or float-to-int conversions: the pass refuses those by design) and
written over one vec2 ``p = screen_uv * 2 - (0.98765, 0.97531) + nudge`` (``nudge`` a uniform, 0 by
default) that the float leaves may read. The offsets keep the pixels off the generator's 1/16 grid
of constants and off p.x = p.y (uv.x = uv.y is on the pixel grid of a square image, and a min or
clamp of p.x against p.y has a kink there whose central differences are the two sides' mean at
every step, so no step change reveals it). The derived graph shows ``wg.gradient`` of the output's
first two channels by p.

1. **Exact in float64**: the derived graph evaluated by the NumPy reference in float64 (every op's
   result widened; the reference's op semantics otherwise) against central differences of the
   graph itself, also in float64, stepping ``nudge`` by h and 2h. A central difference errs by
   h^2 f''' / 6 (plus rounding, 1e-16 |f| / h); halving the step divides that by 4 (by 2
   where f' itself has a kink within h, as x abs(x) has), so D(h)'s error, change / (r - 1) for an
   error ratio r >= 2, is at most |D(h) - D(2h)|; the tolerance is twice that, plus 1e-7 (1 + |D|)
   for the rounding. A value is compared only where the graph is smooth at the
   steps' scale, D(h) and D(2h) agreeing to :data:`SMOOTH` (1 + |D|): a kink or jump within 2h (a
   select's switch, a loop's early exit, min at a tie, floor) breaks that, and there the pass's
   one-sided conventions and the differences' averages rightly differ. Values where the derivative
   itself is not finite (the IEEE conventions at sqrt(0), a zero normalize) are left out too, as
   the fuzzer leaves out pixels whose value is undefined. A kink much closer than h to a pixel
   escapes that test (both steps straddle it, their differences both the two slopes' mean), so a
   value also passes where the central difference lies within the range the derivative itself
   takes at p - h, p and p + h (plus the tolerance): the difference is the mean of f' over
   [p - h, p + h], which lies in that range where f' jumps once, whereas a wrong rule is wrong at
   all three points alike. A graph with fewer than
   :data:`MIN_COMPARED` of its values compared counts as ill-conditioned, not as passed.
2. **Rendered alike**: the derived graph through every oracle of :func:`.oracles.check` on the CPU
   backends (moderngl, wgpu), with the fuzzer's conditioning rule unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from watergraph.backends.numpy_reference import _Frame
from watergraph.harness.render import inputs_for
from watergraph.passes import compile_graph
from watergraph.program import Program

from .generator import (
    RULES,
    Chooser,
    Generator,
    GraphSource,
    Rule,
    _binary,
    _float_binary_call,
    _float_unary,
    _from_matrix,
    _geometry,
    _Scope,
    _swizzle_or_construct,
)
from .oracles import build, fuzz_inputs

STEP = 2.0**-12  # h, exact in float32 (the uniform's type), so p moves by exactly h
MIN_COMPARED = 0.5
ROUNDING = 1e-7
SMOOTH = 1e-3  # how far the two steps' differences may disagree (relative) for a pixel to be compared
POINT = "p"
PREAMBLE = "    p = wg.screen_uv() * 2.0 - wg.vec2(0.98765, 0.97531) + wg.uniform('nudge', wg.vec2, (0.0, 0.0))"
READS = {"float": ("p.x", "p.y"), "vec2": ("p", "p.yx"), "vec3": ("p.xyx", "wg.vec3(p, 0.5)"), "vec4": ("p.xyxy",)}


def _int_constant(type_: str, g: Generator, scope: _Scope, depth: int) -> tuple[str, str]:
    """Ints only as constants, uniforms or loop indices: an int made from a float would be a
    float-to-int conversion, which has no derivative."""
    return g.constant(type_), "const"


SMOOTH_RULES: dict[str, list[Rule]] = {
    "float": [_binary, _float_unary, _float_binary_call, _geometry, _from_matrix],
    **{t: [_binary, _float_unary, _float_binary_call, _geometry, _swizzle_or_construct] for t in ("vec2", "vec3")},
    "vec4": [_binary, _float_unary, _float_binary_call, _geometry, _swizzle_or_construct, _from_matrix],
    "int": [_int_constant], "ivec2": [_int_constant], "bool": RULES["bool"], "mat3": RULES["mat3"],
    "mat4": RULES["mat4"],
}


class DifferentiableGenerator(Generator):
    """:class:`.generator.Generator` without the ops that have no derivative, its float leaves
    reading p where p is visible (the graph and its loops; a function sees only its parameters)."""

    def rules(self, type_: str) -> list[Rule]:
        return SMOOTH_RULES[type_]

    def leaf(self, type_: str, scope: _Scope) -> str:
        outer: _Scope | None = scope
        while outer is not None and outer.kind == "loop":
            outer = outer.parent
        if type_ in READS and outer is not None and outer.kind == "graph" and self.c.chance(0.5):
            return self.c.pick(READS[type_])
        return super().leaf(type_, scope)


@dataclass
class DerivativeCase:
    """One random graph: the plain module and the module showing its gradient."""

    plain: GraphSource
    derived: GraphSource


def generate_case(chooser: Chooser, budget: int = 40) -> DerivativeCase:
    source = DifferentiableGenerator(chooser, budget).module()
    head, _, result = source.text.rpartition("\n    return ")
    head = head.replace("def fuzz():", "def fuzz():\n" + PREAMBLE, 1)
    value = result.rstrip("\n")
    plain = f"{head}\n    return {value}\n"
    derived = (f"{head}\n    shown = {value}\n"
               f"    return wg.vec4(wg.gradient(shown.x, {POINT}), wg.gradient(shown.y, {POINT}))\n")
    return DerivativeCase(replace(source, text=plain), replace(source, text=derived))


def _refract(i: np.ndarray, n: np.ndarray, eta: np.ndarray) -> np.ndarray:
    cos_i = np.sum(n * i, axis=-1, keepdims=True)
    k = 1.0 - eta * eta * (1.0 - cos_i * cos_i)
    return np.where(k < 0.0, 0.0, eta * i - (eta * cos_i + np.sqrt(np.maximum(k, 0.0))) * n)


def _inverse(m: np.ndarray) -> np.ndarray:
    singular = np.linalg.det(m) == 0.0
    result = np.linalg.inv(np.where(singular[:, None, None], np.eye(m.shape[1]), m))
    return np.where(singular[:, None, None], np.nan, result)


FLOAT64_FORMULAS = {"cross": lambda a, b: np.cross(a, b), "refract": _refract, "inverse": _inverse}
"""GLSL's definitions of the ops whose reference implementation rounds its result to float32 (a
matrix is (pixels, column, row), and the inverse of the transpose is the transpose of the inverse)."""


def _float64(program: Program, inputs: dict, size: tuple[int, int]) -> np.ndarray:
    """The program's fragment result per pixel, every op's result widened to float64 (the
    reference's ``perturb`` hook sees each one), and not narrowed at the end as its image is."""

    def widen(op: str, result: np.ndarray, args: list[np.ndarray]) -> np.ndarray:
        if op in FLOAT64_FORMULAS:
            return FLOAT64_FORMULAS[op](*args)
        return result.astype(np.float64) if result.dtype == np.float32 else result

    frame = _Frame(program, inputs, size[0], size[1], "gl", widen)
    with np.errstate(all="ignore"):
        frame.run(program.fragment.body)
        result = frame.expr(program.fragment.result)
    return np.broadcast_to(result, (size[0] * size[1], 4)).astype(np.float64)


@dataclass
class Comparison:
    derived: np.ndarray  # (pixels, 4): d out.x / d p.x, d out.x / d p.y, d out.y / d p.x, d out.y / d p.y
    differences: np.ndarray  # the same from central differences with step h
    tolerance: np.ndarray
    compared: np.ndarray  # the values counted (bool per pixel and channel)
    lowest: np.ndarray  # the derivative's least and greatest value at p - h, p, p + h along its axis
    highest: np.ndarray

    @property
    def fraction(self) -> float:
        return float(self.compared.mean())

    @property
    def failing(self) -> np.ndarray:
        off = np.abs(self.derived - self.differences) > self.tolerance
        outside = (self.differences < self.lowest - self.tolerance) | (self.differences > self.highest + self.tolerance)
        return self.compared & off & outside


def compare_with_differences(case: DerivativeCase) -> Comparison:
    plain = compile_graph(build(case.plain))
    derived = compile_graph(build(case.derived))
    size = case.plain.size
    def at(program: Program, dx: float, dz: float) -> np.ndarray:
        inputs = inputs_for(program, "numpy", size, fuzz_inputs)
        if any(u.name == "nudge" for u in program.uniforms):  # else the program is constant in p
            inputs["nudge"] = (dx, dz)
        return _float64(program, inputs, size)

    def central(step: float) -> np.ndarray:
        by_x = (at(plain, step, 0.0) - at(plain, -step, 0.0))[:, :2] / (2.0 * step)
        by_z = (at(plain, 0.0, step) - at(plain, 0.0, -step))[:, :2] / (2.0 * step)
        return np.stack([by_x[:, 0], by_z[:, 0], by_x[:, 1], by_z[:, 1]], axis=1)

    fine, coarse = central(STEP), central(2.0 * STEP)
    exact = at(derived, 0.0, 0.0)
    # channels 0 and 2 are partials by p.x, 1 and 3 by p.y: the derivative where the x or z step reaches
    ends = [at(derived, STEP, 0.0), at(derived, -STEP, 0.0), at(derived, 0.0, STEP), at(derived, 0.0, -STEP)]
    stencil = np.stack([exact, *(np.where(np.array([True, False, True, False]), e_x, e_z)
                                 for e_x, e_z in ((ends[0], ends[2]), (ends[1], ends[3])))])
    change = np.abs(fine - coarse)
    tolerance = 2.0 * change + ROUNDING * (1.0 + np.abs(fine))
    compared = np.isfinite(exact) & (change <= SMOOTH * (1.0 + np.abs(fine)))
    with np.errstate(invalid="ignore"):
        return Comparison(exact, fine, tolerance, compared, stencil.min(axis=0), stencil.max(axis=0))
