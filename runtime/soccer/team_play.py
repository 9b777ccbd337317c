"""Team play: which robot of the team goes to the ball and which covers, and how they keep out of each
other's way (played by the kinematic team episode and the MuJoCo team episode).

Every robot decides alone, from its own estimates and its team-mates' latest messages
(`runtime.soccer.team_message`): all of them run `assign_roles` on the same data (the poses and the
ball the messages carry), so they agree without a negotiation, up to the messages' age. The robot
that reaches the ball soonest attacks; the others defend (the defender of `runtime.soccer.strategy`:
on the line own goal → ball, facing the ball). A robot's time to the ball is what its dynamic gaits
need to turn towards the approach point behind the ball (on the goal → ball line), walk there and turn
to face the goal: |turn| / turn speed + distance / walk speed + |turn| / turn speed. The attacker keeps
its role unless another robot is faster by `hysteresis_s`, so that two robots at about the same time
do not swap roles at every message; equal times go to the lower robot id.

Giving way (`give_way`): the strategy knows nothing of team-mates, so a table it picks may walk the
robot into one (in MuJoCo two robots that meet trip each other up). A table that, walked at a constant
rate along its straight way from the robot's pose to where it ends, brings the robot within
`clearance_m` of a team-mate, standing or moving on for a second at the velocity its last two messages
show (where the mate last said it was, standing, when it has been silent: a silent mate may lie where
it fell), coming closer, is not played:
the robot that yields (the defender to the attacker; between equal roles the higher robot id) steps
away from the mate instead (the table that leaves it farthest from it), and also steps away whenever
a mate with the right of way comes within `YIELD_DISTANCE_M`; the other takes the clear table that
brings it nearest where its table would have (a way around), or, if none gets it nearer, waits a moment
with its head where the strategy pointed it (the one that yields clears the way).

Frames and units: field frame F (`runtime.soccer.field`); lengths [m], angles [rad], times [s].
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from runtime.errors import ConfigurationError
from runtime.maths.angles import wrap_angle
from runtime.soccer.decision import Decision
from runtime.soccer.field import RobotPose
from runtime.soccer.geometry import compose
from runtime.soccer.primitive import Primitive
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
    from within the team timeout that stand (at the poses their messages carry; a fallen one plays no
    role), around the world model's ball (its own, else a team-mate's). Empty when nobody knows where
    the ball is."""
    ball = world_model.ball()
    if ball is None:
        return {}
    poses = {robot_id: world_model.robot_pose}
    for mate in world_model.active_team_mates():
        message = mate.message
        if message.fallen:
            continue
        poses[message.robot_id] = RobotPose(message.x_m, message.y_m, message.yaw_rad)
    return assign_roles(poses, ball.position_m, goal_m, attacker, parameters)


GIVE_WAY_CLEARANCE_M = 0.8
"""Closest a table may bring R to a team-mate's R [m]: two TULips facing each other touch feet at
0.2 m; the margin covers the estimates' errors and the mate's own step meanwhile."""
DETOUR_GAIN_M = 0.03
"""A table around a team-mate is taken only if it brings R at least this much nearer where the blocked
table would have left it [m]."""
MATE_MOTION_HORIZON_S = 1.0
"""A team-mate is taken to go on at its velocity for this long, then to stand [s]."""
YIELD_DISTANCE_M = 1.2
"""A robot that yields steps away from a team-mate of priority that comes this close [m]."""


@dataclass(frozen=True)
class Mate:
    """A team-mate as its messages put it: robot id, (x, y) in F now [m], role, its velocity in F
    from its last two messages [m/s] (zero when unknown or silent), and whether it lies fallen; or an
    opponent where it stands (`opponent`). A fallen mate and an opponent are obstacles with no right
    of way: the robot walks around them, or waits, but does not step away from them."""

    robot_id: int
    xy_m: np.ndarray
    role: Role
    velocity_m_s: np.ndarray = field(default_factory=lambda: np.zeros(2))
    fallen: bool = False
    opponent: bool = False

    def has_way_over(self, robot_id: int, role: Role) -> bool:
        """Whether this mate has the right of way over robot `robot_id` playing `role`: none when it
        lies fallen or is an opponent, else the attacker over the others, else the lower robot id."""
        if self.fallen or self.opponent:
            return False
        attacks, mine = self.role is Role.ATTACKER, role is Role.ATTACKER
        return (attacks and not mine) or (attacks == mine and self.robot_id < robot_id)


