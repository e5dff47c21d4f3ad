"""Build the API reference of ``watergraph`` and ``watergraph.nodes`` from the docstrings (``make docs``).

pdoc reads the installed package (its public ``__all__`` and the node library), renders
Google-style docstrings (``Args:``, ``Returns:`` and the nodes' ``Uniforms:`` / ``Textures:`` /
``Builtins:`` sections) and writes static HTML with a search index; it prints any problem it meets
as a Python warning, which ``tests/test_docs.py`` requires to be none.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pdoc
import pdoc.render

MODULES = ("watergraph", "watergraph.nodes")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--out", default="build/docs")
    args = parser.parse_args()
    pdoc.render.configure(docformat="google", search=True, show_source=True)
    pdoc.pdoc(*MODULES, output_directory=Path(args.out))
    print(f"API reference: {Path(args.out) / 'index.html'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
