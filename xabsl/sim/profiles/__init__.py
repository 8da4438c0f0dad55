"""Simulation profiles: the figures of a league. Only the AIBO profile is complete."""
from __future__ import annotations

from .aibo import AIBO
from .profile import Profile

PROFILES: dict[str, Profile] = {AIBO.name: AIBO}


def get_profile(name: str) -> Profile:
    """The profile called `name`; KeyError with the known names otherwise."""
    try:
        return PROFILES[name]
    except KeyError:
        raise KeyError(f"unknown profile {name!r} (known: {', '.join(sorted(PROFILES))})") from None
