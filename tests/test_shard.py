"""Sharding across machines: ``watergraph conformance --shard i/n`` and pytest's ``--shard i/n``
(the pytest plugin) each run every graph, or test, on exactly one of the n shards.

The graph names below are written out by hand, so the expected union is not taken from the
program: n shards must together report exactly these names, each once, in shards whose sizes
differ by at most one (the names are dealt round-robin).
"""

from __future__ import annotations

import json
import textwrap
from collections import Counter

import pytest

from watergraph.cli import main

NAMES = ["alpha", "bravo", "charlie", "delta", "echo", "foxtrot", "golf"]
GRAPHS = "import watergraph as wg\n" + "".join(
    f"\n\n@wg.graph\ndef {name}() -> wg.Value:\n    return wg.vec3({index / 10} * wg.screen_uv().x)\n"
    for index, name in enumerate(NAMES))


def conformance_shard(tmp_path, graph_file, shard: str, capsys) -> dict:
    out = tmp_path / f"out-{shard.replace('/', 'of')}"
    code = main(["conformance", str(graph_file), "--backends", "numpy", "--size", "4x4", "--out", str(out),
                 "--shard", shard, "--json"])
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and report["shard"] == shard
    assert json.loads((out / "report.json").read_text()) == report  # the written report is the same part
    return report


@pytest.mark.parametrize("count", [1, 2, 3, 7, 9])
def test_every_graph_runs_in_exactly_one_conformance_shard(tmp_path, capsys, count):
    graph_file = tmp_path / "graphs.py"
    graph_file.write_text(GRAPHS)
    shards = [[g["graph"] for g in conformance_shard(tmp_path, graph_file, f"{i}/{count}", capsys)["graphs"]]
              for i in range(1, count + 1)]
    runs = Counter(name for shard in shards for name in shard)
    assert runs == Counter(NAMES)  # every graph once: none missing, none twice
    sizes = [len(shard) for shard in shards]
    assert max(sizes) - min(sizes) <= 1, sizes


def test_a_shard_is_chosen_by_the_graph_names_alone(tmp_path, capsys):
    """The same names give the same shards whatever order the file defines them in."""
    forward, backward = tmp_path / "forward.py", tmp_path / "backward.py"
    forward.write_text(GRAPHS)
    blocks = GRAPHS.split("\n\n\n")
    backward.write_text("\n\n\n".join([blocks[0], *reversed(blocks[1:])]))
    for shard in ("1/3", "2/3", "3/3"):
        one = {g["graph"] for g in conformance_shard(tmp_path, forward, shard, capsys)["graphs"]}
        other = {g["graph"] for g in conformance_shard(tmp_path, backward, shard, capsys)["graphs"]}
        assert one == other


@pytest.mark.parametrize("shard", ["0/2", "3/2", "1/0", "2", "a/b", "1/2/3", "-1/2"])
def test_a_malformed_shard_is_refused_with_one_line(tmp_path, capsys, shard):
    graph_file = tmp_path / "graphs.py"
    graph_file.write_text(GRAPHS)
    with pytest.raises(SystemExit) as stopped:
        main(["conformance", str(graph_file), "--out", str(tmp_path / "out"), f"--shard={shard}"])
    assert stopped.value.code == 2
    error = capsys.readouterr().err
    assert f"argument --shard: shard '{shard}' is not i/n" in error and "expected: i/n with 1 <= i <= n" in error
    assert "Traceback" not in error and not (tmp_path / "out").exists()


SUITE = textwrap.dedent('''
    import pytest

    @pytest.mark.parametrize("n", range(10))
    def test_number(n):
        pass

    @pytest.mark.xdist_group("shared_browser")
    @pytest.mark.parametrize("n", range(3))
    def test_grouped(n):
        pass
''')
SUITE_TESTS = [f"test_suite.py::test_number[{n}]" for n in range(10)] + \
    [f"test_suite.py::test_grouped[{n}]" for n in range(3)]


def passed_tests(pytester, *options: str) -> list[str]:
    """The tests a run of the small suite passed, in process (a fresh pytest session each time)."""
    recorder = pytester.inline_run("-p", "no:cacheprovider", *options)
    assert recorder.ret in (0, pytest.ExitCode.NO_TESTS_COLLECTED)  # more shards than tests: some get none
    return [report.nodeid for report in recorder.getreports("pytest_runtest_logreport")
            if report.when == "call" and report.passed]


@pytest.mark.parametrize("count", [2, 3, 14])
def test_every_test_runs_in_exactly_one_pytest_shard(pytester, count):
    pytester.makepyfile(test_suite=SUITE)
    shards = [passed_tests(pytester, "--shard", f"{i}/{count}") for i in range(1, count + 1)]
    assert Counter(test for shard in shards for test in shard) == Counter(SUITE_TESTS)
    grouped = [i for i, shard in enumerate(shards) if any("test_grouped" in test for test in shard)]
    assert len(grouped) == 1 and sum("test_grouped" in t for t in shards[grouped[0]]) == 3  # the group stays whole
    sizes = sorted(len(shard) for shard in shards)
    assert sum(sizes) == len(SUITE_TESTS) and (count < 11 or sizes[0] == 0)


def test_a_pytest_shard_is_the_same_on_every_xdist_worker(pytester):
    """Each xdist worker collects and shards on its own: they must keep the same tests (xdist stops a
    run whose workers collected different ones), and the run is the shard a single process runs."""
    pytester.makepyfile(test_suite=SUITE)
    alone = passed_tests(pytester, "--shard", "1/2")
    result = pytester.runpytest_subprocess("-p", "no:cacheprovider", "-n", "2", "--dist", "loadgroup",
                                           "--shard", "1/2", "-rA")
    assert result.ret == 0, result.stdout.str()
    spread = [line.split()[1].split("@")[0] for line in result.outlines if line.startswith("PASSED ")]
    assert sorted(spread) == sorted(alone) and 0 < len(alone) < len(SUITE_TESTS)


def test_a_malformed_pytest_shard_is_a_usage_error(pytester):
    pytester.makepyfile(test_suite=SUITE)
    result = pytester.runpytest_inprocess("--shard", "3/2")
    assert result.ret == pytest.ExitCode.USAGE_ERROR
    assert "--shard: shard '3/2' is not i/n" in result.stderr.str()


def test_the_shard_option_is_documented_where_ci_matrices_read_it():
    """The README's sharding section shows both commands that a CI matrix runs."""
    from .conftest import ROOT

    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## Running the tests"):]
    section = section[:section.index("\n## ", 1)]
    assert "pytest -n auto --dist loadgroup --shard 2/4" in section
    assert "watergraph conformance" in section and "--shard 2/4" in section.split("watergraph conformance", 1)[1]
