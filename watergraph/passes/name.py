"""Deterministic naming: every temporary, parameter and function gets an identifier from its label.

Global names (uniforms, textures, functions) are taken first, then each body names its values in
statement order. Two runs, or two ``PYTHONHASHSEED`` values, give the same names: nothing here
iterates a set or a dict keyed by object identity.
"""

from __future__ import annotations

from ..errors import InputError
from ..naming import RESERVED_WORDS, Namer, is_identifier, texture_binding_names
from ..program import Expr, Let, Program, Stmt, Temp, expr_nodes


def _name_block(stmts: list[Stmt], namer: Namer) -> int:
    count = 0
    for stmt in stmts:
        if isinstance(stmt, Let):
            count += _name_temp(stmt.temp, namer)
        else:
            for state in stmt.states:
                count += _name_temp(state, namer)
            count += _name_temp(stmt.index, namer)
            count += _name_block(stmt.body, namer)
    return count


def _name_temp(temp: Temp, namer: Namer) -> int:
    if temp.name:
        return 0
    temp.name = namer.fresh(temp.label, temp.fallback)
    return 1


def _name_refs(exprs: list[Expr], namer: Namer) -> int:
    """Loop states referenced only after the loop still need names (they are declared at the loop)."""
    count = 0
    for expr in exprs:
        for node in expr_nodes(expr):
            if node.op == "ref" and node.temp is not None:
                count += _name_temp(node.temp, namer)
    return count


def name_globals(program: Program) -> tuple[Namer, int]:
    """Check and reserve the input names and the variables targets declare for them, then name the
    functions; returns the global scope (a material names its varyings there too) and the count."""
    globals_ = Namer()
    for what, name in [*(("uniform", u.name) for u in program.uniforms), *(("texture", t.name) for t in
                                                                          program.textures)]:
        # Input names are emitted as they are (renderers bind them by name), so they must already be
        # identifiers: the DSL and the JSON loader check this; a hand-built graph is checked here.
        if not isinstance(name, str) or not is_identifier(name) or name in RESERVED_WORDS:
            raise InputError(f"bad {what} name", expected="an ASCII identifier free in every target",
                             found=repr(name))
        globals_.reserve(name)
    for texture, sampler in texture_binding_names([t.name for t in program.textures]).values():
        globals_.reserve(texture)  # the texture and sampler variables a target with samplers declares
        globals_.reserve(sampler)
    count = 0
    for function in program.functions:
        function.name = globals_.fresh(function.label, "fn")
        count += 1
    return globals_, count


def name_scope(stmts: list[Stmt], results: list[Expr], globals_: Namer) -> int:
    """Name a body and what it returns in a scope of its own below ``globals_``; returns the count."""
    local = globals_.child()
    return _name_block(stmts, local) + _name_refs(results, local)


def name_bodies(program: Program, globals_: Namer) -> int:
    """Name every function's parameters and body, then the fragment body; returns the count."""
    count = 0
    for function in program.functions:
        local = globals_.child()
        for param in function.params:
            count += _name_temp(param, local)
        count += _name_block(function.body, local)
        count += _name_refs([function.result], local)
    return count + name_scope(program.fragment.body, [program.fragment.result], globals_)


def name_program(program: Program) -> int:
    """Fill in every name; returns how many identifiers were assigned."""
    globals_, count = name_globals(program)
    return count + name_bodies(program, globals_)
