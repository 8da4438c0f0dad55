"""Perception modules: the ball, landmarks (goals, beacons) and other robots in the image.

Each perceptor has a `camera` solution (visibility, occlusion, noise, missed detections and false
positives, each robot drawing from its own perception stream) and a `perfect` one (every object
in the field of view, without noise), for tests and for behavior work without perception errors.
"""
from __future__ import annotations

import numpy as np

from ...framework import Module, Solution
from .camera import wrap


class _CameraSolution(Solution):
    def _noise(self, robots: np.ndarray, stream: str, count: int) -> tuple[np.ndarray, np.ndarray]:
        """Uniform and normal draws, a fixed number per robot and frame, from each robot's stream."""
        us, ns = [], []
        for r in robots:
            g = self.sim.robot_stream(int(r), stream)
            us.append(g.random(count))
            ns.append(g.standard_normal(count))
        return np.array(us), np.array(ns)


# ------------------------------------------------------------------------------------------ ball

def _publish_ball(out, robots, found, dist, bearing, distance_sd, bearing_sd, false_positive) -> None:
    """Writes the BallPercept rows of `robots`; fields of robots that found nothing are 0."""
    out.seen[robots] = found
    out.false_positive[robots] = false_positive
    out.distance[robots] = np.where(found, dist, 0.0)
    out.bearing[robots] = np.where(found, bearing, 0.0)
    out.x[robots] = np.where(found, dist * np.cos(bearing), 0.0)
    out.y[robots] = np.where(found, dist * np.sin(bearing), 0.0)
    out.distance_sd[robots] = np.where(found, distance_sd, 0.0)
    out.bearing_sd[robots] = bearing_sd


class BallCamera(_CameraSolution):
    name = "camera"
    description = "ball seen by the simulated camera: window, occlusion, noise, misses, false positives"

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        view, p = sim.view, sim.profile
        out = sim.board["BallPercept"]
        u, z = self._noise(robots, "ball", 4)
        world = sim.world
        target = world.ball[None, 0:2]
        all_dist, all_bearing = view.relative(target)
        # The ball under the own chin is hidden unless the head looks down at it (the window
        # test decides); robots between camera and ball hide it.
        visible = view.in_window(all_dist, all_bearing, p.ball.radius, p.camera.ball_max_distance)
        visible &= ~view.occluded(target, all_dist)
        pdet = view.detection_probability(all_dist, p.camera.ball_max_distance,
                                          sim.board["SensorData"].head_speed)[robots, 0]
        dist, bearing, visible = all_dist[robots, 0], all_bearing[robots, 0], visible[robots, 0]
        seen = visible & (u[:, 0] < pdet)
        sd_d = view.distance_sd(dist)
        sd_b = p.noise.bearing_sd
        m_dist = np.maximum(dist + sd_d * z[:, 0], 1.0)
        m_bear = wrap(bearing + sd_b * z[:, 1])
        # False positives: somewhere in view, when nothing real was seen.
        fp = ~seen & (u[:, 1] < p.noise.false_positive_rate) & view.active[robots]
        if fp.any():
            fp_bear = wrap(view.pan[robots] + (u[:, 2] - 0.5) * p.camera.hfov)
            fp_dist = 300.0 + u[:, 3] * 2500.0
            m_dist = np.where(fp, fp_dist, m_dist)
            m_bear = np.where(fp, fp_bear, m_bear)
        _publish_ball(out, robots, seen | fp, m_dist, m_bear, view.distance_sd(m_dist), sd_b, fp)


class BallPerfect(Solution):
    name = "perfect"
    description = "the true ball whenever it is in the field of view, without noise"

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        view, p = sim.view, sim.profile
        out = sim.board["BallPercept"]
        target = sim.world.ball[None, 0:2]
        dist, bearing = view.relative(target)
        visible = view.in_window(dist, bearing, p.ball.radius, p.camera.ball_max_distance)[robots, 0]
        _publish_ball(out, robots, visible, dist[robots, 0], bearing[robots, 0], 1.0, 0.001, False)


