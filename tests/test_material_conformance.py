"""Materials on every backend against the NumPy reference rasteriser, at the default tolerance, on
the pixels the reference marks reliable (backends/numpy_raster.py says which and why); and
``watergraph conformance examples/boat.py`` passing on all seven backends.

The mask is no escape hatch: each test also bounds the part of the image it leaves out, per vertex
snapping: at most 1% for llvmpipe and lavapipe (8 sub-pixel bits; measured 0.03% to 0.3% here), at
most 20% for SwiftShader (4 bits; measured 0.2% for the smooth Gerstner sea, 5% for the magnified
texture, 17.5% for the ripple, whose colour changes by up to 0.04 per pixel at this size); and the
materials cover more than 30% of the image."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import watergraph as wg
from watergraph.conformance.metrics import DEFAULT_TOLERANCE, compare_reliable, failures
from watergraph.errors import InputError
from watergraph.harness.render import BACKENDS, DEPTH_CONVENTION, SUBPIXEL_BITS, reference_raster, render

from .conftest import ROOT, need
from .stage_graphs import gerstner_sea_material, ripple, textured_plane

SIZE = (96, 72)
MATERIALS = {"ripple": ripple, "textured_plane": textured_plane, "gerstner_sea": gerstner_sea_material()}
_references: dict[tuple[str, str, int], object] = {}


def reference(name: str, backend: str):
    key = (name, DEPTH_CONVENTION[backend], SUBPIXEL_BITS[backend])
    if key not in _references:
        _references[key] = reference_raster(wg.compile_graph(MATERIALS[name]), backend, size=SIZE)
    return _references[key]


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != "numpy"])
@pytest.mark.parametrize("name", sorted(MATERIALS))
def test_materials_agree_with_the_reference_raster(name, backend):
    raster = reference(name, backend)
    assert raster.covered.mean() > 0.3
    assert raster.unreliable_fraction <= (0.01 if SUBPIXEL_BITS[backend] == 8 else 0.20)
    image = need(lambda: render(MATERIALS[name], backend, size=SIZE), backend)
    assert failures(compare_reliable(raster.image, image, raster.reliable), DEFAULT_TOLERANCE) == []


def test_numpy_renders_a_material_as_its_reference_image():
    image = render(ripple, "numpy", size=SIZE)
    assert np.array_equal(image, reference("ripple", "numpy").image)


def test_a_full_screen_graph_takes_no_mesh():
    from watergraph.harness.mesh import plane_mesh

    from .op_graphs import convention_probe

    with pytest.raises(InputError, match="draws no mesh"):
        render(convention_probe, "numpy", size=(8, 8), mesh=plane_mesh(2))


@pytest.mark.gpu
@pytest.mark.browser
def test_boat_passes_watergraph_conformance_on_every_backend(tmp_path):
    result = subprocess.run([sys.executable, "-m", "watergraph", "conformance", str(ROOT / "examples" / "boat.py"),
                             "--out", str(tmp_path), "--size", "96x72", "--json"],
                            capture_output=True, text=True, timeout=600, cwd=ROOT)
    report = json.loads(result.stdout)
    (graph,) = report["graphs"]
    statuses = {b["backend"]: b["status"] for b in graph["backends"]}
    if any(status == "unavailable" for status in statuses.values()):
        need(lambda: (_ for _ in ()).throw(_unavailable(graph)), "every backend")
    assert result.returncode == 0, statuses
    assert statuses == {b: "pass" for b in BACKENDS if b != "numpy"}
    assert all(b["metrics"]["unreliable_fraction"] <= 0.10 for b in graph["backends"])  # measured 0.1% to 5.9%


def _unavailable(graph: dict) -> Exception:
    from watergraph.errors import BackendUnavailable

    notes = "; ".join(f"{b['backend']}: {b['note']}" for b in graph["backends"] if b["status"] == "unavailable")
    return BackendUnavailable("a backend is unavailable", expected="all seven", found=notes)


SMALL_PLANE_FILE = '''
import watergraph as wg
from watergraph.harness.mesh import plane_mesh

CONFORMANCE_MESH = plane_mesh(4, 2.0)


@wg.material
def flat_uv():
    """An undisplaced plane showing its uv."""
    uv = wg.vertex_uv()
    return {"position": wg.vertex_position(), "color": wg.vec4(uv.x, uv.y, 0.5, 1.0)}
'''


def test_a_graph_file_names_its_conformance_mesh(tmp_path):
    from watergraph.conformance.run import conformance_meshes, run_conformance
    from watergraph.loader import pick_graphs_and_hooks

    path = tmp_path / "small_plane.py"
    path.write_text(SMALL_PLANE_FILE)
    graphs, hooks = pick_graphs_and_hooks(str(path), None)
    meshes = conformance_meshes(graphs, hooks["CONFORMANCE_MESH"])
    assert len(meshes["flat_uv"].indices) == 4 * 4 * 6
    report = run_conformance(graphs, ["numpy", "moderngl"], SIZE, str(tmp_path / "out"), show_progress=False,
                             meshes=meshes)
    assert report["ok"], report["graphs"][0]["backends"]
    # the 4 m plane under the mesh camera covers a few percent of the image; the default 32 m one most
    small = reference_raster(graphs[0], "moderngl", size=SIZE, mesh=meshes["flat_uv"])
    assert 0.005 < small.covered.mean() < 0.1 < reference_raster(graphs[0], "moderngl", size=SIZE).covered.mean()
    with pytest.raises(InputError, match="CONFORMANCE_MESH for 'flat_uv' is not a mesh"):
        conformance_meshes(graphs, {"flat_uv": "a plane"})
