"""GLSL import on the real corpus (tests/glsl_real/): the verbatim import rate, why the rest fails,
and the time per file through preprocess + parse + lowering (every probe traced to a graph).

Target (issue 13): a 200-line file through preprocess, parse and lowering in under 50 ms, and 90%
of the corpus functions imported verbatim. Figures are printed, never asserted. Times are this
process's CPU time (best of --repeat): on a machine shared with other work, wall time measures the
neighbours too.

    .venv/bin/python bench/glsl_import.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import watergraph as wg
from tests.glsl_real_corpus import FILES, probed_source, probes_of


def import_file(file, probes) -> tuple[dict[str, str | None], float, float]:
    """Import the file with its probes; per probe None (imported) or the error summary."""
    source = probed_source(file, probes)
    outcome: dict[str, str | None] = {}
    start = time.process_time()
    try:
        module = wg.glsl(source, f"{file.name}.glsl", **file.import_options())
    except wg.WatergraphError as error:
        elapsed = time.process_time() - start
        return {p.label: error.summary for p in probes}, elapsed, elapsed
    parsed = time.process_time() - start
    for probe in probes:
        try:
            wg.trace_graph(probe_body(module, probe.name), name=probe.name)
            outcome[probe.label] = None
        except wg.WatergraphError as error:
            outcome[probe.label] = error.summary
    return outcome, parsed, time.process_time() - start


def probe_body(module, name: str):
    return lambda: module[name](wg.screen_uv())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="timing runs per file (the best is shown)")
    args = parser.parse_args()
    reasons: Counter[str] = Counter()
    total = imported = 0
    print(f"{'file':28s} {'lines':>5s} {'funcs':>5s} {'ok':>3s} {'parse ms':>9s} {'total ms':>9s}  (CPU time; parse ="
          " preprocess + parse + declarations, total = + lowering every function to a graph)")
    start = 0
    for file in FILES:
        probes = probes_of(file, start)
        start += len(probes)
        lines = len(probed_source(file, probes).splitlines())
        runs = [import_file(file, probes) for _ in range(max(1, args.repeat))]
        outcome = runs[0][0]
        parse_ms = min(r[1] for r in runs) * 1000
        total_ms = min(r[2] for r in runs) * 1000
        ok = sum(1 for v in outcome.values() if v is None)
        total += len(outcome)
        imported += ok
        for label, reason in outcome.items():
            if reason is not None:
                reasons[re.sub(r"'[^']*'", "'...'", reason)] += 1
                print(f"    {label}: {reason}")
        print(f"{file.name:28s} {lines:5d} {len(outcome):5d} {ok:3d} {parse_ms:9.1f} {total_ms:9.1f}")
    print(f"\nverbatim import rate: {imported}/{total} functions = {100.0 * imported / max(total, 1):.1f}%")
    if reasons:
        print("failures by reason:")
        for reason, count in reasons.most_common():
            print(f"  {count:4d}  {reason}")


if __name__ == "__main__":
    main()
