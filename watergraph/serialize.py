"""Graphs as data: a versioned JSON format, loaded with full validation and never executed.

Format (version 1)::

    {"format": "watergraph-graph", "version": 1,
     "graph": {"name", "doc", "loc": [file, line] | null, "tolerance": {...}},
     "functions": [{"name", "params": [node id], "result": node id, "loc", "doc"}],
     "nodes": [{"id", "op", "type", "args": [node id], "attrs": [...], "label", "loc"}],
     "output": node id}

Node ids are positions in ``nodes``; a node's ``args`` may only name nodes listed before it, and a
loop's ``attrs`` name its parameter and body nodes the same way. Loading refuses, in time linear
in the file: files over :data:`MAX_FILE_BYTES`, JSON nested deeper than :data:`MAX_JSON_DEPTH`,
more than :data:`MAX_NODES` nodes, unknown ops and types, wrong arity, dangling references,
cycles (printed), loops without a constant bound, and any type error (the typecheck pass).
"""

from __future__ import annotations

import json
import os
from typing import Any

from .errors import GraphStructureError, LoopError, SerializationError, SourceLocation, WatergraphError
from .ir import Function, Graph, LoopBody, Node, functions_in_order, topological_order
from .ops import OPS
from .passes.typecheck import typecheck
from .types import ALL_TYPES

FORMAT = "watergraph-graph"
VERSION = 1
MAX_FILE_BYTES = 64 * 1024 * 1024
MAX_JSON_DEPTH = 32
MAX_NODES = 2_000_000


def _loc(loc: SourceLocation | None) -> list[Any] | None:
    return None if loc is None else [loc.file, loc.line]


def to_dict(graph: Graph) -> dict[str, Any]:
    """The JSON-ready form of a graph (deterministic: ids follow the operands-first order)."""
    functions = functions_in_order([graph.output])
    roots = [f.result for f in functions] + [graph.output]
    order = topological_order(roots)
    for function in functions:  # unused parameters still belong to the signature
        order = [p for p in function.params if p not in order] + order
    ids = {id(node): index for index, node in enumerate(order)}
    function_ids = {id(f): index for index, f in enumerate(functions)}
    loop_ids: dict[int, int] = {}

    def loop_ref(raw: int) -> int:
        return loop_ids.setdefault(raw, len(loop_ids))

    nodes = []
    for node in order:
        attrs: Any
        if node.op == "loop":
            body = node.loop_body
            attrs = {
                "count": node.attrs[0],
                "loop": loop_ref(body.loop_id),
                "index": ids[id(body.index)],
                "states": [ids[id(s)] for s in body.states],
                "next": [ids[id(n)] for n in body.next_states],
                "stop": None if body.stop is None else ids[id(body.stop)],
                "labels": list(body.state_labels),
            }
        elif node.op == "call":
            attrs = [function_ids[id(node.function)]]
        elif node.op in ("loop_index", "loop_state"):
            attrs = [loop_ref(node.attrs[0]), *node.attrs[1:]]
        else:
            attrs = json.loads(json.dumps(node.attrs, allow_nan=True))
        nodes.append({
            "id": ids[id(node)],
            "op": node.op,
            "type": node.type.name,
            "args": [ids[id(a)] for a in node.args],
            "attrs": attrs,
            "label": node.label,
            "loc": _loc(node.loc),
        })
    return {
        "format": FORMAT,
        "version": VERSION,
        "graph": {"name": graph.name, "doc": graph.doc, "loc": _loc(graph.loc), "tolerance": graph.tolerance},
        "functions": [
            {"name": f.name, "params": [ids[id(p)] for p in f.params], "result": ids[id(f.result)],
             "loc": _loc(f.loc), "doc": f.doc}
            for f in functions
        ],
        "nodes": nodes,
        "output": ids[id(graph.output)],
    }


def dumps(graph: Graph) -> str:
    return json.dumps(to_dict(graph), indent=1, sort_keys=True, allow_nan=True) + "\n"


