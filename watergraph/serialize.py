"""Graphs as data: a versioned JSON format, loaded with full validation and never executed.

Format (version 1)::

    {"format": "watergraph-graph", "version": 1,
     "graph": {"name", "doc", "loc": [file, line] | null, "tolerance": {...}},
     "functions": [{"name", "params": [node id], "result": node id, "loc", "doc"}],
     "nodes": [{"id", "op", "type", "args": [node id], "attrs": [...], "label", "loc"}],
     "output": node id}

Node ids are positions in ``nodes`` (an ``id`` field must equal its position, so a duplicate id is
refused); ``args`` and a loop's ``attrs`` refer to nodes by id. The file is untrusted: loading
checks, in time linear in the file and before any pass runs, that it is UTF-8, at most
:data:`MAX_FILE_BYTES` bytes, nested at most :data:`MAX_JSON_DEPTH` deep and holds at most
:data:`MAX_NODES` nodes (counted before parsing), then every field of every record for its JSON
type and range with the DSL's own rules (:mod:`watergraph.graph_records`: input names, the loop
limit, wrap modes, builtins, 32-bit ints, finite float32 constants, loop and function scopes),
then cycles (printed) and types (the typecheck pass's rule, record by record, operands first). Every
error names the node (id, op, label), the field and the file.
"""

from __future__ import annotations

import gc
import json
import os
import re
from typing import Any

import numpy as np

from .errors import GraphStructureError, SerializationError, SourceLocation, WatergraphError
from .graph_records import RecordChecker, check_scopes, json_type, shown
from .ir import Function, Graph, LoopBody, Node, functions_in_order, topological_order
from .ops import OPS
from .passes.typecheck import check_node
from .types import type_by_name

FORMAT = "watergraph-graph"
VERSION = 1
MAX_FILE_BYTES = 64 * 1024 * 1024
MAX_JSON_DEPTH = 32
MAX_NODES = 250_000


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


_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)


def _json_depth_ok(text: str) -> None:
    """Refuse nesting deeper than MAX_JSON_DEPTH before the (recursive) parser sees it; linear, vectorised."""
    brackets = np.frombuffer(_STRING.sub("", text).encode("utf-8", "surrogatepass"), dtype=np.uint8)
    steps = np.zeros(brackets.shape, dtype=np.int32)
    steps[(brackets == ord("[")) | (brackets == ord("{"))] = 1
    steps[(brackets == ord("]")) | (brackets == ord("}"))] = -1
    if steps.size and int(np.cumsum(steps).max()) > MAX_JSON_DEPTH:
        raise SerializationError("graph file is nested too deeply", expected=f"JSON depth <= {MAX_JSON_DEPTH}",
                                 found=f"more than {MAX_JSON_DEPTH}")


def loads(text: str, source: str = "<string>") -> Graph:
    """Parse and validate a graph; raises a SerializationError/GraphStructureError/... on bad input."""
    if not isinstance(text, str):
        raise SerializationError(f"graph text from {source} is not a string", expected="str",
                                 found=type(text).__name__)
    if len(text) > MAX_FILE_BYTES:
        raise SerializationError(f"graph file {source} is too large", expected=f"<= {MAX_FILE_BYTES} bytes",
                                 found=f"{len(text)} bytes")
    _json_depth_ok(text)
    if text.count('"op"') > MAX_NODES:  # the node limit, before parsing builds millions of objects
        raise SerializationError(f"graph file {source} has too many nodes (field 'nodes')",
                                 expected=f"at most {MAX_NODES} nodes", found=f"about {text.count(chr(34) + 'op')}")
    was_enabled = gc.isenabled()
    gc.disable()  # parsing allocates one dict per node; the collector's scans would make it superlinear
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise SerializationError(f"graph file {source} is not valid JSON",
                                 location=SourceLocation(source, error.lineno, error.colno),
                                 expected="JSON", found=error.msg) from None
    except ValueError as error:  # e.g. an integer literal longer than Python's 4300-digit limit
        raise SerializationError(f"graph file {source} holds a value JSON parsing refuses", expected="JSON",
                                 found=str(error).splitlines()[0][:120]) from None
    finally:
        if was_enabled:
            gc.enable()
    return from_dict(data, source)


