"""What a simulation profile is: the figures of one league's field, ball, robot, camera and rules."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class FieldSpec:
    length: float                 # inside the lines, along x
    width: float
    carpet_length: float
    carpet_width: float
    goal_width: float
    goal_depth: float
    post_radius: float
    penalty_area_depth: float     # from the goal line into the field
    penalty_area_width: float
    centre_circle_radius: float
    line_width: float
    beacons: tuple[tuple[str, float, float], ...]
    borders: bool                 # walls at the carpet edge instead of out-of-bounds and drop-ins

    @property
    def half_length(self) -> float:
        return self.length / 2

    @property
    def half_width(self) -> float:
        return self.width / 2


@dataclass(frozen=True)
class BallSpec:
    radius: float
    mass: float                   # kg
    deceleration: float           # rolling, mm/s^2
    damping: float                # speed-proportional, 1/s
    max_speed: float
    restitution_robot: float
    restitution_post: float
    restitution_border: float


@dataclass(frozen=True)
class RobotSpec:
    players: int
    disc_radius: float            # robot-robot contacts
    body_length: float            # the oriented box for drawing
    body_width: float
    torso_front: float            # the box the ball meets, in robot x
    torso_rear: float
    mass: float
    max_forward: float
    max_backward: float
    max_sideways: float
    max_turn: float               # rad/s on the spot
    max_turn_moving: float        # rad/s at full translation
    max_acceleration: float       # mm/s^2
    max_angular_acceleration: float
    odometry_noise_translation: float
    odometry_noise_rotation: float
    pan_range: tuple[float, float]
    tilt_range: tuple[float, float]
    nod_range: tuple[float, float]
    head_speed: float             # rad/s per joint
    grab_distance: float
    grab_angle: float
    grab_max_tilt: float          # the head must be tilted down at least this far
    grab_hold_distance: float
    grab_success: float
    fall_probability_per_s: float  # while pushing into another robot


@dataclass(frozen=True)
class CameraSpec:
    height: float
    hfov: float
    vfov: float
    width_px: int
    height_px: int
    ball_max_distance: float      # the ball is at least 4 px wide
    landmark_max_distance: float
    robot_max_distance: float


@dataclass(frozen=True)
class NoiseSpec:
    bearing_sd: float
    pixel_angle: float            # rad per pixel: distance from declination error
    relative_distance_floor: float
    p_detect: float
    p_detect_far: float
    blur_speed: float             # rad/s of head motion above which images blur
    blur_factor: float
    false_positive_rate: float
    jersey_flank_weight: float
    pose_sd_xy: float
    pose_sd_angle: float
    pose_correlation: float       # per frame, of the localisation error
    message_loss: float


@dataclass(frozen=True)
class KickSpec:
    kind: str                     # element name of motion.type
    zone_x: tuple[float, float] | None   # None: needs the grabbed ball
    zone_y: float
    direction: float
    speed: float
    speed_sd: float
    direction_sd: float
    duration_ms: int
    contact_ms: int               # when, after the start, the foot or head meets the ball


@dataclass(frozen=True)
class TimingSpec:
    physics_step_ms: int
    cognition_steps: int

    @property
    def frame_ms(self) -> int:
        return self.physics_step_ms * self.cognition_steps


@dataclass(frozen=True)
class RulesSpec:
    half_seconds: int
    halves: int
    ready_seconds: int
    set_seconds: int
    initial_seconds: int
    penalty_seconds: int
    ball_holding_seconds: float
    leaving_margin: float
    pushing_seconds: float
    pushing: bool
    illegal_defender: bool
    leaving_field: bool
    ball_holding: bool
    half_time_seconds: int
    message_latency_frames: int


@dataclass(frozen=True)
class Profile:
    name: str
    title: str
    field: FieldSpec
    ball: BallSpec
    robot: RobotSpec
    camera: CameraSpec
    noise: NoiseSpec
    kicks: tuple[KickSpec, ...]
    special_actions: dict[str, tuple[int, int]] = field(default_factory=dict)  # kind -> (duration, contact)
    block_half_width: float = 300.0
    timing: TimingSpec = TimingSpec(8, 4)
    rules: RulesSpec | None = None

    def kick(self, kind: str) -> KickSpec | None:
        return next((k for k in self.kicks if k.kind == kind), None)