def save(graph: Graph, path: str | os.PathLike[str]) -> None:
    """Write the graph as JSON, atomically (a reader never sees half a file)."""
    from .files import write_text_atomically

    write_text_atomically(path, dumps(graph))


def _json_depth_ok(text: str) -> None:
    depth = 0
    in_string = False
    escaped = False
    for ch in text:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            if depth > MAX_JSON_DEPTH:
                raise SerializationError("graph file is nested too deeply", expected=f"JSON depth <= {MAX_JSON_DEPTH}",
                                         found=f"more than {MAX_JSON_DEPTH}")
        elif ch in "]}":
            depth -= 1


def loads(text: str, source: str = "<string>") -> Graph:
    """Parse and validate a graph; raises a SerializationError/GraphStructureError/... on bad input."""
    if len(text) > MAX_FILE_BYTES:
        raise SerializationError(f"graph file {source} is too large", expected=f"<= {MAX_FILE_BYTES} bytes",
                                 found=f"{len(text)} bytes")
    _json_depth_ok(text)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise SerializationError(f"graph file {source} is not valid JSON",
                                 location=SourceLocation(source, error.lineno, error.colno),
                                 expected="JSON", found=error.msg) from None
    return from_dict(data, source)


def load(path: str | os.PathLike[str]) -> Graph:
    size = os.path.getsize(path)
    if size > MAX_FILE_BYTES:
        raise SerializationError(f"graph file {path} is too large", expected=f"<= {MAX_FILE_BYTES} bytes",
                                 found=f"{size} bytes")
    with open(path, encoding="utf-8") as handle:
        return loads(handle.read(), os.fspath(path))


def _require(condition: bool, summary: str, expected: str, found: Any, where: str = "") -> None:
    if not condition:
        raise SerializationError(summary + (f" ({where})" if where else ""), expected=expected, found=repr(found))


def _as_loc(raw: Any) -> SourceLocation | None:
    if isinstance(raw, list) and len(raw) == 2 and isinstance(raw[0], str) and isinstance(raw[1], int):
        return SourceLocation(raw[0], raw[1])
    return None


