"""One exception hierarchy, so callers (and the CLI) can tell user mistakes from compiler bugs.

Every message is built by :func:`describe` so that it always carries the same facts in the same
order: which node, its label, the user's file and line, what was expected and what was found.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class SourceLocation:
    """Where the user's Python (or GLSL) created something: the first frame outside watergraph."""

    file: str
    line: int
    column: int | None = None

    def __str__(self) -> str:
        if self.column is None:
            return f"{self.file}:{self.line}"
        return f"{self.file}:{self.line}:{self.column}"


def describe(
    summary: str,
    *,
    op: str | None = None,
    label: str | None = None,
    location: SourceLocation | None = None,
    expected: str | None = None,
    found: str | None = None,
    hint: str | None = None,
) -> str:
    """Compose the house-style error message (one line of facts, then optional lines)."""
    where = []
    if op is not None:
        where.append(f"'{op}' node")
    if label is not None:
        where.append(f"labelled '{label}'")
    if location is not None:
        where.append(f"at {location}")
    text = summary if not where else f"{summary} ({' '.join(where)})"
    if expected is not None:
        text += f"\n  expected: {expected}"
    if found is not None:
        text += f"\n  found:    {found}"
    if hint is not None:
        text += f"\n  hint:     {hint}"
    return text


class WatergraphError(Exception):
    """Base of every error watergraph raises on purpose; the CLI prints these without a traceback."""

    def __init__(
        self,
        summary: str,
        *,
        op: str | None = None,
        label: str | None = None,
        location: SourceLocation | None = None,
        expected: str | None = None,
        found: str | None = None,
        hint: str | None = None,
    ) -> None:
        self.summary = summary
        self.op = op
        self.label = label
        self.location = location
        self.expected = expected
        self.found = found
        self.hint = hint
        super().__init__(
            describe(summary, op=op, label=label, location=location, expected=expected, found=found, hint=hint)
        )


class GraphTypeError(WatergraphError):
    """An operand's type does not fit the op's signature or the promotion table."""


class SwizzleError(WatergraphError):
    """A swizzle names components that do not exist or mixes component sets."""


class ArityError(WatergraphError):
    """An op or function was given the wrong number of operands."""


class GraphStructureError(WatergraphError):
    """The graph itself is malformed: a cycle, a dangling reference, an unknown op."""


class LoopError(WatergraphError):
    """A loop without a constant bound, or a body that does not return its state."""


class FunctionError(WatergraphError):
    """A @watergraph.function misuse: recursion, captured values, bad annotations."""


class SerializationError(WatergraphError):
    """A graph file that is not valid watergraph JSON (or is too large or too deep)."""


class InputError(WatergraphError):
    """Inputs given to evaluate/render do not match the graph's declared inputs."""


class NonFiniteConstantError(WatergraphError):
    """An op whose operands are all known at compile time yields NaN or infinity (normalize of a zero
    vector, say): the graph's value is undefined on every target."""


class TargetError(WatergraphError):
    """A graph uses something a backend cannot express."""


class BackendUnavailable(WatergraphError):
    """A renderer or validator that this machine cannot start (missing driver, browser, tool).

    Only a missing tool or driver is "unavailable": a shader that a present compiler refuses is a
    :class:`ShaderCompileError`, a failure of the graph or of watergraph, never a reason to skip."""


class ShaderCompileError(WatergraphError):
    """An emitted shader that a real compiler (GL driver, naga, Tint) refused or a pipeline rejected."""


class GlslImportError(WatergraphError):
    """GLSL source outside the supported subset, or malformed."""


class StageError(WatergraphError):
    """A material value placed in a stage that cannot compute it (see watergraph.passes.stages)."""


class DerivativeError(WatergraphError):
    """A derivative asked of something without one: a texture read, an integer conversion or bit
    operation on the differentiated path, or a result that no watergraph type can hold."""
