"""The table of bad (and hostile) inputs: each case, how to run it, and how to classify what happened.

Classes: ``json`` (graph files, through ``watergraph compile``), ``names`` (hostile or colliding
names in Python graph files, through ``watergraph compile``), ``cli`` (command lines), ``render``
(inputs given to :func:`watergraph.harness.render.render` on numpy, moderngl and wgpu).

Outcomes: ``clear`` (one watergraph error, exit status 2, no traceback, no output file; for a
hostile name that is a valid input: compiled, and nothing hostile outside comments and strings),
``traceback`` (any other exception), ``silent`` (accepted without a word), ``injected`` (hostile
text in the emitted code), ``slow`` (over :data:`SLOW_SECONDS`). Only the public API and the CLI
are used, so ``bench/untrusted_table.py`` can classify the same table against an older checkout.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

SLOW_SECONDS = 5.0
ROOT = Path(__file__).resolve().parent.parent
_BLOCK_COMMENT = re.compile(r"/\*.*?\*/", re.DOTALL)
_STRING = re.compile(r"'(?:[^'\\\n]|\\.)*'")
_LINE_COMMENT = re.compile(r"//.*")


@dataclass
class Case:
    name: str
    cls: str  # json | names | cli | render
    expected: str | None  # a fragment of the error's first line; None: the input is valid and must compile
    make: Callable[[Path], Any] = field(repr=False)  # builds the input in a scratch folder


@dataclass
class Outcome:
    outcome: str
    message: str
    seconds: float
    outputs: dict[str, str] = field(default_factory=dict)  # emitted files of a 'names' case that compiled


# --- the base graph that JSON cases mutate ------------------------------------------------------------

BASE_SOURCE = '''
import watergraph as wg
from watergraph.types import INT


@wg.function
def twice(x: wg.float) -> wg.float:
    return x * 2.0


@wg.graph(name="base")
def base() -> wg.Value:
    amp = wg.uniform("amp", wg.float, 0.5, doc="gain", range=(0.0, 1.0))
    tex = wg.texture("tex", "color")
    depth = wg.texture("depth", "depth")
    uv = wg.screen_uv()
    c = tex.sample(uv)
    s = wg.loop(4, 0.0, lambda i, acc: acc + c.x, name="sum", labels=["acc"])
    k = wg.constant(3, INT)
    return wg.vec3(twice(s * amp + depth.sample(uv) + wg.to_float(k)).named("out"), c.y, uv.x)
'''
_base_cache: dict[str, Any] = {}


def base_json() -> dict[str, Any]:
    """A fresh copy of the base graph's JSON form (ids: see the table in tests/test_untrusted.py)."""
    if "data" not in _base_cache:
        from watergraph.serialize import dumps

        namespace: dict[str, Any] = {}
        exec(compile(BASE_SOURCE, "base_graph.py", "exec"), namespace)
        _base_cache["data"] = dumps(namespace["base"])
    return json.loads(_base_cache["data"])


def node_of(data: dict[str, Any], op: str, k: int = 0) -> dict[str, Any]:
    return [n for n in data["nodes"] if n["op"] == op][k]


def json_case(name: str, expected: str, mutate: Callable[[dict[str, Any]], Any]) -> Case:
    """A graph file: the base graph's JSON after ``mutate`` (which may return replacement text/bytes)."""

    def make(folder: Path) -> list[str]:
        data = base_json()
        replaced = mutate(data)
        path = folder / "graph.json"
        if isinstance(replaced, bytes):
            path.write_bytes(replaced)
        else:
            path.write_text(replaced if isinstance(replaced, str) else json.dumps(data, allow_nan=True))
        return ["compile", str(path), "--target", "all", "--out", str(folder / "out")]

    return Case(name, "json", expected, make)


def names_case(name: str, expected: str | None, source: str) -> Case:
    """A Python graph file using hostile or colliding names."""

    def make(folder: Path) -> list[str]:
        path = folder / "names.py"
        path.write_text("import watergraph as wg\n\n" + source)
        return ["compile", str(path), "--target", "all", "--out", str(folder / "out")]

    return Case(name, "names", expected, make)


def cli_case(name: str, expected: str, argv: list[str]) -> Case:
    """A command line; {dir}, {py}, {json}, {file}, {npy}, {bad_utf8} are scratch paths made first."""

    def make(folder: Path) -> list[str]:
        (folder / "graph.py").write_text(BASE_SOURCE)
        (folder / "graph.json").write_text(json.dumps(base_json()))
        (folder / "plain.txt").write_text("not a graph\n")
        np.save(folder / "single.npy", np.zeros(3))
        (folder / "bad.glsl").write_bytes(b"float f(float x) { return x; } // \xff\xfe\n")
        (folder / "sub").mkdir(exist_ok=True)
        names = {"dir": folder / "sub", "py": folder / "graph.py", "json": folder / "graph.json",
                 "file": folder / "plain.txt", "npy": folder / "single.npy", "bad_utf8": folder / "bad.glsl",
                 "missing": folder / "missing.py", "out": folder / "out"}
        return [a.format(**{k: str(v) for k, v in names.items()}) for a in argv]

    return Case(name, "cli", expected, make)


