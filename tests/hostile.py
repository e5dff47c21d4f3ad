"""Hostile names and labels, and graphs that carry them through every path a name can take.

Every hostile string holds the marker ``EVIL`` (upper case): the namer lower-cases what it keeps,
the comment sanitiser and the JavaScript escaper keep text only inside comments and string
literals, so ``EVIL`` outside a comment or string in emitted code means text got through raw.
"""

from __future__ import annotations

import json
import re

import watergraph as wg
from watergraph.naming import RESERVED_WORDS
from watergraph.serialize import dumps, loads

HOSTILE_LABELS = [
    "*/ float EVIL1;",
    "a\nEVIL2();",
    "</script><script>EVIL3()</script>",
    "'); EVIL4(); ('",
    '"; EVIL5(); "',
    "` + EVIL6() + `",
    "${EVIL7()}",
    "// EVIL8",
    "/* EVIL9",
    "\\'EVIL10",
    "EVIL11\u2028EVIL12\u2029",
    "\u00e9\u212f\U0001d53cVIL13",  # non-ASCII letters (NFKD turns the last into ASCII 'E')
    "EVIL14\x00\x1b[31m",
    "1EVIL15",
    "gl_EVIL16",
    "wg_EVIL17",
    "__proto__EVIL18",
    "EVIL19" * 40,  # longer than any identifier the namer gives out
    "void",
    "main",
    "u",
    "uniforms",
    "colorNode",
    "projection",
    "resolution",
    "fn",
    "let",
    "atomic_uint",  # reserved in GLSL ES 3.00 alone
    "dmat4x3",
]
JSON_ONLY_LABELS = [""]  # the DSL refuses an empty label; a file may still hold one

# Input names that are identifiers (the DSL accepts them) but spell a name an emitter generates.
COLLIDING_INPUT_NAMES = [
    # (reserved words and builtin names among these are refused by the DSL, and left out below)
    "uniforms", "colorNode", "projection", "resolution", "viewMatrix", "screenUv", "Const",
    "Var", "oneMinus", "threeTime", "tex_sampler_2", "texSampler", "wgTextureUv", "THREE_VERSION", "vec4f",
    "inverseSqrt", "createGraph",
]
COLLIDING_TEXTURE_NAMES = ["u", "Uniforms", "tex", "tex_sampler", "inverse_sqrt", "one_minus", "camera_far",
                           "vec3f", "vec2i", "Fn_", "wgDepthAt"]

MARKER = re.compile(r"EVIL")
_BLOCK_COMMENT = re.compile(r"/\*.*?\*/", re.DOTALL)
_STRING = re.compile(r"'(?:[^'\\\n]|\\.)*'")
_LINE_COMMENT = re.compile(r"//.*")


def code_outside_comments_and_strings(text: str, factory: str = "") -> str:
    """The emitted text with comments and single-quoted string literals removed (and the TSL
    factory's exported name, which keeps the graph name's ASCII letters and digits by design)."""
    text = _BLOCK_COMMENT.sub(" ", text)
    if factory:
        text = re.sub(rf"\b{factory}\b", "FACTORY", text)
    return "\n".join(_LINE_COMMENT.sub("", _STRING.sub("''", line)) for line in text.splitlines())


def label_graph(label: str) -> wg.Graph:
    """One graph whose node labels, swizzled labels, loop name and loop-state labels, function name,
    uniform and texture docs and graph name all carry ``label``."""

    @wg.function(name=label or "fn_empty")
    def helper(x: wg.float) -> wg.float:
        """Doc: */ EVIL_DOC </script>"""
        return x * 2.0

    def body() -> wg.Value:
        gain = wg.uniform("gain", wg.float, 0.5, doc=label, range=(0.0, 1.0))
        tex = wg.texture("tex", "color", doc=label)
        uv = wg.screen_uv().named(label)
        texel = tex.sample(uv).named(label)
        swizzled = texel.named(label).xyz  # an unlabelled swizzle of a labelled value: named from the label
        total = wg.loop(3, (0.0, wg.vec2(0.0)), lambda i, a, b: (a + swizzled.x, b + uv),
                        name=label, labels=[label, label + "2"])
        value = helper(total[0] + total[1].x + swizzled.y * swizzled.z + gain).named(label)
        return wg.vec3(value, swizzled.x, value * 0.5)

    return wg.trace_graph(body, name=label or "g")


def colliding_inputs_graph() -> wg.Graph:
    """Uniforms and textures whose names spell generated names, used with builtins and functions
    whose generated names they could shadow."""

    @wg.function(name="u")
    def u_fn(x: wg.float) -> wg.float:
        return x + 1.0

    @wg.function(name="tex_sampler")
    def sampler_fn(x: wg.float) -> wg.float:
        return x * 0.5

    def body() -> wg.Value:
        total = wg.constant(0.0)
        for name in [n for n in COLLIDING_INPUT_NAMES if n not in RESERVED_WORDS and n not in wg.BUILTINS]:
            total = total + wg.uniform(name, wg.float, 0.1)
        for name in [n for n in COLLIDING_TEXTURE_NAMES if n not in RESERVED_WORDS and n not in wg.BUILTINS]:
            total = total + wg.texture(name, "color").sample(wg.screen_uv()).x
        depth = wg.texture("scene_depth", "depth").sample(wg.screen_uv())
        projected = wg.projection() @ wg.vec4(wg.view_position(), 1.0)
        viewed = wg.view_matrix() @ wg.inverse_projection() @ projected
        total = total + depth + projected.x + wg.resolution().x * 0.0 + viewed.y
        return wg.vec3(u_fn(total), sampler_fn(total), viewed.z)

    return wg.trace_graph(body, name="collide")


def json_fields_graph(label: str) -> wg.Graph:
    """A graph from JSON whose free-text fields (labels, function and parameter names, docs, file
    names in source locations, graph name and doc) all carry ``label``."""

    @wg.function
    def scale(x: wg.float, k: wg.float) -> wg.float:
        return x * k

    graph = wg.trace_graph(lambda: wg.vec3(scale(wg.screen_uv().x, 0.5).named("scaled")), name="fields")
    data = json.loads(dumps(graph))
    data["graph"].update(name=label or "g", doc=label, loc=[label, 1])
    for function in data["functions"]:
        function.update(name=label or "f", doc=label, loc=[label, 2])
    for node in data["nodes"]:
        node["label"] = label
        node["loc"] = [label, 3]
        if node["op"] == "param":
            node["attrs"][1] = label + str(node["attrs"][0])
    return loads(json.dumps(data), "hostile.json")


GLSL_NAMES = """
float u(float x) { return x + 1.0; }
float uniforms(float x) { return x * 2.0; }
float colorNode(float x) { return x - 1.0; }
float projection(float x) { return x * x; }
float wgTextureUv(float x) { return x + 0.25; }
"""


def glsl_import_graph() -> wg.Graph:
    """Functions imported from GLSL whose names spell generated names."""
    module = wg.glsl(GLSL_NAMES, "hostile.glsl")

    def body() -> wg.Value:
        x = wg.screen_uv().x
        total = module.u(x) + module.uniforms(x) + module.colorNode(x) + module.projection(x) + module.wgTextureUv(x)
        return wg.vec3(total + (wg.projection() @ wg.vec4(x)).x)

    return wg.trace_graph(body, name="glsl_names")
