"""``watergraph doctor``: which outside tools this machine has, what each is for, and how to get the rest.

Every check calls the same finder the validators and backends use (:mod:`watergraph.tools`), so
what doctor reports is what a run will meet.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable

from .errors import BackendUnavailable
from .tools import THREE_VERSION, Check, find_chromium, find_command, find_three, three_version

RENDER_EXTRA = "pip install 'watergraph[render]'"


def _probe(name: str, used_by: str, find: Callable[[], str]) -> Check:
    try:
        return Check(name, used_by, find())
    except BackendUnavailable as error:
        return Check(name, used_by, None, error.summary, error.hint or "")


def _module(name: str) -> Callable[[], str]:
    def find() -> str:
        spec = importlib.util.find_spec(name)
        if spec is None:
            raise BackendUnavailable(f"the Python package {name} is not installed", hint=RENDER_EXTRA)
        return spec.origin or name

    return find


def _three() -> str:
    three = find_three()
    version = three_version(three)
    if version != THREE_VERSION:
        raise BackendUnavailable(f"three {version} at {three}, but the emitted modules are tested with "
                                 f"{THREE_VERSION}", hint=f"npm install --save-exact three@{THREE_VERSION}")
    return f"{three} ({version})"


def _egl() -> str:
    from .backends.validate import gl_context

    context = gl_context()
    return str(context.info.get("GL_RENDERER", "OpenGL"))


def _wgpu() -> str:
    from .backends.validate import wgpu_device

    device = wgpu_device()
    return str(getattr(device.adapter, "summary", "wgpu device"))


def checks() -> list[Check]:
    """Every outside tool, in the order a new user would install them."""
    result = [
        _probe("glslangValidator", "validate .frag / .es.frag", lambda: find_command("glslangValidator")),
        _probe("OpenGL 3.3 (EGL)", "validate .frag (link), moderngl backend", _egl),
        _probe("wgpu", "validate .wgsl (naga), wgpu backend", _module("wgpu")),
    ]
    if result[-1].found:
        result.append(_probe("Vulkan adapter", "validate .wgsl (naga), wgpu backend", _wgpu))
    result += [
        _probe("node", "validate .tsl.js", lambda: find_command("node")),
        _probe("three.js", "validate .tsl.js, three-webgl2 / three-webgpu backends", _three),
        _probe("playwright", "the four browser backends", _module("playwright")),
        _probe("Chromium", "the four browser backends", find_chromium),
    ]
    fixes = {"OpenGL 3.3 (EGL)": "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri",
             "Vulkan adapter": "apt-get install mesa-vulkan-drivers libvulkan1"}
    return [Check(c.name, c.used_by, c.found, c.problem, fixes.get(c.name, c.fix) if not c.found else "")
            for c in result]


def doctor_lines(found: list[Check]) -> list[str]:
    lines = []
    for check in found:
        if check.found:
            lines.append(f"found    {check.name:<18} {check.found}")
        else:
            lines.append(f"MISSING  {check.name:<18} {check.problem}")
            lines.append(f"         {'':<18} needed for: {check.used_by}")
            if check.fix:
                lines.append(f"         {'':<18} fix: {check.fix}")
    missing = sum(1 for c in found if not c.found)
    lines.append(f"{len(found) - missing} found, {missing} missing")
    return lines
