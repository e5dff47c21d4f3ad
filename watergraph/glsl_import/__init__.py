"""GLSL import: existing GLSL functions become graph functions, lowered into the same IR.

``watergraph.glsl(source)`` parses a GLSL ES 3.00 subset (``glsl_subset.lark``) and returns a
:class:`~watergraph.glsl.lower.GlslModule` whose functions are called like ``@wg.function`` s.

The subset, and its limits:

* functions (several, calling each other, prototypes allowed), parameters ``in`` / ``out`` /
  ``inout``; no recursion; structs; arrays of constant size (indexed by constants or loop indices);
  ``const`` globals and ``#define NAME constant-expression``;
* statements: declarations with and without initialisers, assignment and compound assignment
  (``+= -= *= /=``), ``++`` / ``--``, ``if`` / ``else``, ``for`` loops whose bounds are compile-time
  constants (``for (int i = A; i < B; i += k)``, any of ``< <= > >= !=``), ``break``, ``continue``,
  ``return``; swizzle writes (``v.xz = ...``);
* expressions: GLSL's precedence, the ternary, swizzles, vector / matrix constructors (including
  ``vec3(v4)`` truncation and ``mat3(s)`` diagonals), and the builtins of the op table plus
  ``atan(x)``, ``radians``, ``degrees``, ``trunc``, ``round``;
* types: ``bool int float vec2 vec3 vec4 ivec2 mat3 mat4``, structs of those, arrays of those.

Not supported, each reported with its line and column: ``while`` / ``do`` / ``switch``, loops
with non-constant bounds, ``discard``, bitwise and shift operators, ``%`` on ints, ``uint`` /
``bvec`` / ``ivec3`` / ``mat2`` and other types, samplers and texture calls, uniforms and other
global variables, vector comparisons (``lessThan``...), the comma operator, and preprocessor
directives other than ``#define`` of constants and ``#version``.
"""

from __future__ import annotations

from .lower import GlslModule, import_glsl

__all__ = ["GlslModule", "import_glsl"]