def load(path: str | os.PathLike[str]) -> Graph:
    """Read a graph file: UTF-8 JSON of at most :data:`MAX_FILE_BYTES` bytes."""
    from .arguments import read_input_bytes

    raw = read_input_bytes(path, "graph file", MAX_FILE_BYTES)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        line = raw.count(b"\n", 0, error.start) + 1
        raise SerializationError(f"graph file {path} is not UTF-8 text",
                                 location=SourceLocation(os.fspath(path), line),
                                 expected="UTF-8 encoded JSON", found=f"byte 0x{raw[error.start]:02x} at offset "
                                 f"{error.start}") from None
    return loads(text, os.fspath(path))


def _as_loc(raw: Any) -> SourceLocation | None:
    return None if raw is None else SourceLocation(raw[0], raw[1])


def from_dict(data: Any, source: str = "<data>") -> Graph:
    """Build and validate a graph from its JSON form (every field checked first, by graph_records)."""
    was_enabled = gc.isenabled()
    gc.disable()  # as in compile_graph: the collector's full scans made 100k-node loads superlinear
    try:
        return _from_dict(data, source)
    finally:
        if was_enabled:
            gc.enable()


def _header(data: Any, source: str) -> tuple[list[Any], list[Any]]:
    if not isinstance(data, dict):
        raise SerializationError(f"graph file {source} is not a JSON object", expected="an object",
                                 found=json_type(data))
    if data.get("format") != FORMAT:
        raise SerializationError(f"{source} is not a watergraph graph file (field 'format')",
                                 expected=f"'{FORMAT}'", found=shown(data.get("format")))
    version = data.get("version")
    if version != VERSION or isinstance(version, bool):
        raise SerializationError(f"unsupported graph file version in {source} (field 'version')",
                                 expected=str(VERSION), found=shown(version))
    raw_nodes = data.get("nodes")
    if not isinstance(raw_nodes, list) or not raw_nodes:
        raise SerializationError(f"graph file {source} has no node list (field 'nodes')",
                                 expected="a non-empty array", found=json_type(raw_nodes))
    if len(raw_nodes) > MAX_NODES:
        raise SerializationError(f"graph file {source} has too many nodes (field 'nodes')",
                                 expected=f"at most {MAX_NODES} nodes", found=str(len(raw_nodes)))
    raw_functions = data.get("functions", [])
    if not isinstance(raw_functions, list):
        raise SerializationError(f"bad function list in {source} (field 'functions')", expected="an array",
                                 found=json_type(raw_functions))
    return raw_nodes, raw_functions


