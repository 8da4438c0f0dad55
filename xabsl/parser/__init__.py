"""The XABSL parser: source text -> syntax tree (`ast`) plus syntax diagnostics."""
from . import ast
from .parse import SourceLayout, parse, parse_layout

__all__ = ["ast", "parse", "parse_layout", "SourceLayout"]
