"""One emitter per target, plus the NumPy reference evaluator; installed as ``watergraph.backends``."""
