"""The environment benchmarks give the processes they time: that of a user's shell."""
from __future__ import annotations

import os


def user_environment(**extra: str) -> dict[str, str]:
    """Compiled bytecode is cached (`__pycache__`), as after any first run, even where this
    environment switches that off (PYTHONDONTWRITEBYTECODE); `extra` variables are added."""
    env = dict(os.environ, **extra)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env
