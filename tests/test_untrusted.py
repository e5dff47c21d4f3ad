"""The table of bad inputs (tests/untrusted_table.py): every one gets one clear watergraph error.

For graph files, names and command lines that means exit status 2 from the CLI, a first line
that names what is wrong (node, label, field, file), no traceback and no file written; for render
inputs, the same InputError from numpy, moderngl and wgpu (checked once, in the harness). A hostile
name that is a valid input must instead compile, with nothing hostile outside comments and
strings, and every such output must pass its real compiler.
"""

from __future__ import annotations

import pytest

from .conftest import IN_CI, need
from .untrusted_cases import run_case, scratch
from .untrusted_table import CASES

assert len(CASES) >= 120 and len({(c.cls, c.name) for c in CASES}) == len(CASES)


@pytest.mark.parametrize("case", CASES, ids=[f"{c.cls}: {c.name}" for c in CASES])
def test_bad_input_is_reported_clearly(case, tmp_path):
    if case.cls == "render":
        from watergraph.backends.validate import gl_context, wgpu_device

        need(gl_context, "OpenGL through EGL")
        need(wgpu_device, "wgpu (Vulkan)")
    result = run_case(case, scratch(tmp_path, case.name))
    assert result.outcome == "clear", f"{result.outcome}: {result.message}"
    if case.expected is not None:
        assert case.expected in result.message, f"expected {case.expected!r} in the first line, got:\n{result.message}"
        if case.cls != "render":
            assert result.message.startswith("watergraph: ") and not result.outputs


def test_hostile_names_that_compile_pass_every_real_compiler(tmp_path):
    from watergraph.backends.validate import validate_files

    paths = []
    for case in [c for c in CASES if c.cls == "names" and c.expected is None]:
        folder = scratch(tmp_path, case.name)
        result = run_case(case, folder)
        assert result.outcome == "clear" and len(result.outputs) == 5, (case.name, result.message)  # 4 targets + .d.ts
        paths += [str(p) for p in (folder / "out").iterdir()]
    results = need(lambda: validate_files(paths), "the shader validators")
    failed = [f"{r.validator} {r.path}: {r.message[:300]}" for r in results if not r.ok]
    assert not failed, "\n".join(failed)
    assert IN_CI or results  # outside CI a missing tool skips above; here something was checked


def test_random_field_mutations_never_escape_as_a_traceback():
    # Beyond the table: 400 copies of the base graph file with 1-3 fields replaced by values of other
    # JSON types or out of range (or deleted); each must load and compile, or raise a WatergraphError.
    import copy
    import json
    import random

    import watergraph as wg
    from watergraph.backends.registry import emit_all
    from watergraph.errors import WatergraphError
    from watergraph.serialize import loads

    from .untrusted_cases import base_json

    values = [None, True, 0, 1, -1, 3, 26, 27, 2**31, 10**30, 0.5, 1e39, float("nan"), "", "x", "vec4", "add",
              "loop", "repeat", "screen_uv", "*/EVIL", [], [0], [0, 1], [[0]], {}, {"count": 3}]
    base = base_json()

    def paths(value, prefix=()):
        yield prefix
        children = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else []
        for key, child in children:
            yield from paths(child, (*prefix, key))

    fields = [p for p in paths(base) if p]
    rng = random.Random(11)
    outcomes = {"loaded": 0, "refused": 0}
    for _ in range(400):
        data = copy.deepcopy(base)
        for _ in range(rng.randint(1, 3)):
            path = rng.choice(fields)
            target = data
            try:
                for key in path[:-1]:
                    target = target[key]
                if rng.random() < 0.1 and isinstance(target, dict):
                    del target[path[-1]]
                else:
                    target[path[-1]] = copy.deepcopy(rng.choice(values))
            except (KeyError, IndexError, TypeError):
                pass  # an earlier replacement removed the path
        try:
            emit_all(wg.compile_graph(loads(json.dumps(data, allow_nan=True), "mutated.json")))
            outcomes["loaded"] += 1
        except WatergraphError:
            outcomes["refused"] += 1
    assert outcomes["refused"] > 300  # the mutations mostly break the file: the test exercises the checks
