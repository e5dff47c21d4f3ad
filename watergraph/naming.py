"""Identifiers that are safe in GLSL, WGSL and JavaScript at once, made from user labels.

Labels are free text (they may hold quotes, newlines, ``*/``, ``</script>``, backticks, non-ASCII
or a reserved word); :func:`sanitize` maps any of them to ``[a-z_][a-z0-9_]*`` that no target
reserves and three.js does not declare in the shaders it builds of a TSL module. Emitted code
therefore never contains a label verbatim outside a sanitized identifier.
"""

from __future__ import annotations

import re
import unicodedata

_GLSL = """
attribute const uniform varying layout centroid flat smooth noperspective patch sample break continue do for
while switch case default if else subroutine in out inout float double int void bool true false invariant
precise discard return mat2 mat3 mat4 dmat2 dmat3 dmat4 mat2x2 mat2x3 mat2x4 mat3x2 mat3x3 mat3x4 mat4x2 mat4x3
mat4x4 vec2 vec3 vec4 ivec2 ivec3 ivec4 bvec2 bvec3 bvec4 dvec2 dvec3 dvec4 uint uvec2 uvec3 uvec4 lowp mediump
highp precision sampler1D sampler2D sampler3D samplerCube sampler2DShadow struct common partition active asm
class union enum typedef template this resource goto inline noinline public static extern external interface
long short half fixed unsigned superp input output hvec2 hvec3 hvec4 fvec2 fvec3 fvec4 sampler3DRect filter
sizeof cast namespace using isampler2D usampler2D texture texelFetch textureLod textureSize main
radians degrees sin cos tan asin acos atan sinh cosh tanh pow exp log exp2 log2 sqrt inversesqrt abs sign floor
trunc round ceil fract mod modf min max clamp mix step smoothstep isnan isinf length distance dot cross
normalize reflect refract transpose determinant inverse lessThan greaterThan equal notEqual any all not
dFdx dFdy fwidth
atomic_uint dmat2x2 dmat2x3 dmat2x4 dmat3x2 dmat3x3 dmat3x4 dmat4x2 dmat4x3 dmat4x4
sampler1DShadow sampler1DArray sampler1DArrayShadow sampler2DArray sampler2DArrayShadow samplerCubeShadow
sampler2DRect sampler2DRectShadow samplerBuffer sampler2DMS sampler2DMSArray samplerCubeArray samplerCubeArrayShadow
isampler1D isampler1DArray isampler2DArray isampler3D isamplerCube isampler2DRect isamplerBuffer isampler2DMS
isampler2DMSArray isamplerCubeArray usampler1D usampler1DArray usampler2DArray usampler3D usamplerCube usampler2DRect
usamplerBuffer usampler2DMS usampler2DMSArray usamplerCubeArray image1D image2D image3D imageCube image1DArray
image2DArray imageBuffer iimage1D iimage2D iimage3D iimageCube iimage1DArray iimage2DArray iimageBuffer uimage1D
uimage2D uimage3D uimageCube uimage1DArray uimage2DArray uimageBuffer image2DRect iimage2DRect uimage2DRect
"""
_WGSL = """
alias break case const const_assert continue continuing default diagnostic discard else enable false fn for if
let loop override requires return struct switch true var while f32 f16 i32 u32 bool vec2 vec3 vec4 mat2x2
mat3x3 mat4x4 array atomic sampler texture_2d texture_depth_2d ptr function private storage uniform workgroup
read write read_write NULL Self abstract active alignas alignof as asm asm_fragment async attribute auto await
become binding_array cast catch class co_await co_return co_yield coherent column_major common compile
compile_fragment concept const_cast consteval constexpr constinit crate debugger decltype delete demote
demote_to_helper do dynamic_cast enum explicit export extends extern external fallthrough filter final finally
friend from fxgroup get goto groupshared highp impl implements import inline instanceof interface layout lowp
macro macro_rules match mediump meta mod module move mut mutable namespace new nil noexcept noinline
nointerpolation noperspective null nullptr of operator package packoffset partition pass patch pixelfragment
precise precision premerge priv protected pub public readonly ref regardless register reinterpret_cast require
resource restrict self set shared sizeof smooth snorm static static_assert static_cast std subroutine super
target template this thread_local throw trait try type typedef typeid typename typeof union unless unorm unsafe
unsized use using varying virtual volatile wgsl where with writeonly yield
select atan2 textureSample textureSampleLevel textureLoad textureDimensions saturate bitcast
"""
_JAVASCRIPT = """
await break case catch class const continue debugger default delete do else enum export extends false finally
for function if implements import in instanceof interface let new null package private protected public return
super switch static this throw true try typeof var void while with yield arguments eval undefined NaN Infinity
Object Array Math JSON Number String Boolean Symbol Error globalThis window document
"""
_TSL = """
Fn If Loop Break Continue Return uniform float int uint bool vec2 vec3 vec4 ivec2 mat2 mat3 mat4 add sub mul div mod
bitAnd bitOr bitXor bitNot shiftLeft shiftRight floatBitsToUint uintBitsToFloat
negate abs sign floor ceil fract min max clamp saturate mix step smoothstep sqrt inverseSqrt pow exp exp2 log
log2 sin cos tan asin acos atan length distance dot cross normalize reflect refract transpose select lessThan
lessThanEqual greaterThan greaterThanEqual equal notEqual and or not texture textureLoad textureSize
viewportSharedTexture viewportDepthTexture screenUV screenCoordinate screenSize time positionView normalView
positionWorld
cameraNear cameraFar cameraProjectionMatrix cameraProjectionMatrixInverse cameraViewMatrix cameraWorldMatrix
cameraPosition getViewPosition convertToTexture uniforms colorNode
"""
_WATERGRAPH = "wg"

