"""Conformance: metrics, reports and the pytest plugin."""
