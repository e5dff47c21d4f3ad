"""Source locations: captured per code object (not per node), still exact in nodes and errors.

Expected files and lines are computed independently of watergraph: the path with ``os.path`` from
this file's ``__file__``, the line from the calling frame.
"""

from __future__ import annotations

import os
import sys

import pytest

import watergraph as wg
from watergraph.errors import GraphTypeError, SourceLocation


def _here() -> int:
    return sys._getframe(1).f_lineno


THIS_FILE = os.path.relpath(os.path.abspath(__file__)).replace(os.sep, "/")


def _labelled_uv() -> tuple[wg.Value, int]:
    return wg.screen_uv().x.named("across"), _here()


def test_nodes_point_at_the_user_line_in_a_path_relative_to_the_working_directory():
    lines: list[int] = []

    @wg.graph
    def located() -> wg.Value:
        x, line = _labelled_uv()
        lines.append(line)
        y = wg.sin(x) * 2.0; lines.append(_here())  # noqa: E702 - the node and the line it is on
        return wg.vec4(y, x, x, 1.0)

    nodes = {n.label or n.op: n for n in located.nodes()}
    assert nodes["across"].loc == SourceLocation(THIS_FILE, lines[0])
    assert nodes["sin"].loc == SourceLocation(THIS_FILE, lines[1])
    assert nodes["mul"].loc == SourceLocation(THIS_FILE, lines[1])
    assert nodes["across"].label == "across"


def test_errors_name_the_label_file_and_line():
    with pytest.raises(GraphTypeError) as caught:
        uv = wg.screen_uv().named("uv_here")
        line = _here() + 1
        uv + wg.vec3(1.0)
    assert caught.value.location == SourceLocation(THIS_FILE, line)
    assert f"at {THIS_FILE}:{line}" in str(caught.value)
    assert "vec2 'uv_here'" in str(caught.value)


def test_a_new_working_directory_keeps_project_relative_paths(monkeypatch):
    """Display paths are cached per code object; they are relative to the project root (issue 14's
    reproducible provenance), so a new working directory changes nothing."""
    before, line = _labelled_uv()
    monkeypatch.chdir(os.path.dirname(os.path.abspath(__file__)))
    after, line_after = _labelled_uv()
    assert before.node.loc == SourceLocation(THIS_FILE, line)
    assert after.node.loc == SourceLocation(THIS_FILE, line_after)
    monkeypatch.undo()
    again, _ = _labelled_uv()
    assert again.node.loc.file == THIS_FILE
