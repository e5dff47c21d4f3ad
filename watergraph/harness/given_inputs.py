"""Inputs a user gives to ``eval`` and ``conformance``, merged over the test scene.

The user's inputs come from three places, later ones winning: a graph file's module-level
``CONFORMANCE_INPUTS`` (a dict from input name to value; a string value is an image file, relative
to the graph file's folder), ``--inputs FILE.npz`` and ``--texture NAME=IMAGE``. They are *added*
to the test scene (``fixtures.scene_inputs``), never a replacement for it: a graph reading the
user's ``flow_map`` and the scene's ``scene_color`` gets both. The scene gives only what it defines
by name: a texture it does not know is never stood in, and the error says how to give it.

Image files (:func:`read_texture_file`), top row first like every watergraph image:

* **PNG** (Pillow): the stored values as they are, scaled to 0..1 (8-bit by 1/255, 16-bit by
  1/65535); no sRGB decoding or gamma, so a PNG holding 128 reads as 128/255 (data textures such
  as flow or normal maps want exactly that). Grey and palette images widen to RGB(A).
* **NPY** (NumPy, no pickles): the array as :mod:`.inputs` takes it (float values as they are,
  uint8 normalised by 1/255).
* **EXR** needs an OpenEXR reader, which watergraph does not depend on: the error says so (save
  the image as NPY, ``numpy.save``, instead).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import InputError
from ..program import Program

IMAGE_SUFFIXES = (".png", ".npy", ".exr")
MAX_IMAGE_BYTES = 1024 * 1024 * 1024


def read_texture_file(path: str, name: str) -> np.ndarray:
    """The image at ``path`` as an array for texture ``name`` (module doc: the formats and their values)."""
    from ..arguments import existing_file

    what = f"texture '{name}'"
    text = existing_file(path, f"{what}: image file")
    suffix = os.path.splitext(text)[1].lower()
    if suffix not in IMAGE_SUFFIXES:
        raise InputError(f"{what}: {text} is not an image watergraph reads", expected=", ".join(IMAGE_SUFFIXES),
                         found=suffix or "no suffix")
    if os.path.getsize(text) > MAX_IMAGE_BYTES:
        raise InputError(f"{what}: {text} is too large", expected=f"<= {MAX_IMAGE_BYTES} bytes",
                         found=f"{os.path.getsize(text)} bytes")
    if suffix == ".exr":
        raise InputError(f"{what}: {text} is OpenEXR, which needs a reader watergraph does not install",
                         expected="a PNG or an .npy array (numpy.save of the float image, top row first)",
                         found="an .exr file")
    if suffix == ".npy":
        try:
            return np.load(text, allow_pickle=False)
        except (OSError, ValueError, EOFError) as error:
            raise InputError(f"{what}: {text} is not a NumPy .npy array", expected="numpy.save of a numeric array",
                             found=str(error).splitlines()[0][:120] or type(error).__name__) from None
    return _read_png(text, what)


def _read_png(path: str, what: str) -> np.ndarray:
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(path) as image:
            image.load()
            if image.format != "PNG":
                raise InputError(f"{what}: {path} is not a PNG", expected="a PNG file", found=str(image.format))
            if image.mode in ("I;16", "I;16B", "I;16L", "I"):
                return np.asarray(image, dtype=np.float64).astype(np.float32) / np.float32(65535.0)
            wide = "RGBA" if "A" in image.mode or "transparency" in image.info else "RGB"
            data = np.asarray(image if image.mode in ("L", "RGB", "RGBA") else image.convert(wide), dtype=np.uint8)
    except (OSError, UnidentifiedImageError, ValueError) as error:
        raise InputError(f"{what}: {path} cannot be read as a PNG", expected="a PNG file",
                         found=str(error).splitlines()[0][:120] or type(error).__name__) from None
    return data.astype(np.float32) / np.float32(255.0)


def texture_files(assignments: list[tuple[str, str]] | None) -> dict[str, Any]:
    """``--texture NAME=IMAGE`` options as arrays by texture name; a name given twice is refused."""
    textures: dict[str, Any] = {}
    for name, path in assignments or []:
        if name in textures:
            raise InputError(f"--texture {name} is given twice", expected="each texture once", found=f"{name}={path}")
        textures[name] = read_texture_file(path, name)
    return textures


def hook_inputs(hook: Any, graph_file: str) -> dict[str, Any]:
    """A graph file's ``CONFORMANCE_INPUTS``: a dict from input name to value, where a string is an
    image file relative to the graph file's folder (read by :func:`read_texture_file`)."""
    if hook is None:
        return {}
    if not isinstance(hook, Mapping) or not all(isinstance(k, str) for k in hook):
        raise InputError(f"{graph_file}: CONFORMANCE_INPUTS is not a dict by input name",
                         expected="{'flow_map': array or 'image.png', 'gain': 0.5, ...}", found=type(hook).__name__)
    folder = os.path.dirname(os.path.abspath(graph_file))
    return {name: read_texture_file(os.path.join(folder, value), name) if isinstance(value, str) else value
            for name, value in hook.items()}


