"""A frame as data: an ordered chain of full-frame passes, each an ordinary graph, and its targets.

``wg.frame("lake", water, fog, fxaa)`` is the whole API. Each pass is a graph; the texture inputs
it declares are wired by name:

* ``frame_color``: the colour the previous pass wrote (the first pass may not read it);
* any other texture (``scene_color``, ``scene_depth``, ``reflection``, ...): a render target the
  application provides, the same one for every pass that names it.

Each pass writes one colour target, ``<pass>_color``; the last one writes ``output`` (what the
application presents). A generated target name never takes the place of a target the application
provides: where a pass reads the application's ``scene_color``, a pass named ``scene`` writes
``scene_color_2``; and every pass reads a target alike (one kind, one wrap mode).
Intermediate targets are RGBA8 (``rgba8unorm``), the format every backend
samples colour inputs in, so that each pass reads exactly what the previous one wrote on every
backend; application depth targets are window depth in [0, 1] (``depth32float``).

:func:`Frame.description` is the chain as plain data (targets, formats, order) -- what the chain
emitter writes as JSON next to one shader per pass, and what the harness and a user's renderer read.
This module knows no backend.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .errors import InputError
from .ir import Graph
from .naming import comment_text

PREVIOUS_COLOR = "frame_color"
OUTPUT = "output"
COLOR_FORMAT = "rgba8unorm"
DEPTH_FORMAT = "depth32float"
DESCRIPTION_VERSION = 1


@dataclass(frozen=True)
class FramePass:
    """One pass: its graph, which target each texture input reads, the target it writes."""

    graph: Graph
    reads: dict[str, str]
    writes: str


@dataclass(frozen=True)
class Frame:
    name: str
    passes: tuple[FramePass, ...]

    def provided_targets(self) -> dict[str, str]:
        """Targets the application provides, by name: their kind ("color" or "depth")."""
        provided: dict[str, str] = {}
        written = {p.writes for p in self.passes}
        for frame_pass in self.passes:
            for texture, kind in _textures(frame_pass.graph).items():
                target = frame_pass.reads[texture]
                if target not in written:
                    provided[target] = kind
        return provided

    def description(self) -> dict[str, Any]:
        """The chain as data: every target with its format and origin, and the passes in order."""
        targets = [{"name": name, "format": DEPTH_FORMAT if kind == "depth" else COLOR_FORMAT,
                    "provided_by": "application"} for name, kind in sorted(self.provided_targets().items())]
        targets += [{"name": p.writes, "format": COLOR_FORMAT, "written_by": p.graph.name} for p in self.passes]
        return {
            "watergraph_frame": DESCRIPTION_VERSION,
            "frame": self.name,
            "targets": targets,
            "passes": [{"name": p.graph.name, "doc": comment_text((p.graph.doc or "").strip().split("\n")[0]),
                        "reads": dict(sorted(p.reads.items())), "writes": p.writes} for p in self.passes],
        }


def _textures(graph: Graph) -> dict[str, str]:
    """The texture inputs a graph declares (its functions' included): name -> "color" | "depth"."""
    return {name: kind for name, (kind, _) in _texture_inputs(graph).items()}


def _texture_inputs(graph: Graph) -> dict[str, tuple[str, str]]:
    """The texture inputs a graph declares: name -> (kind, wrap)."""
    from .passes import compile_graph

    return {texture.name: (texture.kind, texture.wrap) for texture in compile_graph(graph).textures}


def _application_targets(graphs: tuple[Graph, ...], declared: list[dict[str, tuple[str, str]]]) -> set[str]:
    """The names a pass's target may not take: the application targets the passes read, ``frame_color``
    and ``output`` (which no texture may be named: a reserved word). A pass ``scene`` then writes
    ``scene_color_2`` where a pass reads the application's ``scene_color``, rather than silently
    taking that target's place.

    An application target is one texture for every pass that reads it, so the passes must declare it
    alike, as the declarations of one graph must: of one kind, and with one wrap mode (three.js keeps
    the wrap mode on the texture, so the frame module cannot give two passes two)."""
    first: dict[str, tuple[str, str, str]] = {}
    for graph, textures in zip(graphs, declared, strict=True):
        for texture, (kind, wrap) in textures.items():
            kind_0, wrap_0, pass_0 = first.setdefault(texture, (kind, wrap, graph.name))
            if kind_0 != kind:
                raise InputError(f"passes '{pass_0}' and '{graph.name}' read the target '{texture}' as a {kind_0} "
                                 f"and as a {kind} texture", location=graph.loc, expected=f"a {kind_0} texture",
                                 found=kind)
            if wrap_0 != wrap and texture != PREVIOUS_COLOR:  # (each pass's frame_color is another target)
                raise InputError(f"passes '{pass_0}' and '{graph.name}' read the target '{texture}' with wrap "
                                 f"'{wrap_0}' and '{wrap}'", location=graph.loc, expected=f"wrap={wrap_0!r}",
                                 found=f"wrap={wrap!r}")
    return set(first) | {PREVIOUS_COLOR, OUTPUT}


def _free_name(name: str, taken: set[str]) -> str:
    """``name``, or ``name_2``, ``name_3``, ... whichever is not taken."""
    candidate, count = name, 1
    while candidate in taken:
        count += 1
        candidate = f"{name}_{count}"
    return candidate


def frame(name: str, *graphs: Graph) -> Frame:
    """Chain ``graphs`` into one frame, in order: each reads the previous one's colour as ``frame_color``."""
    if not graphs:
        raise InputError("a frame needs at least one pass", expected="one or more graphs", found="none")
    names = [g.name for g in graphs]
    for graph in graphs:
        if not isinstance(graph, Graph):
            raise InputError("a frame pass must be a graph", expected="a wg.graph", found=type(graph).__name__)
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise InputError("two passes of one frame share a name", expected="distinct graph names",
                         found=", ".join(duplicates))
    declared = [_texture_inputs(graph) for graph in graphs]
    taken = _application_targets(graphs, declared)
    passes: list[FramePass] = []
    for index, (graph, inputs) in enumerate(zip(graphs, declared, strict=True)):
        textures = {name: kind for name, (kind, _) in inputs.items()}
        if index == 0 and PREVIOUS_COLOR in textures:
            raise InputError(f"the first pass '{graph.name}' reads '{PREVIOUS_COLOR}', but no pass comes before it",
                             location=graph.loc, expected="a first pass that reads application targets only",
                             found=PREVIOUS_COLOR)
        if textures.get(PREVIOUS_COLOR) == "depth":
            raise InputError(f"pass '{graph.name}' reads '{PREVIOUS_COLOR}' as a depth texture",
                             location=graph.loc, expected="a colour texture", found="depth")
        reads = {texture: (passes[-1].writes if texture == PREVIOUS_COLOR else texture) for texture in textures}
        writes = OUTPUT if index == len(graphs) - 1 else _free_name(f"{graph.name}_color", taken)
        taken.add(writes)
        passes.append(FramePass(graph, reads, writes))
    return Frame(name, tuple(passes))


__all__ = ["COLOR_FORMAT", "DEPTH_FORMAT", "OUTPUT", "PREVIOUS_COLOR", "Frame", "FramePass", "frame"]