def render_case(name: str, expected: str | None, source: str, inputs: Callable[[], Any],
                size: Any = (8, 6)) -> Case:
    """Inputs for a small graph, rendered on numpy, moderngl and wgpu (each must refuse alike)."""

    def make(folder: Path) -> tuple[Any, Any, Any]:
        namespace: dict[str, Any] = {}
        exec(compile("import watergraph as wg\nfrom watergraph.types import INT, IVEC2\n" + source, "render_case.py",
                     "exec"), namespace)
        return namespace["graph"], inputs(), size

    return Case(name, "render", expected, make)


# --- running and classifying -------------------------------------------------------------------------


def code_outside_comments_and_strings(text: str) -> str:
    text = _BLOCK_COMMENT.sub(" ", text)
    text = re.sub(r"\bcreate[A-Za-z0-9]*\b", "FACTORY", text)  # the exported factory keeps ASCII letters
    return "\n".join(_LINE_COMMENT.sub("", _STRING.sub("''", line)) for line in text.splitlines())


def _run_cli(argv: list[str]) -> tuple[int, str]:
    from watergraph.cli import main

    stderr, stdout = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(stdout):
        try:
            code = main(argv)
        except SystemExit as exit_:  # argparse usage errors
            code = exit_.code if isinstance(exit_.code, int) else 1
    return code, stderr.getvalue()


def _written(folder: Path) -> dict[str, str]:
    out = folder / "out"
    if out.is_file():
        return {out.name: out.read_text(errors="replace")}
    if not out.is_dir():
        return {}
    return {p.name: p.read_text(errors="replace") for p in sorted(out.iterdir()) if p.is_file()}


BACKENDS = ("numpy", "moderngl", "wgpu")


def run_case(case: Case, folder: Path, backends: tuple[str, ...] = BACKENDS) -> Outcome:
    """Run one case and classify it (any exception escaping the CLI or the API is a 'traceback')."""
    start = time.perf_counter()
    try:
        built = case.make(folder)
        if case.cls == "render":
            return _classify_render(case, built, backends, start)
        code, stderr = _run_cli(built)
    except Exception as error:  # the table is about exactly this: what escapes
        return Outcome("traceback", f"{type(error).__name__}: {error}".splitlines()[0], time.perf_counter() - start)
    seconds = time.perf_counter() - start
    outputs = _written(folder)
    first = stderr.strip().splitlines()[0] if stderr.strip() else ""
    if "Traceback" in stderr or (code not in (0, 2)):
        return Outcome("traceback", first or f"exit status {code}", seconds)
    if seconds > SLOW_SECONDS:
        return Outcome("slow", first, seconds)
    if code == 2:
        clear = first.startswith("watergraph:") or first.startswith("usage:") or "error:" in first
        return Outcome("clear" if clear and not outputs else "traceback", first, seconds)
    if case.cls == "names" or case.expected is None:
        leaked = any("EVIL" in code_outside_comments_and_strings(t) or "</script" in t.lower()
                     for t in outputs.values())
        return Outcome("injected" if leaked else ("silent" if case.expected else "clear"), first, seconds, outputs)
    return Outcome("silent", first or "exit status 0", seconds)


def _classify_render(case: Case, built: tuple[Any, Any, Any], backends: tuple[str, ...], start: float) -> Outcome:
    from watergraph.errors import BackendUnavailable, WatergraphError
    from watergraph.harness.render import render

    graph, inputs, size = built
    outcomes = []
    images = []
    for backend in backends:
        try:
            images.append(render(graph, backend, inputs, size))
            outcomes.append(("silent", f"{backend}: accepted"))
        except BackendUnavailable as error:
            outcomes.append(("unavailable", f"{backend}: {error.summary}"))
        except WatergraphError as error:
            outcomes.append(("clear", str(error).splitlines()[0]))
        except Exception as error:
            outcomes.append(("traceback", f"{backend}: {type(error).__name__}: {str(error)[:100]}".splitlines()[0]))
    seconds = time.perf_counter() - start
    ran = [o for o in outcomes if o[0] != "unavailable"]
    for kind in ("traceback", "silent"):
        if case.expected is not None and any(o[0] == kind for o in ran):
            return Outcome(kind, next(o[1] for o in ran if o[0] == kind), seconds)
    if case.expected is None:  # a valid input: every backend renders it, to the same values
        if any(o[0] != "silent" for o in ran):
            bad = next(o for o in ran if o[0] != "silent")
            return Outcome(bad[0] if bad[0] == "traceback" else "traceback", bad[1], seconds)
        agree = all(np.allclose(images[0], image, atol=2.5 / 255) for image in images[1:])
        return Outcome("clear" if agree else "silent", "accepted" + ("" if agree else ", backends disagree"), seconds)
    if seconds > SLOW_SECONDS:
        return Outcome("slow", ran[0][1] if ran else "", seconds)
    messages = {o[1] for o in ran}
    return Outcome("clear", " | ".join(sorted(messages)), seconds)


def scratch(base: Path, name: str) -> Path:
    folder = base / re.sub(r"[^A-Za-z0-9_-]+", "_", name)
    folder.mkdir(parents=True, exist_ok=True)
    return folder


