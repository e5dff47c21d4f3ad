"""The example graphs and the browser demo page, shipped as ``watergraph.examples``.

``watergraph demo`` and ``watergraph serve`` read them from here in an install as in a checkout
(:func:`watergraph.loader.shipped_examples`). Each example is a plain graph file that
``watergraph compile`` takes as it is; nothing here is imported by watergraph itself.
"""
