"""Mutation testing of nodes/ and watergraph/passes/ with cosmic-ray: the score per module, and its survivors.

Each module is mutated one change at a time (an arithmetic or comparison operator swapped, a number
moved, a boolean flipped, ...) and the fast tests that guard it (:data:`GUARDS`) are run against each
mutant. A mutant the tests still pass is a *survivor*: either a test is missing, or the mutant is
equivalent (the same output for every input), which a reviewer records in
``bench/mutation_equivalent.txt`` with the reason; the score leaves those out. Slow (one pytest
process per mutant), so it runs outside CI::

    pip install -e '.[mutation]'
    python bench/mutation.py nodes/fresnel.py          # one module
    python bench/mutation.py                           # every module in GUARDS (hours)

It mutates the module's file in place (cosmic-ray restores it after each mutant), so it refuses a
module with uncommitted changes, and checks afterwards that the file is back as committed. Do not
run tests from this worktree while it runs.

Operators left out (:data:`EXCLUDED_OPERATORS`): the bit and floor-division operators, ``is``/``is not``
and ``not`` on graph values, and the code-shape operators (decorators, loops, exceptions, variables)
make mutants that fail to trace at all: killed by any test, they would only pad the score.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EQUIVALENT_LIST = ROOT / "bench" / "mutation_equivalent.txt"
NUMPY_ONLY = "not moderngl and not wgpu and not chromium and not three"
"""-k expression that keeps the NumPy-reference cases of tests parametrised over the backends."""

GUARDS: dict[str, list[str]] = {
    "nodes/antialias.py": ["tests/test_fringe.py", "tests/test_post_nodes.py", "-k", NUMPY_ONLY],
    "nodes/buoyancy.py": ["tests/test_boat.py"],
    "nodes/clipmap.py": ["tests/test_clipmap.py", "-k", NUMPY_ONLY],
    "nodes/clipmap_geometry.py": ["tests/test_clipmap.py", "-k", NUMPY_ONLY],
    "nodes/extinction.py": ["tests/test_water_nodes.py", "-k", "beer or red_dies or sky_is_not or guard or distortion"],
    "nodes/foam.py": ["tests/test_foam.py", "-k", NUMPY_ONLY],
    "nodes/fog.py": ["tests/test_post_nodes.py", "tests/test_fringe.py", "-k", NUMPY_ONLY],
    "nodes/fresnel.py": ["tests/test_water_nodes.py", "-k", "f0 or schlick or fresnel or ior"],
    "nodes/hull.py": ["tests/test_hull_mask.py", "-k", f"({NUMPY_ONLY}) or numpy"],
    "nodes/projection.py": ["tests/test_water_nodes.py", "tests/test_foam.py", "-k", NUMPY_ONLY],
    "nodes/reflector.py": ["tests/test_water_nodes.py", "tests/test_sky.py", "-k", NUMPY_ONLY],
    "nodes/sky.py": ["tests/test_sky.py", "-k", NUMPY_ONLY],
    "nodes/ssr.py": ["tests/test_ssr_edges.py", "tests/test_water_nodes.py", "-k", "ssr or thin_target or silhouettes"],
    "nodes/wake.py": ["tests/test_wake.py", "-k", f"({NUMPY_ONLY}) or numpy"],
    "nodes/water.py": ["tests/test_water_nodes.py", "tests/test_sky.py", "-k", NUMPY_ONLY],
    "nodes/waves.py": ["tests/test_water_nodes.py", "tests/test_foam.py", "-k", NUMPY_ONLY],
    **{f"watergraph/passes/{name}.py": ["tests/test_passes.py", "tests/test_pass_notes.py", "tests/test_inline.py",
                                        "tests/test_stages.py"]
       for name in ("cse", "dce", "fold", "inline", "material", "name", "rewrite", "schedule", "stages")},
    "watergraph/passes/typecheck.py": ["tests/test_passes.py", "tests/test_dsl_types.py", "tests/test_errors.py"],
}
"""Per module: the pytest arguments of the fast tests that guard it (NumPy reference only)."""

EXCLUDED_OPERATORS = (
    r"core/ReplaceBinaryOperator_.*_(FloorDiv|RShift|LShift|BitOr|BitAnd|BitXor)$",
    r"core/ReplaceBinaryOperator_(FloorDiv|RShift|LShift|BitOr|BitAnd|BitXor)_",
    r"core/ReplaceComparisonOperator_.*_(Is|IsNot)$",
    r"core/ReplaceComparisonOperator_(Is|IsNot)_",
    r"core/ReplaceUnaryOperator_.*_(Not|Invert)$",
    r"core/AddNot$",
    r"core/(RemoveDecorator|ZeroIterationForLoop|ExceptionReplacer|VariableReplacer|VariableInserter)$",
    r"core/(ReplaceBreakWithContinue|ReplaceContinueWithBreak)$",
)


@dataclass(frozen=True)
class Mutant:
    """One mutation cosmic-ray made: where, which operator, and what the tests said."""

    module: str
    operator: str
    line: int
    column: int
    source_line: str
    outcome: str  # killed, survived, incompetent, skipped
    diff: str

    def key(self) -> tuple[str, str, str, int]:
        """How the equivalent list names it: the module, the operator, the line's text and the column
        (not the line number, so an edit elsewhere in the file does not make an entry stale)."""
        return self.module, self.operator, self.source_line.strip(), self.column


def read_equivalents(path: Path = EQUIVALENT_LIST) -> dict[tuple[str, str, str, int], str]:
    """The reviewed list: ``module | operator | column | source line (stripped) | why it is equivalent``."""
    entries: dict[tuple[str, str, str, int], str] = {}
    if not path.exists():
        return entries
    for number, raw in enumerate(path.read_text().splitlines(), 1):
        if not raw.strip() or raw.lstrip().startswith("#"):
            continue
        fields = [field.strip() for field in raw.split(" | ")]
        if len(fields) != 5 or not fields[2].isdigit() or not fields[4]:
            raise SystemExit(f"{path}:{number}: expected 'module | operator | column | source line | reason', "
                             f"found {raw!r}")
        module, operator, column, source, reason = fields
        entries[(module, operator, source, int(column))] = reason
    return entries


def _config(module: str, test_command: str, timeout: float) -> str:
    excluded = ", ".join(f"'{pattern}'" for pattern in EXCLUDED_OPERATORS)
    return (f"[cosmic-ray]\nmodule-path = '{module}'\ntimeout = {timeout}\nexcluded-modules = []\n"
            f"test-command = \"{test_command}\"\n\n[cosmic-ray.distributor]\nname = 'local'\n\n"
            f"[cosmic-ray.filters.operators-filter]\nexclude-operators = [{excluded}]\n")


def _test_command(module: str) -> str:
    args = " ".join(f"'{arg}'" if " " in arg or "(" in arg else arg for arg in GUARDS[module])
    return f"{sys.executable} -m pytest -x -q -p no:cacheprovider {args}"


def _committed(module: str) -> bool:
    return subprocess.run(["git", "diff", "--quiet", "HEAD", "--", module], cwd=ROOT).returncode == 0


def _run(*command: str, env: dict[str, str] | None = None) -> None:
    subprocess.run(command, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, env=env)


def mutate(module: str, workdir: Path) -> list[Mutant]:
    """Run cosmic-ray over ``module`` with its guards; every mutant with its outcome."""
    from cosmic_ray.work_db import WorkDB, use_db

    if not _committed(module):
        raise SystemExit(f"{module} has uncommitted changes: commit or stash them (it is mutated in place)")
    command = _test_command(module)
    started = time.monotonic()
    baseline = subprocess.run(command, shell=True, cwd=ROOT, capture_output=True, text=True)
    if baseline.returncode != 0:
        raise SystemExit(f"the guards of {module} fail before any mutation:\n{baseline.stdout[-2000:]}")
    # a mutant that makes the tests run 10 times as long (an endless loop) counts as killed
    timeout = max(30.0, 10.0 * (time.monotonic() - started))
    config, session = workdir / "config.toml", workdir / "session.sqlite"
    config.write_text(_config(module, command, round(timeout, 1)))
    bin_dir = Path(sys.executable).parent
    _run(str(bin_dir / "cosmic-ray"), "init", str(config), str(session))
    _run(str(bin_dir / "cr-filter-operators"), str(session), str(config))
    try:
        # bytecode cached from the unmutated module must never stand in for a mutant: an empty cache of its own
        env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1", "PYTHONPYCACHEPREFIX": str(workdir / "pycache")}
        _run(str(bin_dir / "cosmic-ray"), "exec", str(config), str(session), env=env)
    finally:
        if not _committed(module):
            raise SystemExit(f"{module} was left mutated: `git checkout {module}` restores it")
    lines = (ROOT / module).read_text().splitlines()
    mutants = []
    with use_db(str(session), WorkDB.Mode.open) as db:
        for item, result in db.completed_work_items:
            (mutation,) = item.mutations
            line, column = mutation.start_pos
            outcome = (result.test_outcome.value if result.test_outcome is not None
                       else result.worker_outcome.value)
            mutants.append(Mutant(module, mutation.operator_name, line, column, lines[line - 1], outcome,
                                  result.diff or ""))
    return sorted(mutants, key=lambda m: (m.line, m.column, m.operator))


def report(module: str, mutants: list[Mutant], equivalents: dict[tuple[str, str, str, int], str]) -> bool:
    """Print the module's score and its survivors; False if an equivalent entry matches no mutant."""
    tested = [m for m in mutants if m.outcome != "skipped"]
    equivalent = [m for m in tested if m.key() in equivalents]
    counted = [m for m in tested if m.key() not in equivalents]
    killed = [m for m in counted if m.outcome in ("killed", "incompetent")]
    survivors = [m for m in counted if m.outcome == "survived"]
    score = len(killed) / len(counted) if counted else 1.0
    print(f"{module}: score {score:.1%} ({len(killed)} killed of {len(counted)}; {len(equivalent)} listed "
          f"equivalent, {len(mutants) - len(tested)} operators filtered out)")
    for mutant in survivors:
        print(f"  survived {mutant.line}:{mutant.column} {mutant.operator}: {mutant.source_line.strip()}")
        print(f"    entry: {mutant.module} | {mutant.operator} | {mutant.column} | {mutant.source_line.strip()} | ?")
    stale = {key for key in equivalents if key[0] == module} - {m.key() for m in tested}
    for key in sorted(stale):
        print(f"  stale equivalent entry (no such mutant now): {' | '.join(map(str, key))}")
    return not stale


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("modules", nargs="*", help="paths relative to the repository root; default: all of GUARDS")
    args = parser.parse_args(argv)
    unknown = [m for m in args.modules if m not in GUARDS]
    if unknown:
        raise SystemExit(f"no guards listed for {unknown}; known: {sorted(GUARDS)}")
    equivalents = read_equivalents()
    fine = True
    for module in args.modules or sorted(GUARDS):
        with tempfile.TemporaryDirectory(prefix="mutation-") as workdir:
            fine &= report(module, mutate(module, Path(workdir)), equivalents)
    return 0 if fine else 1


if __name__ == "__main__":
    sys.exit(main())
