"""Measure each backend's arithmetic error against exact values: the numbers metrics.py states.

    python bench/driver_error.py [--size 256]

Four probes, rendered into float targets, compared with float64 NumPy:
* ``sin``/``cos``/``tan`` over |x| <= 100 (the GPU's transcendental approximations);
* ``asin``/``acos`` over [-1, 1] and ``atan2`` around the unit circle (their inverses);
* ``exp2``/``log2``/``pow``/``sqrt`` over their usual shading ranges;
* bilinear filtering of an RGBA8 texture between two texels (exact value: the linear blend).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

import watergraph as wg
from watergraph.errors import BackendUnavailable
from watergraph.harness.render import BACKENDS, render

STEPS = (np.array([[[0, 51, 255, 255], [255, 153, 0, 255]]]) / 255.0).astype(np.float32)  # exact in 8 bits


@wg.graph
def trigonometry_probe() -> wg.Value:
    x = wg.screen_uv().x * 200.0 - 100.0
    return wg.vec4(wg.sin(x), wg.cos(x), wg.tan(wg.clamp(x * 0.0125, -1.25, 1.25)), 1.0)


@wg.graph
def inverse_trigonometry_probe() -> wg.Value:
    x = wg.screen_uv().x * 2.0 - 1.0  # the open interval (-1, 1), at texel centres
    angle = wg.screen_uv().x * 6.25 - 3.125  # around the circle, short of the branch cut at +-pi
    return wg.vec4(wg.asin(x), wg.acos(x), wg.atan2(wg.sin(angle), wg.cos(angle)), 1.0)


@wg.graph
def exponential_probe() -> wg.Value:
    x = wg.screen_uv().x * 16.0 - 8.0
    y = wg.screen_uv().y * 4.0 + 0.25
    return wg.vec4(wg.exp2(x) / 256.0, wg.log2(y), wg.pow(y, 2.2) / 25.0, wg.sqrt(y))


@wg.graph
def filtering_probe() -> wg.Value:
    tex = wg.texture("steps")
    # between the centres of texel 0 and texel 1 of a 2x1 texture: u in [0.25, 0.75]
    return tex.sample(wg.vec2(0.25 + wg.screen_uv().x * 0.5, 0.5))


def exact(name: str, size: tuple[int, int]) -> np.ndarray:
    w, h = size
    u = (np.arange(w) + 0.5) / w
    v = (np.arange(h)[::-1] + 0.5) / h  # top row first
    uu, vv = np.meshgrid(u, v)
    if name == "trigonometry_probe":
        x = uu * 200.0 - 100.0
        return np.stack([np.sin(x), np.cos(x), np.tan(np.clip(x * 0.0125, -1.25, 1.25)), np.ones_like(x)], -1)
    if name == "inverse_trigonometry_probe":
        x, angle = uu * 2.0 - 1.0, uu * 6.25 - 3.125
        # atan2 of the backend's own sin and cos would fold their error in: compare with the angle,
        # the exact value of atan2(sin, cos), and read the sin/cos error off the first probe
        return np.stack([np.arcsin(x), np.arccos(x), angle, np.ones_like(x)], -1)
    if name == "exponential_probe":
        x, y = uu * 16.0 - 8.0, vv * 4.0 + 0.25
        return np.stack([np.exp2(x) / 256.0, np.log2(y), y**2.2 / 25.0, np.sqrt(y)], -1)
    t = np.clip((0.25 + uu * 0.5) * 2.0 - 0.5, 0.0, 1.0)  # texel-space weight of texel 1
    low, high = STEPS[0, 0].astype(np.float64), STEPS[0, 1].astype(np.float64)
    return low * (1 - t)[..., None] + high * t[..., None]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--size", type=int, default=256)
    args = parser.parse_args()
    size = (args.size, 8)
    print(f"{'backend':<16} {'sin/cos/tan':>12} {'asin/acos':>12} {'atan2':>12} {'exp/log/pow':>12} "
          f"{'RGBA8 filter':>13}   (max abs error)")
    for backend in BACKENDS:
        row = []
        for graph in (trigonometry_probe, inverse_trigonometry_probe, exponential_probe, filtering_probe):
            inputs = {"steps": STEPS} if graph is filtering_probe else {}
            try:
                image = render(graph, backend, inputs, size).astype(np.float64)
            except BackendUnavailable as error:
                row += [f"n/a ({error.summary})"] * (2 if graph is inverse_trigonometry_probe else 1)
                continue
            error = np.abs(image - exact(graph.name, size))
            if graph is inverse_trigonometry_probe:
                row += [f"{np.nanmax(error[..., :2]):.2e}", f"{np.nanmax(error[..., 2]):.2e}"]
            elif graph is filtering_probe:
                row.append(f"{np.nanmax(error) * 255:.2f}/255")
            else:
                row.append(f"{np.nanmax(error):.2e}")
        print(f"{backend:<16} {row[0]:>12} {row[1]:>12} {row[2]:>12} {row[3]:>12} {row[4]:>13}")
    from watergraph.harness.browser import shutdown_browser

    shutdown_browser()
    return 0


if __name__ == "__main__":
    sys.exit(main())
