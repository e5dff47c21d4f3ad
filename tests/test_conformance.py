"""Every backend against the NumPy reference: the probe (exactly), every op family and both examples
(within tolerance); the report, the CLI, the pytest plugin and the browser's lifecycle."""

from __future__ import annotations

import contextlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import watergraph as wg
from watergraph.conformance.metrics import DEFAULT_TOLERANCE, compare, failures, tolerance_for
from watergraph.harness import browser
from watergraph.harness.processes import still_running
from watergraph.harness.render import BACKENDS, render

from .conftest import ROOT, need
from .op_graphs import OP_FAMILY_GRAPHS, convention_probe

sys.path.insert(0, str(ROOT / "examples"))
import mirror_lake
import ssr_pond

GPU_BACKENDS = [b for b in BACKENDS if b != "numpy"]
SIZE = (64, 48)
_reference_cache: dict[tuple[str, tuple[int, int]], np.ndarray] = {}


def reference(graph: wg.Graph, size: tuple[int, int] = SIZE) -> np.ndarray:
    key = (graph.name, size)
    if key not in _reference_cache:
        _reference_cache[key] = render(graph, "numpy", size=size)
    return _reference_cache[key]


def rendered(graph: wg.Graph, backend: str, size: tuple[int, int] = SIZE) -> np.ndarray:
    return need(lambda: render(graph, backend, size=size), backend)


@pytest.mark.parametrize("backend", GPU_BACKENDS)
def test_convention_probe_matches_exactly(backend):
    """screen_uv and texel-centre samples of a gradient: orientation and texel centres, to the last bit
    (up to the rounding of one division: 1.2e-7 allows one float32 ulp at 1.0)."""
    image = rendered(convention_probe, backend)
    expected = reference(convention_probe)
    assert np.max(np.abs(image - expected)) <= 1.2e-7
    # and the reference itself is what the convention says: uv (0, 0) at the bottom-left pixel corner
    assert expected[-1, 0, 0] == pytest.approx(0.5 / SIZE[0]) and expected[-1, 0, 1] == pytest.approx(0.5 / SIZE[1])
    assert expected[0, 0, 3] == pytest.approx(round(255 / 16) / 255)  # gradient row 0 (green 1/16, in 8 bits): top


@pytest.mark.parametrize("backend", GPU_BACKENDS)
@pytest.mark.parametrize("graph", OP_FAMILY_GRAPHS, ids=lambda g: g.name)
def test_every_op_family_agrees(graph, backend):
    comparison = compare(reference(graph), rendered(graph, backend))
    assert failures(comparison, tolerance_for(graph.tolerance)) == []


@pytest.mark.parametrize("backend", GPU_BACKENDS)
@pytest.mark.parametrize("graph", [mirror_lake.mirror_lake, ssr_pond.ssr_pond], ids=lambda g: g.name)
def test_examples_agree(graph, backend):
    size = (128, 96)
    comparison = compare(reference(graph, size), rendered(graph, backend, size))
    assert failures(comparison, tolerance_for(graph.tolerance)) == []


def test_metrics_against_hand_computed_values():
    a = np.zeros((10, 10, 4), np.float32)
    b = a.copy()
    b[0, 0, 0] = 10 / 255  # one pixel of 100 off by 10/255
    c = compare(a, b)
    assert c.max_abs == pytest.approx(10 / 255)
    assert c.fraction_over == pytest.approx(0.01)
    assert c.mean_abs == pytest.approx(10 / 255 / 400)
    assert c.psnr == pytest.approx(10 * np.log10(1 / ((10 / 255) ** 2 / 400)))
    assert len(failures(c, DEFAULT_TOLERANCE)) == 2  # 1% > 0.1% and 10/255 > 8/255
    b[0, 0, 0] = np.nan
    assert compare(a, b).nan_mismatch == 1


