"""The README's "Install into your own project", followed step by step as a new user would.

A fresh virtualenv outside the checkout, the wheel built from this checkout, an empty folder with
only the README's ``water.py``: every shell line of the section runs in order in one bash, and each
step's exit status and output are checked. Before three.js is installed the Node check and the two
three.js backends must say what is missing (and the others run); after ``npm install`` of the pinned
three from the npm registry, everything must pass. pip and npm use their ordinary caches.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess

import pytest

from .conftest import ROOT, need

SECTION = "## Install into your own project"
RAW_BACKENDS = ("numpy", "moderngl", "wgpu", "chromium-webgl2", "chromium-webgpu")


def readme_section() -> tuple[list[str], str]:
    """The shell lines and the water.py of the README section."""
    text = (ROOT / "README.md").read_text()
    section = text[text.index(SECTION):]
    section = section[:section.index("\n## ", 1)]
    (shell,) = re.findall(r"```sh\n(.*?)```", section, re.S)
    (python,) = re.findall(r"```python\n(.*?)```", section, re.S)
    return [line for line in shell.splitlines() if line.strip()], python


def clean_environment() -> dict[str, str]:
    """The user's environment: no checkout venv on PATH, no watergraph variables, no PYTHONPATH."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("WATERGRAPH_") and k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep) if ".venv" not in p)
    return env


def run_steps(lines: list[str], cwd, env) -> list[tuple[str, int, str]]:
    """Each line in one bash session; returns (line, exit status, its output) per line."""
    script = ["exec 2>&1"]
    for index, line in enumerate(lines):
        script += [f"echo '@@start {index}'", line, f"echo \"@@end {index} $?\""]
    run = subprocess.run(["bash", "-c", "\n".join(script)], cwd=cwd, env=env, capture_output=True, text=True,
                         timeout=900)
    steps = []
    for index, line in enumerate(lines):
        match = re.search(rf"@@start {index}\n(.*?)@@end {index} (\d+)\n", run.stdout, re.S)
        assert match, f"step {index} ({line}) did not run:\n{run.stdout[-3000:]}"
        steps.append((line, int(match.group(2)), match.group(1)))
    return steps


