"""Any node as the output: a graph whose colour is one intermediate value, to see it on any backend.

A probe is a rewrite of the graph's root, not a backend feature: :func:`probe` returns a graph (or a
material) whose fragment colour encodes the selected node, so every backend shows it with no code of
its own, and the NumPy reference's probe is what the GPUs' probes are compared against.

Selecting the node (``selector``):

* a **label** (``.named("height")``): the node of the traced graph carrying it. Labels are read on
  the graph as traced, before any pass, so a label that CSE would later move to a twin (see
  ``passes/cse.py``) is found all the same (the twin is the same value). A label used on several
  nodes is an error listing each with its source line: a probe that picked one silently would show
  a value the user may not have meant. A label inside a ``@wg.function`` body is found by inlining
  the functions that hold it (the call sites' copies keep the body's labels); a function called
  from two sites gives two copies, and so the same several-matches error.
* ``"FILE:LINE"`` (``"waves.py:42"``): the value that source line computes, i.e. the node of that line
  that no other node of the line reads (``a * 2 + 1`` on one line: the sum). ``FILE`` matches the
  node's file by its trailing path components. Two such results on one line: an error listing them.

A node inside a loop body (it depends on the loop's index or state) has no single value per pixel,
and is refused; a matrix, array or texture has no colour and is refused with what to probe instead.

Encoding into the vec4 colour (alpha is always 1, so no blending or premultiplication touches it):

==========  ==========================  =====================================================
type        colour                      notes
==========  ==========================  =====================================================
float       (v, v, v, 1)                grey, every channel the value
vec2        (x, y, 0, 1)
vec3        (x, y, z, 1)
vec4        (x, y, z, w)                as is: alpha is the value's w
bool        (b, b, b, 1)                1.0 for true, 0.0 for false
int / uint  (float(v), ..., 1)          converted as ``wg.to_float`` does (exact below 2^24)
ivecN/uvecN float components, as vecN
==========  ==========================  =====================================================

The values are as-is, not clamped or mapped: every harness backend renders to a float32 target
(moderngl and wgpu read back ``f4``; Chromium WebGPU and three.js render to rgba32float / FloatType;
raw WebGL2 does where ``EXT_color_buffer_float`` exists, as under SwiftShader). Only WebGL2 without
that extension falls back to RGBA8, where a probe reads back clamped to 0..1 in steps of 1/255.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..errors import SourceLocation, WatergraphError
from ..ir import Graph, Material, Node, nodes_and_functions, topological_order
from ..program import Program
from ..types import FLOAT, VEC3, VEC4, vector_of
from .inline import inline_where


class ProbeError(WatergraphError):
    """A probe selector that names no node, several, or a value that has no colour."""


_LOOP_PARAMETERS = frozenset({"loop_index", "loop_state"})
_LISTED = 40  # labels named in an "unknown label" message, at most


def probe(graph: Graph | Material, selector: str) -> Graph | Material:
    """``graph`` with its colour replaced by the encoding of the node ``selector`` names (module doc)."""
    if not isinstance(selector, str) or not selector:
        raise ProbeError("a probe selector must be a label or FILE:LINE", expected="a non-empty string",
                         found=repr(selector))
    roots = _roots(graph)
    node = _select(roots, selector)
    if node is None:  # not in the main body: a function's body holds it, or nothing does
        inlined = inline_where(roots, lambda function: _holds(function.result, selector))
        node = _select(inlined, selector)
        if node is None:
            raise _unknown(roots, selector)
    color = encode(node)
    if isinstance(graph, Material):
        return Material(graph.name, graph.position, graph.normal, color, graph.doc, graph.loc,
                        graph.traced_node_count, dict(graph.tolerance))
    return Graph(graph.name, color, graph.doc, graph.loc, graph.traced_node_count, dict(graph.tolerance))


def probed(graph: Graph | Material | Program, selector: str | None, inputs: Any = None) -> tuple[Program, Any]:
    """``graph`` compiled, probed at ``selector`` first unless it is None, and ``inputs`` for it.

    What evaluate and render take: a compiled Program has lost its labels' nodes, so it cannot be
    probed. A probe reads fewer inputs than its graph, and the renderers refuse an input a program
    does not declare; so a mapping of inputs loses those the graph declares and the probe does not
    read (the caller's inputs for the whole graph work for any of its probes), while a name the
    graph does not declare either stays, to be refused as a typo. Other ``inputs`` pass as they are.
    """
    from . import compile_graph

    if selector is None:
        return (graph if isinstance(graph, Program) else compile_graph(graph)), inputs
    if isinstance(graph, Program):
        raise ProbeError(f"a compiled Program ('{graph.name}') cannot be probed", expected="the Graph or Material",
                         found="a Program", hint="pass the graph itself with node=...")
    program = compile_graph(probe(graph, selector))
    if isinstance(inputs, Mapping):
        unread = unread_inputs(graph, program)
        inputs = {name: value for name, value in inputs.items() if name not in unread}
    return program, inputs


def unread_inputs(graph: Graph | Material, program: Program) -> set[str]:
    """The uniforms and textures ``graph`` declares (function bodies included) that ``program``,
    a probe of it, does not read."""
    nodes, _ = nodes_and_functions(_roots(graph))
    declared = {node.attrs[0] for node in nodes if node.op in ("uniform", "texture")}
    return declared - {u.name for u in program.uniforms} - {t.name for t in program.textures}


def encode(node: Node) -> Node:
    """The vec4 colour that shows ``node``'s value (the table in the module doc)."""
    type_ = node.type
    if type_.kind not in ("scalar", "vector"):
        hint = {"matrix": "probe a column (m[0]) or a product with a vector",
                "array": "probe one element (a[i])"}.get(type_.kind, "probe a value read from it")
        raise ProbeError(f"a {type_} has no colour to probe", op=node.op, label=node.label, location=node.loc,
                         expected="a float, int, uint or bool scalar or vector", found=str(type_), hint=hint)
    value = node
    if type_.scalar != "float":
        value = Node("to_float", (node,), (), vector_of("float", type_.size), None, node.loc)
    one = _const(1.0)
    if type_.size == 1:
        grey = Node("splat", (value,), (3,), VEC3, None, node.loc)
        return Node("construct", (grey, one), ("vec4",), VEC4, None, node.loc)
    if type_.size == 2:
        return Node("construct", (value, _const(0.0), one), ("vec4",), VEC4, None, node.loc)
    if type_.size == 3:
        return Node("construct", (value, one), ("vec4",), VEC4, None, node.loc)
    return value


def _const(value: float) -> Node:
    return Node("const", (), ((value,),), FLOAT, None, None)


def _roots(graph: Graph | Material) -> list[Node]:
    if isinstance(graph, Material):
        return [n for n in (graph.position, graph.normal, graph.color) if n is not None]
    return [graph.output]


def _select(roots: list[Node], selector: str) -> Node | None:
    """The one node of the main body (not function bodies) that ``selector`` names, None if none."""
    order = topological_order(roots)
    in_loop = _in_loop_bodies(order)
    line = _file_line(selector)
    if line is None:
        matches = [n for n in order if n.label == selector]
        what = f"label '{selector}'"
    else:
        on_line = [n for n in order if n.loc is not None and _same_line(n.loc, *line)]
        read = {id(arg) for n in on_line for arg in n.args}
        matches = [n for n in on_line if id(n) not in read]
        what = f"source line {selector}"
    if not matches:
        return None
    outside = [n for n in matches if id(n) not in in_loop]
    if not outside:
        node = matches[0]
        raise ProbeError(f"{what} is inside a loop body: it has a value per iteration, not per pixel",
                         op=node.op, label=node.label, location=node.loc,
                         expected="a node outside wg.loop's body", found="a node reading the loop's index or state",
                         hint="probe the loop's result, or carry the value out as a loop state")
    if len(outside) > 1:
        listed = "; ".join(f"'{n.op}' {n.type}" + (f" '{n.label}'" if n.label else "") + f" at {n.loc}"
                           for n in outside)
        raise ProbeError(f"{what} names {len(outside)} nodes", expected="exactly one node", found=listed,
                         hint="give the value you mean a label of its own (.named(...)); a function called "
                              "from several places has a copy of its body per call")
    return outside[0]


def _in_loop_bodies(order: list[Node]) -> set[int]:
    """Ids of the nodes that read a loop's index or state (directly or not): loop body values."""
    inside: set[int] = set()
    for node in order:  # operands come first, so one sweep sees every operand's verdict
        if node.op in _LOOP_PARAMETERS or (node.op != "loop" and any(id(a) in inside for a in node.args)):
            inside.add(id(node))
    return inside


def _file_line(selector: str) -> tuple[str, int] | None:
    """``("waves.py", 42)`` for ``"waves.py:42"``; None for a label."""
    path, colon, line = selector.rpartition(":")
    if not colon or not path or not line.isdigit():
        return None
    return path.replace("\\", "/"), int(line)


def _same_line(loc: SourceLocation, path: str, line: int) -> bool:
    if loc.line != line:
        return False
    file = loc.file.replace("\\", "/")
    return file == path or file.endswith("/" + path.lstrip("./"))


def _holds(root: Node, selector: str) -> bool:
    """Whether a function body (its callees' bodies included) has a node the selector could name."""
    line = _file_line(selector)
    for node in topological_order([root]):
        if node.op == "call" and _holds(node.function.result, selector):
            return True
        if (node.label == selector if line is None else node.loc is not None and _same_line(node.loc, *line)):
            return True
    return False


def _unknown(roots: list[Node], selector: str) -> ProbeError:
    """The error for a selector that names nothing: every label there is, with where it is made.
    A function's parameter is named apart: inlining binds it to each call's argument, so it is no
    node of its own (the argument, at the call, is)."""
    seen: dict[str, str] = {}
    pending = [roots]
    visited: set[int] = set()
    while pending:  # the main body, then every function body
        for node in topological_order(pending.pop()):
            if node.op == "call" and id(node.function) not in visited:
                function = node.function
                visited.add(id(function))
                pending.append([function.result])
                if selector in function.param_names:
                    return ProbeError(f"'{selector}' is a parameter of @wg.function '{function.name}', not a node",
                                      label=selector, location=function.loc, expected="a node's label or FILE:LINE",
                                      found=f"a parameter of {function.name}",
                                      hint=f"probe the argument given to {function.name} at its call")
            if node.label is not None and node.label not in seen and node.op != "param":
                seen[node.label] = str(node.loc) if node.loc is not None else "no source line"
    labels = ", ".join(f"{label} ({where})" for label, where in list(seen.items())[:_LISTED])
    if len(seen) > _LISTED:
        labels += f", and {len(seen) - _LISTED} more"
    kind = "source line" if _file_line(selector) is not None else "label"
    return ProbeError(f"no node has the {kind} '{selector}'", expected="one of the graph's labels, or FILE:LINE",
                      found=labels or "the graph has no labelled node",
                      hint="label a value with .named('...') to probe it")
