"""Random frames (chains of 2-4 full-frame passes), and their oracles: the fuzzer's frame tier.

A frame is written as one Python module, as a user would write it: each pass is an ordinary random
graph from :class:`~.generator.Generator` (its ``@wg.function`` s and loops included), defined in a
function of its own so that the passes' Python names never meet, then ``wg.frame(...)`` chains them
as ``fuzz_frame`` (``emit_frame(fuzz_frame)`` writes its files; ``watergraph compile`` finds the passes).
What the graphs cannot show and the frames add:

* naming across passes: pass names (and the frame's) that are reserved words, the frame module's own
  JavaScript names (``need``, ``passes``, ``FRAME``), names of generated targets (a pass ``scene``
  writes ``scene_color``; ``output``); two passes with the same labels and function names;
* uniforms shared between passes (one table for the frame: a name has one type and default, as a
  user reusing an input would write it), application targets read by several passes (``scene_color``,
  ``scene_depth``; declared alike in every pass, as ``wg.frame`` requires), and ``frame_color`` (the
  previous pass's RGBA8
  colour) read by later passes -- never by the first -- with ``sample``, ``sample_level``, ``load``
  and ``size``, clamped or repeated.

Oracles, in order (a failure's stage names its class, as in ``oracles.py``):

1. **build / compile / emit**: the module traces, each pass compiles, the chain emitter writes every file;
2. **description**: the ``.frame.json`` says what the frame does: each texture a pass declares reads
   the target of that name from the application, ``frame_color`` reads the previous pass's target,
   every target has one name and the format of its kind, every shader file it names was written;
   and the frame chained again from its passes' JSON round trips emits the same bytes;
3. **validate**: every pass's shaders through their real compilers (glslang, moderngl, naga); the
   TSL pass modules and the ``.frame.tsl.js`` through three.js in Node, batched
   (:func:`validate_frame_tsl_batch`, the validators ``watergraph validate`` runs on a frame's
   folder): the frame factory builds with the targets its description names, from every ``start``,
   and refuses each missing target by name;
4. **render / mismatch**: ``conformance.chain.conform_frame`` renders the chain on each backend (a
   status of ``error`` or ``unavailable`` is a failure; its own pass/fail verdict is at the default
   tolerance without conditioning, so it is not an oracle here), and each pass of each backend's
   chain is compared with the NumPy reference at the default tolerance on its well-conditioned pixels;
5. **module**: on each three.js backend the ``.frame.tsl.js`` itself renders the chain
   (:func:`watergraph.harness.three_frame.render_frame_module`: three wires the passes and renders
   the RGBA8 targets), started after the last pass that reads what the module takes from three
   (``time``, G-buffer builtins) on that backend's own image of it; its final image is judged like
   the chain's last pass, against the reference fed that backend's previous image.

The rule across passes. Pass k+1 reads pass k's image rounded to 8 bits, so a last-bit difference in
pass k can move a texel by 1/255, and a chaotic pass k+1 amplifies it. Errors therefore never
compound: **each pass of a backend's chain is judged against the reference fed the very bytes that
backend's own pass k wrote** (its ``frame_color``; the application targets are the same for every
backend). This checks the chain wiring too -- a pass that read anything but its own backend's
previous image (the reference's, a stale texture) disagrees with a reference fed that image -- and
it needs no tolerance of its own: the reference of pass k+1 is conditioned by the graph tier's rule
(``oracles.stable_pixels``), which treats a ``frame_color`` read like any colour texture read
(filtered reads disturbed by the measured 8-bit filtering error, loads exact, NaN-made values left
out). A pass whose pixels are mostly unstable is not compared; the frame's ``stable_fraction`` is
the share of all its passes' pixels compared on its worst backend. Measured on frames 0-59: 83% of
the pixels compared on average, 59 of 60 frames over half; by pass, 80% of first passes compared,
91% of later passes that do not read ``frame_color`` and 70% of those that do (the rule's 1.5/255 on
every filtered read leaves out a pixel that follows a read closely, even where the read is exact:
``sample(screen_uv())`` of a same-size ``frame_color`` hits texel centres, exact on llvmpipe and
lavapipe to 1.5e-5/255).
"""