def closest_approach_m(pose: RobotPose, primitive: Primitive, mate: Mate) -> tuple[float, float]:
    """(distance now, closest distance while the table plays) between R, moving at a constant rate along
    the table's straight way from `pose` to where it ends, and the team-mate: the nearer of the mate
    standing and the mate going on at its velocity for `MATE_MOTION_HORIZON_S`, then standing (a
    velocity from two messages is only as good as the two estimates) [m]."""
    start = np.array([pose.x_m, pose.y_m])
    end_pose = compose(pose, primitive.dx_m, primitive.dy_m, primitive.dyaw_rad)
    duration = max(primitive.duration_s, 1e-9)
    own_velocity = (np.array([end_pose.x_m, end_pose.y_m]) - start) / duration
    offset = start - np.asarray(mate.xy_m, dtype=float)[:2]
    closest = _closest(offset, own_velocity, duration)
    horizon = min(duration, MATE_MOTION_HORIZON_S)
    moving = _closest(offset, own_velocity - mate.velocity_m_s, horizon)
    after = offset + horizon * (own_velocity - mate.velocity_m_s)
    standing_after = _closest(after, own_velocity, duration - horizon)
    return float(np.hypot(*offset)), min(closest, moving, standing_after)


def _closest(offset: np.ndarray, velocity: np.ndarray, duration: float) -> float:
    """min over t in [0, duration] of |offset + t velocity| [m]."""
    speed2 = float(velocity @ velocity)
    when = 0.0 if speed2 == 0.0 else float(np.clip(-(offset @ velocity) / speed2, 0.0, duration))
    return float(np.hypot(*(offset + when * velocity)))


def in_the_way(pose: RobotPose, primitive: Primitive, mates: Sequence[Mate], clearance_m: float) -> bool:
    """Whether `primitive` from `pose` brings R within `clearance_m` of a team-mate, closer than now."""
    for mate in mates:
        now, closest = closest_approach_m(pose, primitive, mate)
        if closest < clearance_m and closest < now - 1e-6:
            return True
    return False


def give_way(
    decision: Decision,
    pose: RobotPose,
    robot_id: int,
    role: Role,
    primitives: Sequence[Primitive],
    mates: Sequence[Mate],
    allowed: Callable[[Primitive], bool] = lambda _: True,
    clearance_m: float = GIVE_WAY_CLEARANCE_M,
) -> Decision:
    """`decision` of robot `robot_id` at `pose` (module docstring), or instead: a step away from the
    team-mates (the `allowed` table, clear of them, that leaves it farthest from the nearest) when a
    mate with the right of way is within `YIELD_DISTANCE_M` or the table walks into a mate and this
    robot yields to someone; else, when its table walks into a mate, the clear table that brings it
    nearest where that table would have (if nearer by `DETOUR_GAIN_M` than now: a way around), or a
    moment's wait."""
    if not mates:
        return decision
    nearest = min(float(np.hypot(m.xy_m[0] - pose.x_m, m.xy_m[1] - pose.y_m)) for m in mates)
    yields = any(mate.has_way_over(robot_id, role) for mate in mates)
    pressed = any(
        mate.has_way_over(robot_id, role)
        and np.hypot(mate.xy_m[0] - pose.x_m, mate.xy_m[1] - pose.y_m) < YIELD_DISTANCE_M
        for mate in mates
    )
    blocked = decision.table is not None and in_the_way(
        pose, next(p for p in primitives if p.name == decision.table), mates, clearance_m
    )
    if not blocked and not pressed:
        return decision

    def instead(table: str | None, reason: str) -> Decision:
        return Decision(table, decision.state, reason, decision.head_yaw_rad, decision.head_pitch_rad)

    def end_of(primitive: Primitive) -> np.ndarray:
        end = compose(pose, primitive.dx_m, primitive.dy_m, primitive.dyaw_rad)
        return np.array([end.x_m, end.y_m])

    def nearest_after(primitive: Primitive) -> float:
        return min(float(np.hypot(*(end_of(primitive) - m.xy_m))) for m in mates)

    clear = [
        p
        for p in primitives
        if p.kick_foot is None
        and p.translation_m > 0.0
        and allowed(p)
        and not in_the_way(pose, p, mates, clearance_m)
    ]
    away = [p for p in clear if nearest_after(p) > nearest]
    if yields and away:
        return instead(max(away, key=nearest_after).name, f"give way to a team-mate {nearest:.1f} m away")
    if not blocked:
        return decision
    wanted = next(p for p in primitives if p.name == decision.table)
    if clear:
        best = min(clear, key=lambda p: float(np.hypot(*(end_of(p) - end_of(wanted)))))
        if float(np.hypot(*(end_of(best) - end_of(wanted)))) < wanted.translation_m - DETOUR_GAIN_M:
            return instead(best.name, f"around a team-mate {nearest:.1f} m away")
    return instead(None, f"wait: a team-mate {nearest:.1f} m away is in the way")
