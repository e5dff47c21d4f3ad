"""Run the graph fuzzer on any number of graphs; print failures per class, write a report and reproducers.

    python bench/fuzz.py --graphs 5000 --seed 0 --browsers 500 --out build/fuzz
    python bench/fuzz.py --materials --graphs 500 --seed 0 --out build/fuzz-materials

Graph ``seed + k`` is generated from ``random.Random(seed + k)``, so a run is reproducible and a
failing graph is named by its seed. Every graph goes through the CPU tier (real compilers, NumPy,
moderngl, wgpu, the metamorphic checks; the TSL modules are built by three.js in Node in one batch);
the first ``--browsers`` graphs also render on the four browser backends. For each failure class the
first failing graph is shrunk (``tests/fuzzing/minimize.py``) and written as a runnable Python file:
``python -m watergraph compile REPRO.py --target all`` shows the problem.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import re
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.fuzzing.generator import RandomChooser, generate
from tests.fuzzing.materials import check_material, generate_material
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
                        help="generate materials (both stages; tests/fuzzing/materials.py) on moderngl and wgpu")
    args = parser.parse_args()
    out = Path(args.out)
    (out / "reproducers").mkdir(parents=True, exist_ok=True)

    start = time.perf_counter()
    classes: collections.Counter[str] = collections.Counter()
    first: dict[str, tuple[int, object, object]] = {}
    failing_graphs = 0
    ill_conditioned = 0
    pending = []
    for k in range(args.graphs):
        seed = args.seed + k
        backends = CPU_BACKENDS + (BROWSER_BACKENDS if k < args.browsers else ())
        # graphs with an odd seed keep their functions in the browsers (inlining removes most of them)
        disable = OPTIONAL_PASSES if seed % 2 and k < args.browsers else frozenset()
        if args.materials:
            verdict = check_material(generate_material(RandomChooser(seed)))
        else:
            verdict = check(generate(RandomChooser(seed)), backends=backends, disable=disable)
        verdict.seed = seed
        pending.append(verdict)
        if len(pending) >= args.batch or k == args.graphs - 1:
            validate_tsl_batch(pending)
            for done in pending:
                ill_conditioned += done.ill_conditioned
                failing_graphs += bool(done.failures)
                for failure in done.failures:
                    key = failure.key()
                    classes[key] += 1
                    first.setdefault(key, (done.seed, done, failure))
            pending = []
            elapsed = time.perf_counter() - start
            print(f"{k + 1} graphs, {failing_graphs} failing, {ill_conditioned} ill-conditioned, {elapsed:.0f} s",
                  flush=True)

    reproducers = {}
    for key, (seed, verdict, failure) in first.items():
        source = verdict.source if args.no_minimize else minimize(verdict.source, failure, material=args.materials)
        name = re.sub(r"[^a-z0-9]+", "_", key.lower()).strip("_")[:60] + f"_seed{seed}.py"
        text = f"# {key}\n# seed {seed}; {failure.message.strip().splitlines()[0][:200]}\n" + source.text
        (out / "reproducers" / name).write_text(text)
        reproducers[key] = name
    elapsed = time.perf_counter() - start
    report = {
        "graphs": args.graphs, "seed": args.seed, "browser_graphs": min(args.browsers, args.graphs),
        "failing_graphs": failing_graphs, "ill_conditioned": ill_conditioned, "seconds": round(elapsed, 1),
        "classes": [{"class": key, "count": count, "first_seed": first[key][0], "reproducer": reproducers[key]}
                    for key, count in classes.most_common()],
    }
    (out / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    print(f"\n{args.graphs} graphs ({report['browser_graphs']} also in the browsers) in {elapsed:.0f} s: "
          f"{failing_graphs} failing, {ill_conditioned} ill-conditioned (not compared)")
    for key, count in classes.most_common():
        print(f"{count:6d}  {key}  -> {reproducers[key]}")
    print(f"report: {os.path.join(args.out, 'report.json')}")
    from watergraph.harness.browser import shutdown_browser

    shutdown_browser()
    return 1 if failing_graphs else 0


if __name__ == "__main__":
    sys.exit(main())