from __future__ import annotations

import json
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import watergraph as wg
from watergraph.backends.frame_emit import emit_frame
from watergraph.backends.numpy_reference import evaluate_program
from watergraph.backends.validate import is_frame_module, node_frame_tsl, node_tsl, validate_files
from watergraph.errors import BackendUnavailable, NonFiniteConstantError, WatergraphError
from watergraph.frame import COLOR_FORMAT, DEPTH_FORMAT, OUTPUT, PREVIOUS_COLOR
from watergraph.harness.chain import pass_inputs, stored_rgba8
from watergraph.harness.render import DEPTH_CONVENTION, inputs_for
from watergraph.harness.three_frame import THREE_FRAME_BACKENDS, render_frame_module
from watergraph.naming import file_stem
from watergraph.passes import compile_graph
from watergraph.program import Program

from .generator import PLAIN_NAMES, TRICKY_NAMES, Chooser, Generator, GraphSource, _Scope, _texture_read
from .oracles import (
    CPU_BACKENDS,
    MIN_STABLE_FRACTION,
    Failure,
    Verdict,
    compare_images,
    fuzz_inputs,
    stable_pixels,
    tolerance_for_driver_error,
)

PASS_BUDGET = 24
"""Values per pass: a 3-pass frame is then about the size of one graph of the graph tier."""
FRAME_SIZES = ((16, 12), (16, 12), (12, 16), (31, 17), (3, 2), (1, 1), (16, 2))
FRAME_NAMES = ("lake", "post", "frame", "output", "2nd pass", "Wave Height", "main", "default", "createLake", "u")
FRAME_PASS_NAMES = ("scene", "fog", "sky", "frame", "frame_color", "scene_color", "need", "passes", "FRAME", "order",
                    "first", "previous", "camera", "targets", "start", "pass0", "create", "Frame", "lake", "output")
"""Pass names of the frame's own: the frame module's JavaScript names, and names whose target
(``<name>_color``) is also a texture name below; half the passes get one."""
PASS_NAMES = (*TRICKY_NAMES, *PLAIN_NAMES)
FRAME_TEXTURES = {"color": ("scene_color", "scene_color", "reflection", "albedo", "fog_color", "sky_color", "u"),
                  "depth": ("scene_depth", "scene_depth", "u")}
"""Texture names by kind (not ``frameColor`` beside ``frame_color``: TSL refuses two textures of one
camelCase key with a clear TargetError, by design)."""
PREVIOUS_CHANCE = 0.5
"""How often a later pass's colour read is ``frame_color``."""
PREVIOUS_LEAF_CHANCE = 0.5
"""How often a float or vec4 leaf of a later pass is a read of ``frame_color`` (texture reads are one
rule among many: without these leaves 47 of the first 200 frames read the previous pass, with them 136)."""
PREVIOUS_SIZE_CHANCE = 0.1
"""How often a vec2 leaf of a later pass is ``frame_color.size()`` (vec2 leaves are mostly coordinates)."""
SCENE_LEAF_CHANCE = 0.2
"""How often a float or vec4 leaf of any pass reads the application's ``scene_color`` or
``scene_depth`` (so that several passes of a frame read the same targets)."""
LEAF_DEPTH = 7
"""The depth at which a leaf's read picks its coordinates: ``Generator.value`` makes leaves there."""
HEADER = ["import watergraph as wg", "from watergraph import bits", ""]


@dataclass
class FrameInputs:
    """What the passes of one frame share while they are generated."""

    uniforms: dict[str, tuple[str, str]] = field(default_factory=dict)
    targets: dict[str, tuple[str, str]] = field(default_factory=dict)  # texture -> (kind, wrap), in every pass


