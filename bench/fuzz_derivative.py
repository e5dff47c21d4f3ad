"""Run the derivative tier of the fuzzer (tests/fuzzing/derivatives.py) on any number of graphs.

    python bench/fuzz_derivative.py --graphs 2000 --seed 0 --rendered 200 --browsers 20

Graph ``seed + k`` comes from ``random.Random(seed + k)``. Every graph's gradient is checked
against float64 central differences; the first ``--rendered`` derived graphs also go through the
fuzzer's CPU oracles (the real compilers, moderngl, wgpu), and the first ``--browsers`` of those
through the four browser backends as well. Prints the failing seeds with their first failure and
the counts; exits 1 if any failed.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.fuzzing.derivatives import MIN_COMPARED, compare_with_differences, generate_case
from tests.fuzzing.generator import RandomChooser
from tests.fuzzing.oracles import BROWSER_BACKENDS, CPU_BACKENDS, check
from watergraph.errors import NonFiniteConstantError


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--graphs", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rendered", type=int, default=50, help="how many also render on moderngl and wgpu")
    parser.add_argument("--browsers", type=int, default=0, help="how many of those also render in the browsers")
    args = parser.parse_args()
    start = time.perf_counter()
    failed, ill, constant = [], 0, 0
    for k in range(args.graphs):
        seed = args.seed + k
        case = generate_case(RandomChooser(seed))
        try:
            result = compare_with_differences(case)
        except NonFiniteConstantError:  # normalize(vec3(0)): an undefined graph, rightly refused (as in check)
            ill += 1
            continue
        except Exception as error:  # a refusal or a crash of the pass on a differentiable graph is a bug
            failed.append((seed, f"derive: {type(error).__name__}: {str(error).splitlines()[0]}"))
            continue
        bad = np.argwhere(result.failing)
        if len(bad):
            at = tuple(bad[0])
            failed.append((seed, f"exact: {len(bad)} values off, derived {result.derived[at]:.6g}, differences "
                                 f"{result.differences[at]:.6g} +- {result.tolerance[at]:.2g}"))
        ill += result.fraction < MIN_COMPARED
        constant += not np.abs(np.where(result.compared, result.derived, 0.0)).any()
        if k < args.rendered:
            backends = CPU_BACKENDS + (BROWSER_BACKENDS if k < args.browsers else ())
            verdict = check(case.derived, backends, metamorphic=False)
            failed += [(seed, f"{f.stage}: {f.message.strip().splitlines()[0][:300]}") for f in verdict.failures]
    for seed, message in failed:
        print(f"seed {seed}: {message}")
    print(f"{args.graphs} graphs ({min(args.rendered, args.graphs)} rendered, "
          f"{min(args.browsers, args.rendered, args.graphs)} in the browsers): {len({s for s, _ in failed})} failed, "
          f"{ill} ill-conditioned, {constant} constant in p; {time.perf_counter() - start:.1f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
