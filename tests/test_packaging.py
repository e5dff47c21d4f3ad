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
                     "watergraph/examples/web/foam.js", "watergraph/examples/web/foam.png"):
        assert required in names, required
    assert not [name for name in names if "/generated/" in name]  # the demo's build output is never shipped
    entry_points = zipfile.ZipFile(wheel).read("watergraph-0.1.0.dist-info/entry_points.txt").decode()
    assert "watergraph = watergraph.cli:main" in entry_points and "[pytest11]" in entry_points
