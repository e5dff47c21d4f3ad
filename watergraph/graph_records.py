"""Field-by-field validation of the records of a JSON graph file, before any node is built.

:mod:`watergraph.serialize` reads a file in two steps: these checks, then construction. Every
field of every record is checked here for its JSON type and its range, with the rules the DSL
applies to the same values (input names by :func:`watergraph.dsl.inputs.check_input_name`, loop counts
by :data:`watergraph.dsl.MAX_LOOP_COUNT`, wrap modes, builtin names), so that nothing past this
module meets a value of the wrong type. An error names the node (``node #12 'label'``), the field
(``attrs[1]``), the file, and what was expected and found. Every check is linear in the file.

Loop scope (:func:`check_scopes`): a value computed from a loop's parameters lives inside that
loop, so it may reach the rest of the graph only through the loop's ``loop_out`` nodes; a value
may combine parameters of several loops only if those loops are nested. Function parameters are
likewise confined to their function's body.
"""

from __future__ import annotations

import math
from typing import Any

from .errors import GraphStructureError, InputError, LoopError, SerializationError, WatergraphError
from .types import ALL_TYPES, Type, is_type_name, type_by_name

MAX_TEXT = 4096  # longest label, name, doc or file name accepted from a file (characters)
MAX_LOOP_NESTING = 32  # loops inside loops, at most (the cost of the scope check is nodes x nesting)
INT32_MIN, INT32_MAX = -(2**31), 2**31 - 1  # every target's int is a 32-bit two's complement integer
FLOAT32_MAX = 3.4028234663852886e38
WRAP_MODES = ("clamp", "repeat")
ATTR_COUNTS = {
    "const": 1, "uniform": 4, "texture": 4, "builtin": 1, "param": 2, "loop_index": 1, "loop_state": 2,
    "loop_out": 1, "swizzle": 1, "splat": 1, "construct": 1, "matrix": 1, "call": 1,
}