def declared_inputs(program: Program) -> set[str]:
    """The names ``program`` can be given: its uniforms, textures and builtins."""
    from .inputs import _DERIVED

    return {u.name for u in program.uniforms} | {t.name for t in program.textures} | (set(program.builtins)
                                                                                      - set(_DERIVED))


def check_all_read(programs: list[Program], given: Mapping[str, Any]) -> None:
    """Every given input is read by one of ``programs`` (a misspelt ``--texture flowmap`` is an error,
    not silently ignored); each graph then takes only its own (:func:`for_program`)."""
    known = set().union(*(declared_inputs(p) for p in programs)) if programs else set()
    unread = sorted(set(given) - known)
    if unread:
        raise InputError(f"input(s) {', '.join(unread)} are read by no graph ({', '.join(p.name for p in programs)})",
                         expected=", ".join(sorted(known)) or "none", found=", ".join(unread))


def for_program(program: Program, given: Mapping[str, Any]) -> dict[str, Any]:
    """The part of ``given`` that ``program`` declares."""
    names = declared_inputs(program)
    return {name: value for name, value in given.items() if name in names}


class SceneWith:
    """The render inputs of ``render(inputs=...)``: the test scene in the backend's depth convention
    (a material's through the mesh camera) with ``given`` laid over it, every time. The scene stands
    in for nothing: a texture it does not define comes from ``given`` or is an error."""

    def __init__(self, given: Mapping[str, Any] | None = None) -> None:
        self.given = dict(given or {})

    def scene(self, program: Program, size: tuple[int, int], convention: str) -> dict[str, Any]:
        from .fixtures import scene_inputs
        from .render import material_scene_inputs

        if program.vertex is not None:
            return material_scene_inputs(program, size, convention, stand_ins=False)
        return scene_inputs(program, size, convention, stand_ins=False)

    def __call__(self, program: Program, size: tuple[int, int], convention: str) -> dict[str, Any]:
        merged = {name: value for name, value in self.scene(program, size, convention).items()
                  if name not in self.given}
        merged.update(for_program(program, self.given))
        return merged

    def from_scene(self, program: Program, size: tuple[int, int]) -> list[str]:
        """The inputs of ``program`` the test scene gives (what the user did not), sorted."""
        return sorted(set(self.scene(program, size, "gl")) - set(self.given))


def user_inputs(graph_file: str, npz: str | None, textures: list[tuple[str, str]] | None, programs: list[Program],
                hook: Any) -> dict[str, Any]:
    """What the user gives ``conformance`` or ``eval``, later winning: the graph file's
    ``CONFORMANCE_INPUTS`` (``hook``), ``--inputs FILE.npz``, ``--texture NAME=IMAGE``. Each command
    line input must be read by one of ``programs``; the file's may serve graphs not picked (``--graph``)."""
    from ..arguments import load_npz_inputs

    given: dict[str, Any] = {}
    if npz:
        given.update(load_npz_inputs(npz))
    given.update(texture_files(textures))
    check_all_read(programs, given)
    return {**hook_inputs(hook, graph_file), **given}
