"""The installed watergraph's version, read from its package metadata (pyproject.toml holds the one literal).

Its own module, below everything, so that an emitter stamping its output and the conformance report
read it without importing the package face (``watergraph/__init__.py``, which pulls in the DSL and
the compiler); ``watergraph.__version__`` re-exports it.
"""

from __future__ import annotations

from importlib.metadata import version

__version__ = version("watergraph")
