"""The one template environment every emitter renders its files with (``backends/templates/*.j2``).

Emitted code is text for compilers, not HTML: nothing is escaped (every name comes from the namer and
every comment through :func:`watergraph.naming.comment_text`), an undefined field is an error rather
than an empty string, and block tags leave no blank lines behind.
"""

from __future__ import annotations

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