class PassGenerator(Generator):
    """A :class:`Generator` for one pass: textures from the frame's targets, uniforms from its table."""

    def __init__(self, chooser: Chooser, budget: int, index: int, shared: FrameInputs) -> None:
        super().__init__(chooser, budget)
        self.index = index
        self.shared = shared
        self.uniforms = shared.uniforms  # one table for the frame: a name keeps its type and default
        self.next_read: str | None = None  # the kind of read a leaf asked texture() for

    def leaf(self, type_: str, scope: _Scope) -> str:
        chance = {"float": PREVIOUS_LEAF_CHANCE, "vec4": PREVIOUS_LEAF_CHANCE, "vec2": PREVIOUS_SIZE_CHANCE}
        if self.index > 0 and type_ in chance and self.c.chance(chance[type_]):
            self.next_read = "previous"  # what a post-process pass is made of: a read of the previous colour
            return _texture_read(type_, self, scope, LEAF_DEPTH)[0]
        if type_ in ("float", "vec4") and self.c.chance(SCENE_LEAF_CHANCE):
            self.next_read = "scene"
            return _texture_read(type_, self, scope, LEAF_DEPTH)[0]
        return super().leaf(type_, scope)

    def texture(self, kind: str) -> str:
        read, self.next_read = self.next_read, None
        if kind == "color" and self.index > 0 and (read == "previous" or self.c.chance(PREVIOUS_CHANCE)):
            name = PREVIOUS_COLOR
        elif read == "scene":
            name = "scene_depth" if kind == "depth" else "scene_color"
        else:
            name = self.c.pick(FRAME_TEXTURES[kind])
        wrap = "repeat" if kind == "color" and self.c.chance(0.4) else "clamp"
        if name == PREVIOUS_COLOR and kind == "color":
            taken = self.textures.get(name, (kind, wrap)) != (kind, wrap)  # each pass's own previous target
        else:  # an application target is declared alike in every pass, as in one graph (wg.frame checks)
            taken = self.shared.targets.get(name, (kind, wrap)) != (kind, wrap)
        if taken or (name == PREVIOUS_COLOR and kind != "color"):
            name = f"{name}_{kind}_{wrap}"  # another input
        self.textures[name] = (kind, wrap)
        if name != PREVIOUS_COLOR:
            self.shared.targets[name] = (kind, wrap)
        self.ops.add("texture")
        return f"wg.texture({name!r}, {kind!r}, wrap={wrap!r})"


def generate_frame(chooser: Chooser, budget: int = PASS_BUDGET) -> GraphSource:
    """One random frame module from ``chooser``; it defines ``fuzz_frame``. ``budget`` is per pass."""
    count = chooser.integer(2, 4)
    size = chooser.pick(FRAME_SIZES)
    frame_name = chooser.pick(FRAME_NAMES)
    shared = FrameInputs()
    lines = list(HEADER)
    names: list[str] = []
    ops: set[str] = set()
    textures: dict[str, tuple[str, str]] = {}
    for index in range(count):
        name = chooser.pick(FRAME_PASS_NAMES if chooser.chance(0.5) else PASS_NAMES)
        while name in names:  # a frame's passes have distinct names (wg.frame refuses others)
            name = f"{name}_{index}"
        names.append(name)
        generator = PassGenerator(chooser, budget, index, shared)
        generator.graph_name = name
        graph = generator.module()
        body = graph.text.split("\n")
        assert body[:len(HEADER)] == HEADER, body[:3]
        lines += [f"def define_pass_{index}():", *[f"    {line}" if line else "" for line in body[len(HEADER):]],
                  "    return fuzz", "", ""]
        ops |= graph.ops
        textures.update(graph.textures)
    # the passes at module level too: `watergraph compile` finds them there
    lines += [f"pass_{index} = define_pass_{index}()" for index in range(count)]
    lines.append(f"fuzz_frame = wg.frame({json.dumps(frame_name)}, {', '.join(f'pass_{k}' for k in range(count))})")
    lines.append("")
    return GraphSource("\n".join(lines), ops, size, textures, list(chooser.record), budget)