def from_dict(data: Any, source: str = "<data>") -> Graph:
    """Build and validate a graph from its JSON form."""
    _require(isinstance(data, dict), "graph file is not a JSON object", "an object", type(data).__name__)
    _require(data.get("format") == FORMAT, "not a watergraph graph file", f"format '{FORMAT}'", data.get("format"))
    _require(data.get("version") == VERSION, "unsupported graph file version", str(VERSION), data.get("version"))
    raw_nodes = data.get("nodes")
    _require(isinstance(raw_nodes, list), "graph file has no node list", "a 'nodes' array", type(raw_nodes).__name__)
    _require(len(raw_nodes) <= MAX_NODES, "graph file has too many nodes", f"<= {MAX_NODES}", len(raw_nodes))
    raw_functions = data.get("functions", [])
    _require(isinstance(raw_functions, list), "bad 'functions'", "an array", type(raw_functions).__name__)
    count = len(raw_nodes)

    def where(index: int) -> str:
        return f"node #{index} in {source}"

    def check_ref(ref: Any, index: int, what: str) -> int:
        if not isinstance(ref, int) or isinstance(ref, bool) or not 0 <= ref < count:
            raise GraphStructureError(f"dangling reference in {what} ({where(index)})",
                                      expected=f"a node id in 0..{count - 1}", found=repr(ref))
        return ref

    edges: list[list[int]] = []
    for index, raw in enumerate(raw_nodes):
        _require(isinstance(raw, dict), "node is not an object", "an object", type(raw).__name__, where(index))
        op = raw.get("op")
        if op not in OPS:
            raise GraphStructureError(f"unknown op ({where(index)})", expected="an op of the op table", found=repr(op),
                                      label=raw.get("label") if isinstance(raw.get("label"), str) else None)
        _require(raw.get("type") in ALL_TYPES, "unknown type", "a watergraph type name", raw.get("type"), where(index))
        args = raw.get("args", [])
        _require(isinstance(args, list), "node args is not a list", "a list of node ids", args, where(index))
        refs = [check_ref(a, index, "args") for a in args]
        attrs = raw.get("attrs", [])
        if op == "loop":
            _require(isinstance(attrs, dict), "loop attrs is not an object", "an object", attrs, where(index))
            bound = attrs.get("count")
            if not isinstance(bound, int) or isinstance(bound, bool) or bound < 1:
                raise LoopError(f"loop without a constant bound ({where(index)})", op="loop",
                                expected="attrs.count: an int >= 1", found=repr(bound))
            body_refs = [attrs.get("index"), *attrs.get("states", []), *attrs.get("next", [])]
            if attrs.get("stop") is not None:
                body_refs.append(attrs["stop"])
            refs += [check_ref(r, index, "loop body") for r in body_refs]
        if op == "call" and isinstance(attrs, list) and len(attrs) == 1 and isinstance(attrs[0], int) \
                and 0 <= attrs[0] < len(raw_functions) and isinstance(raw_functions[attrs[0]], dict):
            callee = raw_functions[attrs[0]]
            refs += [check_ref(r, index, "callee") for r in [*callee.get("params", []), callee.get("result")]]
        spec = OPS[op]
        if spec.arity is not None and op != "loop" and len(args) != spec.arity:
            raise WatergraphError(f"wrong number of operands ({where(index)})", op=op, expected=str(spec.arity),
                                  found=str(len(args)))
        edges.append(refs)

    _check_acyclic(edges, raw_nodes, source)
    for fn_index, raw in enumerate(raw_functions):
        _require(isinstance(raw, dict) and isinstance(raw.get("params"), list) and "result" in raw,
                 "bad function entry", "{name, params, result}", raw, f"function #{fn_index} in {source}")
        for ref in [*raw["params"], raw["result"]]:
            check_ref(ref, -1, f"function #{fn_index}")

    nodes: list[Node | None] = [None] * count
    functions: list[Function | None] = [None] * len(raw_functions)
    loop_bodies: dict[int, int] = {}
    order = _record_order(edges)
    # Functions are built as soon as their result node exists; calls need them first.
    function_by_result: dict[int, list[int]] = {}
    for fn_index, raw in enumerate(raw_functions):
        function_by_result.setdefault(raw["result"], []).append(fn_index)
    pending_calls: list[int] = []

    def build_function(fn_index: int) -> None:
        raw = raw_functions[fn_index]
        params = tuple(nodes[p] for p in raw["params"])
        if any(p is None or p.op != "param" for p in params):
            raise GraphStructureError(f"function #{fn_index} parameters are not param nodes", expected="param nodes",
                                      found=str([raw_nodes[p].get("op") for p in raw["params"]]))
        name = raw.get("name")
        _require(isinstance(name, str) and bool(name), "function without a name", "a string", name)
        functions[fn_index] = Function(name, params, tuple(p.attrs[1] for p in params), nodes[raw["result"]],
                                       _as_loc(raw.get("loc")), raw.get("doc"))

    for index in order:
        raw = raw_nodes[index]
        op = raw["op"]
        type_ = ALL_TYPES[raw["type"]]
        args = tuple(nodes[a] for a in raw.get("args", []))
        attrs_raw = raw.get("attrs", [])
        label = raw.get("label") if isinstance(raw.get("label"), str) else None
        loc = _as_loc(raw.get("loc"))
        attrs: tuple[Any, ...]
        if op == "loop":
            body = LoopBody(
                loop_id=attrs_raw.get("loop", index),
                index=nodes[attrs_raw["index"]],
                states=tuple(nodes[s] for s in attrs_raw.get("states", [])),
                next_states=tuple(nodes[n] for n in attrs_raw.get("next", [])),
                stop=None if attrs_raw.get("stop") is None else nodes[attrs_raw["stop"]],
                state_labels=tuple(str(x) for x in attrs_raw.get("labels", [])),
            )
            if len(body.state_labels) != len(body.states):
                body.state_labels = tuple(s.label or f"state{k}" for k, s in enumerate(body.states))
            loop_bodies[body.loop_id] = index
            attrs = (attrs_raw["count"], body)
        elif op == "call":
            _require(isinstance(attrs_raw, list) and len(attrs_raw) == 1 and isinstance(attrs_raw[0], int)
                     and 0 <= attrs_raw[0] < len(raw_functions), "call names no function", "[function index]",
                     attrs_raw, where(index))
            function = functions[attrs_raw[0]]
            if function is None:
                raise GraphStructureError(f"call before its function's body is defined ({where(index)})",
                                          expected="callee nodes listed before the call", found=repr(attrs_raw))
            attrs = (function,)
            pending_calls.append(index)
        else:
            _require(isinstance(attrs_raw, list), "node attrs is not a list", "a list", attrs_raw, where(index))
            attrs = _attrs_from_json(op, attrs_raw, where(index))
        nodes[index] = Node(op, args, attrs, type_, label, loc)
        for fn_index in function_by_result.get(index, []):
            build_function(fn_index)

    for fn_index in range(len(raw_functions)):
        if functions[fn_index] is None:
            build_function(fn_index)
    output_ref = data.get("output")
    check_ref(output_ref, -1, "output")
    meta = data.get("graph", {}) if isinstance(data.get("graph"), dict) else {}
    name = meta.get("name") if isinstance(meta.get("name"), str) and meta.get("name") else "graph"
    tolerance = meta.get("tolerance") if isinstance(meta.get("tolerance"), dict) else {}
    output = nodes[output_ref]
    assert output is not None
    graph = Graph(name, output, meta.get("doc"), _as_loc(meta.get("loc")), 0,
                  {str(k): float(v) for k, v in tolerance.items()})
    typecheck(graph)
    from .passes.schedule import schedule

    schedule(graph)  # placement check: no value escapes a loop body
    return graph


