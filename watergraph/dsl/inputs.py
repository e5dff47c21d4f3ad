"""Graph inputs: uniforms, textures and the renderer-provided builtins."""

from __future__ import annotations

import keyword
import re
from typing import Any

import numpy as np

from .. import types as t
from ..builtins import BUILTINS
from ..errors import InputError
from ..ir import Node, user_location
from ..types import Type
from .constructors import _as_type
from .scopes import _counted, _current_scope
from .values import ArrayValue, TextureValue, Value, _components_for

_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")
_RESERVED_INPUT_PREFIXES = ("gl_", "wg_", "__")

# --- inputs ---------------------------------------------------------------------------------------


def check_input_name(name: Any, what: str) -> None:
    """Refuse an input name that is not an identifier, is a Python keyword or takes a reserved prefix.

    Public: the JSON graph loader (``watergraph.graph_records``) checks names by this same rule."""
    if not isinstance(name, str) or not _IDENTIFIER.match(name) or keyword.iskeyword(name) or name.startswith(
        _RESERVED_INPUT_PREFIXES
    ):
        raise InputError(
            f"bad {what} name",
            location=user_location(),
            expected="an ASCII identifier (letter first, then letters, digits, _), not starting with gl_, wg_ or __",
            found=repr(name),
        )
    from ..naming import RESERVED_WORDS

    if name in BUILTINS:
        # inputs are given to renderers by name, so a uniform "projection" would shadow the builtin
        raise InputError(f"{what} name is the name of a builtin input", location=user_location(),
                         expected=f"a name other than {', '.join(BUILTINS)}", found=repr(name))
    if name in RESERVED_WORDS:
        raise InputError(f"{what} name is a reserved word in a target language", location=user_location(),
                         expected="a name free in GLSL, WGSL and JavaScript", found=repr(name))


def _settings(node: Node) -> str:
    if node.op == "uniform":
        return f"default {node.attrs[1]} range {node.attrs[3]}"
    return f"wrap {node.attrs[2]}{' required' if node.attrs[3] else ''}" if node.op == "texture" else ""


def _register_input(name: str, node: Node, what: str) -> Value:
    scope = _current_scope()
    if scope is not None:
        registry = scope.root().inputs
        existing = registry.get(name)
        if existing is not None:
            # The doc string may differ between declarations (the first one is kept); the rest may not.
            same_kind = existing.op == node.op and existing.type == node.type
            settings_differ = same_kind and ((existing.op == "uniform" and (existing.attrs[1], existing.attrs[3]) != (
                node.attrs[1], node.attrs[3])) or (existing.op == "texture" and existing.attrs[2:] != node.attrs[2:]))
            if not same_kind or settings_differ:
                raise InputError(
                    f"input '{name}' is declared twice with different settings",
                    op=node.op,
                    location=node.loc,
                    expected=f"{existing.op} {existing.type} {_settings(existing)}",
                    found=f"{node.op} {node.type} {_settings(node)}",
                )
            node = existing
        registry[name] = node
    return (TextureValue if node.type.kind == "texture" else Value)(node, None)


def uniform(
    name: str,
    type: Any,
    default: Any = 0.0,
    *,
    doc: str = "",
    range: tuple[float, float] | None = None,
) -> Value:
    """A named uniform. Its default is used when a renderer is given no value for it.

    ``type`` may be a uniform array, ``wg.array(wg.vec4, 16)``: its default is one number (every
    component) or a ``(16, 4)`` array (a ``(16,)`` one for float elements), and the value it returns
    is read by index (:class:`~watergraph.dsl.values.ArrayValue`). Renderers take the same shapes.
    """
    check_input_name(name, "uniform")
    value_type = _as_type(type)
    if value_type.kind == "array":
        return _array_uniform(name, value_type, default, str(doc), range)
    if value_type.kind not in ("scalar", "vector", "matrix") or value_type.scalar == "bool":
        raise InputError("unsupported uniform type", location=user_location(),
                         expected="int, uint, float, vecN, ivecN, uvecN or matN", found=str(value_type))
    if default is None:
        default = 0.0
    if value_type.kind == "matrix" and np.ndim(default) == 0:
        default = np.eye(value_type.size) * float(default)
    default_components = _components_for(np.asarray(default, dtype=np.float64).T.reshape(-1), value_type) \
        if value_type.kind == "matrix" else _components_for(default, value_type)
    value_range = None if range is None else (float(range[0]), float(range[1]))
    node = _counted(Node("uniform", (), (name, default_components, str(doc), value_range), value_type, name,
                         user_location()))
    return _register_input(name, node, "uniform")


def _array_uniform(name: str, value_type: Type, default: Any, doc: str, value_range: Any) -> ArrayValue:
    assert value_type.element is not None
    shape = (value_type.size,) if value_type.element.size == 1 else (value_type.size, value_type.element.size)
    raw = np.asarray(0.0 if default is None else default, dtype=np.float64)
    if raw.ndim != 0 and raw.shape != shape:
        raise InputError(f"uniform array '{name}' has a default of the wrong shape", location=user_location(),
                         expected=f"one number or an array of shape {shape}", found=f"shape {raw.shape}")
    components = _components_for(np.broadcast_to(raw, shape).reshape(-1), value_type)
    bounds = None if value_range is None else (float(value_range[0]), float(value_range[1]))
    node = _counted(Node("uniform", (), (name, components, doc, bounds), value_type, name, user_location()))
    value = _register_input(name, node, "uniform")
    return ArrayValue(value.node, None)


