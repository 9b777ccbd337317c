"""The defender, once the ball is known: stand on the line from the own goal's centre to the ball,
`defend_distance_m` out from the goal (never beyond half way to the ball), facing the ball; kick the
ball away when it comes within reach, facing away from the own goal.

Frames and units as `runtime.soccer.geometry`.
"""

from __future__ import annotations

import math

import numpy as np

from runtime.maths.angles import wrap_angle
from runtime.soccer.decision import Decision, Snapshot, State
from runtime.soccer.field import RobotPose
from runtime.soccer.geometry import to_robot
from runtime.soccer.moves import Moves


def defend(moves: Moves, snap: Snapshot, ball_m: np.ndarray) -> Decision:
    """The defender's next table for the ball at `ball_m` (x, y) in F [m] (module docstring)."""
    p = moves.parameters
    own = np.array(p.own_goal_m)
    ball_r = to_robot(snap.robot, ball_m)
    away = wrap_angle(snap.robot.yaw_rad - math.atan2(*(ball_m - own)[::-1]))
    for foot, kick in moves.kicks.items():
        offset = ball_r - moves.kick_point(foot)
        reach = abs(offset[0]) <= p.kick_tolerance_m[0] and abs(offset[1]) <= p.kick_tolerance_m[1]
        if reach and abs(away) < math.pi / 2 and snap.ball_seen_by_self:
            return Decision(kick.name, State.KICK, "clear the ball away from the own goal")
    line = ball_m - own
    distance = float(np.linalg.norm(line))
    out = min(p.defend_distance_m, 0.5 * distance)
    target = own + out * line / max(distance, 1e-9)
    facing = math.atan2(line[1], line[0])
    name, why = moves.go_to(
        snap.robot, RobotPose(float(target[0]), float(target[1]), facing), p.defend_tolerance_m, ball_m
    )
    if name is None:
        return Decision(None, State.DEFEND, "in place between ball and own goal")
    return Decision(name, State.DEFEND, f"intercept: {why}")
