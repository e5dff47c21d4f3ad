"""The vocabulary of tests/test_derivative.py: each op's formula twice, in float64 NumPy (GLSL's
definitions, independent of watergraph's code) and on traced values, and the probes and random
graphs written once over either."""

from __future__ import annotations

import numpy as np

import watergraph as wg


class NP:
    """The ops' formulas in float64 NumPy (GLSL's definitions), independent of watergraph's code."""

    sin, cos, tan, exp, exp2, log, log2, sqrt = np.sin, np.cos, np.tan, np.exp, np.exp2, np.log, np.log2, np.sqrt
    asin, acos, atan2, abs, sign, floor, ceil = np.arcsin, np.arccos, np.arctan2, np.abs, np.sign, np.floor, np.ceil
    pow, min, max = np.power, np.minimum, np.maximum
    cross = staticmethod(lambda a, b: np.cross(a, b))

    @staticmethod
    def inversesqrt(x):
        return 1.0 / np.sqrt(x)

    @staticmethod
    def fract(x):
        return x - np.floor(x)

    @staticmethod
    def mod(x, y):
        return x - y * np.floor(x / y)

    @staticmethod
    def clamp(x, lo, hi):
        return np.minimum(np.maximum(x, lo), hi)

    @staticmethod
    def saturate(x):
        return np.clip(x, 0.0, 1.0)

    @staticmethod
    def mix(a, b, t):
        return a * (1 - t) + b * t

    @staticmethod
    def step(edge, x):
        return np.where(x < edge, 0.0, 1.0)

    @staticmethod
    def smoothstep(e0, e1, x):
        t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
        return t * t * (3 - 2 * t)

    @staticmethod
    def vec3(a, b, c):
        return np.stack(np.broadcast_arrays(a, b, c), -1)

    @staticmethod
    def dot(a, b):
        return np.sum(a * b, -1)

    @staticmethod
    def length(a):
        return np.sqrt(NP.dot(a, a))

    @staticmethod
    def distance(a, b):
        return NP.length(a - b)

    @staticmethod
    def normalize(a):
        return a / NP.length(a)[..., None]

    @staticmethod
    def reflect(i, n):
        return i - 2 * NP.dot(n, i)[..., None] * n

    @staticmethod
    def refract(i, n, eta):
        c = NP.dot(n, i)
        k = 1 - eta * eta * (1 - c * c)
        r = eta[..., None] * i - (eta * c + np.sqrt(np.maximum(k, 0)))[..., None] * n
        return np.where((k < 0)[..., None], 0.0, r)

    @staticmethod
    def scale(v, s):
        return v * np.asarray(s)[..., None]

    @staticmethod
    def select(c, a, b):
        return np.where(c, a, b)

    @staticmethod
    def matrix(*columns):  # m[..., row, column]
        return np.stack(np.broadcast_arrays(*columns), -1)

    @staticmethod
    def matvec(m, v):
        return np.einsum("...rc,...c->...r", m, v)

    @staticmethod
    def matmat(a, b):
        return a @ b

    @staticmethod
    def transpose(m):
        return np.swapaxes(m, -1, -2)

    @staticmethod
    def inverse(m):
        return np.linalg.inv(m)

    @staticmethod
    def column(m, c):
        return m[..., c]


class WG:
    """The same vocabulary on traced values."""

    def __getattr__(self, name):
        return getattr(wg, name)

    vec3 = staticmethod(wg.vec3)
    scale = staticmethod(lambda v, s: v * s)
    select = staticmethod(wg.select)
    matrix = staticmethod(wg.mat3)
    matvec = staticmethod(lambda m, v: m * v)
    matmat = staticmethod(lambda a, b: a * b)
    column = staticmethod(lambda m, c: m * wg.vec3(*(1.0 if r == c else 0.0 for r in range(3))))


W = (0.7, -0.4, 0.9)  # weights that fold a vector result into one float