@pytest.mark.gpu
def test_report_files_and_tolerance_override(tmp_path):
    from watergraph.conformance.run import run_conformance

    report = run_conformance([OP_FAMILY_GRAPHS[0]], ["numpy", "moderngl"], (32, 16), str(tmp_path),
                             tolerance={"max_fraction_over": 0.5}, show_progress=False)
    data = json.loads((tmp_path / "report.json").read_text())
    assert data == json.loads(json.dumps(report, default=str))
    (graph,) = data["graphs"]
    assert graph["tolerance"]["max_fraction_over"] == 0.5  # the report says which tolerance applied
    (moderngl,) = graph["backends"]
    if moderngl["status"] == "unavailable":
        need(lambda: (_ for _ in ()).throw(wg.errors.BackendUnavailable(moderngl["note"])), "moderngl")
    assert moderngl["status"] == "pass"
    assert set(moderngl["metrics"]) >= {"max_abs", "mean_abs", "fraction_over", "psnr", "flip_mean"}
    for name in ("index.html", f"{graph['graph']}/numpy.png", f"{graph['graph']}/moderngl.png",
                 f"{graph['graph']}/moderngl.diff.png"):
        assert (tmp_path / name).exists(), name
    assert "moderngl" in (tmp_path / "index.html").read_text()


@pytest.mark.gpu
def test_cli_conformance_exit_codes(tmp_path):
    source = tmp_path / "graphs.py"
    source.write_text(
        "import watergraph as wg\n\n"
        "@wg.graph\ndef fine():\n    return wg.vec3(wg.screen_uv(), 0.5)\n\n"
        "@wg.graph(tolerance={'max_fraction_over': -1.0})\ndef impossible():\n"
        "    return wg.vec3(wg.screen_uv(), 0.5)\n")

    def run(graph: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "watergraph", "conformance", str(source), "--graph", graph,
                               "--backends", "numpy,moderngl", "--size", "16x8", "--out", str(tmp_path / graph)],
                              capture_output=True, text=True, cwd=ROOT)

    good = run("fine")
    assert good.returncode == 0, good.stdout + good.stderr
    assert "pass  fine" in good.stdout and "report: " in good.stdout
    bad = run("impossible")
    assert bad.returncode == 1 and "pixels over 1/255" in bad.stdout
    wrong = subprocess.run([sys.executable, "-m", "watergraph", "conformance", str(source), "--backends", "vulkan",
                            "--out", str(tmp_path / "x")], capture_output=True, text=True, cwd=ROOT)
    assert wrong.returncode == 2 and "unknown backend" in wrong.stderr


@pytest.mark.gpu
def test_pytest_plugin_fixture(pytester_like_tmp):
    """Run the plugin the way a user would: a test file in its own pytest process."""
    tmp_path = pytester_like_tmp
    (tmp_path / "test_user.py").write_text(
        "import watergraph as wg\n\n"
        "@wg.graph\ndef ramp():\n    return wg.vec3(wg.screen_uv().x)\n\n"
        "def test_agree(assert_backends_agree):\n"
        "    report = assert_backends_agree(ramp, backends=['moderngl', 'wgpu'], size=(16, 16))\n"
        "    assert report['ok']\n\n"
        "def test_disagree(assert_backends_agree):\n"
        "    assert_backends_agree(ramp, backends=['moderngl'], tol={'max_fraction_over': -1.0}, size=(8, 8))\n")
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tmp_path)],
                         capture_output=True, text=True, cwd=tmp_path)
    assert "1 passed" in run.stdout or "1 skipped" in run.stdout, run.stdout
    assert "1 failed" in run.stdout and "report: " in run.stdout and "index.html" in run.stdout


@pytest.fixture
def pytester_like_tmp(tmp_path):
    return tmp_path


def _command_lines(processes: set[tuple[int, int]]) -> list[str]:
    lines = []
    for pid, _ in processes:
        with contextlib.suppress(OSError):
            lines.append(Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace"))
    return lines


@pytest.mark.browser
def test_browser_restarts_after_a_crash_and_leaves_no_process():
    # Only the processes the harness launched count: each session marks its Chromium with a token of
    # its own (BrowserSession.processes: the marked browser and its descendants), so that the
    # browsers of other runs on this machine never do.
    browser.shutdown_browser()
    need(browser.session, "headless Chromium")
    crashed = browser.session()
    ours = crashed.processes()
    lines = _command_lines(ours)
    assert any("--enable-unsafe-swiftshader" in line and "--type=" not in line for line in lines)  # the browser
    assert any("--type=gpu-process" in line for line in lines)  # and what it started
    crashed.browser.close()  # as if it had crashed
    image = rendered(convention_probe, "chromium-webgpu")
    assert np.max(np.abs(image - reference(convention_probe))) <= 1.2e-7
    restarted = browser.session()
    assert restarted is not crashed
    again = restarted.processes()
    assert again and again.isdisjoint(ours)  # a browser of its own
    browser.shutdown_browser()
    assert still_running(ours | again) == set()
