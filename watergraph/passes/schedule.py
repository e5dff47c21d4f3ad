"""Scheduling: turn the DAG into a linear :class:`~watergraph.program.Program`.

Which values become named temporaries (everything else is inlined where it is used):

* a value used more than once (naga's rule), and every texture read;
* a value the user labelled with ``.named()``;
* a value computed outside a loop but read inside it (hoisted: computed once, not per iteration);
* a loop's next-state values and stop condition (so the state updates are hazard-free); a next
  state or stop that *is* one of the loop's states (a swap) is copied at the end of the body;
* a value whose inlined expression would nest deeper than :data:`MAX_INLINE_DEPTH` (readability,
  and bounded recursion in every printer).

Placement: a node lives in the innermost loop whose parameters it depends on; anything a loop
does not depend on is computed before the loop. Statement order follows a deterministic
operands-first walk, so the same graph always gives the same program.
"""

from __future__ import annotations

from ..errors import GraphStructureError
from ..ir import WALKS, Function, Graph, Node, new_mark, operands, topological_order
from ..program import (
    Expr,
    FunctionDef,
    Let,
    LoopStmt,
    Program,
    Stmt,
    Temp,
    TextureInput,
    UniformInput,
    make_stage,
    read_facts,
)

MAX_INLINE_DEPTH = 10
_BAKED = -1  # a node's note while it is being scheduled: its use count, then its inline depth or this
TEXTURE_READS = frozenset({"sample", "sample_level", "load"})
_NEVER_BAKED = frozenset({"const", "uniform", "texture", "builtin", "param", "loop_index", "loop_state",
                          "loop_out", "loop", "varying"})
_FALLBACK_NAMES = {
    "sample": "texel",
    "sample_level": "texel",
    "load": "texel",
    "dot": "d",
    "length": "len",
    "normalize": "dir",
    "view_from_depth": "view_pos",
    "mix": "blend",
    "select": "choice",
}


