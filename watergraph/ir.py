"""The graph IR: typed nodes that record their label and the user's source line.

A graph is a DAG of :class:`Node`. Three structures extend the plain DAG:

* a :class:`Function` is a separately traced body, called through ``call`` nodes and emitted once;
* a ``loop`` node owns a :class:`LoopBody` whose parameter nodes (``loop_index``, ``loop_state``)
  are leaves; body nodes may also refer to values from outside the loop (free variables);
* input nodes (``uniform``, ``texture``, ``builtin``) are global and may appear anywhere.

Nodes are immutable after construction. Passes build new nodes rather than editing old ones.
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from types import FrameType
from typing import Any

from .errors import GraphStructureError, SourceLocation
from .provenance import internal_code_prefixes, source_name
from .types import FLOAT, Type

_INTERNAL_PREFIXES = internal_code_prefixes()  # frames there are skipped when looking for the user's line


def display_path(path: str) -> str:
    """A path as shown to people and written into emitted code: relative and the same from any
    machine or install location (the rule is in :mod:`watergraph.provenance`)."""
    return source_name(path)


class _Overrides(threading.local):
    """The locations :func:`located_at` imposes, per thread (like the tracing scopes)."""

    def __init__(self) -> None:
        self.stack: list[SourceLocation] = []


_location_override = _Overrides()


@contextlib.contextmanager
def located_at(location: SourceLocation) -> Iterator[None]:
    """Attribute every node built inside the block to ``location`` (the GLSL importer uses this so
    nodes point at the GLSL line that made them, not at the Python that imported it)."""
    _location_override.stack.append(location)
    try:
        yield
    finally:
        _location_override.stack.pop()


# Per code object: None for watergraph's own code (skip the frame), else the display path of its
# file. Computing a display path (abspath + relpath) costs ~20 us, which at one node per traced
# operation was most of the tracing time; a code object's file never changes, so it is done once.
# Only a relative file name (a module found through a relative sys.path entry) names a different
# file after a change of working directory: its code objects are not kept, so no traced node asks
# the system for the working directory (os.getcwd per node was a tenth of the tracing time).
# Keyed by id(code), with the code object kept in the entry so that its id cannot be reused:
# hashing a code object hashes its constants and names, every time.
_code_paths: dict[int, tuple[Any, str | None]] = {}
_locations: dict[tuple[str, int], SourceLocation] = {}


def _display_path_of(code: Any) -> str | None:
    filename = code.co_filename
    if filename.startswith(_INTERNAL_PREFIXES) or filename.startswith("<frozen"):
        path = None
    else:
        path = display_path(filename)
    if os.path.isabs(filename) or path is None or path.startswith("<"):
        _code_paths[id(code)] = (code, path)
    return path


def user_location(skip: int = 1) -> SourceLocation | None:
    """The first stack frame outside the watergraph package: the user's file and line.

    Called once per traced node, so it only walks frames and looks things up: each code object's
    display path is computed once, and equal locations share one object.
    """
    overrides = _location_override.stack
    if overrides:
        return overrides[-1]
    frame: FrameType | None = sys._getframe(skip)
    code_paths = _code_paths
    while frame is not None:
        code = frame.f_code
        entry = code_paths.get(id(code))
        path = entry[1] if entry is not None else _display_path_of(code)
        if path is not None:
            key = (path, frame.f_lineno)
            location = _locations.get(key)
            if location is None:
                location = _locations[key] = SourceLocation(path, frame.f_lineno)
            return location
        frame = frame.f_back
    return None


@dataclass(frozen=True, slots=True)
class InlinedLocation(SourceLocation):
    """The source line of a node that the inlining pass copied out of a function's body.

    It prints (and reads in errors) as the plain ``file:line`` of that body line; emitters use
    ``function`` and ``function_loc`` to write a provenance comment where inlined code starts.
    """

    function: str = ""
    function_loc: SourceLocation | None = None


class Node:
    """One operation in the graph. ``attrs`` holds the op's compile-time parameters (hashable)."""

    # ``_visit`` and ``_note`` are scratch space for the compiler's walks (see :func:`new_mark`); a
    # ninth slot would not fit the object in its allocator size class, an eighth does.
    __slots__ = ("_note", "_visit", "args", "attrs", "label", "loc", "op", "type")

    def __init__(
        self,
        op: str,
        args: tuple[Node, ...],
        attrs: tuple[Any, ...],
        type: Type,
        label: str | None = None,
        loc: SourceLocation | None = None,
    ) -> None:
        self.op = op
        self.args = args
        self.attrs = attrs
        self.type = type
        self.label = label
        self.loc = loc
        self._visit = 0
        self._note: Any = None

    def __repr__(self) -> str:
        label = f" '{self.label}'" if self.label else ""
        return f"<Node {self.op}{label}: {self.type}>"

    @property
    def loop_body(self) -> LoopBody:
        assert self.op == "loop"
        return self.attrs[1]

    @property
    def function(self) -> Function:
        assert self.op == "call"
        return self.attrs[0]


