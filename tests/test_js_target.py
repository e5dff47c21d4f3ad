"""The js target and watergraph.sample: emitted modules pass node --check, are imported and called in Node,
and agree with watergraph.sample (float32) and with independent float64 formulas."""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

import watergraph as wg
from watergraph.backends.js import emit_js_module, write_js_module
from watergraph.errors import InputError, TargetError
from watergraph.nodes.buoyancy import damped_pose_velocity, hull_point_world, hull_water_plane
from watergraph.nodes.waves import (
    gerstner_constants,
    gerstner_height,
    gerstner_normal,
    gerstner_offset,
    gerstner_rest_point,
    normal_map_taps,
    rest_point_error_bound,
    wave_height,
)
from watergraph.tools import find_command

from .conftest import need

WAVE_FUNCTIONS = [gerstner_offset, gerstner_normal, gerstner_rest_point, gerstner_height, wave_height,
                  hull_water_plane, hull_point_world, damped_pose_velocity]


def _node() -> str:
    return need(lambda: find_command("node"), "node")


def call_in_node(module: Path, calls: list[tuple[str, list]]) -> list:
    """Import ``module`` in Node and call each (function, args); returns the JSON results."""
    driver = module.parent / "driver.mjs"
    driver.write_text(
        "import * as m from './" + module.name + "';\n"
        "import { readFileSync } from 'node:fs';\n"
        "const calls = JSON.parse(readFileSync(process.argv[2], 'utf8'));\n"
        "console.log(JSON.stringify(calls.map(([name, args]) => m[name](...args))));\n")
    request = module.parent / "calls.json"
    request.write_text(json.dumps(calls))
    run = subprocess.run([_node(), str(driver), str(request)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


@pytest.fixture(scope="module")
def wave_module(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("js")
    paths = write_js_module(WAVE_FUNCTIONS, str(folder / "waves.js"))
    assert [Path(p).name for p in paths] == ["waves.js", "waves.d.ts"]
    check = subprocess.run([_node(), "--check", paths[0]], capture_output=True, text=True)
    assert check.returncode == 0, check.stderr
    return Path(paths[0])


def test_the_module_has_no_import_and_a_declaration_per_export(wave_module):
    text = wave_module.read_text()
    assert "import" not in text and "require(" not in text
    dts = wave_module.with_suffix("").with_suffix(".d.ts").read_text()
    for function in WAVE_FUNCTIONS:
        assert f"export function {function.name}(" in text
        assert f"export declare function {function.name}(" in dts
    assert "export declare function gerstner_offset(rest_xz: Vec2, time_: number, amplitude_scale: number): Vec3;" \
        in dts


def _largest_phase_points(count: int) -> np.ndarray:
    rng = np.random.default_rng(12)
    points = rng.uniform(-2000.0, 2000.0, (count, 2)).astype(np.float32)
    points[:4] = [[2000.0, 2000.0], [-2000.0, 1999.5], [1999.9375, -2000.0], [-1234.5, 0.0625]]
    return points


def test_gerstner_heights_agree_between_js_sample_and_float64_at_the_largest_phase(wave_module):
    points = _largest_phase_points(200)
    times = [3600.0, 3599.5, 0.0]
    for t in times:
        sampled = wg.sample(gerstner_offset, rest_xz=points, time=t, amplitude_scale=1.0)
        js = np.array(call_in_node(wave_module, [("gerstner_offset", [p.tolist(), t, 1.0]) for p in points]))
        reference = np.zeros((len(points), 3))  # the formula of nodes/waves.py in float64, written out
        for a, px, pz, pt, phase, q, _, dx, dz in gerstner_constants():
            cycles = (np.mod(points[:, 0].astype(np.float64), px) / px + np.mod(points[:, 1].astype(np.float64), pz)
                      / pz - math.fmod(t, pt) / pt + phase)
            angle = 2.0 * math.pi * cycles
            reference += np.c_[q * dx * a * np.cos(angle), a * np.sin(angle), q * dz * a * np.cos(angle)]
        # float32 targets: each phase term is exact (binary periods), then ~1e-7 relative per operation
        assert np.abs(sampled - reference).max() < 1e-5
        # float64 arithmetic on the graph's float32 constants (each off by <= 6e-8 relative)
        assert np.abs(js - reference).max() < 1e-6
        assert np.abs(js - sampled).max() < 1e-4


def test_the_height_at_a_world_point_undoes_the_horizontal_motion(wave_module):
    rest = _largest_phase_points(100)
    offset = wg.sample(gerstner_offset, rest_xz=rest, time=3600.0, amplitude_scale=1.0).astype(np.float64)
    world = rest + offset[:, [0, 2]]
    js = np.array(call_in_node(wave_module, [("gerstner_height", [w.tolist(), 3600.0, 1.0]) for w in world]))
    # the solve's stated bound, plus the slope times the float64 -> float32 difference of the rest points
    assert np.abs(js - offset[:, 1]).max() < rest_point_error_bound() + 1e-5
    sampled = wg.sample(gerstner_height, world_xz=world.astype(np.float32), time=3600.0, amplitude_scale=1.0)
    assert np.abs(sampled - offset[:, 1]).max() < 1e-4


def test_buoyancy_runs_in_node_and_in_sample_alike(wave_module):
    centers = np.array([[3.0, 4.0], [1500.0, -1800.0]], np.float32)
    js = np.array(call_in_node(wave_module, [("hull_water_plane", [c.tolist(), 0.4, 3599.0, 1.0]) for c in centers]))
    sampled = wg.sample(hull_water_plane, center_xz=centers, time=3599.0, yaw=0.4, amplitude_scale=1.0)
    assert np.abs(js - sampled).max() < 1e-4
    # a flat sea gives a level hull at height 0
    flat = wg.sample(hull_water_plane, center_xz=centers, yaw=0.4, time=3599.0, amplitude_scale=0.0)
    assert np.abs(flat).max() < 1e-6
    step = call_in_node(wave_module, [("damped_pose_velocity", [[0, 0, 0], [0, 0, 0], [1, 0.1, -0.1], 2.0, 0.5])])[0]
    assert np.allclose(step, [2.0, 0.2, -0.2])  # v + (k^2 (target - pose) - 2 k v) dt


@wg.function
def exercise(p: wg.vec3, m: wg.mat3, k: wg.int, flag: wg.bool) -> wg.vec4:
    """Every kind of statement the js printer has: loop with early exit, select, ints, matrices, swizzles."""
    def body(i, acc, n):
        acc = acc + wg.reflect(wg.normalize(p), wg.vec3(0.0, 1.0, 0.0)) * wg.to_float(i)
        return acc, n + k / 2

    acc, n = wg.loop(4, (wg.vec3(0.0, 0.0, 0.0), wg.to_int(p.x)), body, until=lambda i, acc, n: n > 40)
    turned = m @ wg.cross(p, acc) + wg.mix(p, p.zyx, 0.25)
    chosen = wg.select(flag, turned.xy, wg.vec2(wg.fract(p.x), wg.mod(p.y, 0.7)))
    return wg.vec4(chosen, wg.smoothstep(0.0, 2.0, wg.length(p)), wg.to_float(n) + wg.atan2(p.y, p.x))


def test_every_statement_kind_agrees_with_sample(tmp_path):
    js_path = tmp_path / "exercise.js"
    js, _ = emit_js_module([exercise], "exercise")
    js_path.write_text(js)
    rng = np.random.default_rng(3)
    p = rng.uniform(-3.0, 3.0, (20, 3)).astype(np.float32)
    m = rng.uniform(-1.0, 1.0, (3, 3)).astype(np.float32)  # row-major, numpy style
    for flag in (True, False):
        sampled = wg.sample(exercise, p=p, m=m, k=5, flag=flag)
        columns = m.T.tolist()  # js matrices are arrays of columns
        js_out = np.array(call_in_node(js_path, [("exercise", [row.tolist(), columns, 5, flag]) for row in p]))
        assert np.abs(js_out - sampled).max() < 1e-4


def test_a_function_that_samples_a_texture_is_refused_with_its_line():
    with pytest.raises(TargetError) as error:
        emit_js_module([normal_map_taps])
    text = str(error.value)
    assert "cannot run on the CPU (js)" in text and "water_normals" in text and "nodes/waves.py:" in text
    with pytest.raises(TargetError, match=r"cannot run on the CPU \(watergraph.sample\)"):
        wg.sample(normal_map_taps, xz=np.zeros((2, 2)), time=0.0, strength=1.0)


def test_sample_with_mismatched_shapes_or_names_is_an_error():
    with pytest.raises(InputError, match=r"mismatched shapes \(labelled 'time' at tests/test_js_target.py:\d+"):
        wg.sample(wave_height, xz=np.zeros((5, 2)), time=np.zeros(4), amplitude_scale=1.0)
    with pytest.raises(InputError, match="missing amplitude_scale"):
        wg.sample(wave_height, xz=np.zeros((5, 2)), time=0.0)
    with pytest.raises(InputError, match=r"expected: \(\.\.\., 2\) for vec2"):
        wg.sample(wave_height, xz=np.zeros((5, 3)), time=0.0, amplitude_scale=1.0)


def test_sample_keeps_the_points_shape():
    grid = np.zeros((4, 5, 2), np.float32)
    assert wg.sample(wave_height, xz=grid, time=0.0, amplitude_scale=1.0).shape == (4, 5)
    assert wg.sample(gerstner_offset, rest_xz=grid, time=0.0, amplitude_scale=1.0).shape == (4, 5, 3)
    assert wg.sample(wave_height, xz=[0.0, 0.0], time=0.0, amplitude_scale=1.0).shape == ()


def test_compile_emits_the_files_cpu_functions_for_js_and_for_all(tmp_path):
    """``watergraph compile --target js`` (and ``all``, for a file listing CPU_FUNCTIONS) writes
    ``<file>.js`` + ``.d.ts``; the module it wrote computes boat.py's heights as watergraph.sample does."""
    import sys

    from .conftest import ROOT

    def compile_boat(target: str, out: Path) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "watergraph", "compile", "examples/boat.py", "--target", target,
                               "--out", str(out)], capture_output=True, text=True, cwd=ROOT, timeout=300)

    assert compile_boat("js", tmp_path / "js").returncode == 0
    assert sorted(p.name for p in (tmp_path / "js").iterdir()) == ["boat.d.ts", "boat.js"]
    assert compile_boat("all", tmp_path / "all").returncode == 0
    every = sorted(p.name for p in (tmp_path / "all").iterdir())
    assert "boat.js" in every and "boat.d.ts" in every and "boat_water.tsl.js" in every, every
    for name in ("boat.js", "boat.d.ts"):
        assert (tmp_path / "js" / name).read_bytes() == (tmp_path / "all" / name).read_bytes()
    assert "export declare function gerstner_height(world_xz: Vec2, " in (tmp_path / "js" / "boat.d.ts").read_text()
    world = _largest_phase_points(20)
    js = np.array(call_in_node(tmp_path / "js" / "boat.js", [("gerstner_height", [w.tolist(), 3599.0, 1.0])
                                                             for w in world]))
    sampled = wg.sample(gerstner_height, world_xz=world, time=3599.0, amplitude_scale=1.0)
    assert np.abs(js - sampled).max() < 1e-4  # float64 vs float32 arithmetic, as in the tests above

    refused = compile_boat("glsl", tmp_path / "glsl")  # a shader target alone: no js module
    assert refused.returncode == 0 and not any(p.suffix == ".js" for p in (tmp_path / "glsl").iterdir())
    none = subprocess.run([sys.executable, "-m", "watergraph", "compile", "examples/mirror_lake.py", "--target", "js",
                           "--out", str(tmp_path / "none")], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert none.returncode == 2 and "lists no CPU_FUNCTIONS for the js target" in none.stderr, none.stderr
    assert "Traceback" not in none.stderr and not (tmp_path / "none").exists()
