"""Classify every case of the untrusted-input table and print the counts per class and outcome.

Usage (from a checkout's root): ``python bench/untrusted_table.py [--json OUT] [--timeout S]``.
Each case runs in-process with an alarm after ``--timeout`` seconds (default 20); a case that
takes longer than 5 s is 'slow'. To classify an older checkout, copy ``tests/untrusted_*.py``
into it and run this script there with ``PYTHONPATH`` pointing at it.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

sys.path.insert(0, os.getcwd())

from tests.untrusted_cases import Outcome, run_case, scratch
from tests.untrusted_table import CASES

OUTCOMES = ("clear", "traceback", "silent", "injected", "slow")


class _Timeout(BaseException):  # not an Exception: the runner must not swallow it
    pass


def _alarm(signum: int, frame: object) -> None:
    raise _Timeout


def _compiled(result: Outcome, folder: Path) -> Outcome:
    """A hostile name that compiled must also pass the real compilers (a collision is an injection)."""
    from watergraph.backends.validate import validate_files

    try:
        failed = [r for r in validate_files([str(p) for p in (folder / "out").iterdir()]) if not r.ok]
    except Exception as error:  # a validator choking on the output
        return Outcome("injected", f"validator failed: {type(error).__name__}", result.seconds)
    if failed:
        first = failed[0]
        return Outcome("injected", f"{first.validator} rejects {Path(first.path).name}: "
                       f"{first.message.strip().splitlines()[0][:160] if first.message.strip() else ''}",
                       result.seconds)
    return result


def injection_matrix() -> None:
    """The hostile-label matrix of tests/test_injection.py: graphs whose output leaks or fails to compile."""
    from tests import hostile
    from watergraph.backends.registry import TARGETS, emit_all
    from watergraph.backends.tsl import factory_name
    from watergraph.backends.validate import validate_files
    from watergraph.passes import compile_graph

    builders = [(f"labels{k}", hostile.label_graph, (label,)) for k, label in enumerate(hostile.HOSTILE_LABELS)]
    builders += [(f"json{k}", hostile.json_fields_graph, (label,))
                 for k, label in enumerate(hostile.HOSTILE_LABELS + hostile.JSON_ONLY_LABELS)]
    builders += [("collide", hostile.colliding_inputs_graph, ()), ("glsl_names", hostile.glsl_import_graph, ())]
    counts: Counter[str] = Counter()
    with tempfile.TemporaryDirectory(prefix="wg-matrix-") as base:
        for case, build, arguments in builders:
            try:
                graph = build(*arguments)
                texts = emit_all(compile_graph(graph))
            except Exception as error:
                counts["refused" if hasattr(error, "summary") else "traceback"] += 1
                continue
            factory = factory_name(graph.name)
            leaked = any(hostile.MARKER.search(hostile.code_outside_comments_and_strings(t, factory))
                         for t in texts.values())
            paths = []
            for target, text in texts.items():
                path = Path(base) / f"{case}{TARGETS[target].suffix}"
                path.write_text(text)
                paths.append(str(path))
            try:
                broken = [r for r in validate_files(paths) if not r.ok]
            except Exception:  # a validator choking on the output (bytes that are not UTF-8, say)
                broken = [None]
            counts["leaks" if leaked else ("fails to compile" if broken else "clean")] += 1
    print("injection matrix (graphs):", dict(sorted(counts.items())), f"of {len(builders)}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--json", help="write every case's outcome here")
    parser.add_argument("--timeout", type=float, default=20.0)
    parser.add_argument("--matrix", action="store_true", help="also run the hostile-label matrix")
    args = parser.parse_args()
    if args.matrix:
        injection_matrix()
    signal.signal(signal.SIGALRM, _alarm)
    rows = []
    with tempfile.TemporaryDirectory(prefix="wg-untrusted-") as base:
        for index, case in enumerate(CASES):
            folder = scratch(Path(base), f"{index}-{case.name}")
            start = time.perf_counter()
            signal.setitimer(signal.ITIMER_REAL, args.timeout)
            try:
                result = run_case(case, folder)
            except _Timeout:
                result = Outcome("slow", f"killed after {args.timeout:g} s", time.perf_counter() - start)
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0)
            if case.cls == "names" and result.outcome == "clear" and result.outputs:
                result = _compiled(result, folder)
            if result.outcome == "clear" and case.expected is not None and case.expected not in result.message:
                note = "clear (other message)"
            else:
                note = result.outcome
            rows.append({"class": case.cls, "case": case.name, "outcome": result.outcome, "note": note,
                         "seconds": round(result.seconds, 3), "message": result.message[:300]})
    table = Counter((r["class"], r["outcome"]) for r in rows)
    classes = sorted({r["class"] for r in rows})
    print(f"{'class':<8}" + "".join(f"{o:>11}" for o in OUTCOMES) + f"{'total':>8}")
    for cls in classes:
        print(f"{cls:<8}" + "".join(f"{table[(cls, o)]:>11}" for o in OUTCOMES)
              + f"{sum(table[(cls, o)] for o in OUTCOMES):>8}")
    print(f"{'all':<8}" + "".join(f"{sum(table[(c, o)] for c in classes):>11}" for o in OUTCOMES) + f"{len(rows):>8}")
    slowest = max(rows, key=lambda r: r["seconds"])
    print(f"slowest case: {slowest['case']} ({slowest['seconds']} s); "
          f"clear with the expected message: {sum(r['note'] == 'clear' for r in rows)}")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
