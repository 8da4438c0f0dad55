"""The XABSL parser: source text -> syntax tree (`ast`) plus syntax diagnostics."""
from . import ast
from .parse import parse

__all__ = ["ast", "parse"]
