"""GLSL import: existing GLSL functions become graph functions, lowered into the same IR.

``watergraph.glsl(source, filename, **options)`` preprocesses (``preprocess.py``: pcpp), parses
(``parse.py``: an LALR grammar, ``glsl_subset.lark``) and declares (``module.py``) GLSL ES 3.00
source, and returns a :class:`GlslModule` whose functions are called like ``@wg.function`` s.
Options: ``include_paths`` / ``includes`` (name -> text) / ``defines`` for the preprocessor,
``uniforms`` (defaults by name), ``inputs`` (``in`` / ``varying`` / uniform name -> a callable giving its
graph value), ``loop_limit`` (the iteration cap of loops without constant bounds).

What is supported:

* the preprocessor: ``#define`` (object- and function-like), ``#undef``, ``#if`` / ``#ifdef`` /
  ``#ifndef`` / ``#elif`` / ``#else`` / ``#endif``, ``defined()``, ``#include``, ``__LINE__``;
  ``#version``, ``#extension`` and ``#pragma`` are ignored (``#pragma watergraph loop_limit N``
  sets the loop cap); ``GL_ES`` and ``__VERSION__`` (300) are defined;
* functions, calling each other, overloaded by parameter types (each overload is emitted under its
  own name, ``mod289_vec3``), prototypes; parameters ``in`` / ``out`` / ``inout`` / ``const in``
  in any order, precision qualifiers; no recursion; structs; arrays of constant size;
* globals: ``const``; ``uniform`` scalars, vectors, matrices, structs and arrays of them become
  graph uniforms (``name``, ``name_member``, ``name_0``; default 0 or ``uniforms=``);
  ``uniform sampler2D`` becomes a ``wg.texture`` (colour) read by ``texture`` / ``texture2D``,
  ``textureLod``, ``texelFetch(s, p, 0)``, ``textureSize(s, 0)``; ``in`` / ``varying`` globals
  have the value ``inputs=`` gives them (``gl_FragCoord`` is ``wg.frag_coord()``), and are an
  error where a function reads one without; a function that reads a uniform or sampler is inlined;
* statements: declarations, assignment and compound assignment (``+= -= *= /= %=``), ``++`` /
  ``--``, ``if`` / ``else``, ``switch`` with fall-through, ``for`` / ``while`` / ``do`` (see
  ``loops.py``: exact trip counts between constants, an explicit cap otherwise), ``break``,
  ``continue`` (in every loop: a ``for`` step and a ``do`` condition still run after it; inside a
  ``switch`` it ends the switch and continues the enclosing loop), ``return``; swizzle, element,
  matrix column and matrix element writes;
* global variables (non-const, with or without an initializer; none means zero, where GLSL leaves
  the value undefined): read and written by any function, as state threaded through the functions
  that use them (those are inlined; a write in a callee holds only where the call runs, and loops
  carry the globals their body or its callees write). Each call from Python starts from the initial
  values, as each shader invocation does;
* expressions: GLSL's precedence, the ternary, the comma operator, swizzles, constructors
  (``vec3(v4)``, ``mat3(s)``, ``mat3(m4)``, arrays, structs, ``vecN(bvecN)``), ``%`` on ints and
  uints, ``& | ^ ~ << >>`` on ints, uints and their vectors (a scalar beside a vector, or a scalar
  shift amount, is splatted), ``==`` on vectors, ``.length()``; the builtins of
  ``builtins.py``, integer ``abs`` / ``sign`` / ``min`` / ``max`` / ``clamp``, ``modf``,
  ``lessThan`` ... ``notEqual``, ``any`` / ``all`` / ``not``, ``mix`` with a bvec,
  ``floatBitsToUint`` / ``uintBitsToFloat`` / ``floatBitsToInt`` / ``intBitsToFloat``,
  ``outerProduct``, ``matrixCompMult``, ``determinant``, ``inverse`` (mat2, mat3, mat4; a
  helper in WGSL, which has none); the packing builtins ``pack``/``unpack`` ``Unorm2x16``,
  ``Snorm2x16``, ``Half2x16``, ``Unorm4x8``, ``Snorm4x8`` (WGSL's ``pack2x16unorm`` ..., TSL's
  ``packUnorm2x16`` ..., GLSL ES 3.00's 2x16 builtins, helpers for GLSL 330, which has none, and for
  the 4x8 ones, which are ES 3.10; rounding as WGSL defines it, see ``watergraph/packing.py``);
  ``isnan`` / ``isinf``, decided on the float's IEEE-754 bits (``watergraph.bits.is_nan``), so a
  compiler that assumes no NaNs cannot fold them away: NaNs and infinities made from bits, read from
  textures or produced by arithmetic on an IEEE device (llvmpipe, lavapipe and SwiftShader all make
  them from ``sqrt(-x)``, ``1/0``, ``0/0`` and overflow, which GLSL leaves undefined and WGSL
  indeterminate) are all seen;
* types: ``bool int uint float vec2 vec3 vec4 ivec2 ivec3 ivec4 uvec2 uvec3 uvec4 mat2 mat3 mat4``
  (IR types on every target, uniforms of each included), ``bvec2..4`` (componentwise, inside
  lowering), ``sampler2D``, structs and arrays. A vector constructor converts each part to its
  component kind (``uvec3(ivec2, 1)``, ``vec3(u)``, ``uvec3(-1)`` is all ones); integer arithmetic
  wraps modulo 2**32 on every target (the ``js`` one too); a ``mat2`` uniform is a ``vec4`` of its
  two columns in the TSL module (three r187 does not upload ``mat2`` uniforms). ``mat2x3`` ... ``mat4x3``
  (C != R) are lowered as their C column vectors (``matrices.py``): constructors, products with
  vectors and matrices of any matching shape, ``transpose``, ``outerProduct``, ``matrixCompMult``,
  ``+ - * /``, ``==``, column and element reads and writes; a square result is an IR matrix again;
  a function taking or returning one is inlined; a uniform is one ``vecR`` uniform per column
  (``name_0`` ...). They are not IR types, so the DSL has none and a Python caller cannot receive one.

Not supported, each reported with its name, line and column: ``discard`` (an imported function
computes a value for the graph and cannot end the fragment that calls it: return a mask and apply it
in the graph); ``double`` and the other types the IR lacks; derivatives (``dFdx``,
``dFdy``, ``fwidth``: a graph function has no neighbouring pixels); cube,
3D and shadow samplers, ``texture`` with a bias, ``texelFetch`` / ``textureSize`` of a mip level
other than 0; redefining a builtin (``inverse`` in GLSL ES 1.00 libraries: GLSL ES 3.00 forbids it
too).
"""

from __future__ import annotations

from .module import GlslModule, import_glsl

__all__ = ["GlslModule", "import_glsl"]
