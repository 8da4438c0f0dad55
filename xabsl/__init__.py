"""xabsl: a toolchain and behavior IDE for XABSL."""

__version__ = "0.1.0"
