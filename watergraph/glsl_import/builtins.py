"""The GLSL builtin functions: those that are one DSL call, the names lowering treats itself
(integer forms, bool vectors, out parameters, samplers) and the ones that stay unsupported, each
with what to write instead."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .. import dsl as wg
from ..dsl import bits
from ..ops import OPS


def _atan(*args: Any) -> Any:
    return wg.atan2(args[0], args[1]) if len(args) == 2 else wg.atan2(args[0], 1.0)


def _trunc(x: Any) -> Any:
    return wg.sign(x) * wg.floor(wg.abs(x))


def _sinh(x: Any) -> Any:
    return (wg.exp(x) - wg.exp(-x)) * 0.5


def _cosh(x: Any) -> Any:
    return (wg.exp(x) + wg.exp(-x)) * 0.5


def _tanh(x: Any) -> Any:
    e = wg.exp(x * 2.0)
    return (e - 1.0) / (e + 1.0)


def _faceforward(n: Any, i: Any, reference: Any) -> Any:
    return wg.select(wg.dot(reference, i) < 0.0, n, -n)


# One DSL call each, on floats (the integer forms of min/max/clamp are lowered in expressions.py): every
# op whose DSL function is a GLSL builtin of its name (the op table says which), then the rest.
OP_BUILTINS: dict[str, Callable[..., Any]] = {
    name: function for name, function in wg.OP_FUNCTIONS.items() if (dsl := OPS[name].dsl) is not None and dsl.glsl}
BUILTIN_FUNCTIONS: dict[str, Callable[..., Any]] = {
    **OP_BUILTINS, "atan": _atan,
    "radians": lambda x: x * (np.pi / 180.0), "degrees": lambda x: x * (180.0 / np.pi), "trunc": _trunc,
    "round": lambda x: wg.floor(x + 0.5), "sinh": _sinh, "cosh": _cosh, "tanh": _tanh,
    "fma": lambda a, b, c: a * b + c, "faceforward": _faceforward,
}
PACKING_BUILTINS: dict[str, Callable[..., Any]] = bits.PACKING_BY_GLSL_NAME
"""GLSL ES 3.00's packing builtins (and ES 3.10's 4x8 ones): the op table's "packing" family."""
BUILTIN_FUNCTIONS.update(PACKING_BUILTINS)
FOLDABLE_BUILTINS = set(BUILTIN_FUNCTIONS) - {"radians", "degrees", "fma", "faceforward", *PACKING_BUILTINS}
BUILTIN_ARITY = {**{name: str(OPS[name].arity) for name in OP_BUILTINS}, "faceforward": "3", "fma": "3"}
# Lowered by expressions.py: bool vectors, out parameters and samplers.
COMPARISONS = {"lessThan": "<", "lessThanEqual": "<=", "greaterThan": ">", "greaterThanEqual": ">=", "equal": "==",
               "notEqual": "!="}
SPECIAL_BUILTINS = {*COMPARISONS, "any", "all", "not", "modf", "floatBitsToUint", "uintBitsToFloat", "floatBitsToInt",
                    "intBitsToFloat", "outerProduct", "matrixCompMult", "determinant", "isnan", "isinf", "texture",
                    "texture2D", "textureLod",
                    "texture2DLodEXT", "texelFetch", "textureSize"}
UNSUPPORTED_BUILTINS = {
    **{name: "no derivatives: a graph function computes one pixel's value, with no 2x2 quad of neighbours; a GPU "
       "takes the difference across its quad, which the NumPy reference cannot reproduce exactly (which pixel pairs "
       "and how coarse is the driver's choice). Pass the derivative in as a parameter or compute it analytically"
       for name in ("dFdx", "dFdy", "fwidth", "dFdxFine", "dFdyFine", "dFdxCoarse", "dFdyCoarse", "fwidthFine",
                    "fwidthCoarse")},
    "frexp": "log2 and exp2", "ldexp": "x * exp2(e)",
    "textureProj": "texture(s, p.xy / p.w)", "textureGrad": "texture or textureLod",
    "textureOffset": "texture(s, uv + offset / size)", "texture2DProj": "texture(s, p.xy / p.w)",
    **{name: "no cube, 3D or shadow textures: the graph, the targets and the harness have 2D colour and depth "
       "textures only" for name in ("textureCube", "shadow2D", "texture3D", "shadow2DProj", "textureCubeLodEXT")},
}
