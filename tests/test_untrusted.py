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
        assert result.outcome == "clear" and len(result.outputs) == 4, (case.name, result.message)
        paths += [str(p) for p in (folder / "out").iterdir()]
    results = need(lambda: validate_files(paths), "the shader validators")
    failed = [f"{r.validator} {r.path}: {r.message[:300]}" for r in results if not r.ok]
    assert not failed, "\n".join(failed)
    assert IN_CI or results  # outside CI a missing tool skips above; here something was checked
