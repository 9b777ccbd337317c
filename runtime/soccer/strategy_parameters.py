"""Tuning of the soccer behaviours (attacker, defender, the moves they choose). Lengths [m], angles
[rad], times [s]; frames as `runtime.soccer.geometry`."""

from __future__ import annotations

import math
from dataclasses import dataclass

from runtime.soccer.decision import SEARCH_HEAD_PITCH_RAD


@dataclass(frozen=True)
class StrategyParameters:
    """Tuning of both roles. Lengths [m], angles [rad], times [s]."""

    goal_m: tuple[float, float] = (4.75, 0.0)
    """Where the attacker aims in F: inside the opponent's goal at +x, behind its line (an aim point on
    the line would send a ball lying on the line along it)."""
    own_goal_m: tuple[float, float] = (-4.5, 0.0)
    lost_after_s: float = 120.0
    """The ball counts as lost when not seen for this long (longer than the longest walk table)."""
    search_head_views_rad: tuple[tuple[float, float], ...] = (
        (0.0, SEARCH_HEAD_PITCH_RAD),
        (math.radians(60), SEARCH_HEAD_PITCH_RAD),
        (math.radians(-60), SEARCH_HEAD_PITCH_RAD),
        (0.0, math.radians(60)),
    )
    """(yaw, pitch) of the head sweep [rad]: ahead, left and right afar, then down at the feet (the view
    from 0.15 to 1.6 m), before the torso turns."""
    head_limit_rad: float = math.radians(60)
    head_pitch_range_rad: tuple[float, float] = (0.0, math.radians(60))
    """Head pitch targets are kept in this range (TULip's joint allows −45° to +60°)."""
    camera_height_m: float = 1.24
    """Height of the head camera above the carpet when standing [m]."""
    ball_radius_m: float = 0.11
    look_below_centre_rad: float = math.radians(10)
    kick_point_m: tuple[float, float] = (0.21, 0.09)
    """Ball centre in R for a kick: ahead of the kicking foot's toe, y mirrored for the right foot (the
    placement of tests/integration/test_gaits_in_mujoco.py's MuJoCo kick)."""
    kick_tolerance_m: tuple[float, float] = (0.05, 0.045)
    """How far (x, y) the ball may be from the kick point."""
    kick_heading_tolerance_rad: float = math.radians(10)
    kick_distance_m: float = 1.6
    """How far a kick sends the ball (TULip's MuJoCo kick: 1.60 m), for where the head looks during it."""
    feet_keep_out_m: tuple[float, float] = (0.2, 0.24)
    """Half length and half width of the box in R the feet cover (TULip: 0.2 × 0.1 m soles at y = ±0.09),
    grown by the ball's radius less 1 cm: a ball centre inside it is under or against the feet [m]."""
    orbit_enter_m: float = 1.2
    """Within this of the ball the robot turns around it with short steps (ALIGN) ..."""
    orbit_leave_m: float = 1.6
    """... until the ball is farther than this (after a kick: FOLLOW)."""
    orbit_radius_m: float = 0.3
    orbit_centre_ahead_m: float = 0.15
    """The way around the ball keeps out of a disc of `orbit_radius_m` around the point this far ahead
    of the ball (towards the goal): the ball lies inside it, the kick poses (0.37 m from its centre) do not."""
    heading_cost_m_per_rad: float = 0.3
    """Weight of the heading error in the way left to the kick pose [m/rad]."""
    play_area_half_m: tuple[float, float] = (4.3, 3.4)
    """The robot's feet stay within |x| ≤ this[0] and |y| ≤ this[1] in F [m]: off the goals (posts,
    nets) and on the carpet (the field's halves less 0.2 m; the touch lines' border strip less 0.3 m)."""
    missed_kick_m: float = 0.15
    """A rough kick after which the ball moved less than this missed it: the robot steps back before it
    kicks roughly again [m]."""
    orbit_min_gain_m: float = 0.01
    """A table must shorten the way left by this much to be chosen [m]."""
    approach_distance_m: float = 0.6
    """The approach point is this far behind the ball, on the line goal→ball."""
    avoid_radius_m: float = 0.4
    """A straight way that passes closer to the ball goes via a point beside it."""
    avoid_hysteresis_m: float = 0.1
    """Once going via the point beside the ball, the robot keeps to it until the straight way passes
    the ball by `avoid_radius_m` plus this (from the point beside the ball it passes by 0.42 m, and a
    turn in place flipped the choice back and forth)."""
    near_m: float = 0.8
    """Within this of a target the robot positions with short steps, not turn-and-walk."""
    near_hysteresis_m: float = 0.25
    """Once positioning with short steps to a target, the robot goes back to turn-and-walk to that same
    target (within this) only beyond `near_m` plus this (a turn in place moves R by a centimetre, which
    flipped a target at 0.8 m back and forth between turning to face it and turning to its heading)."""
    face_tolerance_rad: float = math.radians(20)
    """Far from a target the robot first turns until the target is within this bearing."""
    approach_position_tolerance_m: float = 0.25
    shoot_distance_m: float = 2.5
    defend_distance_m: float = 1.2
    defend_tolerance_m: float = 0.3
