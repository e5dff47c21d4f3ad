"""watergraph against three.js's WaterMesh, like for like, in one Chromium page.

The watergraph side is ``tests/watermesh_like.py``: a graph that shades water the way WaterMesh
does (four normal-map taps, sun specular and diffuse, the planar reflector with its distortion,
Schlick Fresnel with F0 = 0.02). Its TSL module and WaterMesh are put on the same 80 m plane in the
same scene, with the same normal-map texture and reflector resolution, at 1024x768, on both of
three.js's backends (WebGPU and its WebGL2 fallback, SwiftShader in headless Chromium).

Printed per backend: the size of the fragment (and vertex) shader three.js generated for each
material, as characters, and the frame time, and both as watergraph / WaterMesh ratios. Frames
alternate between the two waters, one each per round (each followed by a 1-pixel read-back, so the
GPU's work is inside the time); the frame-time ratio is the median over rounds of the ratio of a
round's two frames, which a neighbour's load on a shared machine affects alike.

Targets (issue 15): size <= 1.1x and frame time <= 1.0x. ``--baseline`` adds an older build of the
fixture's module as a third water in the same rounds, so a change is measured A/B in one page. The
shader three.js builds from the ``mirror_lake`` example on the same plane (and from any ``--extra``
module) is measured too. ``--out`` also writes each backend's generated shaders and a screenshot
of each water. Figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "examples"))

import mirror_lake  # noqa: E402

import watergraph as wg  # noqa: E402
from bench.browser_pages import run_pages, served  # noqa: E402
from tests.watermesh_like import watermesh_like  # noqa: E402
from watergraph.backends.tsl import emit_tsl  # noqa: E402
from watergraph.backends.validate import node_root  # noqa: E402

PAGE = Path(__file__).resolve().parent / "watermesh"
BACKENDS = ("webgpu", "webgl2")


def compare(backends: tuple[str, ...], rounds: int, out: Path | None, flat: bool = False,
            extra_files: list[Path] | None = None, baseline: Path | None = None) -> None:
    module = emit_tsl(wg.compile_graph(watermesh_like))
    with tempfile.TemporaryDirectory(prefix="wg-watermesh-") as scratch:
        (Path(scratch) / "watermesh_like.tsl.js").write_text(module)
        extras = {"mirror_lake": emit_tsl(wg.compile_graph(mirror_lake.mirror_lake))}
        extras.update({path.name: path.read_text() for path in extra_files or []})
        for index, text in enumerate(extras.values()):
            (Path(scratch) / f"extra_{index}.tsl.js").write_text(text)
        if baseline is not None:
            (Path(scratch) / "baseline.tsl.js").write_text(baseline.read_text())
        three = node_root() / "node_modules" / "three"
        with served({"/three": three, "/bench": PAGE, "/gen": Path(scratch)}) as origin:
            job = {"module": f"{origin}/gen/watermesh_like.tsl.js", "rounds": rounds, "flat": flat,
                   "baseline": f"{origin}/gen/baseline.tsl.js" if baseline is not None else None,
                   "extras": {name: f"{origin}/gen/extra_{i}.tsl.js" for i, name in enumerate(extras)}}
            run_pages(f"{origin}/bench/index.html", "wgCompareReady",
                      lambda page, backend: page.evaluate("(job) => window.wgCompare(job)",
                                                          {**job, "backend": backend}),
                      backends, lambda result, page: report(result, out, page), timeout_ms=30_000)


def report(result: dict, out: Path | None, page: object) -> None:
    shaders, times = result["shaders"], result["times"]
    mesh, ours = "watermesh", "watergraph"
    fragment = {name: len(s["fragment"]) for name, s in shaders.items()}
    vertex = {name: len(s["vertex"]) for name, s in shaders.items()}
    median = {name: statistics.median(values) for name, values in times.items()}
    paired = statistics.median(b / a for a, b in zip(times[mesh], times[ours], strict=True))
    print(f"three.js r{result['revision']} on {result['backend']}, 1024x768:")
    print(f"  fragment shader: WaterMesh {fragment[mesh]} chars, watergraph {fragment[ours]} chars: "
          f"{fragment[ours] / fragment[mesh]:.2f}x (target <= 1.1x)")
    print(f"  vertex shader:   WaterMesh {vertex[mesh]} chars, watergraph {vertex[ours]} chars: "
          f"{vertex[ours] / vertex[mesh]:.2f}x")
    print(f"  frame time over {len(times[mesh])} rounds: median WaterMesh {median[mesh]:.1f} ms, watergraph "
          f"{median[ours]:.1f} ms; median ratio within a round {paired:.2f}x (target <= 1.0x)")
    if "baseline" in times:
        before = [b / a for a, b in zip(times[mesh], times["baseline"], strict=True)]
        after = [b / a for a, b in zip(times[mesh], times[ours], strict=True)]
        print(f"  A/B in the same rounds: baseline {statistics.median(before):.3f}x WaterMesh, this build "
              f"{statistics.median(after):.3f}x (quartiles of the round ratios: baseline "
              f"{_quartiles(before)}, this build {_quartiles(after)}); baseline fragment shader "
              f"{fragment['baseline']} chars")
    for name in shaders.keys() - {mesh, ours, "baseline"}:
        ratio = fragment[name] / fragment[mesh]
        print(f"  fragment shader of {name}: {fragment[name]} chars, {ratio:.2f}x WaterMesh's")
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        suffix = "wgsl" if result["backend"] == "webgpu" else "glsl"
        for name, shader in shaders.items():
            for stage in ("fragment", "vertex"):
                (out / f"{result['backend']}_{name}.{stage}.{suffix}").write_text(shader[stage])
        images = {}
        for name in (mesh, ours):
            page.evaluate("(name) => window.wgShow(name)", name)
            path = out / f"{result['backend']}_{name}.png"
            page.screenshot(path=str(path))
            images[name] = np.asarray(Image.open(path).convert("RGB"), dtype=np.int16)
        difference = np.abs(images[mesh] - images[ours]).max(axis=-1)
        print(f"  the two images: {np.mean(difference > 2):.2%} of pixels differ by more than 2/255, "
              f"mean difference {difference.mean():.2f}/255 (same shading: only float rounding differs)")


def _quartiles(values: list[float]) -> str:
    low, _, high = statistics.quantiles(values, n=4)
    return f"{low:.3f}..{high:.3f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--backend", choices=[*BACKENDS, "both"], default="both")
    parser.add_argument("--rounds", type=int, default=40)
    parser.add_argument("--out", type=Path, default=None, help="write shaders and screenshots here")
    parser.add_argument("--extra", type=Path, action="append", default=[],
                        help="another emitted TSL module (e.g. an older mirror_lake.tsl.js): its shader size too")
    parser.add_argument("--baseline", type=Path, default=None,
                        help="an older watermesh_like.tsl.js, timed in the same rounds as a third water (A/B)")
    parser.add_argument("--flat", action="store_true",
                        help="a flat normal map: no distortion, so the two images must agree (a check)")
    args = parser.parse_args()
    compare(BACKENDS if args.backend == "both" else (args.backend,), args.rounds, args.out, args.flat, args.extra,
            args.baseline)


if __name__ == "__main__":
    main()
