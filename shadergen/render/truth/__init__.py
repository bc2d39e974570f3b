"""Ground truths from an independent engine (embree): the scene's triangles, traced."""
