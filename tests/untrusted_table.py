"""The bad inputs themselves (runner and classification: ``tests/untrusted_cases.py``).

Node ids of the base graph (``untrusted_cases.BASE_SOURCE``) used below: 0 param x, 1 const 2.0,
2 mul, 3 const 0.0 (loop init), 4 loop_index, 5 loop_state acc, 6 texture tex, 7 builtin screen_uv,
8 sample, 9 swizzle .x, 10 add (next state), 11 loop 'sum', 12 loop_out, 13 uniform amp, 14 mul,
15 texture depth, 16 sample depth, 17 add, 18 const int 3, 19 to_float, 20 add, 21 call 'out',
22-23 swizzles, 24 construct vec3, 25 const 1.0, 26 construct vec4 (the output).
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from .untrusted_cases import Case, cli_case, json_case, names_case, render_case


def _set(path: str, value: Any):
    """A mutation setting ``nodes[i].field...`` (dotted, list indices as ints) to ``value``."""

    def mutate(data: dict[str, Any]) -> None:
        keys = [int(k) if k.isdigit() else k for k in path.split(".")]
        target: Any = data
        for key in keys[:-1]:
            target = target[key]
        target[keys[-1]] = value

    return mutate


def _text(text: str):
    return lambda data: text


def _scope_crossing(data: dict[str, Any]) -> None:
    data["nodes"][24]["args"][1] = 5  # the output reads the loop's state, not its result


def _two_loops_unnested(data: dict[str, Any]) -> None:
    # A second loop whose body adds the first loop's state: values of two unrelated loops meet.
    nodes = data["nodes"]
    base = len(nodes)
    nodes += [
        {"id": base, "op": "loop_index", "type": "int", "args": [], "attrs": [7], "label": "j", "loc": None},
        {"id": base + 1, "op": "loop_state", "type": "float", "args": [], "attrs": [7, 0], "label": "b", "loc": None},
        {"id": base + 2, "op": "add", "type": "float", "args": [base + 1, 5], "attrs": [], "label": "mix", "loc": None},
        {"id": base + 3, "op": "loop", "type": "loop", "args": [3], "label": "second", "loc": None,
         "attrs": {"count": 2, "loop": 7, "index": base, "states": [base + 1], "next": [base + 2], "stop": None,
                   "labels": ["b"]}},
        {"id": base + 4, "op": "loop_out", "type": "float", "args": [base + 3], "attrs": [0], "label": "b",
         "loc": None},
    ]
    nodes[24]["args"][2] = base + 4


def _stray_state(data: dict[str, Any]) -> None:
    data["nodes"].append({"id": 27, "op": "loop_state", "type": "float", "args": [], "attrs": [0, 1], "label": "s",
                          "loc": None})


def _stray_param(data: dict[str, Any]) -> None:
    data["nodes"].append({"id": 27, "op": "param", "type": "float", "args": [], "attrs": [1, "y"], "label": "y",
                          "loc": None})


def _cycle(data: dict[str, Any]) -> None:
    data["nodes"][9]["args"] = [10]


def _too_many_nodes(data: dict[str, Any]) -> str:
    return '{"format": "watergraph-graph", "version": 1, "nodes": [' + ",".join(['{"op":"add"}'] * 250_001) + "]}"


def _duplicate_uniform(data: dict[str, Any]) -> None:
    data["nodes"][25] = {"id": 25, "op": "uniform", "type": "float", "args": [], "attrs": ["amp", [2.0], "", None],
                         "label": "amp", "loc": None}


def _uniform_named_like_texture(data: dict[str, Any]) -> None:
    data["nodes"][13]["attrs"][0] = "tex"


JSON_CASES = [
    json_case("not JSON", "is not valid JSON", _text("{ not json")),
    json_case("not UTF-8", "is not UTF-8 text", lambda d: b'{"format": "\xff\xfe"}'),
    json_case("top level is an array", "is not a JSON object", _text("[1, 2]")),
    json_case("wrong format tag", "not a watergraph graph file", _set("format", "something-else")),
    json_case("version as string", "unsupported graph file version", _set("version", "1")),
    json_case("version true", "unsupported graph file version", _set("version", True)),
    json_case("no nodes", "has no node list", lambda d: d.pop("nodes")),
    json_case("nodes is an object", "has no node list", _set("nodes", {"0": {}})),
    json_case("empty nodes", "has no node list", _set("nodes", [])),
    json_case("node is an array", "node is not a JSON object (node #3", _set("nodes.3", [1, 2])),
    json_case("op is a list", "unknown op (node #19, field 'op'", _set("nodes.19.op", ["add"])),
    json_case("unknown op", "unknown op (node #19, field 'op'", _set("nodes.19.op", "teleport")),
    json_case("type is a list", "unknown type (node #19 to_float, field 'type'", _set("nodes.19.type", ["float"])),
    json_case("unknown type", "unknown type (node #19 to_float, field 'type'", _set("nodes.19.type", "quaternion")),
    json_case("args is a string", "wrong JSON type (node #17 add, field 'args'", _set("nodes.17.args", "14,16")),
    json_case("arg is a string", "dangling reference (node #17 add, field 'args[0]'", _set("nodes.17.args.0", "14")),
    json_case("arg is a bool", "dangling reference (node #17 add, field 'args[1]'", _set("nodes.17.args.1", True)),
    json_case("arg out of range", "dangling reference (node #17 add, field 'args[0]'", _set("nodes.17.args.0", 999)),
    json_case("arg negative", "dangling reference (node #17 add, field 'args[0]'", _set("nodes.17.args.0", -1)),
    json_case("arg is a float", "dangling reference (node #17 add, field 'args[0]'", _set("nodes.17.args.0", 14.0)),
    json_case("wrong arity", "wrong number of operands (node #17 add, field 'args'", _set("nodes.17.args", [14])),
    json_case("attrs is an object", "wrong JSON type (node #18 const, field 'attrs'", _set("nodes.18.attrs", {})),
    json_case("const value is a string", "wrong JSON type (node #18 const, field 'attrs[0][0]'",
              _set("nodes.18.attrs.0.0", "3")),
    json_case("int const too large for C", "integer out of range (node #18 const, field 'attrs[0][0]'",
              _set("nodes.18.attrs.0.0", 10**30)),
    json_case("int const 2^31", "integer out of range (node #18 const, field 'attrs[0][0]'",
              _set("nodes.18.attrs.0.0", 2**31)),
    json_case("int const given a float", "wrong JSON type (node #18 const, field 'attrs[0][0]'",
              _set("nodes.18.attrs.0.0", 1.5)),
    json_case("const component count", "wrong number of components (node #1 const, field 'attrs[0]'",
              _set("nodes.1.attrs.0", [1.0, 2.0])),
    json_case("const NaN", "number is not finite (node #1 const, field 'attrs[0][0]'", _set("nodes.1.attrs.0.0",
                                                                                            float("nan"))),
    json_case("const beyond float32", "number is not finite (node #1 const, field 'attrs[0][0]'",
              _set("nodes.1.attrs.0.0", 1e39)),
    json_case("const bool for float", "wrong JSON type (node #1 const, field 'attrs[0][0]'",
              _set("nodes.1.attrs.0.0", True)),
    json_case("huge integer literal (5000 digits)", "holds a value JSON parsing refuses",
              lambda d: json.dumps(d).replace('"count": 4', '"count": ' + "9" * 5000)),
    json_case("swizzle index is a string", "wrong JSON type (node #9 swizzle, field 'attrs[0][0]'",
              _set("nodes.9.attrs.0.0", "x")),
    json_case("negative swizzle index", "integer out of range (node #9 swizzle, field 'attrs[0][0]'",
              _set("nodes.9.attrs.0.0", -1)),
    json_case("swizzle index 7", "integer out of range (node #9 swizzle, field 'attrs[0][0]'",
              _set("nodes.9.attrs.0.0", 7)),
    json_case("empty swizzle", "bad swizzle (node #9 swizzle, field 'attrs[0]'", _set("nodes.9.attrs.0", [])),
    json_case("swizzle of five", "bad swizzle (node #9 swizzle, field 'attrs[0]'", _set("nodes.9.attrs.0", [0] * 5)),
    json_case("swizzle beyond source", "type mismatch in swizzle", _set("nodes.23.attrs.0", [3])),
    json_case("uniform name injection", "bad uniform name (node #13 uniform 'amp', field 'attrs[0]'",
              _set("nodes.13.attrs.0", "*/ float EVIL;")),
    json_case("uniform name with newline", "bad uniform name (node #13 uniform 'amp', field 'attrs[0]'",
              _set("nodes.13.attrs.0", "a\nb")),
    json_case("uniform name reserved", "uniform name is a reserved word in a target language (node #13",
              _set("nodes.13.attrs.0", "void")),
    json_case("uniform name gl_", "bad uniform name (node #13", _set("nodes.13.attrs.0", "gl_Position")),
    json_case("uniform name is a number", "bad uniform name (node #13", _set("nodes.13.attrs.0", 5)),
    json_case("uniform name script", "bad uniform name (node #13", _set("nodes.13.attrs.0", "</script><script>")),
    json_case("texture name injection", "bad texture name (node #6 texture 'tex', field 'attrs[0]'",
              _set("nodes.6.attrs.0", "'); EVIL(); ('")),
    json_case("texture name empty", "bad texture name (node #6", _set("nodes.6.attrs.0", "")),
    json_case("unknown wrap mode", "unsupported texture wrap mode (node #6 texture 'tex', field 'attrs[2]'",
              _set("nodes.6.attrs.2", "mirror")),
    json_case("repeat on depth", "unsupported texture wrap mode (node #15 texture 'depth', field 'attrs[2]'",
              _set("nodes.15.attrs.2", "repeat")),
    json_case("wrap is a list", "unsupported texture wrap mode (node #6", _set("nodes.6.attrs.2", ["clamp"])),
    json_case("texture of a float type", "texture of a non-texture type (node #6", _set("nodes.6.type", "float")),
    json_case("texture doc is a number", "wrong JSON type (node #6 texture 'tex', field 'attrs[1]'",
              _set("nodes.6.attrs.1", 7)),
    json_case("uniform default count", "wrong number of components (node #13 uniform 'amp', field 'attrs[1]'",
              _set("nodes.13.attrs.1", [0.5, 0.5])),
    json_case("uniform default string", "wrong JSON type (node #13 uniform 'amp', field 'attrs[1]'",
              _set("nodes.13.attrs.1", "0.5")),
    json_case("uniform range bound string", "wrong JSON type (node #13 uniform 'amp', field 'attrs[3][0]'",
              _set("nodes.13.attrs.3", ["0", 1.0])),
    json_case("uniform range inverted", "uniform range is empty (node #13", _set("nodes.13.attrs.3", [1.0, 0.0])),
    json_case("uniform range of three", "bad uniform range (node #13", _set("nodes.13.attrs.3", [0.0, 1.0, 2.0])),
    json_case("uniform doc is a list", "wrong JSON type (node #13 uniform 'amp', field 'attrs[2]'",
              _set("nodes.13.attrs.2", ["gain"])),
    json_case("bool uniform", "unsupported uniform type (node #13", _set("nodes.13.type", "bool")),
    json_case("uniform attrs too short", "uniform node has the wrong attributes (node #13",
              _set("nodes.13.attrs", ["amp"])),
    json_case("unknown builtin", "unknown builtin (node #7 builtin 'screen_uv', field 'attrs[0]'",
              _set("nodes.7.attrs.0", "gl_FragCoord")),
    json_case("builtin of the wrong type", "builtin 'time' has the wrong type (node #7",
              _set("nodes.7.attrs.0", "time")),
    json_case("loop count 10^9", "loop bound out of range (node #11 loop 'sum', field 'attrs.count'",
              _set("nodes.11.attrs.count", 10**9)),
    json_case("loop count string", "loop without a constant bound (node #11 loop 'sum', field 'attrs.count'",
              _set("nodes.11.attrs.count", "4")),
    json_case("loop count zero", "loop bound out of range (node #11", _set("nodes.11.attrs.count", 0)),
    json_case("loop count float", "loop without a constant bound (node #11", _set("nodes.11.attrs.count", 4.0)),
    json_case("loop count 10^100", "loop bound out of range (node #11", _set("nodes.11.attrs.count", 10**100)),
    json_case("loop attrs is a list", "loop attrs is not an object (node #11", _set("nodes.11.attrs", [4])),
    json_case("loop states not a list", "wrong JSON type (node #11 loop 'sum', field 'attrs.states'",
              _set("nodes.11.attrs.states", 5)),
    json_case("loop labels mismatch", "loop labels do not match its state (node #11",
              _set("nodes.11.attrs.labels", ["a", "b"])),
    json_case("loop label is a number", "wrong JSON type (node #11 loop 'sum', field 'attrs.labels[0]'",
              _set("nodes.11.attrs.labels", [3])),
    json_case("loop next count", "loop next-state count differs from its state count (node #11",
              _set("nodes.11.attrs.next", [10, 10])),
    json_case("loop index not a loop_index", "loop parameter is not a loop_index node (node #11",
              _set("nodes.11.attrs.index", 5)),
    json_case("loop state not a loop_state", "loop parameter is not a loop_state node (node #11",
              _set("nodes.11.attrs.states", [3])),
    json_case("loop state belongs to no loop", "loop parameter belongs to no loop (node #27", _stray_state),
    json_case("node crosses loop scope", "the graph output reads a loop's state from outside the loop (node #26",
              _scope_crossing),
    json_case("loop result through another loop", "reads a loop's state from outside the loop (node #26",
              _two_loops_unnested),
    json_case("loop_out of a non-loop", "loop_out does not name a state of a loop", _set("nodes.12.args", [13])),
    json_case("duplicate node ids", "duplicate node id (node #4", _set("nodes.4.id", 3)),
    json_case("node id out of order", "node id differs from its position in 'nodes' (node #4",
              _set("nodes.4.id", 5)),
    json_case("node id is a string", "wrong JSON type (node #4 loop_index 'i', field 'id'", _set("nodes.4.id", "4")),
    json_case("label is a number", "wrong JSON type (node #19 to_float, field 'label'", _set("nodes.19.label", 7)),
    json_case("label is a list", "wrong JSON type (node #19 to_float, field 'label'", _set("nodes.19.label", ["a"])),
    json_case("label too long", "string too long (node #19 to_float", _set("nodes.19.label", "x" * 5000)),
    json_case("loc without a line", "bad source location (node #19 to_float, field 'loc'", _set("nodes.19.loc", ["a"])),
    json_case("loc line is a string", "wrong JSON type (node #19 to_float, field 'loc[1]'",
              _set("nodes.19.loc", ["a.py", "3"])),
    json_case("function name is a list", "function without a name (function #0", _set("functions.0.name", ["f"])),
    json_case("function params not a list", "wrong JSON type (function #0 'twice'", _set("functions.0.params", 0)),
    json_case("function param not a param node", "function parameter is not a param node (function #0 'twice'",
              _set("functions.0.params", [1])),
    json_case("function without result", "function entry lacks 'result' (function #0 'twice'",
              lambda d: d["functions"][0].pop("result")),
    json_case("function result dangling", "dangling reference (function #0 'twice', field 'result'",
              _set("functions.0.result", 500)),
    json_case("call of no function", "call names no function (node #21", _set("functions", [])),
    json_case("param of no function", "function parameter belongs to no function (node #27", _stray_param),
    json_case("call index out of range", "integer out of range (node #21 call 'out', field 'attrs[0]'",
              _set("nodes.21.attrs.0", 3)),
    json_case("call attrs string", "wrong JSON type (node #21 call 'out', field 'attrs[0]'",
              _set("nodes.21.attrs.0", "twice")),
    json_case("output missing", "dangling reference (graph, field 'output'", lambda d: d.pop("output")),
    json_case("output is a string", "dangling reference (graph, field 'output'", _set("output", "26")),
    json_case("cycle", "cycle in graph file", _cycle),
    json_case("nested too deeply", "nested too deeply", _text("[" * 100 + "]" * 100)),
    json_case("too many nodes", "has too many nodes", _too_many_nodes),
    json_case("graph meta is a list", "wrong JSON type (graph, field 'graph'", _set("graph", [])),
    json_case("graph name is a number", "wrong JSON type (graph, field 'graph.name'", _set("graph.name", 12)),
    json_case("tolerance value string", "wrong JSON type (graph, field 'graph.tolerance.max_abs'",
              _set("graph.tolerance", {"max_abs": "big"})),
    json_case("uniform declared twice differently", "input 'amp' is declared twice with different settings",
              _duplicate_uniform),
    json_case("uniform named like a texture", "input 'tex' is declared twice with different settings",
              _uniform_named_like_texture),
    json_case("functions is an object", "bad function list", _set("functions", {})),
]

NAMES_CASES = [
    names_case("uniform name injection", "bad uniform name",
               "g = wg.trace_graph(lambda: wg.vec3(wg.uniform('*/ float EVIL;', wg.float)), name='g')\n"),
    names_case("uniform name with space", "bad uniform name",
               "g = wg.trace_graph(lambda: wg.vec3(wg.uniform('a b', wg.float)), name='g')\n"),
    names_case("texture name script", "bad texture name",
               "g = wg.trace_graph(lambda: wg.texture('</script>', 'color').sample(wg.screen_uv()), name='g')\n"),
    names_case("uniform name reserved", "reserved word",
               "g = wg.trace_graph(lambda: wg.vec3(wg.uniform('discard', wg.float)), name='g')\n"),
    names_case("swizzled label", None,
               "def body():\n    v = wg.vec3(wg.screen_uv().x).named('*/ float EVIL1;')\n"
               "    s = v.xy\n    return wg.vec3(s.x + s.y, s.y, s.x)\n"
               "g = wg.trace_graph(body, name='g')\n"),
    names_case("loop-state label", None,
               "g = wg.trace_graph(lambda: wg.vec3(wg.loop(3, 0.0, lambda i, a: a + 1.0, labels=['a\\nEVIL2();'],"
               " name='</script>EVIL3')), name='g')\n"),
    names_case("function name", None,
               "@wg.function(name=\"'); EVIL4(); ('\")\ndef f(x: wg.float) -> wg.float:\n    return x * 2.0\n"
               "g = wg.trace_graph(lambda: wg.vec3(f(wg.screen_uv().x)), name='g')\n"),
    names_case("function named u", None,
               "@wg.function(name='u')\ndef f(x: wg.float) -> wg.float:\n    return x * 2.0\n"
               "g = wg.trace_graph(lambda: wg.vec3(f(wg.uniform('k', wg.float, 1.0))), name='g')\n"),
    names_case("uniform named like a builtin", "uniform name is the name of a builtin input",
               "g = wg.trace_graph(lambda: wg.vec3((wg.projection() @ wg.vec4(wg.uniform('projection', wg.float)))"
               ".x), name='g')\n"),
    names_case("uniform named like a TSL builtin parameter", None,
               "g = wg.trace_graph(lambda: wg.vec3((wg.view_matrix() @ wg.vec4(wg.uniform('viewMatrix', wg.float)))"
               ".x + wg.uniform('screenUv', wg.float) + wg.screen_uv().x), name='g')\n"),
    names_case("texture named u", None,
               "g = wg.trace_graph(lambda: wg.texture('u', 'color').sample(wg.screen_uv()) + "
               "wg.uniform('k', wg.float, 0.0), name='g')\n"),
    names_case("texture and its sampler name", None,
               "g = wg.trace_graph(lambda: wg.texture('tex', 'color').sample(wg.screen_uv()) + "
               "wg.texture('tex_sampler', 'color').sample(wg.screen_uv()), name='g')\n"),
    names_case("texture named like a builtin parameter", "would both be the TSL factory parameter",
               "g = wg.trace_graph(lambda: wg.texture('view_matrix', 'color').sample(wg.screen_uv()) + "
               "(wg.view_matrix() @ wg.vec4(1.0)), name='g')\n"),
    names_case("graph name", None, "g = wg.trace_graph(lambda: wg.vec3(0.5), name='*/ EVIL5 </script>')\n"),
    names_case("docs", None,
               "def body():\n    'doc */ EVIL6 </script>'\n    return wg.texture('tex', 'color', doc='*/ EVIL7')"
               ".sample(wg.screen_uv()) * wg.uniform('k', wg.float, 1.0, doc='</script>EVIL8')\n"
               "g = wg.trace_graph(body, name='g')\n"),
    names_case("int literal too large", "integer literal out of range",
               "from watergraph.types import INT\n"
               "g = wg.trace_graph(lambda: wg.vec3(wg.to_float(wg.constant(2**40, INT))), name='g')\n"),
    names_case("GLSL import names", None,
               "m = wg.glsl('float u(float x) { return x; }\\nfloat colorNode(float x) { return x; }', 'h.glsl')\n"
               "g = wg.trace_graph(lambda: wg.vec3(m.u(wg.screen_uv().x) + m.colorNode(0.5)), name='g')\n"),
    names_case("label with U+2028", None,
               "g = wg.trace_graph(lambda: wg.vec3(wg.screen_uv().x.named('EVIL9\\u2028x')), name='g')\n"),
]

CLI_CASES = [
    cli_case("compile: missing file", "does not exist", ["compile", "{missing}", "--out", "{out}"]),
    cli_case("compile: json missing", "does not exist", ["compile", "{missing}.json", "--out", "{out}"]),
    cli_case("compile: directory as file", "is a directory", ["compile", "{dir}", "--out", "{out}"]),
    cli_case("list: missing file", "does not exist", ["list", "{missing}"]),
    cli_case("eval: missing file", "does not exist", ["eval", "{missing}", "--out", "{out}"]),
    cli_case("conformance: directory as file", "is a directory", ["conformance", "{dir}", "--out", "{out}"]),
    cli_case("transpile: missing file", "does not exist", ["transpile", "{missing}", "--target", "wgsl"]),
    cli_case("transpile: directory", "is a directory", ["transpile", "{dir}", "--target", "wgsl"]),
    cli_case("transpile: not UTF-8", "is not UTF-8 text", ["transpile", "{bad_utf8}", "--target", "wgsl"]),
    cli_case("validate: missing directory", "does not exist", ["validate", "{missing}"]),
    cli_case("validate: a file", "is not a directory", ["validate", "{file}"]),
    cli_case("compile: --out is a file", "is an existing file", ["compile", "{py}", "--out", "{file}"]),
    cli_case("compile: --out under a file", "lies under a file", ["compile", "{py}", "--out", "{file}/x"]),
    cli_case("eval: --out is a directory", "is a directory", ["eval", "{py}", "--out", "{dir}"]),
    cli_case("eval: --out under a file", "lies under a file", ["eval", "{py}", "--out", "{file}/x.png"]),
    cli_case("compile: --target twice", "--target is given 2 times",
             ["compile", "{py}", "--target", "glsl", "--target", "wgsl", "--out", "{out}"]),
    cli_case("compile: --target abbreviated twice", "--target is given 2 times",
             ["compile", "{py}", "--target", "glsl", "--targ", "wgsl", "--out", "{out}"]),
    cli_case("eval: --inputs missing", "does not exist", ["eval", "{py}", "--out", "{out}", "--inputs", "{missing}"]),
    cli_case("eval: --inputs directory", "is a directory", ["eval", "{py}", "--out", "{out}", "--inputs", "{dir}"]),
    cli_case("eval: --inputs not npz", "is not a NumPy .npz file",
             ["eval", "{py}", "--out", "{out}", "--inputs", "{file}"]),
    cli_case("eval: --inputs single array", "is a single array", ["eval", "{py}", "--out", "{out}", "--inputs",
                                                                  "{npy}"]),
    cli_case("eval: --set NaN", "holds a non-finite value", ["eval", "{py}", "--out", "{out}", "--set", "amp=nan"]),
    cli_case("eval: --set wrong count", "has the wrong number of components",
             ["eval", "{py}", "--out", "{out}", "--set", "amp=1,2"]),
]

COLOR = "graph = wg.trace_graph(lambda: wg.texture('tex', 'color').sample(wg.screen_uv()), name='c')\n"
DEPTH = "graph = wg.trace_graph(lambda: wg.vec3(wg.texture('d', 'depth').sample(wg.screen_uv())), name='d')\n"
UNIFORMS = ("graph = wg.trace_graph(lambda: wg.vec4(wg.uniform('v', wg.vec3, 0.5), 1.0) * wg.uniform('f', wg.float, "
            "1.0) + (wg.uniform('m', wg.mat4, 1.0) @ wg.vec4(1.0)) * 0.0, name='u')\n")
IVEC = ("graph = wg.trace_graph(lambda: wg.vec3(wg.to_float(wg.uniform('iv', IVEC2, (0, 0))) * 0.25, 0.0), "
        "name='iv')\n")
HEAVY = ("graph = wg.trace_graph(lambda: wg.vec3(wg.loop(4096, 0.0, lambda i, a: wg.loop(4096, a, "
         "lambda j, b: b * 0.5 + 1.0))), name='heavy')\n")
VIEW = "graph = wg.trace_graph(lambda: wg.vec3(wg.view_position()), name='vp')\n"
H, W = 6, 8


def _img(*shape: int, dtype: Any = np.float32, value: float = 0.5) -> Any:
    return lambda: {"tex": np.full(shape, value, dtype=dtype)}


RENDER_CASES = [
    render_case("colour rank 1", "has the wrong shape", COLOR, _img(8)),
    render_case("colour rank 4", "has the wrong shape", COLOR, _img(2, 2, 2, 4)),
    render_case("colour 2 channels", "has the wrong shape", COLOR, _img(H, W, 2)),
    render_case("colour 5 channels", "has the wrong shape", COLOR, _img(H, W, 5)),
    render_case("colour empty", "has an unsupported size", COLOR, _img(0, 0, 4)),
    render_case("colour string", "is not numeric", COLOR, lambda: {"tex": "image.png"}),
    render_case("colour None", "is not numeric", COLOR, lambda: {"tex": None}),
    render_case("colour scalar", "has the wrong shape", COLOR, lambda: {"tex": 0.5}),
    render_case("colour ragged list", "is not a regular array", COLOR, lambda: {"tex": [[0.1, 0.2], [0.3]]}),
    render_case("colour complex", "has an unsupported dtype", COLOR, _img(H, W, 4, dtype=np.complex64)),
    render_case("colour bool", "has an unsupported dtype", COLOR, _img(H, W, 4, dtype=bool)),
    render_case("colour int32", "has an unsupported dtype", COLOR, _img(H, W, 4, dtype=np.int32, value=1)),
    render_case("colour uint16", "has an unsupported dtype", COLOR, _img(H, W, 4, dtype=np.uint16, value=200)),
    render_case("colour object array", "has an unsupported dtype", COLOR,
                lambda: {"tex": np.full((H, W, 4), None, dtype=object)}),
    render_case("colour NaN", "holds a non-finite value", COLOR, _img(H, W, 4, value=float("nan"))),
    render_case("colour infinity", "holds a non-finite value", COLOR, _img(H, W, 4, value=float("inf"))),
    render_case("colour oversized side", "has an unsupported size", COLOR,
                lambda: {"tex": np.broadcast_to(np.float32(0.5), (1, 8193, 4))}),
    render_case("colour too many texels", "has an unsupported size", COLOR,
                lambda: {"tex": np.broadcast_to(np.float32(0.5), (4097, 4097, 4))}),
    render_case("colour missing", "texture 'tex' was not given", COLOR, lambda: {}),
    render_case("uint8 colour is normalised everywhere", None, COLOR, _img(H, W, 4, dtype=np.uint8, value=200)),
    render_case("depth given RGBA", "is given a colour image", DEPTH, lambda: {"d": np.full((H, W, 4), 0.5,
                                                                                            np.float32)}),
    render_case("depth given RGB", "is given a colour image", DEPTH, lambda: {"d": np.full((H, W, 3), 0.5,
                                                                                           np.float32)}),
    render_case("depth above 1", "holds depths outside [0, 1]", DEPTH, lambda: {"d": np.full((H, W), 1.5)}),
    render_case("depth negative", "holds depths outside [0, 1]", DEPTH, lambda: {"d": np.full((H, W), -0.1)}),
    render_case("depth NaN", "holds a non-finite value", DEPTH, lambda: {"d": np.full((H, W), np.nan)}),
    render_case("depth uint8", "has an unsupported dtype", DEPTH, lambda: {"d": np.full((H, W), 3, np.uint8)}),
    render_case("vec3 uniform given 2", "has the wrong number of components", UNIFORMS, lambda: {"v": [1.0, 2.0]}),
    render_case("float uniform string", "is not numeric", UNIFORMS, lambda: {"f": "one"}),
    render_case("float uniform None", "is not numeric", UNIFORMS, lambda: {"f": None}),
    render_case("mat4 uniform shape", "has the wrong shape", UNIFORMS, lambda: {"m": np.eye(3)}),
    render_case("uniform NaN", "holds a non-finite value", UNIFORMS, lambda: {"f": float("nan")}),
    render_case("uniform complex", "has an unsupported dtype", UNIFORMS, lambda: {"f": 1 + 2j}),
    render_case("uniform bool", "has an unsupported dtype", UNIFORMS, lambda: {"f": True}),
    render_case("ivec2 uniform given 1.5", "needs integers", IVEC, lambda: {"iv": (1.5, 2)}),
    render_case("ivec2 uniform given 3", "has the wrong number of components", IVEC, lambda: {"iv": (1, 2, 3)}),
    render_case("ivec2 uniform renders everywhere", None, IVEC, lambda: {"iv": (1, 3)}),
    render_case("view_position wrong shape", "has the wrong shape", VIEW, lambda: {"view_position": np.zeros((2, 2,
                                                                                                               3))}),
    render_case("unknown input name", "unknown input(s)", UNIFORMS, lambda: {"amplitude": 1.0}),
    render_case("inputs not a mapping", "render inputs are not a mapping", UNIFORMS, lambda: [("f", 1.0)]),
    render_case("size zero", "render size out of range", UNIFORMS, lambda: {}, size=(0, 4)),
    render_case("size strings", "render size out of range", UNIFORMS, lambda: {}, size=("8", 4)),
    render_case("size not a pair", "render size is not (width, height)", UNIFORMS, lambda: {}, size=8),
    render_case("evaluation over budget", "is too expensive to render", HEAVY, lambda: {}, size=(256, 256)),
]

CASES: list[Case] = JSON_CASES + NAMES_CASES + CLI_CASES + RENDER_CASES