RESERVED_WORDS: frozenset[str] = frozenset((_GLSL + _WGSL + _JAVASCRIPT + _TSL + _WATERGRAPH).split())

# What three.js r187's node builders declare themselves in the shaders they make of a TSL module, in
# the namespace of the module's named temporaries (``.toConst(name)``, ``.toVar(name)``) and functions.
# Only the names ``sanitize`` can return matter (lower case, digits, '_'):
# - geometry attributes, declared in the vertex stage when a node reads them (``positionGeometry``,
#   ``normalGeometry``, ``uv(index)``, ``vertexColor``, ``tangentGeometry``): a temporary of the same
#   name is renamed (``NodeBuilder.registerDeclaration``, with a console warning);
# - the WGSL module-scope variables of ``WGSLNodeBuilder``: the vertex stage's ``varyings``, the
#   fragment stage's ``output`` and one per uniform group (``object``, ``render``, ``frame``). These
#   are not renamed: a temporary shadows them and the WebGPU pipeline fails to build;
# - the variables three's own nodes name (lighting, physical shading, clipping, shadow filtering),
#   renamed with a warning when a lit, clipped or shadowed material also holds a temporary so named;
# - the words of the builders' keyword lists that no target of ours reserves (GLSL ES 3.10's
#   ``buffer``, WGSL's newer ``non_coherent``): renamed with a warning where the app turns on
#   ``renderer.debug.diagnostics.keywords``.
# Inputs may still be called so (three names them ``wg_<name>``); ``tsl_`` is three's helper
# functions' prefix, kept out like ``gl_`` and ``wg_`` (see :func:`sanitize`).
_THREE_DECLARED = """
position normal uv uv1 uv2 uv3 color tangent
varyings output object render frame
radiance irradiance dfg clipped t_basic
buffer non_coherent noncoherent
"""
THREE_DECLARED_NAMES: frozenset[str] = frozenset(_THREE_DECLARED.split())

# Names the emitters write themselves (beside the wg_-prefixed ones, which sanitize never returns):
# WGSL's uniform struct and its binding, WGSL's predeclared types and the builtins it calls, the TSL
# module's helpers, imports, exports and factory parameters. A user's name is free text and may
# spell any of them; the namer never hands one out, so no user value can shadow a generated one.
_GENERATED = """
u Uniforms uniforms colorNode THREE_VERSION Const Var oneMinus threeTime threeCameraNear threeCameraFar
threeCameraPosition WebGPUCoordinateSystem RepeatWrapping wgTextureUv wgDepthAt wgTexelAt wgViewFromDepth
vec2f vec3f vec4f vec2i mat3x3f mat4x4f inverseSqrt screenUv fragCoord resolution time viewPosition viewNormal
cameraNear cameraFar projection inverseProjection viewMatrix inverseView cameraPosition texelFetch
wgMod wgRevisionCheck vertexPosition vertexNormal vertexUv modelMatrix positionGeometry normalGeometry threeUv
modelWorldMatrix positionNode normalNode wgVertexOutputs wgVertex struct Node NodeBuilder TextureNode
UniformNode Options Result uniformArray Vector2 Vector3 Vector4 worldPosition positionWorld
packUnorm2x16 unpackUnorm2x16 packSnorm2x16 unpackSnorm2x16 packUnorm4x8 unpackUnorm4x8 packSnorm4x8
unpackSnorm4x8 packHalf2x16 unpackHalf2x16 inverse
"""
GENERATED_NAMES: frozenset[str] = frozenset(_GENERATED.split())

_INVALID = re.compile(r"[^a-z0-9_]+")
_MAX_IDENTIFIER = 48


