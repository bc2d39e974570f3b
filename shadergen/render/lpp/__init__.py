"""The light pre-pass reference renderer (and its forward path)."""