@dataclass(eq=False)
class LoopBody:
    """The body of a bounded loop: parameters (leaves) and the nodes computing the next state.

    Semantics, shared by every backend: ``state = init; for i in range(count): state = next(i, state);
    if stop(i, state): break``. ``stop`` sees the state *after* the iteration's update.
    """

    loop_id: int
    index: Node
    states: tuple[Node, ...]
    next_states: tuple[Node, ...]
    stop: Node | None
    state_labels: tuple[str, ...]

    def roots(self) -> tuple[Node, ...]:
        return self.next_states + ((self.stop,) if self.stop is not None else ())


@dataclass(eq=False)
class Function:
    """A typed, reusable shader function, emitted once per target however often it is called."""

    name: str
    params: tuple[Node, ...]
    param_names: tuple[str, ...]
    result: Node
    loc: SourceLocation | None
    doc: str | None = None

    @property
    def return_type(self) -> Type:
        return self.result.type

    @property
    def param_types(self) -> tuple[Type, ...]:
        return tuple(p.type for p in self.params)


@dataclass(eq=False)
class Graph:
    """A whole shader: one output node (the fragment colour) plus its metadata."""

    name: str
    output: Node
    doc: str | None = None
    loc: SourceLocation | None = None
    traced_node_count: int = 0
    tolerance: dict[str, float] = field(default_factory=dict)
    _walk: tuple[list[Node], list[Node], list[Function]] | None = field(default=None, init=False, repr=False)

    def nodes(self) -> list[Node]:
        """Every node reachable from the output, operands before users (deterministic order)."""
        return topological_order([self.output])

    def reachable(self) -> tuple[list[Node], list[Node], list[Function]]:
        """``nodes_and_functions([output])`` and its first part, the main body's own order.

        Walked once per graph and kept: nodes never change after construction, and a pass that
        edits nothing returns its input graph, so the passes after it (stages, typecheck, inline,
        the rewrites, schedule) share one walk instead of each making its own. Read-only lists.
        """
        if self._walk is None:
            main = topological_order([self.output])
            nodes, functions = _add_function_bodies(main)
            self._walk = (nodes, main, functions)
        # Both lists are kept, not sliced per call: a slice of 100k nodes touches every node's
        # reference count twice (made, then dropped), a further sweep of the heap per pass.
        return self._walk

    def adopt_main_order(self, main: list[Node], calls: bool = True) -> None:
        """Take ``main`` as ``topological_order([output])`` without walking the main body again (a
        pass that rebuilt the graph in that order already holds it); function bodies are walked.
        ``calls=False``: the caller saw every node of ``main`` and no call among them, so no body is
        looked for (a further sweep of the nodes)."""
        if not calls:
            self._walk = (main, main, [])
            return
        nodes, functions = _add_function_bodies(main)
        self._walk = (nodes, main, functions)

    def functions(self) -> list[Function]:
        """Every function the graph calls, callees before callers, in first-use order."""
        return functions_in_order([self.output])


def operands(node: Node) -> tuple[Node, ...]:
    """The nodes a node depends on; for a loop also its parameters and body roots (all before it)."""
    if node.op == "loop":
        body = node.loop_body
        return (*node.args, body.index, *body.states, *body.roots())
    return node.args


_walks = [0]

WALKS = threading.RLock()
"""Held by every walk (:func:`topological_order`) and by every pass that keeps notes on the nodes
(the rewrites, the scheduler, :func:`~watergraph.passes.compile_graph` as a whole). Marks and notes
live on the nodes, which two graphs, or two threads compiling one graph, may share: two walks over
the same nodes at once corrupted each other (four threads compiling one 3,000-node graph: 11 of 12
compiles raised AttributeError). Python runs one thread's passes at a time anyway, so holding it
costs no parallelism; it is re-entrant, so a pass may walk."""


def new_mark() -> int:
    """A mark no node carries yet, for a pass that keeps a per-node note on the nodes themselves.

    The pass sets ``node._visit = mark`` and ``node._note = value``; a note counts only while
    ``node._visit == mark``, so any later walk over the node (which rewrites ``_visit``) voids it:
    notes live from their writing until the next walk, and a pass using them must finish before any
    other pass or walk sees the same nodes. Reading a note is one attribute of a node the pass reads
    anyway, where a dict keyed by node is one more scattered probe per lookup (on 100k-node graphs,
    the difference between a table that fits the cache and one that does not).
    """
    _walks[0] += 1
    return _walks[0]


def topological_order(roots: list[Node], on_cycle: Callable[[list[Node]], None] | None = None) -> list[Node]:
    """Iterative post-order DFS (no recursion limit), operands in argument order.

    Graphs built by tracing cannot contain cycles; graphs loaded from JSON are checked on load, so
    a cycle found here is a compiler bug unless ``on_cycle`` handles it.
    """
    with WALKS:
        return _topological_order(roots, on_cycle)


