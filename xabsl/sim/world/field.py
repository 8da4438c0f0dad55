"""Field geometry derived from a profile: lines, goals and posts, beacons, landmarks, carpet."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..profiles.profile import Profile


@dataclass(frozen=True)
class Landmark:
    name: str
    x: float
    y: float


class Field:
    """World coordinates: origin at the centre, x along the field (blue attacks +x in the first
    half), y to the left seen from the blue goal; mm."""

    def __init__(self, profile: Profile) -> None:
        f = profile.field
        self.spec = f
        self.half_length = f.half_length
        self.half_width = f.half_width
        self.goal_half_width = f.goal_width / 2
        gx = f.half_length
        self.posts = np.array([[gx, self.goal_half_width], [gx, -self.goal_half_width],
                               [-gx, self.goal_half_width], [-gx, -self.goal_half_width]])
        # Landmarks: the two goals (their centres on the goal line) and the beacons.
        self.landmarks = [Landmark("goal_plus_x", gx, 0.0), Landmark("goal_minus_x", -gx, 0.0)]
        self.landmarks += [Landmark(name, x, y) for name, x, y in f.beacons]
        self.landmark_xy = np.array([[lm.x, lm.y] for lm in self.landmarks])

    def inside(self, x: np.ndarray, y: np.ndarray, margin: float = 0.0) -> np.ndarray:
        return (np.abs(x) <= self.half_length + margin) & (np.abs(y) <= self.half_width + margin)

    def in_penalty_area(self, x: np.ndarray, y: np.ndarray, goal_sign: np.ndarray) -> np.ndarray:
        """Inside the penalty area in front of the goal at x = goal_sign * half_length."""
        f = self.spec
        depth = goal_sign * x - (self.half_length - f.penalty_area_depth)
        return (depth >= 0) & (goal_sign * x <= self.half_length) & (np.abs(y) <= f.penalty_area_width / 2)

    def lines(self) -> list[tuple[float, float, float, float]]:
        """Field lines as segments (for drawing)."""
        hl, hw, f = self.half_length, self.half_width, self.spec
        pa_x, pa_y = hl - f.penalty_area_depth, f.penalty_area_width / 2
        segs = [(-hl, -hw, hl, -hw), (hl, -hw, hl, hw), (hl, hw, -hl, hw), (-hl, hw, -hl, -hw),
                (0, -hw, 0, hw)]
        for s in (1, -1):
            segs += [(s * hl, pa_y, s * pa_x, pa_y), (s * pa_x, pa_y, s * pa_x, -pa_y),
                     (s * pa_x, -pa_y, s * hl, -pa_y)]
        return segs

    def describe(self) -> dict:
        """The geometry as plain data (log header, IDE)."""
        f = self.spec
        return {"length": f.length, "width": f.width, "carpet": [f.carpet_length, f.carpet_width],
                "goal_width": f.goal_width, "goal_depth": f.goal_depth,
                "penalty_area": [f.penalty_area_depth, f.penalty_area_width],
                "centre_circle_radius": f.centre_circle_radius, "borders": f.borders,
                "posts": self.posts.tolist(), "lines": self.lines(),
                "landmarks": [[lm.name, lm.x, lm.y] for lm in self.landmarks]}
