"""A team of kinematic robots and one ball: each robot has its own localization, world model and
strategy, and they share poses and the ball through team messages over real UDP sockets on loopback
(kinematic only: no MuJoCo, no collisions).

Each member is a `KinematicEpisode` (synthetic detections, table displacements plus noise). The team
advances event by event: the member whose clock is furthest behind takes its next decision, on the ball
as it lies then; a kick moves the ball at once, at the start of the kick's table (the kinematic
episode's own simplification). Before every decision the member reads its socket (the team-mates'
latest messages) and takes the role `runtime.soccer.team_play.team_roles` gives it: the robot soonest
behind the ball attacks, the others defend; after it, it sends its own message to every team-mate.
Messages go out once per decision, seconds apart, so the world models keep team-mates for
`TEAM_TIMEOUT_S` instead of the 2 s of a robot that sends several times a second.

Frames and units as `runtime.sim.episode`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from runtime.sim.episode import Outcome
from runtime.sim.kinematic_episode import KinematicEpisode, KinematicModel
from runtime.soccer.field import FieldDescription, RobotPose
from runtime.soccer.strategy import Primitive
from runtime.soccer.team_message import Role, TeamReceiver, TeamSender
from runtime.soccer.team_play import TeamPlayParameters, team_roles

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
        self.roles: list[Role | None] = [None] * len(self.members)
        self.attacker: list[int | None] = [None] * len(self.members)
        """The attacker as each robot last saw it (its hysteresis)."""
        self.sequence = [0] * len(self.members)
        self.team_play = TeamPlayParameters.of_primitives(primitives, hysteresis_s)

    def run(self, time_limit_s: float = 900.0, max_decisions: int = 4000) -> TeamResult:
        """Decide and act, robot by robot, until a goal, an own goal or the time limit."""
        result = TeamResult("time_out", 0.0, [0] * len(self.members))
        receivers = [TeamReceiver(port=0, ignore_robot_id=index) for index in range(len(self.members))]
        try:
            for index, member in enumerate(self.members):
                member.start()
                self._send(index, receivers)
            for _ in range(max_decisions):
                index = int(np.argmin([member.time_s for member in self.members]))
                member = self.members[index]
                if member.time_s >= time_limit_s:
                    break
                self._take_role(index, receivers[index], result)
                member.ball_m = self.ball_m.copy()
                ended = member.step()
                self.ball_m = member.ball_m.copy()
                self._send(index, receivers)
                result.time_s = member.time_s
                if ended is not None:
                    result.outcome = ended
                    break
        finally:
            for receiver in receivers:
                receiver.close()
        result.kicks = [member.kicks_played for member in self.members]
        result.final_ball_m = self.ball_m.copy()
        return result

    def _take_role(self, index: int, receiver: TeamReceiver, result: TeamResult) -> None:
        member = self.members[index]
        member.world_model.poll(receiver, received_s=member.time_s)
        roles = team_roles(
            member.world_model,
            index,
            np.array(member.strategy.parameters.goal_m),
            self.attacker[index],
            self.team_play,
        )
        role = roles.get(index, Role.ATTACKER)  # nobody knows the ball: search as an attacker
        self.attacker[index] = next((robot for robot, r in roles.items() if r is Role.ATTACKER), None)
        if role is not self.roles[index]:
            self.roles[index] = role
            result.role_changes.append((member.time_s, index, role))
        member.strategy.role = "attacker" if role is Role.ATTACKER else "defender"

    def _send(self, index: int, receivers: Sequence[TeamReceiver]) -> None:
        """This robot's team message to every team-mate's socket."""
        member = self.members[index]
        self.sequence[index] += 1
        message = member.world_model.team_message(index, self.sequence[index], self.roles[index] or Role.NONE)
        for other, receiver in enumerate(receivers):
            if other != index:
                with TeamSender(port=receiver.port) as sender:
                    sender.send(message)
