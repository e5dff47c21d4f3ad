"""Derived derivatives (issue 28): their code size against the hand-written nodes, their error
against float64, and the derivative pass's time on the 10,000-node bench graph.

* Size: emitted bytes per target and SPIR-V instructions (glslang, then bench/shader_cost.py's
  canonical clean-up and spirv-opt -O) of a full-screen graph showing the hand-written Gerstner
  normal / Jacobian and the sine waves' normal, and the same graph with the nodes/slopes.py ones
  derived from the offset or height function. Goal: derived <= 1.2x hand-written.
* Error: the derived Gerstner partials (``wg.derivative(gerstner_offset, "rest_xz")``) against
  the float64 closed form, max and median over 4,096 random rest points (|x|, |z| < 20 m), and
  the wake's hand-written slopes against the derived gradient of its height.
* Time: ``passes.derivative.gradient`` of the bench graph's first output component with respect
  to screen_uv, and the compile of the graph showing that gradient (median of 5).
Figures are printed, never asserted.
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import watergraph as wg
from watergraph.backends.glsl import emit_glsl
from watergraph.dsl.derivatives import _new_loop_id
from watergraph.dsl.scopes import collector_paused
from watergraph.nodes import slopes, waves
from watergraph.nodes.wake import PATH_SAMPLES, kelvin_wake
from watergraph.passes import derivative as forward

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compile_scaling import random_graph
from shader_cost import emitted_sizes, spirv_counts

RUNS = 5


def _on_screen(node: object) -> wg.Graph:
    def body() -> wg.Value:
        xz = wg.screen_uv() * 10.0
        value = node(xz)  # type: ignore[operator]
        if value.type.kind == "vector":
            return wg.vec4(value, 1.0)
        return wg.vec4(value, 0.0, 0.0, 1.0)

    return wg.trace_graph(body, name="derivative_cost")


PAIRS = {
    "Gerstner normal": (lambda xz: waves.gerstner_normal(xz, wg.time(), 1.0),
                        lambda xz: slopes.normal_from_displacement(waves.gerstner_offset, xz, wg.time(), 1.0)),
    "Gerstner Jacobian": (lambda xz: waves.gerstner_jacobian(xz, wg.time(), 1.0),
                          lambda xz: slopes.displacement_jacobian(waves.gerstner_offset, xz, wg.time(), 1.0)),
    "sine-wave normal": (lambda xz: waves.wave_normal(xz, wg.time(), 1.0),
                         lambda xz: slopes.normal_from_height(waves.wave_height, xz, wg.time(), 1.0)),
}


def print_sizes() -> None:
    print("size: hand-written -> derived (ratio)")
    for name, (hand, derived) in PAIRS.items():
        programs = [wg.compile_graph(_on_screen(node)) for node in (hand, derived)]
        sizes = [emitted_sizes(p) for p in programs]
        counts = [spirv_counts(emit_glsl(p)) for p in programs]
        targets = ", ".join(f"{t} {sizes[0][t][0]} -> {sizes[1][t][0]} ({sizes[1][t][0] / sizes[0][t][0]:.2f}x)"
                            for t in sizes[0])
        print(f"  {name}: bytes {targets}")
        for field in ("glslang", "canonical", "optimised"):
            a, b = getattr(counts[0], field), getattr(counts[1], field)
            print(f"    SPIR-V {field}: {a} -> {b} ({b / a:.2f}x)")


def gerstner_closed_form(rest: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
    """dP/dx, dP/dz of the offset alone, float64, from the wave table (as tests/test_derivative.py)."""
    dpdx, dpdz = np.zeros((len(rest), 3)), np.zeros((len(rest), 3))
    for amplitude, px, pz, pt, phase, q, _k, dx, dz in waves.gerstner_constants():
        theta = 2 * math.pi * (rest[:, 0] / px + rest[:, 1] / pz - t / pt + phase)
        for grad, kt in ((dpdx, 2 * math.pi / px), (dpdz, 2 * math.pi / pz)):
            grad[:, 0] -= q * amplitude * dx * np.sin(theta) * kt
            grad[:, 1] += amplitude * np.cos(theta) * kt
            grad[:, 2] -= q * amplitude * dz * np.sin(theta) * kt
    return dpdx, dpdz


def print_errors() -> None:
    rng = np.random.default_rng(28)
    rest = rng.uniform(-20, 20, size=(4096, 2))
    derived = wg.sample(wg.derivative(waves.gerstner_offset, "rest_xz"), rest_xz=rest.astype(np.float32),
                        time=3.7, amplitude_scale=1.0)
    exact_x, exact_z = gerstner_closed_form(rest, 3.7)
    error = np.abs(np.concatenate([derived[:, :, 1] - exact_x, derived[:, :, 2] - exact_z], axis=1))
    print(f"error of the derived Gerstner partials against float64: max {error.max():.2e}, median "
          f"{np.median(error):.2e} (|partials| up to {np.abs(exact_x).max():.2f})")
    arc = [(6.0 * math.cos(0.35 * k), -4.0 + 6.0 * math.sin(0.35 * k), 1.25 - 0.4 * k, 1.0 if k < 14 else 0.0)
           for k in range(PATH_SAMPLES)]

    @wg.graph
    def wake_slopes() -> wg.Value:
        uv = wg.screen_uv()
        xz = wg.vec2(-12.0 + 24.0 * uv.x, -12.0 + 24.0 * uv.y)
        wake = kelvin_wake(xz, wg.time(), wg.uniform("boat_path", wg.array(wg.vec4, PATH_SAMPLES), arc))
        exact = wg.gradient(wake.x, xz)
        return wg.vec4(wake.yz, exact)

    image = wg.evaluate(wake_slopes, {"time": 1.25}, (128, 128))
    gap = np.abs(image[..., :2] - image[..., 2:])
    print(f"wake: hand-written slopes against the derived gradient of its height: max {gap.max():.2e}, median "
          f"{np.median(gap):.2e} (slopes up to {np.abs(image[..., 2:]).max():.3f})")


def print_times() -> None:
    graph = random_graph(10_000, 1)
    uv = next(n for n in graph.nodes() if n.op == "builtin" and n.attrs[0] == "screen_uv")
    value = graph.output.args[0].args[0]  # the float sum of the graph's sinks
    seconds = []
    for _ in range(RUNS):
        start = time.perf_counter()
        with collector_paused():  # as wg.gradient runs it
            forward.gradient(value, uv, _new_loop_id)
        seconds.append(time.perf_counter() - start)
    print(f"derivative pass on the 10k-node bench graph ({len(graph.nodes())} nodes): "
          f"{statistics.median(seconds) * 1000:.0f} ms (median of {RUNS})")

    def shown() -> wg.Value:
        return wg.vec4(wg.Value(forward.gradient(value, uv, _new_loop_id), None), 0.0, 1.0)

    derived_graph = wg.trace_graph(shown, name="random_gradient")
    compiles = []
    for _ in range(RUNS):
        start = time.perf_counter()
        program = wg.compile_graph(derived_graph)
        compiles.append(time.perf_counter() - start)
    plain = []
    for _ in range(RUNS):
        start = time.perf_counter()
        wg.compile_graph(graph)
        plain.append(time.perf_counter() - start)
    print(f"  compiling the gradient graph ({len(derived_graph.nodes())} nodes before the passes): "
          f"{statistics.median(compiles) * 1000:.0f} ms; the graph itself: {statistics.median(plain) * 1000:.0f} ms;"
          f" emitted GLSL {len(emit_glsl(program))} bytes")


def main() -> None:
    print_sizes()
    print_errors()
    print_times()


if __name__ == "__main__":
    main()