class _Scheduler:
    """Schedules one body (the graph's main or one function) into statements."""

    def __init__(self, roots: list[Node], params: dict[int, Temp], functions: dict[int, FunctionDef],
                 order: list[Node] | None = None) -> None:
        self.roots = roots
        self.order = topological_order(roots) if order is None else order
        self.params = params
        self.functions = functions
        self.loops: dict[int, Node] = {}
        # What every node needs while its body is scheduled (its use count, then its inline depth or
        # _BAKED, then its Expr) is its note (ir.new_mark): count_uses, choose_baked and build run
        # back to back with no walk between them. The other facts are keyed by the node itself, not
        # id(node): nodes hash by identity in C and compare by ``is`` (no separately allocated int key).
        self.mark = 0
        self.home: dict[Node, int | None] = {}  # node -> loop id of its block (absent or None: top level)
        self.depth: dict[int | None, int] = {None: 0}
        self.used_deeper: set[Node] = set()
        self.temps: dict[int, Temp] = {}
        self.state_temps: dict[tuple[int, int], Temp] = {}
        self.index_temps: dict[int, Temp] = {}
        self.exprs: dict[Node, Expr] | None = None  # the roots' expressions, once built
        self.loop_roles: dict[Node, str] = {}

    def place(self) -> None:
        """Home of each node: the innermost loop whose parameters it reaches (None: top level).

        First the set of loops each node depends on (a loop node excludes itself), then each loop's
        depth is the number of loops it depends on, and a node's home is its deepest such loop.
        Without a loop every node is at top level: nothing is recorded (most graphs, and the
        per-node sets and dicts here were a fifth of the scheduling time on 100k-node graphs).
        """
        if not any(node.op == "loop" for node in self.order):
            return
        empty: frozenset[int] = frozenset()
        reached: dict[Node, frozenset[int]] = {}
        for node in self.order:
            if node.op in ("loop_index", "loop_state"):
                reached[node] = frozenset((node.attrs[0],))
                continue
            sets = [reached[a] for a in operands(node)]
            union = empty
            for item in sets:
                if item:
                    union = union | item
            if node.op == "loop":
                loop_id = node.loop_body.loop_id
                self.loops[loop_id] = node
                union = union - {loop_id}
                self.depth[loop_id] = len(union) + 1
            reached[node] = union
        for node in self.order:
            loops = reached[node]
            if loops:
                self.home[node] = max(loops, key=lambda lid: self.depth[lid])

    def count_uses(self) -> None:
        """Each node's note: how many times this body reads it as an operand (unmarked: none)."""
        mark = self.mark = new_mark()
        if not self.loops:  # one block: nothing is used deeper than it is computed
            for node in self.order:
                for arg in node.args:
                    if arg._visit == mark:
                        arg._note += 1
                    else:
                        arg._visit = mark
                        arg._note = 1
            return
        home = self.home
        for node in self.order:
            user_home = home.get(node)
            if node.op == "loop":
                loop_id = node.loop_body.loop_id
                pairs = [(a, user_home) for a in node.args] + [(r, loop_id) for r in node.loop_body.roots()]
            else:
                pairs = [(a, user_home) for a in operands(node)]
            for arg, where in pairs:
                if arg._visit == mark:
                    arg._note += 1
                else:
                    arg._visit = mark
                    arg._note = 1
                if self.depth[where] > self.depth[home.get(arg)]:
                    self.used_deeper.add(arg)

    def uses(self, node: Node) -> int:
        """How many times this body reads ``node``: valid between count_uses and choose_baked."""
        return node._note if node._visit == self.mark else 0

    def bake(self, node: Node) -> None:
        """Make ``node`` a named temporary: valid after choose_baked, before build."""
        node._note = _BAKED

    def choose_baked(self) -> None:
        """Each node's note becomes its inline depth, or _BAKED for a named temporary."""
        loop_roots: set[Node] = set()
        for loop in self.loops.values():
            loop_id = loop.loop_body.loop_id
            for root in loop.loop_body.roots():
                if self.home.get(root) == loop_id:
                    loop_roots.add(root)
        self.loop_roles = {}
        for loop in self.loops.values():
            body = loop.loop_body
            for nxt, label in zip(body.next_states, body.state_labels, strict=True):
                self.loop_roles.setdefault(nxt, f"{label}_next")
            if body.stop is not None:
                self.loop_roles.setdefault(body.stop, "stop")
        mark, used_deeper = self.mark, self.used_deeper
        for node in self.order:
            op = node.op
            if node._visit != mark:  # read by nothing in this body: a root
                node._visit = mark
                node._note = 0
            if op in _NEVER_BAKED:
                node._note = 0
                continue
            if (
                node._note > 1
                or op in TEXTURE_READS
                or node.label is not None
                or node in used_deeper
                or node in loop_roots
            ):
                node._note = _BAKED
                continue
            depth = 0
            for arg in node.args:
                arg_depth = arg._note  # an operand is scheduled first: its note is its depth
                if arg_depth > depth:
                    depth = arg_depth
            depth += 1
            node._note = _BAKED if depth > MAX_INLINE_DEPTH else depth

    def expr(self, node: Node) -> Expr:
        """``node``'s expression: any node's while build runs, a root's after."""
        return node._note if self.exprs is None else self.exprs[node]

    def build(self) -> list[Stmt]:
        self.place()
        self.count_uses()
        self.choose_baked()
        blocks: dict[int | None, list[Stmt]] = {None: []}
        home = self.home
        # each node's note becomes its Expr (its operands' notes already are theirs)
        for node in self.order:
            op = node.op
            if op == "param":
                node._note = Expr.ref(self.params[id(node)])
            elif op == "loop_index":
                temp = self.index_temps.setdefault(node.attrs[0], Temp(node.type, "i", "index", "i"))
                node._note = Expr.ref(temp)
            elif op == "loop_state":
                temp = self.state_temps.setdefault(
                    (node.attrs[0], node.attrs[1]), Temp(node.type, node.label, "state", "state")
                )
                node._note = Expr.ref(temp)
            elif op == "loop":
                blocks.setdefault(home.get(node), []).append(self.loop_stmt(node, blocks))
            elif op == "loop_out":
                loop = node.args[0]
                temp = self.state_temps.setdefault(
                    (loop.loop_body.loop_id, node.attrs[0]), Temp(node.type, node.label, "state", "state")
                )
                node._note = Expr.ref(temp)
            else:
                attrs = node.attrs
                if op == "call":
                    attrs = (self.functions[id(node.function)],)
                inline = Expr(op, tuple([a._note for a in node.args]), attrs, node.type, None, node.label,
                              node.loc)
                if node._note == _BAKED:
                    temp = Temp(node.type, node.label, "let", self.fallback_name(node))
                    blocks.setdefault(home.get(node), []).append(Let(temp, inline, node.loc))
                    node._note = Expr.ref(temp)
                else:
                    node._note = inline
        # The notes are void after the next walk, so the roots' expressions are kept here, and the
        # notes are cleared: left in place, a graph kept after compiling kept its program's
        # expressions alive, scattered through the heap, and the next compile's objects filled the
        # gaps between them (the fifth 100k-node compile in one process ran 15% slower than the first).
        self.exprs = {root: root._note for root in self.roots}
        for node in self.order:
            node._note = None
        return blocks[None]

    def fallback_name(self, node: Node) -> str:
        """A readable name for an unlabelled temporary, from what computes it or what it feeds."""
        role = self.loop_roles.get(node)
        if role is not None:
            return role
        if node.op == "call":
            return self.functions[id(node.function)].label + "_out"
        if node.op in TEXTURE_READS and node.args[0].label:
            return f"{node.args[0].label}_texel"
        if node.op == "swizzle" and node.args[0].label:
            return f"{node.args[0].label}_{''.join('xyzw'[i] for i in node.attrs[0])}"
        return _FALLBACK_NAMES.get(node.op, "tmp")

    def loop_stmt(self, node: Node, blocks: dict[int | None, list[Stmt]]) -> LoopStmt:
        body = node.loop_body
        loop_id = body.loop_id
        states = [
            self.state_temps.setdefault((loop_id, s.attrs[1]), Temp(s.type, label, "state", "state"))
            for s, label in zip(body.states, body.state_labels, strict=True)
        ]
        index = self.index_temps.setdefault(loop_id, Temp(body.index.type, "i", "index", "i"))
        statements = blocks.get(loop_id, [])
        own = set(map(id, states))

        def before_updates(expr: Expr, role: str, keep: Temp | None = None) -> Expr:
            """A state read directly (a swap ``(a, b) -> (b, a)``, or ``until`` returning a state) would see
            the value already overwritten by an earlier update: copy it first, at the end of the body."""
            if expr.op != "ref" or expr.temp is None or id(expr.temp) not in own or expr.temp is keep:
                return expr
            copy = Temp(expr.type, None, "let", role)
            statements.append(Let(copy, expr, node.loc))
            return Expr.ref(copy)

        updates = [before_updates(self.expr(n), f"{label}_next", state)
                   for n, label, state in zip(body.next_states, body.state_labels, states, strict=True)]
        stop = before_updates(self.expr(body.stop), "stop") if body.stop is not None else None
        return LoopStmt(
            count=node.attrs[0],
            index=index,
            states=states,
            inits=[self.expr(a) for a in node.args],
            body=statements,
            updates=updates,
            stop=stop,
            label=node.label,
            loc=node.loc,
        )


