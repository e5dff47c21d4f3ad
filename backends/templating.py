"""The text emitters are made of: the one template environment every emitter renders its files with
(``backends/templates/*.j2``), and the helper functions they paste in (``backends/helpers/<target>/``).

Emitted code is text for compilers, not HTML: nothing is escaped (every name comes from the namer and
every comment through :func:`watergraph.naming.comment_text`), an undefined field is an error rather
than an empty string, and block tags leave no blank lines behind. A helper is a file in its own
language (``.glsl``, ``.wgsl``, ``.js``), so it reads, diffs and lints as what it is; it is pasted
as it stands, without the file's final newline.
"""

from __future__ import annotations

import functools
from importlib import resources

import jinja2

_environment = jinja2.Environment(
    loader=jinja2.PackageLoader("watergraph.backends", "templates"),
    undefined=jinja2.StrictUndefined,
    keep_trailing_newline=True,
    trim_blocks=True,
    lstrip_blocks=True,
    autoescape=False,
)


def render(template: str, **fields: object) -> str:
    """``templates/<template>`` rendered with ``fields``."""
    return _environment.get_template(template).render(**fields)


@functools.cache
def helper_text(name: str) -> str:
    """``backends/helpers/<name>`` (``"glsl/depth_at.glsl"``), as emitted code pastes it."""
    text = resources.files("watergraph.backends").joinpath("helpers", *name.split("/")).read_text(encoding="utf-8")
    return text.removesuffix("\n")
