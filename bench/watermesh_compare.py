"""watergraph against three.js's WaterMesh, like for like, in one Chromium page.

The watergraph side is ``tests/watermesh_like.py``: a graph that shades water the way WaterMesh
does (four normal-map taps, sun specular and diffuse, the planar reflector with its distortion,
Schlick Fresnel with F0 = 0.02). Its TSL module and WaterMesh are put on the same 80 m plane in the
same scene, with the same normal-map texture and reflector resolution, at 1024x768, on both of
three.js's backends (WebGPU and its WebGL2 fallback, SwiftShader in headless Chromium).

Printed per backend: the size of the fragment (and vertex) shader three.js generated for each
material, as characters, and the frame time, and both as watergraph / WaterMesh ratios. Frames
alternate between the two waters (each followed by a 1-pixel read-back, so the GPU's work is inside
the time; on WebGL2 a synchronous one, as three.js's asynchronous read-back rounds frames to 16.7 ms
ticks); a round times ``--frames-per-round`` frames of each and keeps each one's fastest (load from a
neighbour only adds time), and the frame-time ratio is the median over rounds of the ratio of a
round's two fastest frames.

Each ratio is given as the median of the per-round ratios, a 95% confidence interval of that median
(distribution-free: the order statistics n/2 -+ 0.98 sqrt(n), the normal approximation of the sign
test) and their quartiles, with the machine's load average before and after the rounds: on a shared
machine a neighbour's burst widens the interval, and an interval that contains 1.0 says "no
difference measured", whatever the median. ``--runs`` repeats the whole measurement in fresh pages
and prints the median of the runs' medians per backend.

Targets (issue 15): size <= 1.1x and frame time <= 1.0x. ``--baseline`` adds an older build of the
fixture's module as a third water in the same rounds, so a change is measured A/B in one page. The
shader three.js builds from the ``mirror_lake`` example on the same plane (and from any ``--extra``
module) is measured too. ``--out`` also writes each backend's generated shaders and a screenshot
of each water. Figures are printed, never asserted.
"""

from __future__ import annotations

import argparse
import math
import os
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
            extra_files: list[Path] | None = None, baseline: Path | None = None,
            frames_per_round: int = 3, plain: bool = False) -> list[dict]:
    """Runs the page on each backend, prints its figures, and returns them (one dict per backend)."""
    figures: list[dict] = []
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
                   "framesPerRound": frames_per_round, "plain": plain,
                   "baseline": f"{origin}/gen/baseline.tsl.js" if baseline is not None else None,
                   "extras": {name: f"{origin}/gen/extra_{i}.tsl.js" for i, name in enumerate(extras)}}
            run_pages(f"{origin}/bench/index.html", "wgCompareReady",
                      lambda page, backend: {"load_before": os.getloadavg(),  # evaluated first, then the rounds
                                             **page.evaluate("(job) => window.wgCompare(job)",
                                                             {**job, "backend": backend}), "load": os.getloadavg(),
                                             "frames_per_round": frames_per_round},
                      backends, lambda result, page: figures.append(report(result, out, page)), timeout_ms=30_000)
    return figures


