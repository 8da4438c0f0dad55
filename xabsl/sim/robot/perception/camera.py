"""Camera geometry for all robots at once: where targets appear, what the image window holds,
what other robots hide, and the noise of a measurement (simulation design §4)."""
from __future__ import annotations

import numpy as np

from ...profiles.profile import Profile

TWO_PI = 2 * np.pi


def wrap(a: np.ndarray) -> np.ndarray:
    """Angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - a, TWO_PI)


class CameraView:
    """One frame's view of every robot's camera, computed from the truth once and shared by the
    perceptors. Rows: observers (robots in game order)."""

    def __init__(self, profile: Profile, pose: np.ndarray, pan: np.ndarray, tilt: np.ndarray,
                 nod: np.ndarray, active: np.ndarray) -> None:
        c = profile.camera
        self.profile = profile
        self.pose = pose
        self.pan = pan
        self.active = active                  # robots on the field (observers and occluders)
        self.heading = pose[:, 2] + pan
        pitch = -tilt - nod                   # camera pitch, positive down
        self.view_low = pitch + c.vfov / 2    # steepest depression angle in the image
        self.view_high = pitch - c.vfov / 2   # shallowest

    def relative(self, targets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Distance and bearing (relative to the robot's body) of targets (T, 2): arrays (R, T)."""
        dx = targets[None, :, 0] - self.pose[:, 0:1]
        dy = targets[None, :, 1] - self.pose[:, 1:2]
        return np.hypot(dx, dy), wrap(np.arctan2(dy, dx) - self.pose[:, 2:3])

    def in_window(self, distance: np.ndarray, bearing: np.ndarray, height: float,
                  max_distance: float) -> np.ndarray:
        """Inside the horizontal field of view and the vertical image window, and near enough."""
        c = self.profile.camera
        in_fov = np.abs(wrap(bearing - self.pan[:, None])) < c.hfov / 2
        depression = np.arctan2(c.height - height, np.maximum(distance, 1.0))
        vertical = (depression <= self.view_low[:, None]) & (depression >= self.view_high[:, None])
        return in_fov & vertical & (distance < max_distance) & self.active[:, None]

    def occluded(self, targets: np.ndarray, distance: np.ndarray, exclude: np.ndarray | None = None) -> np.ndarray:
        """True where another robot's body lies on the ray to the target's centre (so it covers at
        least half of the target) before the target. `exclude` (R or T,) names the robot that is
        the target, which does not hide itself; arrays (R, T)."""
        r_occ = self.profile.robot.body_width / 2
        pos = self.pose[:, 0:2]
        rel = pos[None, :, :] - pos[:, None, :]                          # (R, K, 2) observer -> occluder
        ray = targets[None, :, :] - pos[:, None, :]                       # (R, T, 2)
        unit = ray / np.maximum(distance, 1.0)[:, :, None]
        along = np.einsum("rtd,rkd->rtk", unit, rel)
        perp = np.abs(unit[:, :, 0, None] * rel[:, None, :, 1] - unit[:, :, 1, None] * rel[:, None, :, 0])
        hides = (along > 0) & (along < distance[:, :, None]) & (perp < r_occ)
        n = len(pos)
        hides &= ~np.eye(n, dtype=bool)[:, None, :]                       # not the observer itself
        hides &= self.active[None, None, :]
        if exclude is not None:
            hides &= np.arange(n)[None, None, :] != exclude[None, :, None]
        return hides.any(axis=2)

    def distance_sd(self, distance: np.ndarray) -> np.ndarray:
        """From the angle of declination: sd_d = d^2 / h * sd_theta, with a relative floor."""
        p = self.profile
        return np.maximum(distance * distance / p.camera.height * p.noise.pixel_angle,
                          p.noise.relative_distance_floor * distance)

    def detection_probability(self, distance: np.ndarray, max_distance: float,
                              head_speed: np.ndarray) -> np.ndarray:
        """0.95 inside the window, falling linearly to 0.5 towards the far limit; less when the
        head turns fast (motion blur)."""
        n = self.profile.noise
        start = 0.7 * max_distance
        far = np.clip((distance - start) / (max_distance - start), 0.0, 1.0)
        p = n.p_detect + (n.p_detect_far - n.p_detect) * far
        blur = np.where(head_speed > n.blur_speed, n.blur_factor, 1.0)
        return p * blur[:, None]
