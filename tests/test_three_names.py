"""Names three.js uses itself, given to a graph's inputs and values, still render right on both of its backends.

three.js names each uniform after the graph (``.setName``) but does not rename a uniform that
collides with its own output variable (``fragColor`` in the WebGL2 backend's GLSL); the ``wg_``
prefix keeps the two apart. The expected colour follows from the uniforms' values:
``vec4(v * 0.5 / (|v| + 1) + 0.5, 0.25, 1)`` at v = (-1, 3) is (0.25, 0.875, 0.25, 1).

Temporaries and functions keep their names in three's shaders (``.toConst(name)``, ``Fn`` layouts), so
the namer keeps them off the names three's node builders declare there (``naming.THREE_DECLARED_NAMES``):
a temporary called ``position`` beside the ``position`` attribute is renamed by three with a console
warning, and one called ``object`` or ``varyings`` shadows a module-scope variable of three's WGSL and
the WebGPU pipeline is not built at all (nothing is drawn).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import watergraph as wg
from watergraph.naming import RESERVED_WORDS, THREE_DECLARED_NAMES

from .conftest import need

THREE_BACKENDS = ["three-webgl2", "three-webgpu"]


@wg.graph
def three_named_uniforms() -> wg.Value:
    """Uniforms called like three.js's fragment output and generated variables."""
    v = wg.vec2(wg.uniform("fragColor", wg.float, -1.0), wg.uniform("nodeVar0", wg.float, 3.0))
    return wg.vec4(v * 0.5 / (wg.abs(v) + 1.0) + 0.5, 0.25, 1.0)


@pytest.mark.parametrize("backend", THREE_BACKENDS)
def test_uniforms_named_like_three_identifiers(backend):
    from watergraph.harness.render import render

    image = need(lambda: render(wg.compile_graph(three_named_uniforms), backend, None, (8, 8)), backend)
    # Float32 targets: the values are exact binary fractions, so the only error is the shader's
    # float arithmetic; 1e-5 is far below one 8-bit step.
    assert np.abs(image - np.array([0.25, 0.875, 0.25, 1.0])).max() <= 1e-5


NAMES = sorted(THREE_DECLARED_NAMES)
LEVEL, TINT = 0.25, 0.125  # the uniforms' defaults (the renders are given no inputs)


@wg.function(name="render")
def render_named(x: wg.float) -> wg.float:
    """x / 4, by a loop, so it stays a function of its own (named like three's WGSL 'render' group)."""
    return wg.loop(2, x, lambda i, a: a * 0.5, name="halve")


@wg.material
def three_named_values():
    """A temporary named like each of three.js's own declarations in each stage, every one used twice
    (so it is a named constant); the vertex stage has a loop, so three builds its statements (a Fn)."""
    p, n, uv = wg.vertex_position(), wg.vertex_normal(), wg.vertex_uv()  # three declares these attributes
    level, tint = wg.uniform("level", wg.float, LEVEL), wg.uniform("tint", wg.float, TINT)
    per_vertex = [wg.per_vertex((level + k / 64).named(name)) for k, name in enumerate(NAMES, 1)]
    squares = sum(v * v for v in per_vertex[1:]) + per_vertex[0] * per_vertex[0]
    red = wg.loop(2, squares, lambda i, a: a * 0.5, name="quarter")
    per_fragment = [wg.per_fragment((tint + k / 64).named(name)) for k, name in enumerate(NAMES, 1)]
    green = render_named(sum(v * v for v in per_fragment[1:]) + per_fragment[0] * per_fragment[0])
    return {"position": p, "normal": n, "color": wg.vec4(red, green, uv.x * 0.0 + 0.25, 1.0)}