def report(result: dict, out: Path | None, page: object) -> dict:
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
    print(f"  load average (1, 5, 15 min): before the rounds {_load(result['load_before'])}, after "
          f"{_load(result['load'])}")
    print(f"  frame time over {len(times[mesh])} rounds (fastest of {result['frames_per_round']} frames each): "
          f"median WaterMesh {median[mesh]:.1f} ms, watergraph "
          f"{median[ours]:.1f} ms; ratio within a round: {_ratios(times[mesh], times[ours])} (target <= 1.0x)")
    figures = {"backend": result["backend"], "size": fragment[ours] / fragment[mesh], "time": paired}
    if "baseline" in times:
        print(f"  A/B in the same rounds: baseline {_ratios(times[mesh], times['baseline'])}; "
              f"this build against the baseline {_ratios(times['baseline'], times[ours])}; baseline fragment "
              f"shader {fragment['baseline']} chars ({fragment['baseline'] / fragment[mesh]:.2f}x)")
        figures["baseline_time"] = statistics.median(b / a for a, b in zip(times[mesh], times["baseline"],
                                                                           strict=True))
        figures["baseline_size"] = fragment["baseline"] / fragment[mesh]
    if "plain" in times:
        mesh_own = [a - p for a, p in zip(times[mesh], times["plain"], strict=True)]
        ours_own = [b - p for b, p in zip(times[ours], times["plain"], strict=True)]
        share = statistics.median((a - p) / a for a, p in zip(times[mesh], times["plain"], strict=True))
        print(f"  the plain plane (one colour, no mirror): median {statistics.median(times['plain']):.1f} ms; "
              f"WaterMesh's shading and mirror pass are {share:.0%} of its frame; their own ratio, frame minus "
              f"the plain frame of the same round: {_ratios(mesh_own, ours_own)}")
    for name in shaders.keys() - {mesh, ours, "baseline", "plain"}:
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
    return figures


def _ratios(reference: list[float], measured: list[float]) -> str:
    """The per-round ratios measured / reference: median, its 95% interval, quartiles."""
    ratios = sorted(b / a for a, b in zip(reference, measured, strict=True))
    n = len(ratios)
    half_width = 0.98 * math.sqrt(n)  # 1.96 sqrt(n / 4): the sign test's ranks around n / 2
    low, high = ratios[max(0, math.floor(n / 2 - half_width))], ratios[min(n - 1, math.ceil(n / 2 + half_width))]
    first, _, third = statistics.quantiles(ratios, n=4)
    return (f"median {statistics.median(ratios):.3f}x (95% interval {low:.3f}..{high:.3f}, quartiles "
            f"{first:.3f}..{third:.3f})")


def _load(load: list[float] | tuple[float, ...]) -> str:
    return ", ".join(f"{x:.2f}" for x in load)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--backend", choices=[*BACKENDS, "both"], default="both")
    parser.add_argument("--rounds", type=int, default=60)
    parser.add_argument("--frames-per-round", type=int, default=3,
                        help="frames of each water per round, of which the fastest counts")
    parser.add_argument("--runs", type=int, default=1, help="repeat the measurement in fresh pages")
    parser.add_argument("--out", type=Path, default=None, help="write shaders and screenshots here")
    parser.add_argument("--extra", type=Path, action="append", default=[],
                        help="another emitted TSL module (e.g. an older mirror_lake.tsl.js): its shader size too")
    parser.add_argument("--baseline", type=Path, default=None,
                        help="an older watermesh_like.tsl.js, timed in the same rounds as a third water (A/B)")
    parser.add_argument("--plain", action="store_true",
                        help="time a one-colour plane too: the water's own share of the frame, and its own ratio")
    parser.add_argument("--flat", action="store_true",
                        help="a flat normal map: no distortion, so the two images must agree (a check)")
    args = parser.parse_args()
    figures = [figure for _ in range(args.runs)
               for figure in compare(BACKENDS if args.backend == "both" else (args.backend,), args.rounds, args.out,
                                     args.flat, args.extra, args.baseline, args.frames_per_round, args.plain)]
    if args.runs > 1:
        summarise_runs(figures)


def summarise_runs(figures: list[dict]) -> None:
    """Per backend: each run's median frame-time ratio and the median of the runs (and the baseline's)."""
    for backend in dict.fromkeys(f["backend"] for f in figures):
        mine = [f for f in figures if f["backend"] == backend]
        for key, name in (("time", "this build"), ("baseline_time", "baseline")):
            if key in mine[0]:
                runs = ", ".join(f"{f[key]:.3f}" for f in mine)
                print(f"{backend}, {name}: frame-time ratio per run {runs}; median of {len(mine)} runs "
                      f"{statistics.median(f[key] for f in mine):.3f}x")


if __name__ == "__main__":
    main()
