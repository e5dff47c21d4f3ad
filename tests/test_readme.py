"""The README's example runs as written, and its claims about the result hold."""

from __future__ import annotations

import re

import numpy as np

from .conftest import ROOT


def test_readme_example_runs_as_written(tmp_path, monkeypatch):
    text = (ROOT / "README.md").read_text()
    (code,) = [block for block in re.findall(r"```python\n(.*?)```", text, re.S) if "wg.evaluate" in block]
    module = tmp_path / "readme_example.py"
    module.write_text(code)
    namespace: dict = {}
    exec(compile(code, str(module), "exec"), namespace)  # the project's own README
    image = namespace["image"]
    assert image.shape == (64, 256, 4) and image.dtype == np.float32
    cos_theta = (np.arange(256) + 0.5) / 256
    assert np.allclose(image[0, :, 0], 0.02 + 0.98 * (1 - cos_theta) ** 5, atol=1e-6)


def test_readme_commands_are_the_makefile_targets():
    readme = (ROOT / "README.md").read_text()
    makefile = (ROOT / "Makefile").read_text()
    assert "make demo" in readme and "make test" in readme
    assert re.search(r"^demo:", makefile, re.M) and re.search(r"^test:", makefile, re.M)
    assert "make test" in (ROOT / ".ci" / "run").read_text()