def sanitize(label: str | None, fallback: str = "value") -> str:
    """A lower-case ASCII identifier for ``label`` that every target accepts (maybe needing a suffix)."""
    text = unicodedata.normalize("NFKD", label or "").encode("ascii", "ignore").decode("ascii")
    text = re.sub(r"([a-z0-9])([A-Z])", r"\1_\2", text).lower()
    text = _INVALID.sub("_", text)
    text = re.sub(r"_+", "_", text).strip("_")[:_MAX_IDENTIFIER].rstrip("_")
    if not text:
        # the fallback may be built from a label too (``<label>_next``): it goes through the same rules
        text = sanitize(fallback, "value") if fallback != "value" else "value"
    if text[0].isdigit():
        text = "v" + text
    if text.startswith(("gl_", "wg_", "tsl_")):
        text = "v_" + text
    if _reserved(text):
        text = text + "_"
    return text


def _reserved(name: str) -> bool:
    """A target's reserved word, or a name three.js declares in the shaders it builds."""
    return name in RESERVED_WORDS or name in THREE_DECLARED_NAMES


class Namer:
    """Hands out unique identifiers within one scope, deterministically (first come, plain name)."""

    def __init__(self, taken: set[str] | None = None) -> None:
        self._taken: set[str] = set(taken or ()) | GENERATED_NAMES
        self._counters: dict[str, int] = {}

    def fresh(self, label: str | None, fallback: str = "value") -> str:
        base = sanitize(label, fallback)
        if base not in self._taken:
            self._taken.add(base)
            return base
        count = self._counters.get(base, 1)
        while True:
            count += 1
            candidate = f"{base.rstrip('_')}_{count}"
            if candidate not in self._taken and not _reserved(candidate):
                self._counters[base] = count
                self._taken.add(candidate)
                return candidate

    def reserve(self, name: str) -> None:
        self._taken.add(name)

    def claim(self, name: str) -> str:
        """``name`` itself when it is a free, valid identifier (an input's API name), else a fresh one.

        ``wgSomething`` is the emitters' own spelling (``wgMod``, ``wgTextureUv``), like ``wg_`` is: an
        input called that never keeps it, whether or not the helper exists today."""
        generated_spelling = name.startswith("wg") and name[2:3].isupper()
        if name not in self._taken and name not in RESERVED_WORDS and is_identifier(name) and not generated_spelling:
            self._taken.add(name)
            return name
        return self.fresh(name)

    def taken(self) -> frozenset[str]:
        return frozenset(self._taken)

    def child(self) -> Namer:
        """A nested scope that also avoids every name taken here."""
        namer = Namer(self._taken)
        return namer


def comment_text(text: str) -> str:
    """Text safe inside a ``//`` comment of any target: one line, printable ASCII, no comment closers."""
    flat = unicodedata.normalize("NFKD", text).encode("ascii", "backslashreplace").decode("ascii")
    flat = "".join(ch if 32 <= ord(ch) < 127 else " " for ch in flat)
    return flat.replace("*/", "* /").replace("/*", "/ *").replace("</", "< /").strip()


_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,63}\Z")


def is_identifier(name: str) -> bool:
    """ASCII letter first, then letters, digits, ``_``; no gl_/wg_/__ prefix (valid in every target)."""
    return bool(_IDENTIFIER.match(name)) and not name.startswith(("gl_", "wg_", "__"))


def js_string(text: str) -> str:
    """A single-quoted JavaScript string literal for ``text`` that cannot end early, whatever it holds.

    Quotes, backslashes, line terminators (including U+2028/U+2029), ``</script>`` and every
    non-ASCII or control character are escaped, so the literal is inert in a module or a page.
    """
    out = []
    for ch in text:
        code = ord(ch)
        if ch in "'\\\"":
            out.append("\\" + ch)
        elif ch == "<" or ch == ">" or code < 32 or code > 126:
            if code > 0xFFFF:  # a surrogate pair, as JSON and every JavaScript engine read it
                code -= 0x10000
                out.append(f"\\u{0xD800 + (code >> 10):04x}\\u{0xDC00 + (code & 0x3FF):04x}")
            else:
                out.append(f"\\u{code:04x}")
        else:
            out.append(ch)
    return "'" + "".join(out) + "'"


def texture_binding_names(texture_names: list[str]) -> dict[str, tuple[str, str]]:
    """Texture input name -> (shader texture variable, sampler variable) for targets that bind a sampler
    beside each texture (WGSL). It depends on the texture names alone, so the naming pass reserves
    exactly these before it names functions and values: a texture called ``u`` (the uniform struct) or
    ``<other>_sampler`` gets a variable of its own, and no local or function can shadow it."""
    namer = Namer()
    textures = {name: namer.claim(name) for name in texture_names}
    return {name: (ident, namer.claim(f"{ident}_sampler")) for name, ident in textures.items()}


def file_stem(graph_name: str) -> str:
    """A graph name as a file name: letters, digits, '_' and '-' only (no path tricks)."""
    stem = re.sub(r"[^A-Za-z0-9_-]+", "_", graph_name).strip("_-")
    return stem or "graph"
