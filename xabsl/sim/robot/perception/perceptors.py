"""Perception modules: the ball, landmarks (goals, beacons) and other robots in the image.

Each perceptor has a `camera` solution (visibility, occlusion, noise, missed detections and false
positives, each robot drawing from its own perception stream) and the ball perceptor a `perfect`
one (every ball in the field of view, without noise), for tests and for behavior work without
perception errors. The camera model itself is a compiled kernel per perceptor
(sim_cpp/perception.cpp) that handles every robot of a solution in one call.
"""
from __future__ import annotations

import numpy as np

from ...framework import Module, Solution
from ...framework.native import columns, kernels, parameters, stream_addresses


class _CameraSolution(Solution):
    """The arguments every camera kernel takes, resolved once."""

    stream = ""

    def __init__(self, sim) -> None:
        super().__init__(sim)
        self.params = parameters(sim.profile, kernels.CAMERA_PARAMS)
        self.streams = stream_addresses(sim, self.stream) if self.stream else np.zeros(sim.world.robots, np.uint64)

    def camera(self) -> tuple:
        """Truth the camera kernels read: poses, head joints, who is off the field."""
        sim = self.sim
        return sim.world.pose, sim.motion.head, sim.world.removed

    def run(self, robots: np.ndarray) -> None:
        self.kernel.run(robots)


# ------------------------------------------------------------------------------------------ ball

class BallCamera(_CameraSolution):
    name = "camera"
    description = "ball seen by the simulated camera: window, occlusion, noise, misses, false positives"
    stream = "ball"
    noisy = True

    def __init__(self, sim) -> None:
        super().__init__(sim)
        self.cols = columns(sim.board, kernels.BALL_PERCEPT_COLUMNS)

    def bind(self) -> None:
        sim = self.sim
        self.kernel = kernels.BallPercepts(sim.board.matrix, self.cols, *self.camera(), sim.world.ball,
                                           self.streams, self.params, self.noisy)


class BallPerfect(BallCamera):
    name = "perfect"
    description = "the true ball whenever it is in the field of view, without noise"
    stream = ""
    noisy = False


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
    stream = "landmarks"

    def bind(self) -> None:
        sim = self.sim
        out = sim.board["LandmarkPercept"]
        self.kernel = kernels.LandmarkPercepts(*self.camera(), sim.world.field.landmark_xy, self.streams,
                                               self.params, out.seen, out.distance, out.bearing)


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
    stream = "robots"

    def __init__(self, sim) -> None:
        super().__init__(sim)
        self.cols = columns(sim.board, ["SensorData.head_speed"])

    def bind(self) -> None:
        sim = self.sim
        out = sim.board["RobotPercept"]
        self.kernel = kernels.RobotPercepts(sim.board.matrix, self.cols, *self.camera(), sim.world.team,
                                            self.streams, self.params, out.seen, out.distance, out.bearing,
                                            out.team)


class RobotPerceptor(Module):
    name = "robot_perceptor"
    kind = "perception"
    requires = ("SensorData",)
    provides = ("RobotPercept",)
    solutions = (RobotCamera,)
