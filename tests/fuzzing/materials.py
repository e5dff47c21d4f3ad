"""Random well-typed materials (a vertex stage and a fragment stage), and their oracles.

The generator is :class:`~.generator.Generator` with stage-aware leaves: the vertex part of the
material reads mesh attributes, uniforms and per-draw builtins and never a texture; the fragment
part reads everything a full-screen graph may, plus the vertex part's float values (which the stage
pass turns into varyings, or recomputes per fragment). The material returns

* ``position``: ``vertex_position() + offset * fuzz_displacement``, ``offset`` squashed into (-0.5, 0.5);
* ``normal`` (sometimes): a squashed vertex value;
* ``color``: a squashed fragment value.

Oracles, in order:

1. **build / compile / emit**: the material traces, compiles and emits its six files;
2. **validate**: glslang on the four GLSL stages, moderngl linking them, naga, three.js in Node
   (batched with the graphs' TSL, see ``oracles.validate_tsl_batch``);
3. **vertex**: the vertex probes (moderngl, wgpu and the four browser backends: transform feedback,
   a compute pass, three.js's positionNode in a compute kernel) agree with the NumPy vertex stage on a
   displaced grid under the standard camera, on the well-conditioned vertices;
4. **image**: the material drawn on a grid that covers clip space exactly (identity matrices,
   ``fuzz_displacement = 0``, so ``w = 1`` and the interpolation is affine) agrees with a NumPy
   rasterisation of the same grid: the vertex stage evaluated at the vertices, varyings interpolated
   barycentrically at the pixel centres, the fragment stage evaluated per pixel.

The conditioning rule is the graphs' (``oracles.py``), applied through both stages: the vertex stage,
the interpolation and the fragment stage are disturbed together, in each of the rule's directions.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from watergraph.backends.clike import VERTEX_ATTRIBUTES
from watergraph.backends.numpy_reference import _Frame
from watergraph.backends.numpy_stages import evaluate_vertex_stage
from watergraph.backends.registry import material_files
from watergraph.errors import BackendUnavailable, NonFiniteConstantError, StageError, WatergraphError
from watergraph.harness.mesh import Mesh, mesh_inputs, plane_mesh
from watergraph.harness.render import DEPTH_CONVENTION
from watergraph.passes import compile_graph
from watergraph.program import Program

from .generator import FLOATS, RULES, Chooser, Generator, GraphSource, _Scope, _texture_read
from .oracles import (
    BROWSER_BACKENDS,
    DIRECTIONS,
    STABLE,
    Failure,
    Verdict,
    compare_images,
    disturbance,
    guarded,
    texture_data,
    tolerance_for_driver_error,
    undefined_rows,
)

MATERIAL_BACKENDS = ("moderngl", "wgpu")
GRID = 6
"""Quads per side of the clip-space grid: vertices at 1/3 steps, so a varying that is not affine in
the position is really interpolated (and no pixel centre of the sizes used lies on a grid line)."""
VERTEX_RELATIVE = 4e-4
"""Vertex outputs agree within this, relative to max(1, |value|): 2^-20 per op over the ~60 ops a
generated value may chain, with SwiftShader-free backends (llvmpipe and lavapipe fuse multiply-adds)."""
VERTEX_STABLE = VERTEX_RELATIVE / 4
"""A vertex output is compared only if every disturbed evaluation stays this close (the pixels' ratio)."""
IMAGE_SIZE = (20, 14)
VERTEX_LEAVES = {
    "float": ("wg.time()", "wg.vertex_uv().x", "wg.vertex_position().x", "wg.vertex_normal().y"),
    "vec2": ("wg.vertex_uv()", "wg.vertex_position().xz", "wg.vertex_uv().yx"),
    "vec3": ("wg.vertex_position()", "wg.vertex_normal()", "wg.camera_position()", "wg.vertex_position().zyx"),
    "vec4": ("wg.vec4(wg.vertex_position(), 1.0)",),
    "mat4": ("wg.model_matrix()", "wg.view_matrix()", "wg.projection()"),
}


class MaterialGenerator(Generator):
    """A :class:`Generator` whose leaves follow the stage being written (see the module docstring)."""

    def __init__(self, chooser: Chooser, budget: int = 40) -> None:
        super().__init__(chooser, budget)
        self.stage = "vertex"

    def leaf(self, type_: str, scope: _Scope) -> str:
        if self.stage != "vertex":
            return super().leaf(type_, scope)
        options = [lambda: self.constant(type_)]
        if type_ != "bool":
            options.append(lambda: self.uniform(type_))
        for text in VERTEX_LEAVES.get(type_, ()):
            options.append(lambda text=text: (self.ops.add("builtin"), text)[1])
        if scope.kind == "loop" and type_ == "int":
            options.append(lambda: self.loop_index(scope))
        return self.c.pick(options)()

    def rules(self, type_: str) -> list[Any]:
        if self.stage == "vertex":  # no texture per vertex
            return [rule for rule in RULES[type_] if rule is not _texture_read]
        return RULES[type_]

    def material(self) -> GraphSource:
        vertex = _Scope("graph", 1, [], {})
        offset = self.value("vec3", vertex, 0)
        normal = self.value("vec3", vertex, 0) if self.c.chance(0.4) else None
        for type_ in FLOATS:  # more per-vertex values for the fragment part to read
            if self.c.chance(0.5):
                self.value(type_, vertex, 0)
        self.stage = "fragment"
        self.budget = max(self.budget, 12)
        fragment = _Scope("graph", 1, vertex.lines, {t: list(vertex.pool.get(t, [])) for t in FLOATS})
        color_type = self.c.pick(FLOATS)
        color = self.value(color_type, fragment, 0)
        squashed = f"{color} * 0.5 / (wg.abs({color}) + 1.0) + 0.5"
        if color_type != "vec4":
            squashed = {"float": f"wg.vec4(wg.vec3({squashed}), 1.0)", "vec2": f"wg.vec4({squashed}, 0.25, 1.0)",
                        "vec3": f"wg.vec4({squashed}, 1.0)"}[color_type]
        outputs = [f'"position": wg.vertex_position() + {offset} * 0.5 / (wg.abs({offset}) + 1.0) '
                   '* wg.uniform("fuzz_displacement", wg.float, 1.0)']
        if normal is not None:
            outputs.append(f'"normal": wg.vec3(0.0, 1.0, 0.0) + {normal} * 0.5 / (wg.abs({normal}) + 1.0)')
        outputs.append(f'"color": {squashed}')
        lines = ["import watergraph as wg", "from watergraph import bits", "", *self.functions, "",
                 '@wg.material(name="fuzz_material")', "def fuzz():", *fragment.lines,
                 "    return {" + ", ".join(outputs) + "}", ""]
        return GraphSource("\n".join(lines), self.ops, IMAGE_SIZE, dict(self.textures), list(self.c.record),
                           self.initial_budget)


def generate_material(chooser: Chooser, budget: int = 40) -> GraphSource:
    return MaterialGenerator(chooser, budget).material()


# --- the references --------------------------------------------------------------------------------


def clip_space_grid(quads: int = GRID) -> Mesh:
    """A ``quads`` x ``quads`` grid over clip space's [-1, 1]^2 at z = 0 (normal +z)."""
    steps = np.linspace(-1.0, 1.0, quads + 1)
    x, y = np.meshgrid(steps, steps)  # row j is y = steps[j]
    vertices = np.zeros(((quads + 1) ** 2, 8), np.float32)
    vertices[:, 0], vertices[:, 1], vertices[:, 5] = x.reshape(-1), y.reshape(-1), 1.0
    vertices[:, 6], vertices[:, 7] = (x.reshape(-1) + 1.0) / 2.0, (y.reshape(-1) + 1.0) / 2.0
    corner = (np.arange(quads)[:, None] * (quads + 1) + np.arange(quads)[None, :]).reshape(-1)
    a, b, c, d = corner, corner + 1, corner + quads + 1, corner + quads + 2
    indices = np.stack([a, b, c, b, d, c], axis=1).reshape(-1).astype(np.uint32)
    return Mesh(vertices, indices)


def identity_inputs(program: Program, size: tuple[int, int], convention: str) -> dict[str, Any]:
    """Identity camera and model (clip = position), no displacement, the fuzzer's textures."""
    inputs = mesh_inputs(size, convention)
    eye = np.eye(4)
    inputs.update(view=eye, projection=eye, inverse_view=eye, inverse_projection=eye, model_matrix=eye,
                  fuzz_displacement=0.0)
    return _with_textures(program, inputs)


def _with_textures(program: Program, inputs: dict[str, Any]) -> dict[str, Any]:
    for texture in program.textures:  # RGBA8 as every GPU backend uploads it
        data = texture_data(texture.name, texture.kind)
        if texture.kind == "color":
            data = (np.clip(np.rint(data * 255.0), 0, 255) / 255.0).astype(np.float32)
        inputs[texture.name] = data
    return {k: v for k, v in inputs.items() if k in _known_inputs(program)}


def _known_inputs(program: Program) -> set[str]:
    from watergraph.dsl import BUILTINS

    return {u.name for u in program.uniforms} | {t.name for t in program.textures} | set(BUILTINS)


def rasterised_reference(program: Program, inputs: dict[str, Any], size: tuple[int, int], mesh: Mesh,
                         perturb: Any = None, depth_range: str = "gl") -> np.ndarray:
    """The material's image on :func:`clip_space_grid` by NumPy: top row first, (H, W, 4)."""
    stage = program.vertex
    assert stage is not None
    outputs = evaluate_vertex_stage(program, mesh.attributes, inputs, perturb, depth_range, size)
    width, height = size
    cols, rows = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    x = (cols / width * 2.0 - 1.0).reshape(-1)
    y = (1.0 - rows / height * 2.0).reshape(-1)  # top row first
    cell_x = np.clip(np.floor((x + 1.0) / 2.0 * GRID), 0, GRID - 1).astype(int)
    cell_y = np.clip(np.floor((y + 1.0) / 2.0 * GRID), 0, GRID - 1).astype(int)
    fx, fy = (x + 1.0) / 2.0 * GRID - cell_x, (y + 1.0) / 2.0 * GRID - cell_y
    a = cell_y * (GRID + 1) + cell_x
    b, c, d = a + 1, a + GRID + 1, a + GRID + 2
    lower = fx + fy <= 1.0  # triangle (a, b, c); else (b, d, c)
    weights = np.where(lower[:, None], np.stack([1 - fx - fy, fx, fy, 0 * fx], 1),
                       np.stack([0 * fx, 1 - fy, 1 - fx, fx + fy - 1], 1))
    frame = _Frame(program, inputs, width, height, depth_range, perturb,
                   [b for b in program.builtins if b not in VERTEX_ATTRIBUTES])
    for varying in stage.varyings:
        values = outputs[varying.name].astype(np.float64)
        interpolated = sum(weights[:, k:k + 1] * values[corner] for k, corner in enumerate((a, b, c, d)))
        interpolated = interpolated.astype(np.float32)
        if perturb is not None:
            interpolated = perturb("mix", interpolated, [interpolated])
        frame.varyings.append(interpolated)
    with np.errstate(all="ignore"):
        image = np.array(frame.output())  # writable
    # A vertex whose position is not exactly its grid point (offset * 0 is NaN where the offset is
    # not finite) is dropped or moved by a GPU: the pixels of its triangles are left out (NaN).
    exact = outputs if perturb is None else evaluate_vertex_stage(program, mesh.attributes, inputs, None,
                                                                  depth_range, size)
    moved = ~(exact["position"] == mesh.vertices[:, :3]).all(axis=1)
    corners = np.where(lower[:, None], np.stack([a, b, c], 1), np.stack([b, d, c], 1))
    image.reshape(-1, 4)[moved[corners].any(axis=1)] = np.nan
    return image


def _stable(values: list[np.ndarray], reference: np.ndarray, limit: float, relative: bool) -> np.ndarray:
    scale = np.maximum(1.0, np.abs(reference.astype(np.float64))) if relative else 1.0
    mask = np.isfinite(reference).all(axis=-1)
    for disturbed in values:
        with np.errstate(invalid="ignore"):
            mask &= (np.abs(disturbed.astype(np.float64) - reference) <= limit * scale).all(axis=-1)
    return mask


def _disturbed(evaluate: Any, seed: int = 0) -> tuple[list[Any], list[np.ndarray]]:
    """The evaluations in each of the rule's directions, and the rows (vertices or pixels) where an
    op took a NaN operand (see ``oracles.disturbance``)."""
    results, poisoned = [], []
    for direction in range(DIRECTIONS):
        hook = disturbance(np.random.default_rng([seed, direction]), across_ties=direction > 0)
        results.append(evaluate(hook))
        poisoned += hook.poisoned
    return results, poisoned


# --- the oracles -------------------------------------------------------------------------------------


def check_material(source: GraphSource, backends: tuple[str, ...] = MATERIAL_BACKENDS, validate: bool = True
                   ) -> Verdict:
    """Every material oracle on one generated material (all failures are collected)."""
    from watergraph.harness.mesh import (
        probe_vertex_moderngl,
        probe_vertex_wgpu,
        render_material_moderngl,
        render_material_wgpu,
    )
    from watergraph.harness.mesh_browser import probe_vertex_browser, render_material_browser

    verdict = Verdict(source)
    fail = verdict.failures
    namespace: dict[str, Any] = {}
    try:
        exec(compile(source.text, "fuzz_material.py", "exec"), namespace)
        program = compile_graph(namespace["fuzz"])
    except NonFiniteConstantError:
        verdict.stable_fraction = 0.0
        return verdict
    except StageError as error:
        if "from a loop" in str(error) or "from a call" in str(error):  # documented: not recomputed per fragment
            verdict.stable_fraction = 0.0
            return verdict
        fail.append(Failure("build", str(error)))
        return verdict
    except WatergraphError as error:
        fail.append(Failure("build", str(error)))
        return verdict
    except Exception as error:
        fail.append(Failure("build", f"{type(error).__name__}: {error}"))
        return verdict
    verdict.program = program
    try:
        files = material_files(program)
    except Exception as error:
        fail.append(Failure("emit", f"{type(error).__name__}: {error}"))
        return verdict
    verdict.texts = {"tsl": files[".tsl.js"]}
    if validate:
        _validate_material(files, fail)
    probes = {"moderngl": (probe_vertex_moderngl, "gl"), "wgpu": (probe_vertex_wgpu, "zero_one")}
    draws = {"moderngl": (render_material_moderngl, "gl"), "wgpu": (render_material_wgpu, "zero_one")}
    for name in BROWSER_BACKENDS:  # the same draws and probes through the browser pages
        probes[name] = (functools.partial(probe_vertex_browser, name), DEPTH_CONVENTION[name])
        draws[name] = (functools.partial(render_material_browser, name), DEPTH_CONVENTION[name])
    surface = plane_mesh(5, 4.0)
    for backend in backends:
        probe, convention = probes[backend]
        inputs = _with_textures(program, mesh_inputs(IMAGE_SIZE, convention))
        inputs.setdefault("fuzz_displacement", 1.0)
        probed = guarded(f"vertex:{backend}", fail, lambda i=inputs, c=convention, p=probe: (
            evaluate_vertex_stage(program, surface.attributes, i, depth_range=c),
            _disturbed(lambda hook: evaluate_vertex_stage(program, surface.attributes, i, hook, c)),
            p(program, i, surface)))
        if probed is None:
            continue
        reference, (disturbed, poisoned), found = probed
        undefined = undefined_rows(poisoned, len(surface.vertices))  # made from a NaN: GPUs may differ
        for output in ("position", "normal", "clip"):
            if output not in found or (output == "normal" and program.vertex.normal is None):
                # without a normal output the probes report none (zeros): the draw uses three's own
                continue
            mask = _stable([d[output] for d in disturbed], reference[output], VERTEX_STABLE, True) & ~undefined
            scale = np.maximum(1.0, np.abs(reference[output]))
            error = np.where(mask[:, None], np.abs(found[output] - reference[output]) / scale, 0.0)
            if np.nan_to_num(error, nan=1.0).max() > VERTEX_RELATIVE:
                worst = int(np.nan_to_num(error, nan=1.0).max(axis=1).argmax())
                fail.append(Failure(f"vertex:{backend}", f"{output} differs by {float(error.max()):.3g} relative "
                                    f"at vertex {worst}: {found[output][worst].tolist()} vs "
                                    f"{reference[output][worst].tolist()}"))
    grid = clip_space_grid()
    for backend in backends:
        draw, convention = draws[backend]
        inputs = identity_inputs(program, IMAGE_SIZE, convention)
        drawn = guarded(f"image:{backend}", fail, lambda i=inputs, c=convention, d=draw: (
            rasterised_reference(program, i, IMAGE_SIZE, grid, depth_range=c),
            _disturbed(lambda hook: rasterised_reference(program, i, IMAGE_SIZE, grid, hook, c)),
            d(program, i, IMAGE_SIZE, grid)))
        if drawn is None:
            continue
        reference, disturbed, image = drawn
        disturbed, poisoned = disturbed
        pixels = IMAGE_SIZE[0] * IMAGE_SIZE[1]  # (vertex rows are left to the moved-vertex rule)
        undefined = undefined_rows([m for m in poisoned if m.shape in ((pixels,), (1,))], pixels)
        mask = _stable(disturbed, reference, STABLE, False) & ~undefined.reshape(IMAGE_SIZE[1], IMAGE_SIZE[0])
        verdict.stable_fraction = min(verdict.stable_fraction, float(mask.mean()))
        if verdict.ill_conditioned:
            continue
        tolerance = tolerance_for_driver_error(reference, disturbed[0], mask)  # as for graphs (FLIP's floor)
        compare_images(f"image:{backend}", image, reference, mask, tolerance, fail)
    return verdict


def _validate_material(files: dict[str, str], fail: list[Failure]) -> None:
    import tempfile
    from pathlib import Path

    from watergraph.backends.validate import validate_files

    with tempfile.TemporaryDirectory(prefix="wg-fuzz-material-") as scratch:
        paths = []
        for suffix, text in files.items():
            if suffix == ".tsl.js":
                continue  # three.js builds it in the batch with the graphs' modules
            path = Path(scratch) / f"fuzz_material{suffix}"
            path.write_text(text)
            paths.append(str(path))
        try:
            results = validate_files(paths)
        except BackendUnavailable as error:
            fail.append(Failure("validate", f"unavailable: {error}"))
            return
    for result in results:
        if not result.ok:
            fail.append(Failure(f"validate:{result.validator}", result.message))


__all__ = ["check_material", "clip_space_grid", "generate_material", "rasterised_reference"]
