"""What the strategy reads and what it answers: the `Snapshot` of the world model at one decision, and
the `Decision` (a table or a head motion, and where the head points), with the state that chose it.

Frames and units: field frame F, robot frame R (`runtime.soccer.geometry`); lengths [m], angles [rad],
times [s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import Any

import numpy as np

from runtime.soccer.field import RobotPose

SEARCH_HEAD_PITCH_RAD = math.radians(30)
"""Head pitch looking afar: the view reaches from about 1 m to the horizon (TULip's camera at 1.24 m)."""


@dataclass(frozen=True)
class Snapshot:
    """What the strategy reads of the world model at one decision.

    Attributes:
        robot: the robot's pose estimate in F.
        ball_m: the ball's position (x, y) in F [m], or None if never seen.
        time_since_ball_s: since the ball was last seen, by the robot or (for a team-mate's ball) by
            the team-mate [s]; inf if never.
        head_yaw_rad: the head's current yaw in R [rad].
        ball_std_m: the ball estimate's spread: the standard deviation of its position along its
            least certain axis [m].
        ball_seen_by_self: False when the ball estimate is a team-mate's (from its messages).
    """

    robot: RobotPose
    ball_m: np.ndarray | None
    time_since_ball_s: float
    head_yaw_rad: float = 0.0
    ball_std_m: float = 0.0
    ball_seen_by_self: bool = True


def snapshot_from_world_model(world_model: Any) -> Snapshot:
    """A `Snapshot` of a `runtime.soccer.world_model.WorldModel`: pose estimate, ball estimate (its own,
    else a team-mate's) with its age and spread, head yaw."""
    ball = world_model.ball()
    if ball is None:
        return Snapshot(world_model.robot_pose, None, math.inf, float(world_model.attitude.head_yaw_rad))
    spread_m2 = float(np.max(np.linalg.eigvalsh(np.asarray(ball.covariance)[:2, :2])))
    return Snapshot(
        world_model.robot_pose,
        np.asarray(ball.position_m, dtype=float),
        float(world_model.time_s - ball.last_seen_s),
        float(world_model.attitude.head_yaw_rad),
        math.sqrt(max(spread_m2, 0.0)),
        bool(ball.seen_by_self),
    )


class State(Enum):
    SEARCH = "search"
    APPROACH = "approach"
    ALIGN = "align"
    KICK = "kick"
    FOLLOW = "follow"
    SHOOT = "shoot"
    DEFEND = "defend"


@dataclass(frozen=True)
class Decision:
    """The strategy's choice: a table to play next (None: none this time) and where to point the head.

    Attributes:
        table: name of the next table, or None for a head motion only.
        state: the state machine's state that chose it.
        reason: a human-readable why.
        head_yaw_rad: head yaw target in R [rad] (positive: to the left).
        head_pitch_rad: head pitch target [rad] (positive: looking down).
    """

    table: str | None
    state: State
    reason: str
    head_yaw_rad: float = 0.0
    head_pitch_rad: float = SEARCH_HEAD_PITCH_RAD
