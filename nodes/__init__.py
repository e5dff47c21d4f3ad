"""The water node library, written in the public DSL like any user code; installed as ``watergraph.nodes``."""
