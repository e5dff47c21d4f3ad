"""Integer bit operations, ``uint`` and the packing builtins for graphs: ``from watergraph import bits``.

They are DSL functions, so they live in :mod:`watergraph.dsl.bits`; this module is their public name.
The numbers they are made of (the 32-bit integer ranges, the float32 infinity bits) are in
:mod:`watergraph.types`, where passes and backends read them without the DSL.
"""

from __future__ import annotations

from .dsl.bits import *  # noqa: F403
from .dsl.bits import __all__ as __all__