def build_frame(source: GraphSource) -> wg.Frame:
    namespace: dict[str, Any] = {}
    exec(compile(source.text, "fuzz_frame.py", "exec"), namespace)  # the generated module, as a user would run it
    return namespace["fuzz_frame"]


# --- the oracles ----------------------------------------------------------------------------------


def check_frame(source: GraphSource, backends: tuple[str, ...] = CPU_BACKENDS, validate: bool = True) -> Verdict:
    """Every frame oracle on one generated frame but the batched three.js one (all failures collected)."""
    verdict = Verdict(source)
    fail = verdict.failures
    try:
        frame = build_frame(source)
    except NonFiniteConstantError:  # wg.frame compiles its passes: normalize(vec3(0)), rightly refused
        verdict.stable_fraction = 0.0
        return verdict
    except WatergraphError as error:
        fail.append(Failure("build", str(error)))
        return verdict
    except Exception as error:  # a traceback from the DSL or wg.frame is a bug, whatever the input
        fail.append(Failure("build", f"{type(error).__name__}: {error}"))
        return verdict
    try:
        programs = [compile_graph(p.graph) for p in frame.passes]
    except NonFiniteConstantError:  # normalize(vec3(0)) in some pass: an undefined graph, rightly refused
        verdict.stable_fraction = 0.0
        return verdict
    except Exception as error:
        fail.append(Failure("compile", f"{type(error).__name__}: {error}"))
        return verdict
    verdict.program = programs[-1]
    try:
        verdict.texts = emit_frame(frame, programs)
    except Exception as error:
        fail.append(Failure("emit", f"{type(error).__name__}: {error}"))
        return verdict
    fail += [Failure("description", problem) for problem in description_problems(frame, programs, verdict.texts)]
    _json_round_trip(frame, verdict.texts, fail)
    if validate:
        _validate_shaders(verdict.texts, fail)
    if backends:
        _render_and_compare(frame, programs, source.size, backends, verdict)
    return verdict


def description_problems(frame: wg.Frame, programs: list[Program], files: dict[str, str]) -> list[str]:
    """What the emitted ``.frame.json`` gets wrong about the frame (see the module docstring, oracle 2)."""
    description = json.loads(files[f"{file_stem(frame.name)}.frame.json"])
    problems = []
    targets = {t["name"]: t for t in description["targets"]}
    if len(targets) != len(description["targets"]):
        problems.append(f"a target name is used twice: {[t['name'] for t in description['targets']]}")
    previous = None
    for index, (entry, program) in enumerate(zip(description["passes"], programs, strict=True)):
        if entry["name"] != program.name:
            problems.append(f"pass {index} is named {entry['name']!r}, its graph {program.name!r}")
        declared = {texture.name: texture.kind for texture in program.textures}
        if set(entry["reads"]) != set(declared):
            problems.append(f"pass {program.name!r} reads {sorted(entry['reads'])}, declares {sorted(declared)}")
        for texture, kind in declared.items():
            target = targets.get(entry["reads"].get(texture, ""), {})
            if texture == PREVIOUS_COLOR:
                if target.get("name") != previous or target.get("written_by") != description["passes"][index - 1][
                        "name"]:
                    problems.append(f"pass {program.name!r} reads {PREVIOUS_COLOR} from {target.get('name')!r}, "
                                    f"not from the previous pass's target {previous!r}")
            elif target.get("name") != texture or target.get("provided_by") != "application":
                problems.append(f"pass {program.name!r} reads its texture {texture!r} from {target!r}, not from "
                                "the application's target of that name")
            elif target["format"] != (DEPTH_FORMAT if kind == "depth" else COLOR_FORMAT):
                problems.append(f"target {texture!r} is {target['format']}, read as {kind}")
        previous = entry["writes"]
        if targets.get(previous, {}).get("written_by") != program.name:
            problems.append(f"pass {program.name!r} writes {previous!r}, which the targets do not say it writes")
        missing = sorted(set(entry["shaders"].values()) - set(files))
        if missing:
            problems.append(f"pass {program.name!r} names shader files that were not written: {missing}")
    if previous != OUTPUT:
        problems.append(f"the last pass writes {previous!r}, not {OUTPUT!r}")
    return problems


