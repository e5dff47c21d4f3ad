"""The wheel: one top-level package (nodes/, backends/ and examples/ live under watergraph), data files included."""

from __future__ import annotations

import zipfile


def test_wheel_has_only_the_watergraph_package(watergraph_wheel):
    wheel = watergraph_wheel
    names = zipfile.ZipFile(wheel).namelist()
    assert {name.split("/")[0] for name in names} == {"watergraph", "watergraph-0.1.0.dist-info"}
    for required in ("watergraph/py.typed", "watergraph/nodes/ssr.py", "watergraph/backends/wgsl.py",
                     "watergraph/backends/templates/tsl.js.j2", "watergraph/glsl_import/glsl_subset.lark",
                     "watergraph/harness/web/harness.js", "watergraph/conformance/templates/index.html.j2",
                     "watergraph/examples/mirror_lake.py", "watergraph/examples/boat.py",
                     "watergraph/examples/web/index.html", "watergraph/examples/web/main.js",
                     "watergraph/examples/web/boat.js", "watergraph/examples/web/raw_panel.js",
                     "watergraph/examples/web/foam.js", "watergraph/examples/web/foam.png",
                     "watergraph/nodes/hull_mask.js", "watergraph/nodes/hull_mask.d.ts"):  # beside hull.py
        assert required in names, required
    assert not [name for name in names if "/generated/" in name]  # the demo's build output is never shipped
    entry_points = zipfile.ZipFile(wheel).read("watergraph-0.1.0.dist-info/entry_points.txt").decode()
    assert "watergraph = watergraph.cli:main" in entry_points and "[pytest11]" in entry_points


def test_a_file_left_in_build_lib_stays_out_of_the_wheel(tmp_path):
    """setuptools packs whatever ``build/lib`` holds; the wheel the tests install is built from a copy of
    the source files (build/ is ignored), so a module an earlier build left there is not in it."""
    import shutil

    from .conftest import ROOT, build_wheel

    made_build = not (ROOT / "build").exists()  # then all of build/ is this test's and goes afterwards
    stale = [ROOT / "build" / "lib" / "watergraph" / "stale_leftover_module.py",
             ROOT / "build" / "lib" / "watergraph" / "nodes" / "stale_leftover_helper.js"]
    planted = [path for path in stale if not path.exists()]
    try:
        for path in planted:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text("raise RuntimeError('a stale build file was packed')\n")
        names = zipfile.ZipFile(build_wheel(tmp_path)).namelist()
    finally:
        for path in planted:
            path.unlink()
        if made_build:
            shutil.rmtree(ROOT / "build")
    assert "watergraph/nodes/ssr.py" in names  # the wheel was built, from the checkout's files
    assert not [name for name in names if "stale_leftover" in name], names
