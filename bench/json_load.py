"""Time loading an N-node JSON chain graph (the linear-load guarantee of watergraph.serialize).

Usage: python bench/json_load.py [N ...]   (default 10000 50000 150000); prints seconds and us/node.
"""

from __future__ import annotations

import json
import sys
import time

from watergraph.serialize import loads


def chain_text(count: int) -> str:
    """screen_uv.x + screen_uv.x + ... : ``count`` nodes, each depending on the one before."""
    nodes = [{"id": 0, "op": "builtin", "type": "vec2", "args": [], "attrs": ["screen_uv"], "label": None,
              "loc": None},
             {"id": 1, "op": "swizzle", "type": "float", "args": [0], "attrs": [[0]], "label": None, "loc": None}]
    for i in range(2, count):
        nodes.append({"id": i, "op": "add", "type": "float", "args": [i - 1, 1], "attrs": [], "label": None,
                      "loc": None})
    nodes.append({"id": count, "op": "construct", "type": "vec4", "args": [count - 1] * 4, "attrs": ["vec4"],
                  "label": None, "loc": None})
    return json.dumps({"format": "watergraph-graph", "version": 1,
                       "graph": {"name": "chain", "doc": None, "loc": None, "tolerance": {}},
                       "functions": [], "nodes": nodes, "output": count})


def main() -> None:
    for count in [int(a) for a in sys.argv[1:]] or [10_000, 50_000, 150_000]:
        text = chain_text(count)
        start = time.perf_counter()
        loads(text)
        seconds = time.perf_counter() - start
        print(f"{count:>8} nodes  {seconds:6.2f} s  {seconds / count * 1e6:6.1f} us/node")


if __name__ == "__main__":
    main()
