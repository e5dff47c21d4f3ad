"""Run the graph fuzzer on any number of graphs; print failures per class, write a report and reproducers.

    python bench/fuzz.py --graphs 5000 --seed 0 --browsers 500 --out build/fuzz
    python bench/fuzz.py --materials --graphs 500 --seed 0 --out build/fuzz-materials
    python bench/fuzz.py --frames --graphs 300 --seed 0 --browsers 30 --out build/fuzz-frames

Graph ``seed + k`` is generated from ``random.Random(seed + k)``, so a run is reproducible and a
failing graph is named by its seed. Every graph goes through the CPU tier (real compilers, NumPy,
moderngl, wgpu, the metamorphic checks; the TSL modules are built by three.js in Node in one batch);
the first ``--browsers`` graphs also render on the four browser backends. The report is rewritten
after every batch, and SIGTERM or Ctrl-C ends the run after the current graph with a report of what
was done (``"complete": false``). For each failure class the
first failing graph is shrunk (``tests/fuzzing/minimize.py``) and written as a runnable Python file:
``python -m watergraph compile REPRO.py --target all`` shows the problem (a frame's reproducer also
defines ``fuzz_frame``: ``watergraph.backends.frame_emit.emit_frame(fuzz_frame)`` gives its chain files).
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import re
import signal
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.fuzzing.frames import check_frame, generate_frame, validate_frame_tsl_batch
from tests.fuzzing.generator import RandomChooser, generate
from tests.fuzzing.materials import MATERIAL_BACKENDS, check_material, generate_material
from tests.fuzzing.minimize import minimize
from tests.fuzzing.oracles import BROWSER_BACKENDS, CPU_BACKENDS, check, validate_tsl_batch
from watergraph.passes import OPTIONAL_PASSES


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--graphs", type=int, default=200, help="how many graphs (CPU tier)")
    parser.add_argument("--seed", type=int, default=0, help="the first seed")
    parser.add_argument("--browsers", type=int, default=0, help="how many of them also render in the browsers")
    parser.add_argument("--out", default="build/fuzz", help="report folder")
    parser.add_argument("--no-minimize", action="store_true", help="write the failing graphs as generated")
    parser.add_argument("--batch", type=int, default=100, help="graphs per Node (three.js) batch")
    parser.add_argument("--materials", action="store_true",
                        help="generate materials (both stages; tests/fuzzing/materials.py): moderngl and wgpu, and "
                             "the browsers for the first --browsers of them")
    parser.add_argument("--frames", action="store_true",
                        help="generate frames (2-4 passes; tests/fuzzing/frames.py): each pass of the chain on "
                             "moderngl and wgpu, and the browsers for the first --browsers of them")
    args = parser.parse_args()
    out = Path(args.out)
    (out / "reproducers").mkdir(parents=True, exist_ok=True)

    start = time.perf_counter()
    classes: collections.Counter[str] = collections.Counter()
    first: dict[str, tuple[int, object, object]] = {}
    seeds: dict[str, list[int]] = collections.defaultdict(list)
    counts = {"graphs": 0, "failing": 0, "ill_conditioned": 0}
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append("SIGTERM"))  # finish the batch, write the report

    def write_report(complete: bool, reproducers: dict[str, str]) -> dict:
        report = {
            "graphs": counts["graphs"], "requested": args.graphs, "complete": complete, "seed": args.seed,
            "materials": args.materials, "frames": args.frames, "browser_graphs": min(args.browsers, counts["graphs"]),
            "failing_graphs": counts["failing"], "ill_conditioned": counts["ill_conditioned"],
            "seconds": round(time.perf_counter() - start, 1),
            "classes": [{"class": key, "count": count, "first_seed": first[key][0], "seeds": seeds[key][:50],
                         "reproducer": reproducers.get(key)} for key, count in classes.most_common()],
        }
        (out / "report.json").write_text(json.dumps(report, indent=2) + "\n")
        return report

    pending = []
    try:
        for k in range(args.graphs):
            if stop:
                break
            seed = args.seed + k
            backends = CPU_BACKENDS + (BROWSER_BACKENDS if k < args.browsers else ())
            # graphs with an odd seed keep their functions in the browsers (inlining removes most of them)
            disable = OPTIONAL_PASSES if seed % 2 and k < args.browsers else frozenset()
            if args.materials:
                verdict = check_material(generate_material(RandomChooser(seed)),
                                         backends=MATERIAL_BACKENDS + (BROWSER_BACKENDS if k < args.browsers else ()))
            elif args.frames:
                verdict = check_frame(generate_frame(RandomChooser(seed)), backends=CPU_BACKENDS + (
                    BROWSER_BACKENDS if k < args.browsers else ()))
            else:
                verdict = check(generate(RandomChooser(seed)), backends=backends, disable=disable)
            verdict.seed = seed
            if stop:  # a SIGTERM from `timeout` reached this graph's validators and browser too (one process
                break  # group): their failures are the signal's, so the graph in flight is not counted
            pending.append(verdict)
            if len(pending) >= args.batch or k == args.graphs - 1:
                _finish_batch(pending, counts, classes, first, seeds)
                pending = []
                write_report(False, {})
                print(f"{counts['graphs']} graphs, {counts['failing']} failing, {counts['ill_conditioned']} "
                      f"ill-conditioned, {time.perf_counter() - start:.0f} s", flush=True)
    except KeyboardInterrupt:
        stop.append("interrupted")
    if pending:
        _finish_batch(pending, counts, classes, first, seeds)

    reproducers = {}
    for key, (seed, verdict, failure) in first.items():
        source = verdict.source if args.no_minimize else minimize(verdict.source, failure, material=args.materials,
                                                                   frame=args.frames)
        name = re.sub(r"[^a-z0-9]+", "_", key.lower()).strip("_")[:60] + f"_seed{seed}.py"
        text = f"# {key}\n# seed {seed}; {failure.message.strip().splitlines()[0][:200]}\n" + source.text
        (out / "reproducers" / name).write_text(text)
        reproducers[key] = name
    report = write_report(not stop, reproducers)
    print(f"\n{report['graphs']} graphs ({report['browser_graphs']} also in the browsers) in {report['seconds']:.0f} s"
          f"{' (stopped early: ' + stop[0] + ')' if stop else ''}: {report['failing_graphs']} failing, "
          f"{report['ill_conditioned']} ill-conditioned (not compared)")
    for key, count in classes.most_common():
        print(f"{count:6d}  {key}  -> {reproducers[key]}")
    print(f"report: {os.path.join(args.out, 'report.json')}")
    from watergraph.harness.browser import shutdown_browser

    shutdown_browser()
    return 1 if counts["failing"] else 0


def _finish_batch(pending: list, counts: dict[str, int], classes: collections.Counter, first: dict,
                  seeds: dict[str, list[int]]) -> None:
    """Build the batch's TSL modules in Node (one process for the batch), then count its verdicts."""
    validate_tsl_batch(pending)
    validate_frame_tsl_batch(pending)  # (only frames have a .frame.tsl.js: a no-op for the other tiers)
    for done in pending:
        counts["graphs"] += 1
        counts["ill_conditioned"] += done.ill_conditioned
        counts["failing"] += bool(done.failures)
        for failure in done.failures:
            key = failure.key()
            classes[key] += 1
            first.setdefault(key, (done.seed, done, failure))
            if done.seed not in seeds[key]:
                seeds[key].append(done.seed)


if __name__ == "__main__":
    sys.exit(main())