def _check_roots_on_top(scheduler: _Scheduler, root: Node) -> None:
    if scheduler.home.get(root) is not None:
        raise GraphStructureError(
            "a value computed inside a loop body escapes the loop",
            op=root.op,
            label=root.label,
            location=root.loc,
            expected="values leave a loop only through loop_out",
            found="the result depends on a loop parameter directly",
        )


def schedule_function(function: Function, functions: dict[int, FunctionDef]) -> FunctionDef:
    params = {id(p): Temp(p.type, name, "param", "arg") for p, name in zip(function.params, function.param_names,
                                                                              strict=True)}
    scheduler = _Scheduler([function.result], params, functions)
    body = scheduler.build()
    _check_roots_on_top(scheduler, function.result)
    result = scheduler.expr(function.result)
    return FunctionDef(
        label=function.name,
        params=[params[id(p)] for p in function.params],
        body=body,
        result=result,
        return_type=function.return_type,
        loc=function.loc,
        doc=function.doc,
        reads=read_facts(body, [result]),
    )


def schedule(graph: Graph) -> Program:
    """Schedule a (checked, optimised) graph into a Program with unnamed temporaries."""
    with WALKS:  # the scheduler's notes live on the nodes (see ir.WALKS)
        return _schedule(graph)


def _schedule(graph: Graph) -> Program:
    function_defs: dict[int, FunctionDef] = {}
    ordered: list[FunctionDef] = []
    all_nodes, main, functions = graph.reachable()
    for function in functions:
        definition = schedule_function(function, function_defs)
        function_defs[id(function)] = definition
        ordered.append(definition)
    scheduler = _Scheduler([graph.output], {}, function_defs, main)
    body = scheduler.build()
    _check_roots_on_top(scheduler, graph.output)

    uniforms, textures = program_inputs(all_nodes)
    return Program(
        name=graph.name,
        stages=[make_stage("fragment", body, {"color": scheduler.expr(graph.output)}, ordered)],
        functions=ordered,
        uniforms=uniforms,
        textures=textures,
        loc=graph.loc,
        doc=graph.doc,
        tolerance=dict(graph.tolerance),
    )


def program_inputs(nodes: list[Node]) -> tuple[list[UniformInput], list[TextureInput]]:
    """The uniform and texture inputs among ``nodes``, each once, sorted by name."""
    uniforms: dict[str, UniformInput] = {}
    textures: dict[str, TextureInput] = {}
    for node in nodes:
        if node.op == "uniform":
            name, default, doc, value_range = node.attrs
            uniforms.setdefault(name, UniformInput(name, node.type, default, doc, value_range))
        elif node.op == "texture":
            textures.setdefault(node.attrs[0], TextureInput(node.attrs[0], node.type, *node.attrs[1:4]))
    return sorted(uniforms.values(), key=lambda u: u.name), sorted(textures.values(), key=lambda x: x.name)