# name -> f(m, x, y, z): a float of three coordinates in (0.2, 0.8), through the op (and a chain)
PROBES = {
    "add": lambda m, x, y, z: x + y * z, "sub": lambda m, x, y, z: x - y, "neg": lambda m, x, y, z: -(x * y),
    "mul": lambda m, x, y, z: x * y * z, "div": lambda m, x, y, z: x / (y + z),
    "sin": lambda m, x, y, z: m.sin(3 * x + y), "cos": lambda m, x, y, z: m.cos(x * y),
    "tan": lambda m, x, y, z: m.tan(x * y + z), "asin": lambda m, x, y, z: m.asin(x * y),
    "acos": lambda m, x, y, z: m.acos(x - y), "atan2": lambda m, x, y, z: m.atan2(y - 0.5, x - 0.1),
    "exp": lambda m, x, y, z: m.exp(x * y), "exp2": lambda m, x, y, z: m.exp2(x + z),
    "log": lambda m, x, y, z: m.log(x * y),
    "log2": lambda m, x, y, z: m.log2(x + z), "pow": lambda m, x, y, z: m.pow(x + y, z * 2),
    "sqrt": lambda m, x, y, z: m.sqrt(x + y * z), "inversesqrt": lambda m, x, y, z: m.inversesqrt(x * z),
    "abs": lambda m, x, y, z: m.abs(x - y) * z, "sign": lambda m, x, y, z: m.sign(x - y) * z,
    "floor": lambda m, x, y, z: m.floor(3 * x) * y + z, "ceil": lambda m, x, y, z: m.ceil(3 * x) * y + z,
    "fract": lambda m, x, y, z: m.fract(3 * x + y), "mod": lambda m, x, y, z: m.mod(3 * x, y),
    "min": lambda m, x, y, z: m.min(x, y) * z, "max": lambda m, x, y, z: m.max(x * z, y),
    "clamp": lambda m, x, y, z: m.clamp(x * 2 - 0.5, y - 0.3, z + 0.2),
    "saturate": lambda m, x, y, z: m.saturate(x * 2 - 0.5) * y,
    "mix": lambda m, x, y, z: m.mix(x, y * y, z), "step": lambda m, x, y, z: m.step(x, y) * z + x,
    "smoothstep": lambda m, x, y, z: m.smoothstep(x - 0.5, y + 0.5, z),
    "length": lambda m, x, y, z: m.length(m.vec3(x, y, z * x)),
    "distance": lambda m, x, y, z: m.distance(m.vec3(x, y, z), m.vec3(z, 0.1, x * y)),
    "dot": lambda m, x, y, z: m.dot(m.vec3(x, y, z), m.vec3(y, z * z, 0.5)),
    "cross": lambda m, x, y, z: m.dot(m.cross(m.vec3(x, y, z), m.vec3(z, x * y, 1.0)), m.vec3(*W)),
    "normalize": lambda m, x, y, z: m.dot(m.normalize(m.vec3(x, y * z, 0.3)), m.vec3(*W)),
    "reflect": lambda m, x, y, z: m.dot(m.reflect(m.vec3(x, -y, z), m.normalize(m.vec3(z, 1.0, x))), m.vec3(*W)),
    "refract": lambda m, x, y, z: m.dot(m.refract(m.normalize(m.vec3(x, -1.0, z)), m.vec3(0.0, 1.0, 0.0), y),
                                       m.vec3(*W)),
    "select": lambda m, x, y, z: m.select(x < y, x * z, y * y),
    "swizzle_construct": lambda m, x, y, z: m.dot(m.vec3(x * y, z, x), m.vec3(*W)),
    "matrix_matmul": lambda m, x, y, z: m.dot(m.matvec(m.matrix(m.vec3(x, y, 1.0), m.vec3(z, 2.0, x),
                                                                m.vec3(y * z, 0.5, 1.0)), m.vec3(z, x, y)), m.vec3(*W)),
    "transpose_matmat": lambda m, x, y, z: m.dot(m.column(m.matmat(m.transpose(m.matrix(
        m.vec3(x, y, 1.0), m.vec3(z, 2.0, x), m.vec3(0.2, 0.5, 1.0))), m.matrix(m.vec3(1.0, y, z), m.vec3(x, 1.0, 0.0),
                                                                           m.vec3(z, z, 1.0))), 1), m.vec3(*W)),
    "inverse": lambda m, x, y, z: m.dot(m.column(m.inverse(m.matrix(m.vec3(2.0 + x, y, 0.1), m.vec3(z, 2.0, x),
                                                                   m.vec3(0.3, y * z, 2.0))), 2), m.vec3(*W)),
}


SMOOTH_UNARY = {
    "sin": lambda m, a: m.sin(a), "cos": lambda m, a: m.cos(a * 1.7), "exp_sin": lambda m, a: m.exp(m.sin(a)),
    "soft": lambda m, a: m.sqrt(a * a + 1.0), "atan2": lambda m, a: m.atan2(a, 1.5), "normalize": lambda m, a: m.dot(
        m.normalize(m.vec3(a, 1.0, a * a)), m.vec3(*W)), "smoothstep": lambda m, a: m.smoothstep(-2.0, 2.0, a),
}
SMOOTH_BINARY = {
    "add": lambda m, a, b: a + b, "sub": lambda m, a, b: a - b, "mul": lambda m, a, b: a * b * 0.5,
    "mix": lambda m, a, b: m.mix(a, b, 0.3), "length": lambda m, a, b: m.length(m.vec3(a, b, 0.5)),
    "div": lambda m, a, b: a / (b * b + 1.0), "pow": lambda m, a, b: m.pow(a * a + 0.5, m.sin(b)),
}