def _from_dict(data: Any, source: str) -> Graph:
    raw_nodes, raw_functions = _header(data, source)
    checker = RecordChecker(raw_nodes, raw_functions, source)
    for fn_index, raw in enumerate(raw_functions):
        checker.function(fn_index, raw)
    edges = [checker.node(index, raw) for index, raw in enumerate(raw_nodes)]
    checker.graph_meta(data.get("graph", {}))
    output_ref = checker.ref(data.get("output"), None, "output")
    _check_acyclic(edges, raw_nodes, source)
    order = _record_order(edges)
    check_scopes(checker, order, output_ref)

    nodes: list[Node | None] = [None] * len(raw_nodes)
    functions: list[Function | None] = [None] * len(raw_functions)
    # Functions are built as soon as their result node exists; calls need them first.
    function_by_result: dict[int, list[int]] = {}
    for fn_index, raw in enumerate(raw_functions):
        function_by_result.setdefault(raw["result"], []).append(fn_index)

    def build_function(fn_index: int) -> None:
        raw = raw_functions[fn_index]
        params = tuple(nodes[p] for p in raw["params"])
        assert all(p is not None for p in params), "params come before their function's result"
        functions[fn_index] = Function(raw["name"], params, tuple(p.attrs[1] for p in params),
                                       nodes[raw["result"]], _as_loc(raw.get("loc")), raw.get("doc"))

    for index in order:
        raw = raw_nodes[index]
        op = raw["op"]
        args = tuple(nodes[a] for a in raw.get("args", []))
        attrs_raw = raw.get("attrs", [])
        attrs: tuple[Any, ...]
        if op == "loop":
            body = LoopBody(
                loop_id=attrs_raw.get("loop", index),
                index=nodes[attrs_raw["index"]],
                states=tuple(nodes[s] for s in attrs_raw.get("states", [])),
                next_states=tuple(nodes[n] for n in attrs_raw.get("next", [])),
                stop=None if attrs_raw.get("stop") is None else nodes[attrs_raw["stop"]],
                state_labels=tuple(attrs_raw.get("labels", [])),
            )
            attrs = (attrs_raw["count"], body)
        elif op == "call":
            function = functions[attrs_raw[0]]
            if function is None:
                checker.fail(index, "attrs[0]", "call before its function's body is defined",
                             "callee nodes listed before the call", shown(attrs_raw), GraphStructureError)
            attrs = (function,)
        else:
            attrs = _attrs_from_json(attrs_raw)
            if op == "texture" and len(attrs) == 3:  # a file from before `required` (graph_records accepts it)
                attrs = (*attrs, False)
        nodes[index] = Node(op, args, attrs, type_by_name(raw["type"]), raw.get("label"), _as_loc(raw.get("loc")))
        for fn_index in function_by_result.get(index, []):
            build_function(fn_index)

    for fn_index in range(len(raw_functions)):
        if functions[fn_index] is None:
            build_function(fn_index)
    meta = data.get("graph", {})
    name = meta.get("name") or "graph"
    output = nodes[output_ref]
    assert output is not None
    graph = Graph(name, output, meta.get("doc"), _as_loc(meta.get("loc")), 0,
                  {str(k): float(v) for k, v in meta.get("tolerance", {}).items()})
    _typecheck_records(nodes, order, checker)  # the placement rules were checked above
    return graph


def _typecheck_records(nodes: list[Node | None], order: list[int], checker: RecordChecker) -> None:
    """Every record's type against the op table (the typecheck pass's rule), operands first: a record
    whose type was edited is reported itself, by id, op, label and field, not at the record that
    consumes it (a call of a function whose result it is, say)."""
    for index in order:
        node = nodes[index]
        assert node is not None
        try:
            check_node(node)
        except WatergraphError as error:
            checker.fail(index, _faulty_field(node), error.summary, error.expected or "", error.found or "",
                         type(error))


def _faulty_field(node: Node) -> str:
    """The field to blame in a record that :func:`check_node` refused while its operands passed:
    ``type`` when the op table gives a type from the operands and it is not the recorded one, else
    ``args`` (the operands do not fit the op) or, for a loop, its ``attrs``."""
    if node.op == "loop":
        return "attrs"
    if OPS[node.op].family == "leaf" or node.op == "loop_out":
        return "type"
    operand_types = tuple(a.type for a in node.args)
    if node.op == "call":
        function = node.function
        return "args" if operand_types != function.param_types else "type"
    try:
        inferred = OPS[node.op].infer(operand_types, node.attrs)
    except Exception:  # a Mismatch, or attributes the rule cannot read: the operands are what is wrong
        return "args"
    return "type" if inferred != node.type else "args"


def _attrs_from_json(raw: list[Any]) -> tuple[Any, ...]:
    """JSON arrays to the tuples the IR hashes (the shapes were checked by graph_records)."""

    def tupled(x: Any) -> Any:
        return tuple(tupled(v) for v in x) if isinstance(x, list) else x

    return tupled(raw)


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
