"""Finding textual duplication in emitted code: a subexpression printed twice in one function body.

The scheduler names every value used more than once, so the only way one expression can appear
twice in a body is an emitter lowering that repeats an argument (GLSL ``mod`` spelled out as
``x - y * floor(x / y)`` in a target without it), or the IR itself holding two copies. Both are
looked for here, on the printed text, in every target's dialect:

* a *function body* is the text between a function's opening line (a GLSL / WGSL signature at
  column 0, or a JS line ending in ``=> {``) and its matching closing brace, comments removed;
* its *subexpressions* are every call ``name(...)`` and parenthesised group, and each
  comma-separated argument inside one (a binary expression passed as an argument is one);
* references (a name, ``u.name``, ``name.xyz``) compute nothing and are exempt, and so are
  constants (only literals and type constructors): the printer writes a constant at each
  use on purpose (a literal is never worth a name), so ``vec2(0.94, 0.34)`` may appear twice.
"""

from __future__ import annotations

import itertools
import re
from collections import Counter

from watergraph.program import Expr, Program, expr_nodes, walk_exprs

TYPE_WORDS = frozenset(
    "bool int float vec2 vec3 vec4 ivec2 mat3 mat4 f32 i32 vec2f vec3f vec4f vec2i mat3x3f mat4x4f true false".split()
)
_TOKEN = re.compile(r"[A-Za-z_]\w*|\d[\d.]*(?:e[+-]?\d+)?|\S")
_CALLEE = re.compile(r"[A-Za-z_][\w.]*$")
_SIGNATURE = re.compile(r"[A-Za-z_].*\)(\s*->\s*\S.*)?\s*\{$")  # GLSL / WGSL function, at column 0
_REFERENCE = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*$")  # a name, a member, a swizzle: not computed


def function_bodies(source: str) -> list[str]:
    """The bodies of every function in an emitted file (GLSL, WGSL or TSL), outermost only."""
    bodies: list[str] = []
    current: list[str] | None = None
    depth = 0
    for raw in source.splitlines():
        line = raw.split("//", 1)[0].rstrip()
        if current is None:
            if _SIGNATURE.match(line) or line.endswith("=> {"):
                current, depth = [], line.count("{") - line.count("}")
            continue
        depth += line.count("{") - line.count("}")
        if depth <= 0:
            bodies.append("\n".join(current))
            current = None
        else:
            current.append(line)
    return bodies


def _is_constant(text: str) -> bool:
    if _REFERENCE.match(text):
        return True
    return all(not (t[0].isalpha() or t[0] == "_") or t in TYPE_WORDS for t in _TOKEN.findall(text))


def subexpressions(body: str) -> list[str]:
    """Every call, parenthesised group and call argument of a body, one entry per position."""
    spans: set[tuple[int, int]] = set()
    stack: list[tuple[str, int, list[int]]] = []  # open bracket, its position, commas directly in it
    for position, char in enumerate(body):
        if char in "([{":
            stack.append((char, position, []))
        elif char == "," and stack:
            stack[-1][2].append(position)
        elif char in ")]}" and stack:
            opener, start, separators = stack.pop()
            if opener != "(":
                continue  # a JS object or array (a loop's options, a layout): not an expression
            callee = _CALLEE.search(body, 0, start)
            spans.add((callee.start() if callee else start, position + 1))
            bounds = [start, *separators, position]
            for left, right in itertools.pairwise(bounds):
                piece = body[left + 1 : right]
                stripped = piece.strip()
                if stripped:
                    offset = left + 1 + piece.index(stripped)
                    spans.add((offset, offset + len(stripped)))
    return [body[a:b] for a, b in sorted(spans)]


def duplicated(source: str, min_length: int, allowed: set[str] = frozenset()) -> list[tuple[str, int]]:
    """Non-constant subexpressions longer than ``min_length`` that occur twice in one body."""
    found: list[tuple[str, int]] = []
    for body in function_bodies(source):
        counts = Counter(s for s in subexpressions(body) if len(s) > min_length and not _is_constant(s))
        found += [(text, n) for text, n in counts.items() if n > 1 and text not in allowed]
    return found


def _key(expr: Expr, memo: dict[int, object]) -> object:
    if id(expr) not in memo:
        if expr.op == "ref":
            memo[id(expr)] = ("ref", id(expr.temp))
        else:
            attrs = tuple(id(a) if hasattr(a, "body") else repr(a) for a in expr.attrs)
            memo[id(expr)] = (expr.op, attrs, expr.type, tuple(_key(a, memo) for a in expr.args))
    return memo[id(expr)]


def ir_copies(program: Program) -> list[list[Expr]]:
    """Non-constant expressions the Program itself holds twice (structurally equal, both inlined)
    within one body: the duplicates a printer is allowed to print twice."""
    bodies = [[*walk_exprs(f.body), f.result] for f in program.functions]
    bodies.append([*walk_exprs(program.fragment.body), program.fragment.result])
    copies: list[list[Expr]] = []
    for roots in bodies:
        memo: dict[int, object] = {}
        groups: dict[object, list[Expr]] = {}
        for root in roots:
            for node in expr_nodes(root):
                if node.op not in ("ref", "const", "uniform", "builtin", "texture"):
                    groups.setdefault(_key(node, memo), []).append(node)
        copies += [group for group in groups.values() if len(group) > 1]
    return copies