@pytest.mark.gpu
@pytest.mark.browser
def test_readme_install_into_your_own_project(tmp_path, watergraph_wheel):
    for command in ("npm", "node", "glslangValidator"):
        need(lambda c=command: shutil.which(c) or (_ for _ in ()).throw(
            __import__("watergraph").errors.BackendUnavailable(f"{c} is not installed")), command)
    lines, water = readme_section()
    project = tmp_path / "my-water"
    project.mkdir()
    shutil.copy(watergraph_wheel, project / watergraph_wheel.name)
    (project / "water.py").write_text(water)
    steps = run_steps(lines, project, clean_environment())
    by_command = {}
    for line, status, output in steps:
        by_command.setdefault(line.split("#")[0].strip(), []).append((status, output))

    def step(prefix: str, occurrence: int = 0) -> tuple[int, str]:
        matches = [v for k, v in by_command.items() if k.startswith(prefix)]
        return [item for values in matches for item in values][occurrence]

    for line, status, output in steps[:3]:  # venv, pip install, activate
        assert status == 0, f"{line}\n{output}"
    installed = subprocess.run([str(project / ".venv" / "bin" / "python"), "-c",
                                "import watergraph, watergraph.nodes; print(watergraph.__file__)"],
                               capture_output=True, text=True, cwd=project)
    assert str(project / ".venv") in installed.stdout and str(ROOT) not in installed.stdout

    status, output = step("watergraph compile")
    assert status == 0, output
    names = sorted(p.name for p in (project / "shaders").iterdir())
    assert names == ["sky_glint.es.frag", "sky_glint.frag", "sky_glint.tsl.d.ts", "sky_glint.tsl.js", "sky_glint.wgsl"]
    tsl = (project / "shaders" / "sky_glint.tsl.js").read_text()
    assert "from water.py:" in tsl and str(tmp_path) not in tsl and "site-packages" not in tsl

    status, output = step("watergraph doctor")
    assert status == 1 and re.search(r"MISSING\s+three\.js", output) and "npm install --save-exact three@0.187.0" \
        in output, output
    assert re.search(r"found\s+Chromium", output), output

    status, output = step("watergraph validate", 0)  # before three.js: node-three n/a, the rest ran
    assert status == 1, output
    assert re.search(r"^n/a\s+node-three", output, re.M) and output.count("\nok   ") + output.startswith("ok") == 4
    assert "3 passed" not in output and "4 passed, 0 failed, 1 unavailable" in output, output

    status, output = step("watergraph conformance", 0)  # before three.js: the raw Chromium pages still render
    assert status == 1, output
    report = json.loads((project / "before-three" / "report.json").read_text())
    backends = {b["backend"]: b for b in report["graphs"][0]["backends"]}
    assert {name: backends[name]["status"] for name in RAW_BACKENDS[1:]} == dict.fromkeys(RAW_BACKENDS[1:], "pass")
    for name in ("three-webgl2", "three-webgpu"):
        assert backends[name]["status"] == "unavailable"
        assert "npm install --save-exact three@0.187.0" in backends[name]["note"], backends[name]

    assert step("npm init")[0] == 0 and step("npm install")[0] == 0
    package = json.loads((project / "package.json").read_text())
    assert package.get("type", "commonjs") == "commonjs" and package["dependencies"] == {"three": "0.187.0"}
    lock = json.loads((project / "package-lock.json").read_text())["packages"]["node_modules/three"]
    pinned = json.loads((ROOT / "package-lock.json").read_text())["packages"]["node_modules/three"]
    assert lock["version"] == pinned["version"] and lock["integrity"] == pinned["integrity"]

    status, output = step("watergraph validate", 1)
    assert status == 0 and "5 passed, 0 failed" in output, output
    status, output = step("watergraph conformance", 1)
    assert status == 0, output
    report = json.loads((project / "conformance" / "report.json").read_text())
    statuses = {b["backend"]: b["status"] for b in report["graphs"][0]["backends"]}
    assert statuses == {name: "pass" for name in ("moderngl", "wgpu", "chromium-webgl2", "chromium-webgpu",
                                                   "three-webgl2", "three-webgpu")}, statuses

    # The browser demo from the install: the shipped examples and page, built into the user's folder,
    # served with the project's three.js, and one view rendered in Chromium without a message.
    serve_shipped_demo_and_render_one_view(project)


def serve_shipped_demo_and_render_one_view(project) -> None:
    import urllib.request

    from watergraph import webdemo
    from watergraph.harness import browser

    server = subprocess.Popen([str(project / ".venv" / "bin" / "watergraph"), "serve", "--port", "0"], cwd=project,
                              env=clean_environment(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        lines, match = [], None
        for line in server.stdout:  # ends if the server exits
            lines.append(line)
            if match := re.search(r"serving (\S+) at (http://127\.0\.0\.1:\d+)/", line):
                break
        assert match, "".join(lines)
        site, origin = project / "watergraph-web", match.group(2)
        assert (project / match.group(1)).resolve() == site.resolve() and (site / "index.html").exists()
        assert (site / "generated" / "boat_water.tsl.js").exists() and (site / "generated" / "boat.js").exists()
        installed = next((project / ".venv").rglob("site-packages/watergraph/examples/web"))
        assert not (installed / "generated").exists()  # the install is only read
        module = urllib.request.urlopen(f"{origin}/generated/mirror_lake.tsl.js", timeout=30).read().decode()
        assert "from watergraph/examples/mirror_lake.py:" in module and "site-packages" not in module
        chromium = need(browser.session, "headless Chromium").browser
        page = chromium.new_page()
        try:
            state = webdemo.load_view(page, origin, "boat", "webgl2", raw=False)
        finally:
            page.close()
        assert state["ready"] and not state["errors"] and not state["console"], state
    finally:
        server.terminate()
        server.wait(timeout=30)