def _json_round_trip(frame: wg.Frame, files: dict[str, str], fail: list[Failure]) -> None:
    """The frame chained again from its passes' JSON round trips emits the same bytes, every file."""
    from watergraph import serialize

    try:
        again = emit_frame(wg.frame(frame.name, *[serialize.loads(serialize.dumps(p.graph)) for p in frame.passes]))
    except Exception as error:
        fail.append(Failure("metamorphic:json", f"{type(error).__name__}: {error}"))
        return
    changed = sorted(name for name in set(files) | set(again) if files.get(name) != again.get(name))
    if changed:
        fail.append(Failure("metamorphic:json", f"{len(changed)} files differ after a JSON round trip: "
                            f"{', '.join(changed[:4])}"))


def _validate_shaders(files: dict[str, str], fail: list[Failure]) -> None:
    """Every pass's GLSL and WGSL through glslang, moderngl and naga (TSL: the Node batch)."""
    with tempfile.TemporaryDirectory(prefix="wg-fuzz-frame-") as scratch:
        paths = []
        for name, text in files.items():
            if name.endswith((".frag", ".wgsl")):
                Path(scratch, name).write_text(text)
                paths.append(str(Path(scratch, name)))
        try:
            results = validate_files(paths)
        except BackendUnavailable as error:
            fail.append(Failure("validate:unavailable", str(error)))
            return
    for result in results:
        if not result.ok:
            fail.append(Failure(f"validate:{result.validator}", f"{Path(result.path).name}: {result.message}"))


def validate_frame_tsl_batch(verdicts: list[Verdict]) -> None:
    """three.js in Node on every frame's TSL, as ``watergraph validate`` checks a frame's folder: the
    pass modules as the graph tier checks them (one process for the batch), then each
    ``.frame.tsl.js`` built from every start (``backends/node_tools/check_frame.mjs``)."""
    with tempfile.TemporaryDirectory(prefix="wg-fuzz-frame-tsl-") as scratch:
        modules: dict[str, Verdict] = {}
        frames: dict[str, Verdict] = {}
        for k, verdict in enumerate(verdicts):
            if not any(name.endswith(".frame.json") for name in verdict.texts):
                continue
            folder = Path(scratch, f"case{k}")
            folder.mkdir()
            for name, text in verdict.texts.items():
                (folder / name).write_text(text)
            for name in verdict.texts:
                path = str(folder / name)
                if is_frame_module(path):
                    frames[path] = verdict
                elif name.endswith(".tsl.js"):
                    modules[path] = verdict
        if not frames:
            return
        for result in [*node_tsl(list(modules)), *node_frame_tsl(list(frames))]:
            if not result.ok:
                (modules | frames)[result.path].failures.append(
                    Failure(f"validate:{result.validator}", f"{Path(result.path).name}: {result.message}"))


