"""Reference docs: ``make docs`` (pdoc) builds without a warning, and every public node documents itself.

A public node is a module-level ``@wg.function``, or a function returning graph values (``wg.*``),
of ``watergraph.nodes.*`` whose name has no leading underscore (plain-number helpers are not nodes).
Its docstring (Google style, as pdoc renders it) must have:

* ``Args:`` with one entry per parameter, each stating its unit in parentheses (``(m)``, ``(s)``,
  ``(unitless)``, ...), and for a Python parameter with a default, that default;
* ``Returns:`` with the unit of the result in parentheses;
* ``Uniforms:``, ``Textures:`` and ``Builtins:`` entries for every input the node reads, found by
  tracing it (each of its ``reflection`` modes where it has them; a Python helper that needs graph
  values as arguments reads only those), a uniform's entry giving its unit in parentheses and its
  default as declared.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import pkgutil
import re
import subprocess
import sys
from collections.abc import Callable

import pytest

import watergraph as wg
import watergraph.nodes
from watergraph.dsl import ShaderFunction
from watergraph.errors import BackendUnavailable

from .conftest import ROOT, need


def public_nodes() -> list[tuple[str, object]]:
    nodes = []
    for info in sorted(pkgutil.iter_modules(watergraph.nodes.__path__), key=lambda i: i.name):
        module = importlib.import_module(f"watergraph.nodes.{info.name}")
        for name, value in vars(module).items():
            if name.startswith("_"):
                continue
            if (isinstance(value, ShaderFunction) and value.fn.__module__ == module.__name__) or (
                    inspect.isfunction(value) and value.__module__ == module.__name__
                    and "wg." in str(inspect.signature(value).return_annotation)):
                nodes.append((f"{info.name}.{name}", value))
    return nodes


def sections(doc: str) -> dict[str, dict[str, str]]:
    """Google-style sections: {'Args': {'xz': 'text ...'}, 'Returns': {'': 'text'}, ...}."""
    found: dict[str, dict[str, str]] = {}
    current: dict[str, str] | None = None
    key = ""
    for line in doc.splitlines():
        header = re.fullmatch(r"(Args|Returns|Uniforms|Textures|Builtins):\s*", line)
        if header:
            current = found.setdefault(header.group(1), {})
            key = ""
            continue
        if current is None:
            continue
        if not line.strip():
            current = None
            continue
        entry = re.match(r"    (\w+): (.*)", line)
        if entry and header is None and not line.startswith("        ") and line.split(":")[0].strip().isidentifier():
            key = entry.group(1)
            current[key] = entry.group(2)
        else:
            current[key] = (current.get(key, "") + " " + line.strip()).strip()
    return found


PROBE = "docprobe"


def probe_argument(index: int, type_: wg.t.Type) -> wg.Value:
    """A uniform, not a constant: a constant argument would be folded (and 1/0 refused) at trace time."""
    return wg.uniform(f"{PROBE}{index}", type_, tuple([0.5] * type_.components) if type_.components > 1 else 0.5)


def traced_inputs(node: object) -> tuple[dict[str, tuple[float, ...]], set[str], set[str]]:
    """The uniforms (with defaults), textures and builtins the node reads, over its modes."""
    from watergraph.nodes.water import REFLECTION_MODES

    calls = []
    if isinstance(node, ShaderFunction):
        calls.append(lambda: node(*[probe_argument(i, p.type) for i, p in enumerate(node.traced().params)]))
    elif "reflection" in inspect.signature(node).parameters:
        calls += [lambda mode=mode: node(mode) for mode in REFLECTION_MODES]
    elif all(p.default is not inspect.Parameter.empty for p in inspect.signature(node).parameters.values()):
        calls.append(node)
    # else: a Python helper of graph values (a texture, say): what it reads is what it is given
    uniforms, textures, builtins = {}, set(), set()
    def probe(call) -> wg.Value:
        value = call()
        if isinstance(value, tuple):  # a node that declares several values (fog_uniforms)
            value = sum((v.x if v.type.kind == "vector" else v for v in value[1:]), value[0] if
                        value[0].type.kind != "vector" else value[0].x)
        if value.type.kind == "array":  # a uniform array (wake.boat_path): read its first element
            value = value[0]
        if value.type.kind == "vector" and value.type.size == 4:
            return value
        return wg.vec4(value.x if value.type.kind == "vector" else value, 0.0, 0.0, 1.0)

    def graph_of(call) -> Callable[[], wg.Value]:
        return lambda: probe(call)

    for call in calls:
        program = wg.compile_graph(wg.trace_graph(graph_of(call), name="probe"))
        uniforms.update({u.name: u.default for u in program.uniforms if not u.name.startswith(PROBE)})
        textures |= {t.name for t in program.textures}
        builtins |= set(program.builtins)
    return uniforms, textures, builtins


def spelled(default: tuple[float, ...]) -> str:
    values = [f"{v:g}" for v in default]
    if len(values) > 16 and len(set(values)) == 1:  # a uniform array filled with one value says it once
        return values[0]
    return values[0] if len(values) == 1 else f"({', '.join(values)})"


UNIT = re.compile(r"\([^()]*\)")


@pytest.mark.parametrize("qualname,node", public_nodes(), ids=lambda v: v if isinstance(v, str) else "")
def test_every_public_node_states_its_inputs_units_and_defaults(qualname, node):
    doc = inspect.getdoc(node) or ""
    assert doc, f"{qualname} has no docstring"
    found = sections(doc)
    fn = node.fn if isinstance(node, ShaderFunction) else node
    parameters = inspect.signature(fn).parameters
    args = found.get("Args", {})
    assert sorted(args) == sorted(parameters), f"{qualname}: Args {sorted(args)} != parameters {sorted(parameters)}"
    for name, parameter in parameters.items():
        assert UNIT.search(args[name]), f"{qualname}: Args {name} states no unit: {args[name]!r}"
        if parameter.default is not inspect.Parameter.empty:
            assert "default" in args[name].lower() and repr(parameter.default) in args[name], \
                f"{qualname}: Args {name} does not give its default {parameter.default!r}"
    assert UNIT.search(" ".join(found.get("Returns", {}).values())), f"{qualname}: Returns states no unit"
    uniforms, textures, builtins = traced_inputs(node)
    for name, default in uniforms.items():
        entry = found.get("Uniforms", {}).get(name, "")
        assert entry, f"{qualname} reads uniform {name} but its Uniforms section does not list it"
        assert UNIT.search(entry) and f"default {spelled(default)}" in entry, \
            f"{qualname}: uniform {name} must state its unit and 'default {spelled(default)}': {entry!r}"
    assert sorted(found.get("Textures", {})) == sorted(textures), f"{qualname}: Textures != {sorted(textures)}"
    assert sorted(found.get("Builtins", {})) == sorted(builtins), f"{qualname}: Builtins != {sorted(builtins)}"


def pdoc_installed() -> str:
    spec = importlib.util.find_spec("pdoc")
    if spec is None:
        raise BackendUnavailable("pdoc is not installed", hint="pip install 'watergraph[docs]' (make setup)")
    return spec.name


def test_the_reference_builds_without_warnings(tmp_path):
    need(pdoc_installed, "pdoc")
    run = subprocess.run([sys.executable, "-W", "always", str(ROOT / "docs" / "build.py"), "--out", str(tmp_path)],
                         capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert run.returncode == 0 and run.stderr.strip() == "", run.stderr
    assert "docs/build.py" in (ROOT / "Makefile").read_text()  # what `make docs` runs
    for page in ("watergraph.html", "watergraph/nodes.html", "watergraph/nodes/waves.html"):
        assert (tmp_path / page).is_file(), page
    waves = (tmp_path / "watergraph" / "nodes" / "waves.html").read_text()
    assert "amplitude_scale" in waves and "Returns" in waves


def test_shared_entries_fill_the_docstring_in_signature_order():
    """``nodes._glossary.documented``: Args in signature order (the docstring's own entry wins over the
    shared one), Returns as written, then the input sections (textures and builtins alphabetical)."""
    from watergraph.nodes._glossary import documented

    @documented(args={"b": "shared b (m).", "a": "shared a (s)."}, uniforms={"z_gain": "gain (unitless), default 1."},
                textures={"scene_depth": "depth (depth, [0, 1])."},
                builtins={"view": "world to view.", "projection": "view to clip."})
    def node(a, b, c):
        """Summary.

        More prose.

        Args:
            c: its own entry,
                over two lines (unitless).
            b: its own b (m).

        Returns:
            something (m).
        """

    assert inspect.getdoc(node) == "\n".join([
        "Summary.", "", "More prose.", "",
        "Args:", "    a: shared a (s).", "    b: its own b (m).",
        "    c: its own entry,", "        over two lines (unitless).",
        "", "Returns:", "    something (m).",
        "", "Uniforms:", "    z_gain: gain (unitless), default 1.",
        "", "Textures:", "    scene_depth: depth (depth, [0, 1]).",
        "", "Builtins:", "    projection: view to clip.", "    view: world to view."])


def test_a_parameter_described_nowhere_or_a_section_written_twice_is_refused():
    from watergraph.nodes._glossary import documented

    def undocumented(a, b):
        """Summary.

        Args:
            a: an entry (m).

        Returns:
            something (m).
        """

    with pytest.raises(ValueError, match="no Args entry for b"):
        documented(args={})(undocumented)

    def listed(a):
        """Summary.

        Returns:
            something (m).

        Builtins:
            view: world to view.
        """

    with pytest.raises(ValueError, match="writes Builtins"):
        documented(args={"a": "x (m)."}, builtins={"view": "world to view."})(listed)


def test_a_shader_function_gets_the_filled_docstring_too():
    """``@wg.function`` over ``@documented`` and the other way round: the node's doc (what pdoc and the
    graph records read) is the completed one either way."""
    from watergraph.nodes._glossary import documented

    def twice() -> Callable[[wg.float], wg.float]:
        def body(x: wg.float) -> wg.float:
            """Twice x.

            Returns:
                2 x (m).
            """
            return x * 2.0
        return body

    for node in (wg.function(documented(args={"x": "a length (m)."})(twice())),
                 documented(args={"x": "a length (m)."})(wg.function(twice()))):
        assert "Args:\n    x: a length (m)." in inspect.getdoc(node) and "Args:" in node.doc
        assert node.traced().doc == node.doc  # what the graph records serialise
