"""The packing builtins and the matrix inverse where a target has no builtin for them: helper
functions per target, written once here (semantics: :mod:`watergraph.packing`).

* GLSL 330 has none of the packing builtins (they are GLSL 4.00 / 4.10); GLSL ES 3.00 has the
  2x16 ones but not the 4x8 ones (ES 3.10). Both have ``inverse``.
* WGSL has every packing builtin (``pack2x16unorm`` ...) but no matrix inverse. It gets the helpers
  all the same: lavapipe's constant folder (Mesa NIR, which RADV and ANV share) drops the mask of a
  negative ``pack4x8snorm`` field, reads the high half of ``unpack2x16float`` as 0, and rounds the
  ``pack4x8unorm``/``pack2x16unorm`` tie 76.5 to even where WGSL says ``floor(x + 0.5)`` (measured),
  and a constant reaches a builtin through any call the driver inlines. Integer and float
  arithmetic folds exactly.
* TSL has all of them (three's ``packUnorm2x16`` ... ``inverse``); the ``js`` target has none.

The helpers round half up (``floor(x + 0.5)``) as WGSL defines it, and convert to binary16 with
F. Giesen's round-to-nearest-even bit method (float_to_half_fast3_rtne, public domain), so every
target computes the reference's bits.
"""

from __future__ import annotations

from .templating import helper_text

PACKING_OPS = ("pack_unorm2x16", "unpack_unorm2x16", "pack_snorm2x16", "unpack_snorm2x16", "pack_half2x16",
               "unpack_half2x16", "pack_unorm4x8", "unpack_unorm4x8", "pack_snorm4x8", "unpack_snorm4x8")
GLSL_ES_NATIVE = {"pack_unorm2x16": "packUnorm2x16", "unpack_unorm2x16": "unpackUnorm2x16",
                  "pack_snorm2x16": "packSnorm2x16", "unpack_snorm2x16": "unpackSnorm2x16",
                  "pack_half2x16": "packHalf2x16", "unpack_half2x16": "unpackHalf2x16"}
TSL_NAMES = {op: op.split("_")[0] + op.split("_")[1].capitalize() for op in PACKING_OPS}
"""pack_unorm2x16 -> packUnorm2x16 ... (three's TSL names are GLSL's)."""

_GLSL_FIXED = """\
uint wg_{op}(vec{n} v) {{
    uvec{n} fields = uvec{n}({convert}(floor(clamp(v, {low}, 1.0) * {scale} + 0.5))) & {mask}u;
    return {combine};
}}"""
_GLSL_UNPACK = """\
vec{n} wg_{op}(uint p) {{
    {fields}
    return {result};
}}"""
GLSL_HALF = {op: helper_text(f"glsl/{op}.glsl") for op in ("pack_half2x16", "unpack_half2x16")}


def glsl_helper(op: str) -> str:
    """The GLSL (330 and ES 3.00 alike) helper that computes ``op``, named ``wg_<op>``."""
    if op in GLSL_HALF:
        return GLSL_HALF[op]
    signed = "snorm" in op
    n, bits = (2, 16) if op.endswith("2x16") else (4, 8)
    shifts = [bits * k for k in range(n)]
    if op.startswith("pack"):
        combine = " | ".join(f"(fields.{c} << {s}u)" if s else f"fields.{c}" for c, s in zip("xyzw", shifts,
                                                                                              strict=False))
        return _GLSL_FIXED.format(op=op, n=n, convert=f"ivec{n}" if signed else "", low="-1.0" if signed else "0.0",
                                  scale=f"{(1 << (bits - 1)) - 1 if signed else (1 << bits) - 1}.0",
                                  mask=f"0x{(1 << bits) - 1:x}", combine=combine)
    if signed:  # shift each field to the top, then arithmetic-shift back down: sign extension
        tops = ", ".join(f"p << {32 - bits - s}u" if 32 - bits - s else "p" for s in shifts)
        fields = f"ivec{n} fields = ivec{n}(uvec{n}({tops})) >> {32 - bits};"
        result = f"clamp(vec{n}(fields) / {(1 << (bits - 1)) - 1}.0, -1.0, 1.0)"
    else:
        parts = ", ".join(f"p >> {s}u" if s else "p" for s in shifts)
        fields = f"uvec{n} fields = uvec{n}({parts}) & 0x{(1 << bits) - 1:x}u;"
        result = f"vec{n}(fields) / {(1 << bits) - 1}.0"
    return _GLSL_UNPACK.format(op=op, n=n, fields=fields, result=result)


_WGSL_HALF = {op: helper_text(f"wgsl/{op}.wgsl") for op in ("pack_half2x16", "unpack_half2x16")}


