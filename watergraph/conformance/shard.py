"""Shards: the part ``i/n`` of a set of graphs (or tests) that one machine of a CI matrix runs.

A shard is chosen by name alone, so that ``n`` machines that each load the same file (or collect
the same tests) and run ``--shard 1/n`` ... ``--shard n/n`` cover every name exactly once, with no
coordination between them: the names are sorted and dealt round-robin, so the shards differ in
size by at most one whatever the names are (a hash of each name would not promise that: with a
few graphs, a shard could get all of them and another none).
"""

from __future__ import annotations

from collections.abc import Iterable

from ..errors import InputError


def parse_shard(text: str) -> tuple[int, int]:
    """``"i/n"`` as ``(i, n)``: shard ``i`` (counted from 1) of ``n``."""
    parts = text.split("/")
    try:
        index, count = (int(part) for part in parts) if len(parts) == 2 else (0, 0)
    except ValueError:
        index, count = 0, 0
    if count < 1 or not 1 <= index <= count:
        raise InputError(f"shard {text!r} is not i/n", expected="i/n with 1 <= i <= n, e.g. 2/4", found=text)
    return index, count


def shard_names(names: Iterable[str], index: int, count: int) -> set[str]:
    """The names that shard ``index`` of ``count`` runs: every ``count``-th of the sorted distinct
    names, from the ``index``-th on. Over ``index`` = 1 .. ``count`` the shards are disjoint and
    together hold every name."""
    return set(sorted(set(names))[index - 1::count])