def json_type(value: Any) -> str:
    """The JSON spelling of a parsed value's type, for 'found:' lines."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int):
        return "an integer"
    if isinstance(value, float):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "an array"
    return "an object" if isinstance(value, dict) else type(value).__name__


def shown(value: Any) -> str:
    """A short, single-line rendering of a found value (files may hold huge or hostile values)."""
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


class RecordChecker:
    """Checks the records of one file; ``where`` strings name the node and field for every error."""

    def __init__(self, raw_nodes: list[Any], raw_functions: list[Any], source: str) -> None:
        self.raw_nodes = raw_nodes
        self.raw_functions = raw_functions
        self.source = source
        self.inputs: dict[str, tuple[int, str]] = {}  # input name -> (first node, its settings)

    # --- naming the place of an error ---------------------------------------------------------------

    def node_name(self, index: int) -> str:
        raw = self.raw_nodes[index] if 0 <= index < len(self.raw_nodes) else None
        label = raw.get("label") if isinstance(raw, dict) else None
        op = raw.get("op") if isinstance(raw, dict) else None
        text = f"node #{index}"
        from .ops import OPS

        if isinstance(op, str) and op in OPS:
            text += f" {op}"
        if isinstance(label, str) and label:
            text += f" '{shown(label)[1:-1]}'"
        return text

    def fail(self, index: int | None, field: str, summary: str, expected: str, found: Any,
             kind: type[WatergraphError] = SerializationError) -> None:
        place = self.node_name(index) if index is not None else "graph"
        raise kind(f"{summary} ({place}, field '{field}', in {self.source})", expected=expected,
                   found=found if isinstance(found, str) else shown(found))

    # --- primitive checks ---------------------------------------------------------------------------

    def integer(self, value: Any, index: int | None, field: str, low: int, high: int) -> int:
        if not isinstance(value, int) or isinstance(value, bool):
            self.fail(index, field, "wrong JSON type", f"an integer in {low}..{high}",
                      f"{json_type(value)} {shown(value)}")
        if not low <= value <= high:
            self.fail(index, field, "integer out of range", f"{low}..{high}",
                      str(value) if len(str(value)) <= 40 else f"an integer of {len(str(value))} digits")
        return value

    def ref(self, value: Any, index: int | None, field: str) -> int:
        if not isinstance(value, int) or isinstance(value, bool) or not 0 <= value < len(self.raw_nodes):
            self.fail(index, field, "dangling reference", f"a node id in 0..{len(self.raw_nodes) - 1}",
                      shown(value), GraphStructureError)
        return value

    def refs(self, value: Any, index: int | None, field: str) -> list[int]:
        if not isinstance(value, list):
            self.fail(index, field, "wrong JSON type", "an array of node ids", json_type(value))
        return [self.ref(v, index, f"{field}[{k}]") for k, v in enumerate(value)]

    def text(self, value: Any, index: int | None, field: str, *, optional: bool = False) -> str | None:
        if value is None and optional:
            return None
        if not isinstance(value, str):
            self.fail(index, field, "wrong JSON type", "a string" + (" or null" if optional else ""),
                      f"{json_type(value)} {shown(value)}")
        if len(value) > MAX_TEXT:
            self.fail(index, field, "string too long", f"at most {MAX_TEXT} characters", f"{len(value)} characters")
        if any(0xD800 <= ord(ch) <= 0xDFFF for ch in value):
            self.fail(index, field, "string is not valid Unicode", "text without lone surrogates", shown(value))
        return value

    def number(self, value: Any, index: int | None, field: str, type_: Type) -> Any:
        scalar = type_.scalar
        if scalar == "bool":
            if not isinstance(value, bool):
                self.fail(index, field, "wrong JSON type", f"true or false for a {type_}", shown(value))
            return value
        if isinstance(value, bool) or not isinstance(value, int | float):
            self.fail(index, field, "wrong JSON type", f"a number for a {type_}", f"{json_type(value)} {shown(value)}")
        if scalar == "int":
            if isinstance(value, float):
                self.fail(index, field, "wrong JSON type", f"an integer for a {type_}", shown(value))
            return self.integer(value, index, field, INT32_MIN, INT32_MAX)
        if isinstance(value, int) and abs(value) > FLOAT32_MAX:
            self.fail(index, field, "number out of range", "a finite 32-bit float", f"{len(str(value))} digits")
        number = float(value)
        if not math.isfinite(number) or abs(number) > FLOAT32_MAX:
            self.fail(index, field, "number is not finite", "a finite 32-bit float", shown(value))
        return number

    def components(self, value: Any, index: int, field: str, type_: Type) -> tuple[Any, ...]:
        if not isinstance(value, list):
            self.fail(index, field, "wrong JSON type", f"an array of {type_.components} numbers", json_type(value))
        if len(value) != type_.components:
            self.fail(index, field, "wrong number of components", f"{type_.components} for a {type_}",
                      str(len(value)))
        return tuple(self.number(v, index, f"{field}[{k}]", type_) for k, v in enumerate(value))

    def location(self, value: Any, index: int | None, field: str) -> None:
        if value is None:
            return
        if not (isinstance(value, list) and len(value) == 2):
            self.fail(index, field, "bad source location", "null or [file, line]", shown(value))
        self.text(value[0], index, f"{field}[0]")
        self.integer(value[1], index, f"{field}[1]", 0, INT32_MAX)

    def input_name(self, value: Any, index: int, what: str) -> str:
        from .dsl.inputs import check_input_name

        try:
            check_input_name(value, what)
        except InputError as error:
            self.fail(index, "attrs[0]", f"{error.summary}", error.expected or "", error.found or shown(value))
        return value

    def same_input(self, index: int, name: str, settings: str) -> None:
        """An input declared by several nodes must be declared alike (the DSL's rule; docs may differ)."""
        first = self.inputs.setdefault(name, (index, settings))
        if first[1] != settings:
            self.fail(index, "attrs", f"input '{name}' is declared twice with different settings",
                      f"{first[1]} (as {self.node_name(first[0])})", settings, InputError)

    # --- records ------------------------------------------------------------------------------------

    def node(self, index: int, raw: Any) -> list[int]:
        """Check one node record; returns every node it refers to (operands, loop body, callee)."""
        from .ops import OPS

        if not isinstance(raw, dict):
            self.fail(index, "node", "node is not a JSON object", "an object", json_type(raw))
        if "id" in raw:
            node_id = self.integer(raw["id"], index, "id", 0, len(self.raw_nodes) - 1)
            if node_id < index:
                self.fail(index, "id", "duplicate node id", "each id once, equal to the node's position",
                          f"id {node_id}, already used by node #{node_id}", GraphStructureError)
            if node_id != index:
                self.fail(index, "id", "node id differs from its position in 'nodes'", str(index), str(node_id),
                          GraphStructureError)
        op = raw.get("op")
        if not isinstance(op, str) or op not in OPS:
            self.fail(index, "op", "unknown op", "an op of the op table", shown(op), GraphStructureError)
        type_name = raw.get("type")
        if not isinstance(type_name, str) or not is_type_name(type_name):
            self.fail(index, "type", "unknown type", "a watergraph type name (an array: element[1..128])",
                      shown(type_name))
        type_ = type_by_name(type_name)
        self.text(raw.get("label"), index, "label", optional=True)
        self.location(raw.get("loc"), index, "loc")
        refs = self.refs(raw.get("args", []), index, "args")
        spec = OPS[op]
        if spec.arity is not None and op != "loop" and len(refs) != spec.arity:
            self.fail(index, "args", "wrong number of operands", str(spec.arity), str(len(refs)))
        attrs = raw.get("attrs", [])
        if op == "loop":
            return refs + self.loop_attrs(index, attrs)
        if not isinstance(attrs, list):
            self.fail(index, "attrs", "wrong JSON type", "an array", json_type(attrs))
        expected = ATTR_COUNTS.get(op, 0)
        if op == "texture" and len(attrs) == 3:  # written before textures had `required`: not required
            attrs = [*attrs, False]
        if len(attrs) != expected:
            self.fail(index, "attrs", f"{op} node has the wrong attributes", f"{expected} attribute(s)",
                      f"{len(attrs)}: {shown(attrs)}")
        check = getattr(self, f"attrs_{op}", None)
        if check is not None:
            return refs + (check(index, attrs, type_) or [])
        return refs

    def attrs_const(self, index: int, attrs: list[Any], type_: Type) -> None:
        if type_.kind not in ("scalar", "vector", "matrix"):
            self.fail(index, "type", "constant of a non-value type", "a scalar, vector or matrix type", type_.name)
        self.components(attrs[0], index, "attrs[0]", type_)

    def attrs_uniform(self, index: int, attrs: list[Any], type_: Type) -> None:
        self.input_name(attrs[0], index, "uniform")
        if type_.kind not in ("scalar", "vector", "matrix", "array") or type_.scalar == "bool":
            self.fail(index, "type", "unsupported uniform type", "int, float, vecN, matN or a uniform array",
                      type_.name)
        self.components(attrs[1], index, "attrs[1]", type_)
        self.text(attrs[2], index, "attrs[2]")
        value_range = attrs[3]
        if value_range is not None:
            if not (isinstance(value_range, list) and len(value_range) == 2):
                self.fail(index, "attrs[3]", "bad uniform range", "null or [low, high]", shown(value_range))
            from .types import FLOAT

            low, high = (self.number(v, index, f"attrs[3][{k}]", FLOAT) for k, v in enumerate(value_range))
            if low > high:
                self.fail(index, "attrs[3]", "uniform range is empty", "low <= high", shown(value_range))
        self.same_input(index, attrs[0], f"uniform {type_.name} default {attrs[1]} range {value_range}")

    def attrs_texture(self, index: int, attrs: list[Any], type_: Type) -> None:
        self.input_name(attrs[0], index, "texture")
        if type_.kind != "texture":
            self.fail(index, "type", "texture of a non-texture type", "texture2d or depth2d", type_.name)
        self.text(attrs[1], index, "attrs[1]")
        wrap = attrs[2]
        if wrap not in WRAP_MODES or (wrap == "repeat" and type_.name == "depth2d"):
            self.fail(index, "attrs[2]", "unsupported texture wrap mode", "'clamp', or 'repeat' for a colour texture",
                      f"{shown(wrap)} on a {type_.name} texture", InputError)
        if not isinstance(attrs[3], bool):
            self.fail(index, "attrs[3]", "texture 'required' is not a boolean", "true or false", shown(attrs[3]))
        self.same_input(index, attrs[0], f"texture {type_.name} wrap {wrap} required {attrs[3]}")

    def attrs_builtin(self, index: int, attrs: list[Any], type_: Type) -> None:
        from .builtins import BUILTINS

        name = attrs[0]
        if not isinstance(name, str) or name not in BUILTINS:
            self.fail(index, "attrs[0]", "unknown builtin", ", ".join(BUILTINS), shown(name))
        if BUILTINS[name] != type_:
            self.fail(index, "type", f"builtin '{name}' has the wrong type", str(BUILTINS[name]), type_.name)

    def attrs_param(self, index: int, attrs: list[Any], type_: Type) -> None:
        self.integer(attrs[0], index, "attrs[0]", 0, 255)
        self.text(attrs[1], index, "attrs[1]")

    def attrs_loop_index(self, index: int, attrs: list[Any], type_: Type) -> None:
        self.integer(attrs[0], index, "attrs[0]", 0, len(self.raw_nodes))

    def attrs_loop_state(self, index: int, attrs: list[Any], type_: Type) -> None:
        self.integer(attrs[0], index, "attrs[0]", 0, len(self.raw_nodes))
        self.integer(attrs[1], index, "attrs[1]", 0, 255)

    def attrs_loop_out(self, index: int, attrs: list[Any], type_: Type) -> None:
        self.integer(attrs[0], index, "attrs[0]", 0, 255)

    def attrs_swizzle(self, index: int, attrs: list[Any], type_: Type) -> None:
        indices = attrs[0]
        if not isinstance(indices, list) or not 1 <= len(indices) <= 4:
            self.fail(index, "attrs[0]", "bad swizzle", "an array of 1 to 4 component indices", shown(indices))
        for k, component in enumerate(indices):
            self.integer(component, index, f"attrs[0][{k}]", 0, 3)

    def attrs_splat(self, index: int, attrs: list[Any], type_: Type) -> None:
        self.integer(attrs[0], index, "attrs[0]", 2, 4)

    def attrs_construct(self, index: int, attrs: list[Any], type_: Type) -> None:
        if not isinstance(attrs[0], str) or attrs[0] not in ALL_TYPES or ALL_TYPES[attrs[0]].kind != "vector":
            self.fail(index, "attrs[0]", "bad constructor type", "a vector type name", shown(attrs[0]))

    def attrs_matrix(self, index: int, attrs: list[Any], type_: Type) -> None:
        self.integer(attrs[0], index, "attrs[0]", 2, 4)

    def attrs_call(self, index: int, attrs: list[Any], type_: Type) -> list[int]:
        if not self.raw_functions:
            self.fail(index, "attrs[0]", "call names no function", "a function index (the file has no functions)",
                      shown(attrs[0]))
        callee = self.integer(attrs[0], index, "attrs[0]", 0, len(self.raw_functions) - 1)
        raw = self.raw_functions[callee]
        refs = []
        if isinstance(raw, dict):
            refs = [r for r in [*raw.get("params", []), raw.get("result")]
                    if isinstance(r, int) and not isinstance(r, bool) and 0 <= r < len(self.raw_nodes)]
        return refs

    def loop_attrs(self, index: int, attrs: Any) -> list[int]:
        from .dsl import MAX_LOOP_COUNT

        if not isinstance(attrs, dict):
            self.fail(index, "attrs", "loop attrs is not an object", "an object", json_type(attrs), LoopError)
        count = attrs.get("count")
        if not isinstance(count, int) or isinstance(count, bool):
            self.fail(index, "attrs.count", "loop without a constant bound", f"an integer in 1..{MAX_LOOP_COUNT}",
                      f"{json_type(count)} {shown(count)}", LoopError)
        if not 1 <= count <= MAX_LOOP_COUNT:
            self.fail(index, "attrs.count", "loop bound out of range", f"1..{MAX_LOOP_COUNT} (the DSL's limit)",
                      str(count) if len(str(count)) <= 40 else f"{len(str(count))} digits", LoopError)
        self.integer(attrs.get("loop", index), index, "attrs.loop", 0, len(self.raw_nodes))
        refs = [self.ref(attrs.get("index"), index, "attrs.index")]
        states = self.refs(attrs.get("states", []), index, "attrs.states")
        nexts = self.refs(attrs.get("next", []), index, "attrs.next")
        if not states:
            self.fail(index, "attrs.states", "a loop needs at least one state value", "1 or more", "0", LoopError)
        if len(nexts) != len(states):
            self.fail(index, "attrs.next", "loop next-state count differs from its state count", str(len(states)),
                      str(len(nexts)), LoopError)
        if attrs.get("stop") is not None:
            refs.append(self.ref(attrs["stop"], index, "attrs.stop"))
        labels = attrs.get("labels", [])
        if not isinstance(labels, list) or len(labels) != len(states):
            self.fail(index, "attrs.labels", "loop labels do not match its state",
                      f"an array of {len(states)} strings", shown(labels), LoopError)
        for k, label in enumerate(labels):
            self.text(label, index, f"attrs.labels[{k}]")
        return refs + states + nexts

    def function(self, fn_index: int, raw: Any) -> None:
        place = f"function #{fn_index} in {self.source}"
        if not isinstance(raw, dict):
            raise SerializationError(f"function entry is not a JSON object ({place})", expected="an object",
                                     found=json_type(raw))
        name = raw.get("name")
        if not isinstance(name, str) or not name or len(name) > MAX_TEXT:
            raise SerializationError(f"function without a name ({place}, field 'name')",
                                     expected="a non-empty string", found=shown(name))
        place = f"function #{fn_index} '{shown(name)[1:-1]}' in {self.source}"
        for field in ("params", "result"):
            if field not in raw:
                raise SerializationError(f"function entry lacks '{field}' ({place})", expected="{name, params, result}",
                                         found=shown(sorted(raw)))
        try:
            params = self.refs(raw["params"], None, "params")
            self.ref(raw["result"], None, "result")
            self.text(raw.get("doc"), None, "doc", optional=True)
            self.location(raw.get("loc"), None, "loc")
        except WatergraphError as error:
            raise type(error)(error.summary.replace("(graph,", f"(function #{fn_index} '{shown(name)[1:-1]}',"),
                              expected=error.expected,
                              found=error.found) from None
        for k, param in enumerate(params):
            raw_param = self.raw_nodes[param]
            if not isinstance(raw_param, dict) or raw_param.get("op") != "param":
                raise GraphStructureError(f"function parameter is not a param node ({place}, field 'params[{k}]')",
                                          expected="a param node", found=self.node_name(param))
        if len(set(params)) != len(params):
            raise GraphStructureError(f"function lists a parameter twice ({place}, field 'params')",
                                      expected="distinct param nodes", found=shown(raw["params"]))

    def graph_meta(self, meta: Any) -> None:
        if not isinstance(meta, dict):
            self.fail(None, "graph", "wrong JSON type", "an object", json_type(meta))
        self.text(meta.get("name", "graph"), None, "graph.name")
        self.text(meta.get("doc"), None, "graph.doc", optional=True)
        self.location(meta.get("loc"), None, "graph.loc")
        tolerance = meta.get("tolerance", {})
        if not isinstance(tolerance, dict):
            self.fail(None, "graph.tolerance", "wrong JSON type", "an object", json_type(tolerance))
        from .types import FLOAT

        for key, value in tolerance.items():
            self.number(value, None, f"graph.tolerance.{shown(key)[1:-1]}", FLOAT)


def _union(sets: list[frozenset[int]]) -> frozenset[int]:
    """Union that keeps sharing the common object (most nodes live in one scope)."""
    result: frozenset[int] = frozenset()
    for item in sets:
        if item and item is not result:
            result = item if not result else result | item
    return result


def check_scopes(checker: RecordChecker, order: list[int], output: int) -> None:
    """Loop and function parameters stay inside their body; loops that mix are nested (module doc)."""
    raw_nodes = checker.raw_nodes
    loop_of: dict[int, int] = {}  # loop_index / loop_state record -> its loop record
    loop_ids: dict[int, int] = {}  # the file's loop id -> loop record
    for index, raw in enumerate(raw_nodes):
        if raw["op"] != "loop":
            continue
        attrs = raw["attrs"]
        loop_id = attrs.get("loop", index)
        if loop_id in loop_ids:
            checker.fail(index, "attrs.loop", "two loops share a loop id", "a distinct id per loop",
                         f"{loop_id}, also {checker.node_name(loop_ids[loop_id])}", LoopError)
        loop_ids[loop_id] = index
        keys: set[int] = set()
        for position, param in enumerate([attrs["index"], *attrs.get("states", [])]):
            field = "attrs.index" if position == 0 else f"attrs.states[{position - 1}]"
            raw_param = raw_nodes[param]
            wanted = "loop_index" if position == 0 else "loop_state"
            if raw_param["op"] != wanted:
                checker.fail(index, field, f"loop parameter is not a {wanted} node", f"a {wanted} node",
                             checker.node_name(param), LoopError)
            if param in loop_of:
                checker.fail(index, field, "a loop parameter is claimed by two loops", "one loop per parameter",
                             f"{checker.node_name(param)}, also in {checker.node_name(loop_of[param])}", LoopError)
            if raw_param["attrs"][0] != loop_id:
                checker.fail(param, "attrs[0]", "loop parameter names another loop", f"loop id {loop_id}",
                             str(raw_param["attrs"][0]), LoopError)
            if position:
                key = raw_param["attrs"][1]
                if key in keys:
                    checker.fail(param, "attrs[1]", "two loop states share a key", "distinct keys", str(key),
                                 LoopError)
                keys.add(key)
            loop_of[param] = index
    function_of: dict[int, int] = {}
    for fn_index, raw in enumerate(checker.raw_functions):
        for param in raw["params"]:
            if param in function_of and function_of[param] != fn_index:
                raise GraphStructureError(f"a function parameter is shared by two functions ({checker.node_name(param)}"
                                          f", in {checker.source})", expected="one function per parameter",
                                          found=f"functions #{function_of[param]} and #{fn_index}")
            function_of[param] = fn_index
    for index, raw in enumerate(raw_nodes):
        if raw["op"] in ("loop_index", "loop_state") and index not in loop_of:
            checker.fail(index, "attrs[0]", "loop parameter belongs to no loop", "a node listed by a loop's "
                         "'index' or 'states'", checker.node_name(index), LoopError)
        if raw["op"] == "param" and index not in function_of:
            checker.fail(index, "op", "function parameter belongs to no function", "a node listed by a "
                         "function's 'params'", checker.node_name(index), GraphStructureError)

    empty: frozenset[int] = frozenset()
    loops = [empty] * len(raw_nodes)  # the loops whose parameters each value depends on
    functions = [empty] * len(raw_nodes)  # likewise for function parameters
    for index in order:
        raw = raw_nodes[index]
        op = raw["op"]
        args = raw.get("args", [])
        if op in ("loop_index", "loop_state"):
            loops[index] = frozenset({loop_of[index]})
            continue
        if op == "param":
            functions[index] = frozenset({function_of[index]})
            continue
        inner = _union([loops[a] for a in args])
        fns = _union([functions[a] for a in args])
        if op == "loop":
            if index in inner:
                checker.fail(index, "args", "a loop's initial value reads the loop's own state",
                             "initial values computed outside the loop", checker.node_name(index), LoopError)
            attrs = raw["attrs"]
            roots = [*attrs["next"], *([attrs["stop"]] if attrs.get("stop") is not None else [])]
            inner = _union([inner, *(loops[r] for r in roots)]) - {index}
            fns = _union([fns, *(functions[r] for r in roots)])
            if len(inner) >= MAX_LOOP_NESTING:
                checker.fail(index, "attrs", "loops nested too deeply", f"at most {MAX_LOOP_NESTING} levels",
                             f"{len(inner) + 1} levels", LoopError)
        loops[index] = inner
        functions[index] = fns
    for index in order:
        scope = loops[index]
        if len(scope) > 1:
            innermost = max(scope, key=lambda loop: len(loops[loop]))
            if not scope - {innermost} <= loops[innermost]:
                other = min(scope - {innermost} - loops[innermost])
                checker.fail(index, "args", "a value crosses loop scopes: it combines the state of two loops that "
                             "are not nested", "values of one loop and the loops around it",
                             f"{checker.node_name(innermost)} and {checker.node_name(other)}", LoopError)
    for fn_index, raw in enumerate(checker.raw_functions):
        result = raw["result"]
        if loops[result]:
            checker.fail(result, "result", f"function #{fn_index} returns a value from inside a loop",
                         "a loop's result (a loop_out node)", checker.node_name(min(loops[result])), LoopError)
        if functions[result] - {fn_index}:
            checker.fail(result, "result", f"function #{fn_index} returns a value of another function's parameters",
                         "a value computed from its own parameters",
                         f"function #{min(functions[result] - {fn_index})}", GraphStructureError)
    if loops[output]:
        checker.fail(output, "output", "the graph output reads a loop's state from outside the loop",
                     "a loop's result (a loop_out node)", checker.node_name(min(loops[output])), LoopError)
    if functions[output]:
        checker.fail(output, "output", "the graph output reads a function's parameter from outside the function",
                     "a call of the function", f"function #{min(functions[output])}", GraphStructureError)