def _attrs_from_json(op: str, raw: list[Any], where: str) -> tuple[Any, ...]:
    def tupled(x: Any) -> Any:
        return tuple(tupled(v) for v in x) if isinstance(x, list) else x

    attrs = tupled(raw)
    shapes = {
        "const": 1, "uniform": 4, "texture": 3, "builtin": 1, "param": 2, "loop_index": 1, "loop_state": 2,
        "loop_out": 1, "swizzle": 1, "splat": 1, "construct": 1, "matrix": 1,
    }
    expected = shapes.get(op, 0)
    _require(len(attrs) == expected, f"{op} node has the wrong attributes", f"{expected} attribute(s)", raw, where)
    return attrs


def _check_acyclic(edges: list[list[int]], raw_nodes: list[Any], source: str) -> None:
    state = [0] * len(edges)
    for start in range(len(edges)):
        if state[start]:
            continue
        stack = [(start, 0)]
        path = [start]
        state[start] = 1
        while stack:
            node, position = stack[-1]
            if position < len(edges[node]):
                stack[-1] = (node, position + 1)
                child = edges[node][position]
                if state[child] == 1:
                    cycle = [*path[path.index(child):], child]
                    described = " -> ".join(
                        f"#{i} {raw_nodes[i].get('op')}"
                        + (f" '{raw_nodes[i].get('label')}'" if raw_nodes[i].get("label") else "")
                        for i in cycle
                    )
                    raise GraphStructureError(f"cycle in graph file {source}", expected="an acyclic graph",
                                              found=described)
                if state[child] == 0:
                    state[child] = 1
                    stack.append((child, 0))
                    path.append(child)
            else:
                stack.pop()
                path.pop()
                state[node] = 2


def _record_order(edges: list[list[int]]) -> list[int]:
    """Operands-first order of node records (the file need not list them sorted)."""
    order: list[int] = []
    done = [False] * len(edges)
    for start in range(len(edges)):
        if done[start]:
            continue
        stack = [(start, 0)]
        while stack:
            node, position = stack[-1]
            if done[node]:
                stack.pop()
                continue
            if position < len(edges[node]):
                stack[-1] = (node, position + 1)
                child = edges[node][position]
                if not done[child]:
                    stack.append((child, 0))
            else:
                stack.pop()
                done[node] = True
                order.append(node)
    return order