def texture(name: str, kind: Any = "color", *, doc: str = "", wrap: str = "clamp",
            required: bool = False) -> TextureValue:
    """A texture input: ``"color"`` (RGBA, bilinear) or ``"depth"`` (window depth in [0, 1], nearest).

    ``wrap`` is how ``sample`` treats coordinates outside [0, 1]: ``"clamp"`` to the edge, or
    ``"repeat"`` (colour textures only; a tiling normal map, say). ``load`` always clamps.

    Every texture must be given to a render (``watergraph.harness.inputs``, the TSL factory).
    ``required=True`` also rules out every stand-in: the harness's test scene does not substitute
    an image of its own for it, and the three.js factory has no default for it even where it has
    one (``scene_color``, ``scene_depth``) and refuses anything but a texture node holding a texture.
    Use it for an image that only its author can give (a foam pattern): without it the graph
    renders something plausible and wrong.
    """
    check_input_name(name, "texture")
    if wrap not in ("clamp", "repeat") or (wrap == "repeat" and kind in ("depth", t.DEPTH_TEXTURE)):
        raise InputError("unsupported texture wrap mode", location=user_location(),
                         expected="'clamp', or 'repeat' for a colour texture", found=f"{wrap!r} on a {kind} texture")
    if kind in ("color", t.COLOR_TEXTURE):
        texture_type = t.COLOR_TEXTURE
    elif kind in ("depth", t.DEPTH_TEXTURE):
        texture_type = t.DEPTH_TEXTURE
    else:
        raise InputError("unknown texture kind", location=user_location(), expected="'color' or 'depth'",
                         found=repr(kind))
    if not isinstance(required, bool):
        raise InputError("texture 'required' is not a bool", location=user_location(), expected="True or False",
                         found=repr(required))
    node = _counted(Node("texture", (), (name, str(doc), wrap, required), texture_type, name, user_location()))
    value = _register_input(name, node, "texture")
    assert isinstance(value, TextureValue)
    return value


def builtin(name: str) -> Value:
    """A renderer-provided input, by name (see :data:`BUILTINS`)."""
    if name not in BUILTINS:
        raise InputError("unknown builtin", location=user_location(), expected=", ".join(BUILTINS), found=repr(name))
    node = _counted(Node("builtin", (), (name,), BUILTINS[name], name, user_location()))
    return Value(node, None)


def screen_uv() -> Value:
    """Screen position in [0, 1]^2, origin bottom-left, y up (as gl_FragCoord / resolution)."""
    return builtin("screen_uv")


def frag_coord() -> Value:
    """Pixel position, origin bottom-left, y up, pixel centres at +0.5."""
    return builtin("frag_coord")


def resolution() -> Value:
    return builtin("resolution")


def time() -> Value:
    """Seconds, as the renderer says (the harness pins it for reproducible images)."""
    return builtin("time")


def view_position() -> Value:
    """View-space position of the shaded surface point (camera at the origin, looking down -z)."""
    return builtin("view_position")


def view_normal() -> Value:
    """View-space unit normal of the shaded surface (before any wave perturbation)."""
    return builtin("view_normal")


def world_position() -> Value:
    """World-space position of the shaded surface point (three.js ``positionWorld``).

    In a material it is ``(model_matrix * vec4(position, 1)).xyz`` of the material's own
    ``position``, interpolated per fragment (a varying, like three.js's). In a full-screen graph
    it is a per-pixel G-buffer input, like ``view_position``, that the renderer provides: the same
    point in world space, ``(inverse_view * vec4(view_position, 1)).xyz``. Reading it instead of
    reconstructing it from ``view_position`` saves a matrix product per fragment.
    """
    return builtin("world_position")


def camera_near() -> Value:
    return builtin("camera_near")


def camera_far() -> Value:
    return builtin("camera_far")


def projection() -> Value:
    return builtin("projection")


def inverse_projection() -> Value:
    return builtin("inverse_projection")


def view_matrix() -> Value:
    return builtin("view")


def inverse_view() -> Value:
    return builtin("inverse_view")


def camera_position() -> Value:
    return builtin("camera_position")



def vertex_position() -> Value:
    """The mesh vertex's position in object (model) space, before displacement (vertex stage)."""
    return builtin("vertex_position")


def vertex_normal() -> Value:
    """The mesh vertex's unit normal in object space (vertex stage)."""
    return builtin("vertex_normal")


def vertex_uv() -> Value:
    """The mesh vertex's texture coordinate (vertex stage; per fragment it arrives interpolated)."""
    return builtin("vertex_uv")


def model_matrix() -> Value:
    """Object space to world space (three.js ``modelWorldMatrix``); one value per draw, any stage."""
    return builtin("model_matrix")
