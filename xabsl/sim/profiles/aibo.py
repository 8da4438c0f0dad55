"""The AIBO / Four-Legged League profile (2005 rules, Sony ERS-7).

Figures follow the simulation design: field and goals from the 2005 rule book, robot and camera
from the ERS-7 data sheet, walk limits derived from rUNSWift 2005; the ball, kick and noise figures
are defaults to calibrate. All lengths in mm, times in ms, speeds in mm/s, angles in radians unless
a name says otherwise.
"""
from __future__ import annotations

import math

from .profile import (BallSpec, CameraSpec, FieldSpec, KickSpec, NoiseSpec, Profile, RobotSpec,
                      RulesSpec, TimingSpec)

_D = math.radians

AIBO = Profile(
    name="aibo",
    title="AIBO / Four-Legged League (ERS-7, 2005 rules)",
    field=FieldSpec(
        length=5400.0, width=3600.0, carpet_length=6000.0, carpet_width=4000.0,
        goal_width=800.0, goal_depth=300.0, post_radius=25.0,
        penalty_area_depth=650.0, penalty_area_width=1300.0, centre_circle_radius=180.0,
        line_width=25.0,
        # Beacons: 1350 mm from the halfway line, 150 mm outside the side lines.
        beacons=(("beacon_pink_yellow", 1350.0, 1950.0), ("beacon_yellow_pink", 1350.0, -1950.0),
                 ("beacon_pink_blue", -1350.0, 1950.0), ("beacon_blue_pink", -1350.0, -1950.0)),
        borders=False,
    ),
    ball=BallSpec(radius=42.0, mass=0.026, deceleration=250.0, damping=0.0, max_speed=3000.0,
                  restitution_robot=0.5, restitution_post=0.6, restitution_border=0.5),
    robot=RobotSpec(
        players=4, disc_radius=140.0, body_length=300.0, body_width=180.0,
        # The body the ball meets: the torso from the rear to the chest, between the legs; the ball
        # can lie under the head, in front of the chest, where kicks and the grab reach it.
        torso_front=50.0, torso_rear=-150.0, mass=1.6,
        max_forward=400.0, max_backward=290.0, max_sideways=200.0,
        max_turn=3.7, max_turn_moving=1.5, max_acceleration=1000.0, max_angular_acceleration=6.0,
        odometry_noise_translation=0.10, odometry_noise_rotation=0.10,
        pan_range=(_D(-88), _D(88)), tilt_range=(_D(-75), _D(0)), nod_range=(_D(-15), _D(45)),
        head_speed=_D(360),
        grab_distance=150.0, grab_angle=_D(20), grab_max_tilt=_D(-40), grab_hold_distance=110.0,
        grab_success=0.9,
        fall_probability_per_s=0.03,
    ),
    camera=CameraSpec(height=250.0, hfov=_D(56.9), vfov=_D(45.2), width_px=208, height_px=160,
                      ball_max_distance=4400.0, landmark_max_distance=7000.0,
                      robot_max_distance=3500.0),
    noise=NoiseSpec(
        bearing_sd=_D(1.5), pixel_angle=0.0049, relative_distance_floor=0.03,
        p_detect=0.95, p_detect_far=0.5, blur_speed=2.0, blur_factor=0.3,
        false_positive_rate=0.005,
        # A robot is recognised by its waist jersey: seen from the side it shows most of it.
        jersey_flank_weight=0.8,
        pose_sd_xy=80.0, pose_sd_angle=_D(4.0), pose_correlation=0.95,
        message_loss=0.05,
    ),
    kicks=(
        # kind, zone x range, |y| bound, direction, speed mean and sd, direction sd, duration, contact
        KickSpec("kick_k", (60.0, 160.0), 40.0, 0.0, 1200.0, 200.0, _D(10), 600, 200),
        KickSpec("head_kick_left", (50.0, 150.0), 60.0, _D(90), 800.0, 150.0, _D(15), 500, 200),
        KickSpec("head_kick_right", (50.0, 150.0), 60.0, _D(-90), 800.0, 150.0, _D(15), 500, 200),
        KickSpec("soft_tap", (60.0, 160.0), 40.0, 0.0, 400.0, 100.0, _D(15), 300, 100),
        KickSpec("chest_push", None, 0.0, 0.0, 1000.0, 150.0, _D(8), 500, 150),
    ),
    special_actions={"grab": (400, 200), "block": (1000, 0), "get_up": (1500, 0)},
    block_half_width=300.0,
    timing=TimingSpec(physics_step_ms=8, cognition_steps=4),
    rules=RulesSpec(half_seconds=600, halves=2, ready_seconds=30, set_seconds=5,
                    initial_seconds=2, penalty_seconds=30, ball_holding_seconds=3.0,
                    leaving_margin=250.0, pushing_seconds=2.0, pushing=False,
                    illegal_defender=True, leaving_field=True, ball_holding=True,
                    half_time_seconds=0, message_latency_frames=1),
)
