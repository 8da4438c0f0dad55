"""Pausing Python's cyclic garbage collector around work that allocates a lot and frees little.

Parsing and analysing a behavior creates hundreds of thousands of small objects that all stay
alive; the collector would traverse them again and again for nothing (a fifth of a check).
"""
from __future__ import annotations

import gc
from contextlib import contextmanager


@contextmanager
def paused_gc():
    """Switch the cyclic collector off for the block (as it was before, afterwards)."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()
