"""A team of kinematic robots and one ball: each robot has its own localization, world model and
strategy, and they share poses and the ball through team messages over real UDP sockets on loopback
(kinematic only: no MuJoCo, no collisions).

Each member is a `KinematicEpisode` (synthetic detections, table displacements plus noise). The team
advances event by event: the member whose clock is furthest behind takes its next decision, on the ball
as it lies then; a kick moves the ball at once, at the start of the kick's table (the kinematic
episode's own simplification). Before every decision the member reads its socket (the team-mates'
latest messages) and takes the role `runtime.soccer.team_play.team_roles` gives it: the robot soonest
behind the ball attacks, the others defend; a table that would walk it into a team-mate (where the
mate's messages put it) is replaced by a step away, a way around or a wait, as in MuJoCo
(`runtime.soccer.team_play.give_way`); after it, it sends its own message to every team-mate.
Messages go out once per decision, seconds apart, so the world models keep team-mates for
`TEAM_TIMEOUT_S` instead of the 2 s of a robot that sends several times a second.

Frames and units as `runtime.sim.episode`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from runtime.sim.episode import Outcome
from runtime.sim.kinematic_episode import KinematicEpisode, KinematicModel
from runtime.soccer.field import FieldDescription, RobotPose
from runtime.soccer.primitive import Primitive
from runtime.soccer.team_link import TeamLink
from runtime.soccer.team_message import Role
from runtime.soccer.team_play import TeamPlayParameters

TEAM_TIMEOUT_S = 30.0
"""How long a team-mate's last message counts (one message per decision; a static turn takes 16 s) [s]."""


@dataclass
class TeamResult:
    """A team episode: its outcome, the time [s], kicks per robot, and every role change (time [s],
    robot, role)."""

    outcome: Outcome
    time_s: float
    kicks: list[int]
    role_changes: list[tuple[float, int, Role]] = field(default_factory=list)
    final_ball_m: np.ndarray = field(default_factory=lambda: np.zeros(2))
    paths: list[np.ndarray] = field(default_factory=list)
    """Per robot, (time [s], x [m], y [m]) of its true pose in F at the start and after every decision."""

    @property
    def scored(self) -> bool:
        return self.outcome == "goal"


class KinematicTeamEpisode:
    """Robots `0 … n−1` of one team, from `robots` (poses in F), and a ball at `ball_m`; see the module
    docstring."""

    def __init__(
        self,
        field_description: FieldDescription,
        primitives: Sequence[Primitive],
        robots: Sequence[RobotPose],
        ball_m: np.ndarray,
        seed: int,
        model: KinematicModel | None = None,
        hysteresis_s: float = 10.0,
    ):
        self.members = [
            KinematicEpisode(
                field_description, primitives, pose, ball_m, np.random.default_rng([seed, index]), model
            )
            for index, pose in enumerate(robots)
        ]
        for member in self.members:
            member.world_model.team_timeout_s = TEAM_TIMEOUT_S
        self.ball_m = np.asarray(ball_m, dtype=float).copy()
        self.team_play = TeamPlayParameters.of_primitives(primitives, hysteresis_s)

    def run(self, time_limit_s: float = 900.0, max_decisions: int = 4000) -> TeamResult:
        """Decide and act, robot by robot, until a goal, an own goal or the time limit."""
        result = TeamResult("time_out", 0.0, [0] * len(self.members))
        paths = [[(0.0, member.robot_truth.x_m, member.robot_truth.y_m)] for member in self.members]
        links = [
            TeamLink(index, member.world_model, np.array(member.strategy.parameters.goal_m), self.team_play)
            for index, member in enumerate(self.members)
        ]
        try:
            for link, member in zip(links, self.members, strict=True):
                link.connect([other.port for other in links if other is not link])
                member.link = link
            for link, member in zip(links, self.members, strict=True):
                member.start()
                link.send(member.time_s)
            for _ in range(max_decisions):
                index = int(np.argmin([member.time_s for member in self.members]))
                member, link = self.members[index], links[index]
                if member.time_s >= time_limit_s:
                    break
                role = link.take_role(member.time_s)
                member.strategy.role = "attacker" if role is Role.ATTACKER else "defender"
                member.ball_m = self.ball_m.copy()
                ended = member.step()
                paths[index].append((member.time_s, member.robot_truth.x_m, member.robot_truth.y_m))
                self.ball_m = member.ball_m.copy()
                link.send(member.time_s)
                result.time_s = member.time_s
                if ended is not None:
                    result.outcome = ended
                    break
        finally:
            for link in links:
                link.close()
        result.kicks = [member.kicks_played for member in self.members]
        result.role_changes = sorted(
            (time_s, index, role) for index, link in enumerate(links) for time_s, role in link.role_changes
        )
        result.final_ball_m = self.ball_m.copy()
        result.paths = [np.array(path) for path in paths]
        return result


def mate_starts(
    field_description: FieldDescription,
    first: RobotPose,
    ball_m: np.ndarray,
    count: int,
    seed: int,
    margin_m: float = 0.5,
    apart_m: float = 1.0,
) -> list[RobotPose]:
    """`count` seeded team-mate starts anywhere on the field facing anywhere, `margin_m` inside the
    lines, at least 0.5 m from the ball and `apart_m` from `first` and each other [m]."""
    half = _inside_half_m(field_description, margin_m)
    return _free_starts(np.random.default_rng([seed, 7]), -half, half, [first], ball_m, count, apart_m)


def opponent_starts(
    field_description: FieldDescription,
    team: Sequence[RobotPose],
    ball_m: np.ndarray,
    count: int,
    seed: int,
    margin_m: float = 0.5,
    apart_m: float = 1.0,
) -> list[RobotPose]:
    """`count` seeded starts of opponents in the half they defend (x ≥ 0: the goal the team attacks)
    facing anywhere, `margin_m` inside the lines, at least 0.5 m from the ball and `apart_m` from the
    `team` and each other [m]."""
    half = _inside_half_m(field_description, margin_m)
    low = np.array([0.0, -half[1]])
    return _free_starts(np.random.default_rng([seed, 11]), low, half, team, ball_m, count, apart_m)


def _inside_half_m(field_description: FieldDescription, margin_m: float) -> np.ndarray:
    """Half the field's length and width less `margin_m` [m]."""
    dimensions = field_description.dimensions
    return np.array([dimensions.length_m, dimensions.width_m]) / 2 - margin_m


def _free_starts(
    rng: np.random.Generator,
    low_m: np.ndarray,
    high_m: np.ndarray,
    taken: Sequence[RobotPose],
    ball_m: np.ndarray,
    count: int,
    apart_m: float,
) -> list[RobotPose]:
    """`count` poses drawn uniformly in the box `low_m`..`high_m` (x, y) facing anywhere, at least 0.5 m
    from the ball and `apart_m` from `taken` and each other [m]."""
    kept = [np.array([pose.x_m, pose.y_m]) for pose in taken]
    starts: list[RobotPose] = []
    while len(starts) < count:
        xy = rng.uniform(low_m, high_m)
        yaw = float(rng.uniform(-math.pi, math.pi))
        if np.linalg.norm(xy - ball_m) >= 0.5 and all(np.linalg.norm(xy - t) >= apart_m for t in kept):
            kept.append(xy)
            starts.append(RobotPose(float(xy[0]), float(xy[1]), yaw))
    return starts
