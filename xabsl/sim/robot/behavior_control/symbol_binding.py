"""The AIBO profile's XABSL symbols, declared once: symbol -> representation field, unit, direction.

Every behavior written against these names runs in the simulation; `examples/behaviors/soccer/
Symbols/` declares them all (docs/sim-profile.md lists them). Values cross the boundary without a
Python call per symbol: inputs are gathered from the blackboard matrix into each engine's input
array in one indexing operation per team, input functions are C++ kernels of the binding, and
outputs and basic-behavior parameters land in the engine's output array.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ...representations import BALL_MODES, GAME_STATES, MOTION_TYPES, ROLES

DEG = 180.0 / math.pi   # radians (representations) -> degrees (symbols)
RAD = math.pi / 180.0


@dataclass(frozen=True)
class SymbolBinding:
    """A plain input or output symbol bound to a representation field."""

    symbol: str
    field: str            # "Representation.field"
    type: str             # "decimal", "boolean", "enumerated"
    unit: str = ""
    scale: float = 1.0    # field value * scale = symbol value (inputs); symbol * scale = field (outputs)
    enumeration: str = ""
    doc: str = ""


@dataclass(frozen=True)
class FunctionBinding:
    """An input symbol with parameters, computed by a kernel of the engine binding."""

    symbol: str
    kernel: str
    params: tuple[str, ...]
    unit: str = ""
    pose_args: bool = False   # the kernel also reads the robot pose inputs
    doc: str = ""


@dataclass(frozen=True)
class BehaviorBinding:
    """A basic behavior whose parameters land in representation fields, with a flag field set
    in the frames where the behavior ran."""

    behavior: str
    flag: str
    params: tuple[tuple[str, str, float], ...]   # (parameter, "Representation.field", scale)
    doc: str = ""


ENUMERATIONS: dict[str, tuple[str, ...]] = {
    "game.state": GAME_STATES,
    "ball.mode": BALL_MODES,
    "motion.type": MOTION_TYPES,
    "team.role": ROLES,
}

_in = SymbolBinding
INPUTS: tuple[SymbolBinding, ...] = (
    _in("ball.distance", "BallModel.distance", "decimal", "mm", doc="distance to the estimated ball"),
    _in("ball.angle", "BallModel.angle", "decimal", "deg", DEG, doc="direction of the ball, left positive"),
    _in("ball.x", "BallModel.x", "decimal", "mm", doc="ball ahead of the robot"),
    _in("ball.y", "BallModel.y", "decimal", "mm", doc="ball to the left of the robot"),
    _in("ball.speed", "BallModel.speed", "decimal", "mm/s", doc="estimated ball speed"),
    _in("ball.seen", "BallModel.seen", "boolean", doc="a ball percept in this frame, taken by the ball model"),
    _in("ball.time_since_last_seen", "BallModel.time_since_last_seen", "decimal", "ms"),
    _in("ball.mode", "BallModel.mode", "enumerated", enumeration="ball.mode",
        doc="most probable motion mode of the ball"),
    _in("ball.in_grab_zone", "BallModel.in_grab_zone", "boolean",
        doc="estimate within the grab distance and angle"),
    _in("ball.position_at_rest.x", "BallModel.rest_x", "decimal", "mm"),
    _in("ball.position_at_rest.y", "BallModel.rest_y", "decimal", "mm"),
    _in("ball.field.x", "BallModel.field_x", "decimal", "mm", doc="ball in the team's field frame"),
    _in("ball.field.y", "BallModel.field_y", "decimal", "mm"),
    _in("challenge.home.x", "TeamInfo.home_x", "decimal", "mm", doc="centre of the robot's circle"),
    _in("challenge.home.y", "TeamInfo.home_y", "decimal", "mm"),
    _in("game.state", "GameInfo.state", "enumerated", enumeration="game.state"),
    _in("game.kickoff", "GameInfo.kickoff", "boolean", doc="the own team kicks off"),
    _in("game.secs_remaining", "GameInfo.secs_remaining", "decimal", "s"),
    _in("game.penalized", "GameInfo.penalized", "boolean"),
    _in("head.pan", "SensorData.head_pan", "decimal", "deg", DEG, doc="measured pan joint"),
    _in("head.tilt", "SensorData.head_tilt", "decimal", "deg", DEG, doc="measured tilt joint"),
    _in("robot.fallen", "SensorData.fallen", "boolean"),
    _in("robot_pose.x", "RobotPose.x", "decimal", "mm"),
    _in("robot_pose.y", "RobotPose.y", "decimal", "mm"),
    _in("robot_pose.angle", "RobotPose.angle", "decimal", "deg", DEG),
    _in("robot_pose.validity", "RobotPose.validity", "decimal"),
    _in("team.player_number", "GameInfo.player_number", "decimal"),
    _in("team.mates_seeing_ball", "TeamInfo.mates_seeing_ball", "decimal"),
    _in("team.ball.x", "TeamBall.x", "decimal", "mm",
        doc="the ball fused from the mates' messages (age- and variance-weighted), field frame"),
    _in("team.ball.y", "TeamBall.y", "decimal", "mm"),
    _in("team.ball.distance", "TeamBall.distance", "decimal", "mm", doc="from this robot to the team ball"),
    _in("team.ball.angle", "TeamBall.angle", "decimal", "deg", DEG,
        doc="direction of the team ball relative to the robot's heading"),
    _in("team.ball.age", "TeamBall.age", "decimal", "ms", doc="since the mates saw the ball they report"),
    _in("team.ball.sd", "TeamBall.sd", "decimal", "mm", doc="standard deviation of the team ball per axis"),
    _in("team.ball.valid", "TeamBall.valid", "boolean", doc="a mate reports a ball seen in the last 3 s"),
    _in("team.ball.nearer_mates", "TeamBall.nearer_mates", "decimal",
        doc="mates (goalie included) nearer to the ball than this robot, by their reports"),
    _in("team.best_mate_time_to_ball", "TeamInfo.best_mate_time_to_ball", "decimal", "ms"),
    _in("team.mates_behind_me", "TeamInfo.mates_behind_me", "decimal"),
    _in("team.pass_receiver.seen", "PassPartners.receiver_seen", "boolean",
        doc="the mate this robot would pass to (the nearest, kept while nearly as near) is in the image"),
    _in("team.pass_receiver.angle", "PassPartners.receiver_angle", "decimal", "deg", DEG,
        doc="direction of the receiver (seen, else communicated)"),
    _in("team.pass_receiver.distance", "PassPartners.receiver_distance", "decimal", "mm"),
    _in("team.pass_incoming", "TeamInfo.pass_incoming", "boolean",
        doc="a mate announced a pass to this robot"),
    _in("team.pass_sender.known", "PassPartners.sender_known", "boolean",
        doc="a mate that has the ball names this robot as its pass receiver"),
    _in("team.pass_sender.seen", "PassPartners.sender_seen", "boolean", doc="that mate is in the image"),
    _in("team.pass_sender.passing", "PassPartners.sender_passing", "boolean", doc="that mate announces the pass"),
    _in("team.pass_sender.angle", "PassPartners.sender_angle", "decimal", "deg", DEG,
        doc="direction of the sender (seen, else communicated)"),
    _in("team.pass_sender.distance", "PassPartners.sender_distance", "decimal", "mm"),
    _in("challenge.flank_angle", "PassPartners.flank_angle", "decimal", "deg", DEG,
        doc="how far a receiver turns its side to the sender (80; force 0 to keep facing it)"),
)

OUTPUTS: tuple[SymbolBinding, ...] = (
    _in("head.request.pan", "MotionRequest.pan", "decimal", "deg", RAD),
    _in("head.request.tilt", "MotionRequest.tilt", "decimal", "deg", RAD),
    _in("head.request.nod", "MotionRequest.nod", "decimal", "deg", RAD),
    _in("led.ball_seen", "BehaviorOutput.led_ball_seen", "boolean"),
    _in("led.role", "BehaviorOutput.led_role", "enumerated", enumeration="team.role"),
    _in("motion.type", "MotionRequest.type", "enumerated", enumeration="motion.type"),
    _in("motion.walk_speed.x", "MotionRequest.walk_x", "decimal", "mm/s"),
    _in("motion.walk_speed.y", "MotionRequest.walk_y", "decimal", "mm/s"),
    _in("motion.walk_speed.rot", "MotionRequest.walk_rot", "decimal", "deg/s", RAD),
    _in("team.message.role", "BehaviorOutput.message_role", "enumerated", enumeration="team.role"),
    _in("team.message.time_to_ball", "BehaviorOutput.message_time_to_ball", "decimal", "ms"),
    _in("team.message.passing", "BehaviorOutput.message_passing", "boolean"),
)

_fn = FunctionBinding
FUNCTIONS: tuple[FunctionBinding, ...] = (
    _fn("math.abs", "abs", ("value",)),
    _fn("math.min", "min", ("a", "b")),
    _fn("math.max", "max", ("a", "b")),
    _fn("math.clip", "clip", ("value", "min", "max")),
    _fn("math.distance", "distance", ("x1", "y1", "x2", "y2"), "mm"),
    _fn("math.normalize", "normalize_deg", ("angle",), "deg"),
    _fn("field.angle_to", "field_angle_to", ("x", "y"), "deg", True,
        "direction of a field position relative to the robot's heading"),
    _fn("field.direction_to", "field_direction_to", ("x", "y"), "deg", True,
        "direction from the robot to a field position, in field coordinates"),
    _fn("field.distance_to", "field_distance_to", ("x", "y"), "mm", True),
    _fn("field.to_robot_x", "field_to_robot_x", ("x", "y"), "mm", True),
    _fn("field.to_robot_y", "field_to_robot_y", ("x", "y"), "mm", True),
)

BEHAVIORS: tuple[BehaviorBinding, ...] = (
    BehaviorBinding("go_to_point_avoiding", "MotionRequest.planner",
                    (("x", "MotionRequest.target_x", 1.0), ("y", "MotionRequest.target_y", 1.0),
                     ("angle", "MotionRequest.target_angle", RAD),
                     ("max_speed", "MotionRequest.target_speed", 1.0)),
                    "walks to a field position around obstacles (the motion's path planner)"),
    BehaviorBinding("walk_around_ball", "MotionRequest.around",
                    (("direction", "MotionRequest.around_direction", RAD),
                     ("distance", "MotionRequest.around_distance", 1.0)),
                    "walks sideways around the ball until the robot faces the direction"),
)

POSE_INPUTS = ("robot_pose.x", "robot_pose.y", "robot_pose.angle")

INPUT_BY_NAME = {b.symbol: b for b in INPUTS}
OUTPUT_BY_NAME = {b.symbol: b for b in OUTPUTS}
FUNCTION_BY_NAME = {b.symbol: b for b in FUNCTIONS}
BEHAVIOR_BY_NAME = {b.behavior: b for b in BEHAVIORS}