class BallPerceptor(Module):
    name = "ball_perceptor"
    kind = "perception"
    requires = ("SensorData",)
    provides = ("BallPercept",)
    solutions = (BallCamera, BallPerfect)


# ------------------------------------------------------------------------------------------ landmarks

class LandmarkCamera(_CameraSolution):
    name = "camera"
    description = "goals and beacons in the field of view, with distance and bearing noise"

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        view, p = sim.view, sim.profile
        out = sim.board["LandmarkPercept"]
        xy = sim.world.field.landmark_xy
        dist, bearing = view.relative(xy)
        dist, bearing = dist[robots], bearing[robots]
        c = p.camera
        # Landmarks are tall: only the horizontal field of view and the distance matter, and the
        # camera must not look at the ground only.
        in_fov = np.abs(wrap(bearing - view.pan[robots, None])) < c.hfov / 2
        up = view.view_high[robots] < np.radians(10)
        visible = in_fov & (dist < c.landmark_max_distance) & up[:, None] & view.active[robots, None]
        k = xy.shape[0]
        u, z = self._noise(robots, "landmarks", 2 * k)
        seen = visible & (u[:, :k] < p.noise.p_detect)
        out.seen[robots] = seen
        out.distance[robots] = np.where(seen, dist * (1 + 0.05 * z[:, :k]), 0.0)
        out.bearing[robots] = np.where(seen, wrap(bearing + p.noise.bearing_sd * z[:, k:]), 0.0)


class LandmarkPerceptor(Module):
    name = "landmark_perceptor"
    kind = "perception"
    requires = ("SensorData",)
    provides = ("LandmarkPercept",)
    solutions = (LandmarkCamera,)


# ------------------------------------------------------------------------------------------ robots

class RobotCamera(_CameraSolution):
    name = "camera"
    description = ("other robots by their waist jersey: seen best from the side, worst head-on or "
                   "from behind; occlusion, noise, misses, wrong team colour")

    def run(self, robots: np.ndarray) -> None:
        sim = self.sim
        view, p = sim.view, sim.profile
        world = sim.world
        out = sim.board["RobotPercept"]
        n = world.robots
        pos = world.pose[:, 0:2]
        dist, bearing = view.relative(pos)
        visible = view.in_window(dist, bearing, 0.0, p.camera.robot_max_distance)
        visible &= ~np.eye(n, dtype=bool) & view.active[None, :]
        visible &= ~view.occluded(pos, dist, np.arange(n))
        # Jersey area seen: |sin| of the angle between the target's heading and the line of sight.
        sight = np.arctan2(pos[:, None, 1] - pos[None, :, 1], pos[:, None, 0] - pos[None, :, 0])
        aspect = np.abs(np.sin(sight - world.pose[None, :, 2]))
        w = p.noise.jersey_flank_weight
        pdet = view.detection_probability(dist, p.camera.robot_max_distance,
                                          sim.board["SensorData"].head_speed) * (1 - w + w * aspect)
        u, z = self._noise(robots, "robots", 2 * n)
        seen = visible[robots] & (u[:, :n] < pdet[robots])
        d, b = dist[robots], bearing[robots]
        colour = np.where(u[:, n:] < 0.02, 1 - world.team[None, :], world.team[None, :])
        out.seen[robots] = seen
        out.distance[robots] = np.where(seen, np.maximum(d + view.distance_sd(d) * z[:, :n], 1.0), 0.0)
        out.bearing[robots] = np.where(seen, wrap(b + p.noise.bearing_sd * z[:, n:]), 0.0)
        out.team[robots] = np.where(seen, colour, -1)


class RobotPerceptor(Module):
    name = "robot_perceptor"
    kind = "perception"
    requires = ("SensorData",)
    provides = ("RobotPercept",)
    solutions = (RobotCamera,)
