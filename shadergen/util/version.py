"""The version, in a module that imports nothing (the no-op build path reads it)."""

__version__ = "0.1.0"