def _render_and_compare(frame: wg.Frame, programs: list[Program], size: tuple[int, int], backends: tuple[str, ...],
                        verdict: Verdict) -> None:
    """The chain on each backend (through ``conform_frame``), each pass against the reference fed that
    backend's own previous image (the rule in the module docstring)."""
    from watergraph.conformance.chain import conform_frame

    fail = verdict.failures
    try:
        results, images = conform_frame(frame, list(backends), size, fuzz_inputs)
    except Exception as error:  # conform_frame reports a backend's watergraph errors itself
        fail.append(Failure("conformance", f"{type(error).__name__}: {error}"))
        return
    references: dict[tuple[int, str, bytes], Any] = {}
    fractions = []
    for result in results:
        if result.status in ("error", "unavailable"):
            fail.append(Failure(f"render:{result.backend}", f"{result.status}: {result.note}"))
            continue
        chain = images[result.backend]
        convention = DEPTH_CONVENTION[result.backend]
        compared = 0
        for index, program in enumerate(programs):
            previous = chain[index - 1] if index else None
            key = (index, convention, b"" if previous is None else stored_rgba8(previous).tobytes())
            if key not in references:
                try:
                    references[key] = _reference(program, previous, size, convention)
                except Exception as error:
                    fail.append(Failure("render:numpy", f"pass {index}: {type(error).__name__}: {error}"))
                    return
            reference, mask, tolerance = references[key]
            if mask.mean() < MIN_STABLE_FRACTION:
                continue  # an ill-conditioned pass: not compared (the frame's stable_fraction says how many)
            compared += int(mask.sum())
            before = len(fail)
            compare_images(f"mismatch:{result.backend}", chain[index], reference, mask, tolerance, fail)
            for failure in fail[before:]:
                failure.message = f"pass {index} {program.name!r}: {failure.message}"
        fractions.append(compared / (len(programs) * size[0] * size[1]))
        if result.backend in THREE_FRAME_BACKENDS:
            _module_oracle(frame, programs, size, result.backend, chain, references, fail)
    if fractions:
        verdict.stable_fraction = min(fractions)


def _module_oracle(frame: wg.Frame, programs: list[Program], size: tuple[int, int], backend: str,
                   chain: list[np.ndarray], references: dict[tuple[int, str, bytes], Any], fail: list[Failure]) -> None:
    """Oracle 5: the chain module's final image on ``backend``, started after the last pass reading
    ``time`` or a G-buffer builtin, judged like the chain's last pass (the reference fed ``chain[-2]``)."""
    from watergraph.backends.glsl import GBUFFER_BUILTINS

    from_three = [i for i, p in enumerate(programs) if any(b == "time" or b in GBUFFER_BUILTINS for b in p.builtins)]
    start = from_three[-1] + 1 if from_three else 0
    last = len(programs) - 1
    key = (last, DEPTH_CONVENTION[backend], b"" if last == 0 else stored_rgba8(chain[-2]).tobytes())
    if start > last or key not in references:
        return  # the last pass reads three's clock or G-buffer; or its reference failed (reported)
    reference, mask, tolerance = references[key]
    if mask.mean() < MIN_STABLE_FRACTION:
        return
    try:
        image = render_frame_module(frame, backend, fuzz_inputs, size, start=frame.passes[start].graph.name
                                    if start else None, previous=chain[start - 1] if start else None)
    except Exception as error:
        fail.append(Failure(f"module:{backend}", f"{type(error).__name__}: {error}"))
        return
    before = len(fail)
    compare_images(f"module:{backend}", image, reference, mask, tolerance, fail)
    for failure in fail[before:]:
        failure.message = f"chain module from pass {start}: {failure.message}"


def _reference(program: Program, previous: np.ndarray | None, size: tuple[int, int], convention: str
               ) -> tuple[np.ndarray, np.ndarray, dict[str, float]]:
    """One pass's reference in ``convention``, fed ``previous`` as ``frame_color`` the way the harness
    feeds every backend: its image, mask of well-conditioned pixels, and tolerance."""
    like = next(backend for backend, c in DEPTH_CONVENTION.items() if c == convention)
    inputs = inputs_for(program, like, size, pass_inputs(fuzz_inputs, previous))
    reference = evaluate_program(program, inputs, size, depth_range=convention)
    mask, disturbed = stable_pixels(program, inputs, size, reference, convention)
    return reference, mask, tolerance_for_driver_error(reference, disturbed, mask)


__all__ = ["build_frame", "check_frame", "description_problems", "generate_frame", "validate_frame_tsl_batch"]
