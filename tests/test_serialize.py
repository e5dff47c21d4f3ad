"""Graphs as data: round trips preserve behaviour; loading validates (bad files: test_errors.py)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

import watergraph as wg
from watergraph.harness.fixtures import scene_inputs
from watergraph.serialize import MAX_FILE_BYTES, dumps, loads

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "examples"))


def test_round_trip_of_both_examples_renders_identically(tmp_path):
    import mirror_lake
    import ssr_pond

    for graph in (mirror_lake.mirror_lake, ssr_pond.ssr_pond):
        path = tmp_path / f"{graph.name}.json"
        wg.save(graph, path)
        loaded = wg.load(path)
        assert dumps(loaded) == dumps(graph)
        program = wg.compile_graph(graph)
        inputs = scene_inputs(program, (48, 32))
        assert np.array_equal(wg.evaluate(program, inputs, (48, 32)),
                              wg.evaluate(wg.compile_graph(loaded), inputs, (48, 32)))


def test_file_is_versioned_and_deterministic():
    graph = wg.trace_graph(lambda: wg.vec3(wg.screen_uv().x))
    data = json.loads(dumps(graph))
    assert data["format"] == "watergraph-graph" and data["version"] == 1
    assert dumps(graph) == dumps(graph)


def test_oversized_input_is_refused_before_parsing():
    # Not JSON at all: a parser would report a syntax error; the size check must come first.
    try:
        loads("{" * (MAX_FILE_BYTES + 1))
    except wg.WatergraphError as error:
        assert "too large" in str(error)
    else:
        raise AssertionError("not refused")


def test_strict_loader_accepts_every_valid_graph():
    # The loader checks every field (watergraph/graph_records.py); it must still take back every graph
    # the DSL can write. Random graphs from the fuzzer's generator cover loops, functions, every op.
    from .fuzzing.generator import Generator, RandomChooser
    from .fuzzing.oracles import build

    for seed in range(40):
        text = dumps(build(Generator(RandomChooser(seed)).module()))
        assert dumps(loads(text)) == text, seed
