"""Threads: compiling and tracing from several threads at once gives what one thread gives.

Walk marks and per-node notes live on the nodes (``ir.WALKS`` serialises the walks and the passes);
the tracing state (open scopes, the traced-node count, ``located_at``) is per thread. Each test
switches threads every 10 us, so that a walk or a trace is interrupted many times.
"""

from __future__ import annotations

import sys
import threading

import watergraph as wg
from watergraph.backends.glsl import emit_glsl


@wg.function
def ripple(x: wg.float) -> wg.float:
    """A loop in the body: called from many sites, it stays a function."""
    return wg.loop(3, [x], lambda i, s: [wg.sin(s * 2.0) + 0.5])[0]


def _run_at_once(jobs: list) -> None:
    """Each job in a thread of its own, all at once, Python switching threads every 10 us."""
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)
    try:
        threads = [threading.Thread(target=job) for job in jobs]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
    finally:
        sys.setswitchinterval(interval)


def test_threads_compiling_one_graph_at_once_get_the_sequential_program() -> None:
    """Walk marks and notes live on the nodes, so compiles that share nodes are serialised
    (``ir.WALKS``): four threads compiling one graph, switching every 10 us, each get the program a
    lone compile gives (without the lock 11 of 12 compiles raised AttributeError mid-walk). A JSON
    dump walks the same nodes meanwhile."""
    from watergraph.serialize import dumps

    def wide() -> wg.Value:
        uv = wg.screen_uv()
        values = [uv.x, uv.y]
        for k in range(600):
            values.append(wg.sin(values[-1] * float(k % 7 + 1)) + values[-2 - k % 2])
        return wg.vec3(values[-1], values[-2], ripple(values[-3]))

    graph = wg.trace_graph(wide, name="wide")
    expected, expected_json = emit_glsl(wg.compile_graph(graph)), dumps(graph)
    results: list[tuple[str, bool]] = []  # (what, equal to the lone run's)
    failures: list[str] = []

    def work() -> None:
        for _ in range(3):
            try:
                results.append(("glsl", emit_glsl(wg.compile_graph(graph)) == expected))
                results.append(("json", dumps(graph) == expected_json))
            except Exception as error:  # any raise is the failure this test is about
                failures.append(f"{type(error).__name__}: {error}")

    _run_at_once([work] * 4)
    assert failures == []
    assert sorted(results) == [("glsl", True)] * 12 + [("json", True)] * 12


def _chain(k: int):
    def body() -> wg.Value:
        uv = wg.screen_uv()
        value = uv.x * float(k + 1)
        for i in range(300):
            value = wg.sin(value) + ripple(uv.y * float(i % 5))  # a @wg.function, traced once and shared
        return wg.vec3(value)

    return body


def _trace(k: int) -> wg.Graph:
    return wg.trace_graph(_chain(k), name=f"chain_{k}")


def test_threads_tracing_at_once_each_get_their_own_graph() -> None:
    """The tracing state (open scopes, the traced-node count, located_at's override) is per thread:
    four threads tracing four graphs at once, switching every 10 us, get the graphs a lone trace
    gives. With one shared scope stack, 11 or 12 of 12 failed ("uses a value traced outside it")."""
    from watergraph.serialize import dumps

    expected = {k: (dumps(g), g.traced_node_count) for k in range(4) for g in [_trace(k)]}
    found: list[tuple[int, bool]] = []
    failures: list[str] = []

    def work(k: int) -> None:
        for _ in range(3):
            try:
                graph = _trace(k)
                found.append((k, (dumps(graph), graph.traced_node_count) == expected[k]))
            except Exception as error:  # any raise is the failure this test is about
                failures.append(f"{type(error).__name__}: {error}")

    _run_at_once([lambda k=k: work(k) for k in range(4)])
    assert failures == []
    assert sorted(found) == [(k, True) for k in range(4) for _ in range(3)]
