"""Team play: which robot of the team goes to the ball and which covers (the kinematic team episode
plays it; no MuJoCo episode plays two robots yet).

Every robot decides alone, from its own estimates and its team-mates' latest messages
(`runtime.soccer.team_message`): all of them run `assign_roles` on the same data (the poses and the
ball the messages carry), so they agree without a negotiation, up to the messages' age. The robot
that reaches the ball soonest attacks; the others defend (the defender of `runtime.soccer.strategy`:
on the line own goal → ball, facing the ball). A robot's time to the ball is what its dynamic gaits
need to turn towards the approach point behind the ball (on the goal → ball line), walk there and turn
to face the goal: |turn| / turn speed + distance / walk speed + |turn| / turn speed. The attacker keeps
its role unless another robot is faster by `hysteresis_s`, so that two robots at about the same time
do not swap roles at every message; equal times go to the lower robot id.

Frames and units: field frame F (`runtime.soccer.field`); lengths [m], angles [rad], times [s].
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from runtime.errors import ConfigurationError
from runtime.maths.angles import wrap_angle
from runtime.soccer.field import RobotPose
from runtime.soccer.strategy import Primitive
from runtime.soccer.team_message import Role
from runtime.soccer.world_model import WorldModel


@dataclass(frozen=True)
class TeamPlayParameters:
    """Speeds of the time-to-ball estimate and the role hysteresis."""

    walk_speed_m_s: float = 0.27
    """The 1 m dynamic walk: 1 m in 3.65 s (docs/soccer.md)."""
    turn_speed_rad_s: float = 0.52
    """The dynamic 90° turn: in 3 s."""
    approach_distance_m: float = 0.6
    """The approach point lies this far behind the ball, away from the goal (as the attacker's)."""
    hysteresis_s: float = 1.0
    """The attacker keeps its role unless another robot reaches the ball this much sooner."""

    @classmethod
    def of_primitives(cls, primitives: Sequence[Primitive], hysteresis_s: float = 1.0) -> TeamPlayParameters:
        """The speeds of the fastest forward walk and the fastest point turn among `primitives`
        (displacement over duration), with `hysteresis_s`."""
        walks = [
            p.dx_m / p.duration_s
            for p in primitives
            if p.kick_foot is None and p.dx_m > 0 and abs(p.dyaw_rad) < 1e-3
        ]
        turns = [
            abs(p.dyaw_rad) / p.duration_s
            for p in primitives
            if p.kick_foot is None and p.translation_m < 1e-3 and abs(p.dyaw_rad) > 1e-3
        ]
        if not walks or not turns:
            raise ConfigurationError("team play needs a forward walk and a point turn among the primitives")
        return cls(walk_speed_m_s=max(walks), turn_speed_rad_s=max(turns), hysteresis_s=hysteresis_s)


def time_to_ball_s(
    pose: RobotPose, ball_m: np.ndarray, goal_m: np.ndarray, parameters: TeamPlayParameters
) -> float:
    """How long a robot at `pose` needs to stand behind the ball facing the goal [s] (module docstring)."""
    ball, goal = np.asarray(ball_m, dtype=float)[:2], np.asarray(goal_m, dtype=float)[:2]
    to_goal = goal - ball
    norm = float(np.hypot(*to_goal))
    shoot_heading = math.atan2(to_goal[1], to_goal[0]) if norm > 0.0 else pose.yaw_rad
    approach = ball - parameters.approach_distance_m * np.array(
        [math.cos(shoot_heading), math.sin(shoot_heading)]
    )
    way = approach - np.array([pose.x_m, pose.y_m])
    distance = float(np.hypot(*way))
    walk_heading = math.atan2(way[1], way[0]) if distance > 0.0 else pose.yaw_rad
    turns = abs(float(wrap_angle(walk_heading - pose.yaw_rad))) + abs(
        float(wrap_angle(shoot_heading - walk_heading))
    )
    return turns / parameters.turn_speed_rad_s + distance / parameters.walk_speed_m_s


def assign_roles(
    poses: Mapping[int, RobotPose],
    ball_m: np.ndarray,
    goal_m: np.ndarray,
    attacker: int | None = None,
    parameters: TeamPlayParameters | None = None,
) -> dict[int, Role]:
    """Roles of the robots `poses` (by robot id): ATTACKER for the one that reaches the ball soonest
    (the current `attacker` keeps it within `hysteresis_s`), DEFENDER for the others."""
    if not poses:
        return {}
    p = parameters or TeamPlayParameters()
    times = {robot: time_to_ball_s(pose, ball_m, goal_m, p) for robot, pose in poses.items()}
    fastest = min(sorted(times), key=lambda robot: times[robot])
    if attacker in times and times[attacker] <= times[fastest] + p.hysteresis_s:
        fastest = attacker
    return {robot: Role.ATTACKER if robot == fastest else Role.DEFENDER for robot in poses}


def team_roles(
    world_model: WorldModel,
    robot_id: int,
    goal_m: np.ndarray,
    attacker: int | None = None,
    parameters: TeamPlayParameters | None = None,
) -> dict[int, Role]:
    """`assign_roles` for this robot (`robot_id`, at its own pose estimate) and the team-mates heard
    from within the team timeout (at the poses their messages carry), around the world model's ball
    (its own, else a team-mate's). Empty when nobody knows where the ball is."""
    ball = world_model.ball()
    if ball is None:
        return {}
    poses = {robot_id: world_model.robot_pose}
    for mate in world_model.active_team_mates():
        message = mate.message
        poses[message.robot_id] = RobotPose(message.x_m, message.y_m, message.yaw_rad)
    return assign_roles(poses, ball.position_m, goal_m, attacker, parameters)