def wgsl_helper(op: str) -> str:
    """The WGSL helper ``wg_<op>``: :func:`glsl_helper`'s arithmetic in WGSL's spelling (why WGSL does
    not call its own builtins: the module docstring)."""
    if op in _WGSL_HALF:
        return _WGSL_HALF[op]
    signed = "snorm" in op
    n, bits = (2, 16) if op.endswith("2x16") else (4, 8)
    shifts, mask = [bits * k for k in range(n)], f"vec{n}u(0x{(1 << bits) - 1:x}u)"
    scale = (1 << (bits - 1)) - 1 if signed else (1 << bits) - 1
    if op.startswith("pack"):
        low = "-1.0" if signed else "0.0"
        rounded = f"floor(clamp(v, vec{n}f({low}), vec{n}f(1.0)) * {scale}.0 + 0.5)"
        fields = f"vec{n}u(vec{n}i({rounded}))" if signed else f"vec{n}u({rounded})"  # i32 -> u32 keeps the bits
        combine = " | ".join(f"(fields.{c} << {s}u)" if s else f"fields.{c}" for c, s in zip("xyzw", shifts,
                                                                                              strict=False))
        return (f"fn wg_{op}(v: vec{n}f) -> u32 {{\n    let fields = {fields} & {mask};\n"
                f"    return {combine};\n}}")
    if signed:  # each field shifted to the top, then arithmetic-shifted back down: sign extension
        tops = ", ".join(f"p << {32 - bits - s}u" if 32 - bits - s else "p" for s in shifts)
        body = (f"    let fields = bitcast<vec{n}i>(vec{n}u({tops})) >> vec{n}u({32 - bits}u);\n"
                f"    return clamp(vec{n}f(fields) / {scale}.0, vec{n}f(-1.0), vec{n}f(1.0));")
    else:
        parts = ", ".join(f"p >> {s}u" if s else "p" for s in shifts)
        body = f"    return vec{n}f(vec{n}u({parts}) & {mask}) / {scale}.0;"
    return f"fn wg_{op}(p: u32) -> vec{n}f {{\n{body}\n}}"


def wgsl_inverse(size: int) -> str:
    """``wg_inverse_<n>``: the adjugate over the determinant, written out (WGSL has no inverse)."""
    name = f"mat{size}x{size}f"
    if size == 2:
        body = ("    let d = 1.0 / (m[0].x * m[1].y - m[1].x * m[0].y);\n"
                f"    return {name}(vec2f(m[1].y, -m[0].y) * d, vec2f(-m[1].x, m[0].x) * d);")
    elif size == 3:
        body = ("    let c0 = cross(m[1], m[2]);\n    let c1 = cross(m[2], m[0]);\n    let c2 = cross(m[0], m[1]);\n"
                "    let d = 1.0 / dot(m[0], c0);\n"
                f"    return transpose({name}(c0 * d, c1 * d, c2 * d));")
    else:
        body = _WGSL_INVERSE_4
    return (f"// The inverse of a {size}x{size} matrix: adjugate / determinant (WGSL has no inverse builtin).\n"
            f"fn wg_inverse_{size}(m: {name}) -> {name} {{\n{body}\n}}")


_WGSL_INVERSE_4 = helper_text("wgsl/inverse_4.wgsl")


JS_HALF = {
    "pack_half2x16": "(v) => (wg_half_bits(v[0]) | (wg_half_bits(v[1]) << 16)) >>> 0",
    "unpack_half2x16": "(p) => [wg_half_value(p & 0xffff), wg_half_value(p >>> 16)]",
}
JS_HALF_SUPPORT = {
    "wg_half_bits": "(value) => { wg_f32[0] = value; let bits = wg_u32[0]; const signBit = (bits >>> 16) & 0x8000; "
                    "bits &= 0x7fffffff; if (bits >= 0x47800000) return signBit | (bits > 0x7f800000 ? 0x7e00 : "
                    "0x7c00); if (bits < 0x38800000) { wg_u32[0] = bits; wg_f32[0] = wg_f32[0] + 0.5; return signBit "
                    "| (wg_u32[0] - 0x3f000000); } return signBit | (((bits + 0xc8000fff + ((bits >>> 13) & 1)) >>> 0) "
                    ">>> 13); }",
    "wg_half_value": "(h) => { const e = (h >> 10) & 31, m = h & 1023, s = h & 0x8000 ? -1 : 1; return e === 0 ? "
                     "s * m * 2 ** -24 : e === 31 ? (m ? NaN : s * Infinity) : s * (1 + m / 1024) * 2 ** (e - 15); }",
}
JS_INVERSE = ("(m) => { const n = m.length; const a = m.map((c) => [...c]); "
              "const r = m.map((c, i) => c.map((_, j) => (i === j ? 1 : 0))); "
              "for (let c = 0; c < n; c++) { let p = c; for (let k = c + 1; k < n; k++) if (Math.abs(a[k][c]) > "
              "Math.abs(a[p][c])) p = k; [a[c], a[p]] = [a[p], a[c]]; [r[c], r[p]] = [r[p], r[c]]; "
              "const d = a[c][c]; for (let j = 0; j < n; j++) { a[c][j] /= d; r[c][j] /= d; } "
              "for (let k = 0; k < n; k++) if (k !== c) { const f = a[k][c]; for (let j = 0; j < n; j++) { "
              "a[k][j] -= f * a[c][j]; r[k][j] -= f * r[c][j]; } } } return r; }")
"""Gauss-Jordan with partial pivoting in float64, on the array of columns as if it were rows (the
inverse of the transpose is the transpose of the inverse)."""


def js_helper(op: str) -> str:
    """The js target's helper for a packing op (float64 arithmetic, 32-bit integer results)."""
    if op in JS_HALF:
        return JS_HALF[op]
    signed = "snorm" in op
    n, bits = (2, 16) if op.endswith("2x16") else (4, 8)
    mask, scale = (1 << bits) - 1, (1 << (bits - 1)) - 1 if signed else (1 << bits) - 1
    if op.startswith("pack"):
        fields = [f"((Math.floor(Math.min(Math.max(v[{k}], {-1 if signed else 0}), 1) * {scale} + 0.5) & {mask}) "
                  f"<< {bits * k})" for k in range(n)]
        return f"(v) => ({' | '.join(fields)}) >>> 0"
    if signed:
        parts = [f"Math.min(Math.max(((p << {32 - bits - bits * k}) >> {32 - bits}) / {scale}, -1), 1)"
                 for k in range(n)]
    else:
        parts = [f"((p >>> {bits * k}) & {mask}) / {scale}" for k in range(n)]
    return f"(p) => [{', '.join(parts)}]"
