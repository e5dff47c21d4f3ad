"""Running a small ES module in Node against the pinned three.js, for tests of emitted TSL modules."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any

from watergraph.backends.validate import NODE_TOOLS, node_root
from watergraph.tools import find_command

from .conftest import need

RESOLVE_THREE = "import { register } from 'node:module';\nregister( './three_resolve_hook.mjs', import.meta.url );\n"
"""The module's first lines: bare ``three`` imports resolve to the pinned copy (node_tools' hook)."""


def run_with_three(folder: Path, script: str) -> Any:
    """Run ``script`` as ``folder/check.mjs`` (after :data:`RESOLVE_THREE`) and return the JSON its last
    line prints. Without node or three.js the test fails under CI=true and is skipped otherwise."""
    node = need(lambda: find_command("node"), "node")
    root = need(node_root, "the pinned three.js")
    shutil.copy(NODE_TOOLS / "three_resolve_hook.mjs", folder)
    (folder / "check.mjs").write_text(RESOLVE_THREE + script)
    run = subprocess.run([node, str(folder / "check.mjs")], capture_output=True, text=True, timeout=120,
                         env=dict(os.environ, WATERGRAPH_NODE_ROOT=root.as_uri() + "/"))
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout.strip().splitlines()[-1])
