"""mypy plugin: ``wg.vec3`` (and every other type constructor) in an annotation means a traced :class:`Value`.

A ``@wg.function`` declares its parameter types with the constructors themselves
(``def fresnel(cos_theta: wg.float) -> wg.float``): at run time ``wg.vec3`` is a
:class:`~watergraph.dsl.constructors.TypeConstructor` instance that the tracer reads, and the
parameter receives a :class:`~watergraph.dsl.values.Value`. mypy refuses a variable as a type, so
this plugin tells it what the annotation stands for; calls (``wg.vec3(1, 0, 0)``) need no help.
Enable it with ``plugins = ["watergraph.mypy_plugin"]`` (watergraph's own pyproject.toml names the file).
"""

from __future__ import annotations

from collections.abc import Callable

from mypy.nodes import Var
from mypy.plugin import AnalyzeTypeContext, Plugin
from mypy.types import Type

CONSTRUCTORS = "watergraph.dsl.constructors"
VALUE = "watergraph.dsl.values.Value"


class WatergraphPlugin(Plugin):
    """Maps an annotation naming a module-level constructor of :mod:`watergraph.dsl.constructors` to Value."""

    def get_type_analyze_hook(self, fullname: str) -> Callable[[AnalyzeTypeContext], Type] | None:
        if fullname.rpartition(".")[0] != CONSTRUCTORS:
            return None
        symbol = self.lookup_fully_qualified(fullname)  # a class (TypeConstructor) stays its own type
        return _traced_value if symbol is not None and isinstance(symbol.node, Var) else None


def _traced_value(ctx: AnalyzeTypeContext) -> Type:
    return ctx.api.named_type(VALUE, [])


def plugin(version: str) -> type[Plugin]:
    """mypy's entry point; the hook API used here is stable across mypy 1.x and 2.x."""
    return WatergraphPlugin
