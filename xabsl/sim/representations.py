"""The representations the robot's modules exchange (one row per robot).

Coordinates: "robot" fields are relative to the robot (x forward, y left, mm); "own" fields are in
the team's own field frame (own goal at negative x), which is what a behavior sees. Angles in
radians, speeds in mm/s, times in ms.
"""
from __future__ import annotations

from .framework import Representation

# Element codes shared by the world and the symbol binding (the behavior's enumerations are
# registered with these values, by element name).
GAME_STATES = ("_initial", "ready", "set", "playing", "finished")
BALL_MODES = ("none", "grabbed", "kicked", "stopped", "manipulated")
MOTION_TYPES = ("stand", "walk", "kick_k", "head_kick_left", "head_kick_right", "chest_push",
                "soft_tap", "grab", "block", "get_up")
ROLES = ("goalie", "striker", "supporter", "defender")
MOTION = {name: i for i, name in enumerate(MOTION_TYPES)}


class GameInfo(Representation):
    """What the game controller tells this robot."""
    FIELDS = ("state", "kickoff", "secs_remaining", "penalized", "player_number", "side")
    DOC = {"side": "+1 when the team attacks +x in world coordinates, -1 otherwise"}


class SensorData(Representation):
    """Joint angles, odometry since the last frame, fall and grab-zone flags."""
    FIELDS = ("head_pan", "head_tilt", "head_nod", "head_speed", "odometry_x", "odometry_y",
              "odometry_rot", "fallen", "ball_grabbed", "in_grab_zone")


class BallPercept(Representation):
    """The ball in this frame's image, relative to the robot."""
    FIELDS = ("seen", "distance", "bearing", "x", "y", "distance_sd", "bearing_sd", "false_positive")


class LandmarkPercept(Representation):
    """Goals and beacons seen in this frame (index as in the profile's landmark list)."""
    ARRAYS = {"seen": ("landmarks",), "distance": ("landmarks",), "bearing": ("landmarks",)}


class RobotPercept(Representation):
    """Other robots seen in this frame: per robot of the game, distance, bearing and team colour."""
    ARRAYS = {"seen": ("robots",), "distance": ("robots",), "bearing": ("robots",),
              "team": ("robots",)}


class RobotPose(Representation):
    """Self-localisation in the team's own frame."""
    FIELDS = ("x", "y", "angle", "validity")


class BallModel(Representation):
    """The ball estimate, relative to the robot, and what the behavior reads of it."""
    FIELDS = ("x", "y", "vx", "vy", "distance", "angle", "speed", "seen", "time_since_last_seen",
              "last_seen_ms", "mode", "rest_x", "rest_y", "field_x", "field_y", "variance",
              "in_grab_zone", "valid")


class TeamInfo(Representation):
    """What the team mates' messages say (see TeamCommunication)."""
    FIELDS = ("mates_seeing_ball", "best_mate_time_to_ball", "mates_behind_me", "pass_incoming", "home_x",
              "home_y")


class TeamBall(Representation):
    """The ball fused from the team mates' messages (team frame; see modeling/team_ball.py)."""
    FIELDS = ("x", "y", "distance", "angle", "age", "sd", "mates", "valid", "nearer_mates")
    DOC = {"age": "ms since the fused reports' ball was seen (weighted like the reports)",
           "sd": "standard deviation per axis, mm", "mates": "reports fused",
           "nearer_mates": "mates whose report puts them nearer to the ball than this robot"}


class PassPartners(Representation):
    """The mate this robot passes to and the mate about to pass to it (modeling/pass_partners.py);
    angles and distances relative to the robot."""
    FIELDS = ("receiver_known", "receiver_seen", "receiver_angle", "receiver_distance", "sender_known",
              "sender_seen", "sender_passing", "sender_angle", "sender_distance", "flank_angle")
    DOC = {"flank_angle": "how far a receiver turns its side to the sender (rad)"}


class MotionRequest(Representation):
    """What the behavior asks the motion modules to do."""
    FIELDS = ("type", "walk_x", "walk_y", "walk_rot", "pan", "tilt", "nod", "target_x", "target_y",
              "target_angle", "target_speed", "planner", "around_direction", "around_distance",
              "around")


class BehaviorOutput(Representation):
    """Outputs of the behavior the world does not act on: LEDs and the team message."""
    FIELDS = ("led_ball_seen", "led_role", "message_role", "message_time_to_ball",
              "message_passing")


class MotionInfo(Representation):
    """What the motion modules execute: the special action and its timing."""
    FIELDS = ("type", "action_start_ms", "action_end_ms")


ALL = (GameInfo, SensorData, BallPercept, LandmarkPercept, RobotPercept, RobotPose, BallModel,
       TeamInfo, TeamBall, PassPartners, MotionRequest, BehaviorOutput, MotionInfo)
