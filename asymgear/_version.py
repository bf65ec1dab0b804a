"""The distribution's version (a leaf: it imports nothing)."""

__version__ = "0.1.0"
