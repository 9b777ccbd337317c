"""One robot's end of its team: its UDP socket, the messages it sends, and the role it takes from the
messages it hears (`runtime.soccer.team_play`).

A `TeamLink` owns a `TeamReceiver` (loopback, a free port by default) and one `TeamSender` per
team-mate (`connect`). `send` puts the robot's estimates (pose, ball) and its role in a team message
to every team-mate; `take_role` reads every message waiting into the world model (keeping each
mate's previous message too, for its velocity: `mates`) and runs `team_roles` on it: the robot
soonest behind the ball attacks, the others defend. The hysteresis goes to the robot that claims the
attacker's role now (in its last message, or this robot itself; of two claims the lower id's), so
that all robots count the same one as the current attacker. Each robot judges from its own estimates,
so two may both find the other faster; when nobody claims the attacker's role, the robot with the
lowest id takes it. A robot that lies fallen says so in its messages (`send(fallen=True)`): the
others give it no role and avoid it where it lies. Every role change is kept (`role_changes`).
`keep_clear` amends a decision whose table would walk the robot into a team-mate (where the messages
put it) or an obstacle (`give_way`).

Frames and units: field frame F; times [s] on the robot's clock.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from runtime.soccer.decision import Decision
from runtime.soccer.field import RobotPose
from runtime.soccer.primitive import Primitive
from runtime.soccer.team_message import LOOPBACK, Role, TeamMessage, TeamReceiver, TeamSender
from runtime.soccer.team_play import Mate, TeamPlayParameters, give_way, team_roles
from runtime.soccer.world_model import WorldModel

SILENT_MATE_KEPT_S = 15.0
"""A team-mate silent for longer is no longer avoided where it last was [s]: a robot that fell and
stayed down has been taken off the field by then (the team episode's referee does it after 10 s)."""


class TeamLink:
    """Robot `robot_id`'s messages and role; see the module docstring. `goal_m` is the opponent's goal
    (x, y) in F [m]."""

    def __init__(
        self,
        robot_id: int,
        world_model: WorldModel,
        goal_m: np.ndarray,
        parameters: TeamPlayParameters,
        port: int = 0,
        host: str = LOOPBACK,
    ):
        self.robot_id = robot_id
        self.world_model = world_model
        self.goal_m = np.asarray(goal_m, dtype=float)
        self.parameters = parameters
        self.receiver = TeamReceiver(port=port, host=host, ignore_robot_id=robot_id)
        self.senders: list[TeamSender] = []
        self.sequence = 0
        self.role: Role | None = None
        self.role_changes: list[tuple[float, Role]] = []
        """(time [s], new role) at every change."""
        self.sent: list[tuple[float, TeamMessage]] = []
        """(time sent [s], message) of every message sent."""
        self.received = 0
        """Messages read from the socket."""
        self._previous: dict[int, TeamMessage] = {}
        """Each team-mate's message before its latest (its velocity)."""

    @property
    def port(self) -> int:
        """The UDP port this robot listens on."""
        return self.receiver.port

    def connect(self, ports: Sequence[int], host: str = LOOPBACK) -> None:
        """Send to the team-mates listening on `ports` (at `host`)."""
        self.senders = [TeamSender(port=port, host=host) for port in ports]

    def send(self, now_s: float, pose: RobotPose | None = None, fallen: bool = False) -> None:
        """This robot's team message (its estimates and role, stamped `now_s`) to every team-mate; `pose`
        instead of the world model's estimate (while a table plays: the estimate moved on by the
        table's planned motion so far); `fallen` while it lies on the ground (no role then)."""
        self.sequence += 1
        role = Role.NONE if fallen else self.role or Role.NONE
        message = self.world_model.team_message(self.robot_id, self.sequence, role)
        message = replace(message, timestamp_s=now_s, fallen=fallen)
        if pose is not None:
            message = replace(message, x_m=pose.x_m, y_m=pose.y_m, yaw_rad=pose.yaw_rad)
        for sender in self.senders:
            sender.send(message)
        self.sent.append((now_s, message))

    def take_role(self, now_s: float) -> Role:
        """Read the messages waiting, then this robot's role from `team_roles` (attacker while nobody
        knows where the ball is: it searches)."""
        for message in self.receiver.receive_all():
            kept = self.world_model.team.get(message.robot_id)
            if kept is not None and message.timestamp_s > kept.message.timestamp_s:
                self._previous[message.robot_id] = kept.message
            self.world_model.ingest(message, now_s)
            self.received += 1
        heard = [mate for mate in self.world_model.active_team_mates() if not mate.message.fallen]
        claims = [mate.message.robot_id for mate in heard if mate.message.role is Role.ATTACKER]
        if self.role is Role.ATTACKER:
            claims.append(self.robot_id)
        attacker = min(claims, default=None)  # two claims: the lower id keeps it
        roles = team_roles(self.world_model, self.robot_id, self.goal_m, attacker, self.parameters)
        role = roles.get(self.robot_id, Role.ATTACKER)
        if role is Role.DEFENDER and not claims and all(m.message.robot_id > self.robot_id for m in heard):
            role = Role.ATTACKER  # the others defend too, by their own views: the lowest id attacks
        if role is not self.role:
            self.role = role
            self.role_changes.append((now_s, role))
        return role

    def mates(self) -> list[Mate]:
        """Every team-mate heard from within `SILENT_MATE_KEPT_S`, where its last message put it, moving
        at the velocity of its last two messages; standing when it says it fell or has been silent for
        the team timeout (for giving way: a mate that fell lies where it last was)."""
        mates = []
        for robot_id, mate in sorted(self.world_model.team.items()):
            if self.world_model.time_s - mate.received_s > SILENT_MATE_KEPT_S:
                continue  # a referee has taken it off the field by now
            latest, previous = mate.message, self._previous.get(robot_id)
            xy = np.array([latest.x_m, latest.y_m])
            velocity = np.zeros(2)
            silent = self.world_model.time_s - mate.received_s > self.world_model.team_timeout_s
            if previous is not None and not silent and not latest.fallen:
                velocity = (xy - [previous.x_m, previous.y_m]) / (latest.timestamp_s - previous.timestamp_s)
            mates.append(Mate(robot_id, xy, Role(latest.role), velocity, latest.fallen))
        return mates

    def keep_clear(
        self,
        decision: Decision,
        primitives: Sequence[Primitive],
        allowed: Callable[[RobotPose, Primitive], bool],
        obstacles: Sequence[Mate] = (),
    ) -> Decision:
        """`decision`, or instead a step away, a way around or a wait (`give_way`), from the pose
        estimate, for this robot in its role, around the team-mates (`mates`) and the `obstacles`
        (robots of the other side); `allowed(pose, table)`: the tables it may take (in play)."""
        pose = self.world_model.robot_pose
        return give_way(
            decision,
            pose,
            self.robot_id,
            self.role or Role.ATTACKER,
            primitives,
            [*self.mates(), *obstacles],
            functools.partial(allowed, pose),
        )

    def close(self) -> None:
        self.receiver.close()
        for sender in self.senders:
            sender.close()