def _topological_order(roots: list[Node], on_cycle: Callable[[list[Node]], None] | None) -> list[Node]:
    return list(post_order(roots, on_cycle))


def post_order(roots: list[Node], on_cycle: Callable[[list[Node]], None] | None = None,
               walk: int | None = None) -> Iterator[Node]:
    """:func:`topological_order`'s walk, yielding each node as it finishes (after its operands), for
    a pass that works on a node while the walk still has it in the cache
    (``passes.rewrite.merge_while_walking``). The caller holds :data:`WALKS`.

    ``walk``: the mark to walk with (default: a new one). A node is marked ``walk`` while on the
    stack and ``-walk`` once finished, which the walk writes after the node's turn: so the caller may
    mark a yielded node ``-walk`` itself, and keep a note on it (see :func:`new_mark`), never another
    mark."""
    # Marks live on the nodes (this walk's number: on the stack; its negation: done) rather than in
    # a dict keyed by id: the node is read anyway, and on 100k-node graphs the dict's scattered
    # lookups were the walk's main cost (it grew ~28x from 10k to 100k nodes, not 10x).
    if walk is None:
        _walks[0] += 1
        walk = _walks[0]
    done = -walk
    for root in roots:
        if root._visit == done:
            continue
        stack: list[tuple[Node, Iterator[Node]]] = [(root, iter(operands(root)))]
        root._visit = walk
        while stack:
            node, children = stack[-1]
            for child in children:
                mark = child._visit
                if mark != walk and mark != done:
                    child._visit = walk
                    stack.append((child, iter(operands(child))))
                    break
                if mark == walk:
                    cycle = [entry[0] for entry in stack[next(i for i, e in enumerate(stack) if e[0] is child) :]]
                    if on_cycle is not None:
                        on_cycle(cycle)
                    raise GraphStructureError("cycle in graph", op=child.op, label=child.label, location=child.loc)
            else:
                stack.pop()
                yield node
                node._visit = done


def nodes_and_functions(roots: list[Node]) -> tuple[list[Node], list[Function]]:
    """One traversal: every node reachable from ``roots`` and through the functions they call
    (main body first), and those functions, callees before callers."""
    return _add_function_bodies(topological_order(roots))


def _add_function_bodies(main: list[Node]) -> tuple[list[Node], list[Function]]:
    """``main`` and the bodies of the functions it calls (``main`` itself, not a copy, if none)."""
    functions: list[Function] = []
    seen: set[int] = set()
    bodies: list[Node] = []

    def visit(order: list[Node]) -> None:
        for node in order:
            if node.op == "call" and id(node.function) not in seen:
                function = node.function
                seen.add(id(function))
                body = topological_order([function.result])
                bodies.extend(body)
                visit(body)
                functions.append(function)

    visit(main)
    return (main + bodies if bodies else main), functions


def functions_in_order(roots: list[Node]) -> list[Function]:
    """Functions reachable from ``roots``, each after the functions it calls."""
    result: list[Function] = []
    seen: set[int] = set()

    def visit(roots_: list[Node]) -> None:
        for node in topological_order(roots_):
            if node.op == "call":
                function = node.function
                if id(function) not in seen:
                    seen.add(id(function))
                    visit([function.result])
                    result.append(function)

    visit(roots)
    return result


def bundle_roots(roots: list[Node], carrier: str, prefix: str) -> Node:
    """One node standing for several roots, for the passes, which take one: a ``call`` whose
    arguments are ``roots`` of a function ``carrier`` (parameters ``<prefix>0``, ...) that returns a
    constant nobody reads. Every pass already rewrites call arguments, so the roots come out of the
    passes as the call's arguments, optimised together (a value two roots share is merged once);
    the caller takes them out again and the carrier never reaches a Program's code."""
    params = tuple(Node("param", (), (i, f"{prefix}{i}"), r.type, f"{prefix}{i}", None) for i, r in enumerate(roots))
    function = Function(carrier, params, tuple(p.label or "" for p in params),
                        Node("const", (), ((0.0,),), FLOAT, None, None), None)
    return Node("call", tuple(roots), (function,), FLOAT, None, None)


STAGE_PIN = "stage_pin"
"""The op of a ``wg.per_vertex`` / ``wg.per_fragment`` pin (attrs: the stage). Only the stage pass
reads it, and removes it: no other pass, backend or file format ever sees one."""


@dataclass(eq=False)
class Material:
    """A shader with stages: a displaced ``position`` and optional ``normal`` per vertex, a ``color``
    per fragment. Position and normal are in object (model) space, as three.js's ``positionNode``;
    the colour is RGBA (vec4) like a :class:`Graph`'s output."""

    name: str
    position: Node
    normal: Node | None
    color: Node
    doc: str | None = None
    loc: SourceLocation | None = None
    traced_node_count: int = 0
    tolerance: dict[str, float] = field(default_factory=dict)
