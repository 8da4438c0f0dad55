"""Angles as the Python modules use them (the compiled kernels have the same `wrap`)."""
from __future__ import annotations

import numpy as np


def wrap(a):
    """Angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - a, 2 * np.pi)
