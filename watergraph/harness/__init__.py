"""Render harnesses: fixtures, and one renderer per backend behind :func:`watergraph.harness.render`."""
