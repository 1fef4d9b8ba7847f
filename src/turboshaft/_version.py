"""The library version, also written into every model file."""

__version__ = "0.1.0"
