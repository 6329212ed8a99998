"""Olfactory scene graph, text encoders and language grounding."""