@wg.material
def three_named_uniforms_material():
    """Uniforms labelled like three's declarations (three calls them wg_<name>), on three's attributes."""
    names = [name for name in NAMES if name not in RESERVED_WORDS]
    values = [wg.uniform(name, wg.float, (k + 1) / 64) for k, name in enumerate(names)]
    total = sum(values[1:]) + values[0]
    return {"position": wg.vertex_position(), "normal": wg.vertex_normal(),
            "color": wg.vec4(total, wg.vertex_uv().x * 0.0 + 0.5, 0.25, 1.0)}


def expected_colours() -> dict[str, np.ndarray]:
    """Each material's colour, from its definition: sums of the per-name values, with the loops' quarters."""
    red = sum((LEVEL + k / 64) ** 2 for k in range(1, len(NAMES) + 1)) / 4
    green = sum((TINT + k / 64) ** 2 for k in range(1, len(NAMES) + 1)) / 4
    count = len([name for name in NAMES if name not in RESERVED_WORDS])
    return {"three_named_values": np.array([red, green, 0.25, 1.0]),
            "three_named_uniforms_material": np.array([count * (count + 1) / 2 / 64, 0.5, 0.25, 1.0])}


def test_no_name_three_declares_reaches_its_shaders():
    """The names the module gives three for its shaders (named constants and variables, loop indices,
    varyings, function layouts) are none of three's own, whatever the graph's labels."""
    from watergraph.backends.tsl_stages import emit_tsl_material

    text = emit_tsl_material(wg.compile_graph(three_named_values))
    given = set(re.findall(r"\.to(?:Const|Var)\( '([^']*)' \)", text))
    given |= set(re.findall(r"varying\( .*?, '([^']*)' \)", text)) | set(re.findall(r"\{ name: '([^']*)'", text))
    given |= set(re.findall(r"wgLoop\( \d+, '([^']*)'", text))
    assert {f"{name}_" for name in NAMES if name != "output"} <= given  # each label kept, with the suffix
    assert not given & THREE_DECLARED_NAMES and not [name for name in given if name.startswith("tsl_")], given


def test_no_word_of_three_keyword_lists_is_handed_out():
    """The words three.js's WGSL and GLSL builders treat as reserved (renamed, with a warning, where
    ``renderer.debug.diagnostics.keywords`` is on), read from the pinned three.js itself: the namer
    never returns one of those it could spell (lower case, digits, '_')."""
    from watergraph.naming import sanitize
    from watergraph.tools import find_three

    three = need(find_three, "the pinned three.js")
    words = set()
    for builder, name in (("webgpu/nodes/WGSLNodeBuilder.js", "wgslReservedKeywords"),
                          ("webgl-fallback/nodes/GLSLNodeBuilder.js", "glslReservedKeywords")):
        source = (three / "src" / "renderers" / builder).read_text()
        listed = re.search(rf"const {name} = new Set\( \[(.*?)\] \);", source, re.DOTALL)
        assert listed, f"{builder} no longer declares {name}"
        words |= set(re.findall(r"'(\w+)'", listed.group(1)))
    spellable = {word for word in words if re.fullmatch(r"[a-z_][a-z0-9_]*", word)}
    assert len(spellable) > 150  # both lists were read (174 and 144 words in r187, most lower case)
    assert not {word for word in spellable if sanitize(word) == word}


@pytest.mark.parametrize("backend", THREE_BACKENDS)
@pytest.mark.parametrize("material", [three_named_values, three_named_uniforms_material], ids=lambda m: m.name)
def test_values_named_like_three_declarations_render_without_a_warning(material, backend):
    from watergraph.harness.browser import session
    from watergraph.harness.render import render

    image = need(lambda: render(wg.compile_graph(material), backend, None, (8, 8)), backend)
    assert session().console == []  # three renamed nothing (it warns) and built its pipeline (it errors)
    # Float32 arithmetic on values below 3 (about 60 operations, each within 2**-24 relative) and the
    # interpolation of a varying equal at every vertex stay far below 1e-4; a shader three failed to
    # build draws nothing (0) and a dropped term is off by at least (1/64)**2 / 4.
    assert np.abs(image[4, 4] - expected_colours()[material.name]).max() <= 1e-4
