"""A team of robots and one ball in one MuJoCo physics: each robot with its own player and supervisor,
cameras, vision, localization and strategy, sharing poses and the ball through team messages over
real UDP sockets on loopback.

The scene is `runtime.sim.team_scene` (the robot attached once per robot, robots colliding with each
other). Every robot is a `TeamMember`: the one-robot `SimulatedEpisode` on its robot of the shared
scene, plus its `TeamLink`. Before every decision it reads its socket and takes the role
`runtime.soccer.team_play` gives it (the robot soonest behind the ball attacks, the others defend on the
line own goal → ball); it sends its message after every decision and every `MESSAGE_PERIOD_S` while a
table plays (a robot on the field sends several a second), with its pose estimate moved on by the
table's planned motion so far (seeing only at the stops, the estimate itself waits for the table's end). A table that would walk it into a team-mate
is replaced by a step away or a moment's wait (`runtime.soccer.team_play.give_way`).

The robots are stepped together (`runtime.sim.lockstep`): each robot's loop runs in its own thread;
every control period every robot still playing sets its torques from its own sensor readings, then the
physics steps once. A robot decides when its own table ends, whatever the others do: its decision
holds the physics for no simulated time, as in the one-robot episode, and the others go on with their
tables afterwards. So a 4.6 s kick of one robot and the 1 s head motions of the other interleave at
the 1 ms period, and neither waits for the other's table to end.

The episode ends when a robot's referee sees a goal or an own goal (at the end of that robot's table),
or when the time is up (at the first decision of any robot after the limit). A robot that falls runs
the on-board get-up sequence when it has get-up tables (`getup_tables`, as the one-robot episode:
`runtime.sim.pushes.EpisodeGetUp`; with `pushes` it is also pushed over at random) and plays on when
it stands; without them, or when the sequence gives up, it lies damped where it fell and the others
play on without it; after `REMOVE_FALLEN_S` lying so the referee takes it off the field. While it lies
it sends its messages flagged fallen (`TeamLink.send(fallen=True)`): the others give it no role, so a
team-mate takes over the ball, and walk around it where it lies. Every contact between two robots is
logged; every fall is reported with what came before it within `COLLISION_FALL_WINDOW_S` (a contact
with another robot, a push) and whether the robot got up (`TeamFall`).

Frames and units as `runtime.sim.episode`.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from runtime.backend import RobotState
from runtime.robot.model import Robot
from runtime.safety import SafetyState
from runtime.sim.episode import EpisodeResult, Outcome
from runtime.sim.field_scene import place_robot
from runtime.sim.lockstep import Lockstep
from runtime.sim.simulated_episode import SimulatedEpisode
from runtime.sim.team_opponent import Opponent, true_pose
from runtime.sim.team_scene import build_team_scene, place_team, robot_prefix, team_sims
from runtime.soccer.decision import Decision
from runtime.soccer.field import FieldDescription, RobotPose
from runtime.soccer.geometry import compose
from runtime.soccer.odometry import planned_robot_poses, relative_pose
from runtime.soccer.primitive import Primitive
from runtime.soccer.team_link import TeamLink
from runtime.soccer.team_message import Role
from runtime.soccer.team_play import Mate, TeamPlayParameters
from runtime.soccer.vision import VisionConfig
from runtime.table import JointTable

MESSAGE_PERIOD_S = 0.5
"""A robot sends its team message this often while a table plays, and after every decision [s]."""
CONTACT_EVERY = 10
"""Contacts between robots are looked for every this many physics steps."""
REMOVE_FALLEN_S = 10.0
"""A robot that fell is taken off the field (laid beyond the touch line) after lying this long [s]."""
COLLISION_FALL_WINDOW_S = 3.0
"""A fall this soon after a contact with another robot is reported with that contact [s]."""
HYSTERESIS_S = 10.0
"""The attacker keeps its role unless a team-mate is faster by this much [s] (as the kinematic team)."""


class TeamMember(SimulatedEpisode):
    """One robot of the team: a `SimulatedEpisode` on its robot of the shared scene, with its
    `TeamLink` (set `link` before the first decision)."""

    link: TeamLink

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        self._next_message_s = 0.0
        self._planned: np.ndarray | None = None
        """R's planned poses through the table playing (`planned_robot_poses`), None between tables."""
        self.down = False
        """It lies fallen (its supervisor tripped, its get-up runs, or it gave up): its messages say so."""

    @property
    def falls_s(self) -> list[float]:
        """When it fell [s]: every fall the get-up sequence started from, else the supervisor's first."""
        if self.getup is not None:
            return [event.time_s for event in self.events if event.what == "fell"]
        return [event.time_s for event in self.player.supervisor.events[:1]]

    def step(self) -> Outcome | None:
        """Take the role the team messages give, decide and act (`Episode.step`), tell the team."""
        role = self.link.take_role(self.time_s)
        self.strategy.role = "attacker" if role is Role.ATTACKER else "defender"
        ended = super().step()
        self.tell_team()
        return ended

    def tell_team(self, pose: RobotPose | None = None) -> None:
        """Send the team message now (with `pose` instead of the pose estimate; flagged fallen while
        it lies)."""
        self.link.send(self.time_s, None if self.down else pose, fallen=self.down)
        self._next_message_s = self.time_s + MESSAGE_PERIOD_S

    def tell_team_while_down(self) -> None:
        """While it lies (its own loop damps it, gets it up, or has ended): the fallen message every
        `MESSAGE_PERIOD_S` (called after the physics steps, in whichever robot's thread)."""
        if self.down and self.time_s >= self._next_message_s:
            self.tell_team()

    def _after_fall(self, detail: str) -> Outcome | None:
        self.down = True
        self.tell_team()
        ended = super()._after_fall(detail)
        self.down = ended == "fell"
        return ended

    def play(self, primitive: Primitive, decision: Decision) -> Outcome | None:
        self._planned = planned_robot_poses(self.tables[primitive.name])
        try:
            return super().play(primitive, decision)
        finally:
            self._planned = None

    def _watch(self, k: int, state: RobotState) -> None:
        super()._watch(k, state)
        self.down = self.down or self.player.supervisor.state is not SafetyState.RUNNING
        if state.time_s >= self._next_message_s:
            self.tell_team(self._pose_now(k))

    def _pose_now(self, k: int) -> RobotPose | None:
        """While a table plays, at its period k: the pose estimate moved on by the table's planned
        motion not yet given to the localization (what odometry would make of it on the robot)."""
        if self._planned is None:
            return None
        fed = 0 if self._odometry is None else self._odometry.row
        row = min(max(k - self._ramp_rows, fed), len(self._planned) - 1)
        return compose(self.world_model.robot_pose, *relative_pose(self._planned[fed], self._planned[row]))


@dataclass(frozen=True)
class TeamFall:
    """Robot `robot` fell at `time_s` [s]. Within `COLLISION_FALL_WINDOW_S` before: the start of its
    last contact with another robot [s] and which ("robot j" of the team, "opponent j"; None, None: no
    contact), the start of a push [s] (None: none); and whether it stood up again (the get-up)."""

    time_s: float
    robot: int
    contact_s: float | None
    contact_with: str | None
    pushed_s: float | None
    stood_up: bool

    @property
    def cause(self) -> str:
        """What the fall followed: "contact with robot j", "contact with opponent j", "push", or
        "unexplained"."""
        if self.contact_s is not None:
            return f"contact with robot {self.contact_with}"
        return "push" if self.pushed_s is not None else "unexplained"


@dataclass
class TeamEpisodeResult:
    """A team episode: outcome, simulated time [s], which robot's table ended it, every robot's own
    result, role changes (time [s], robot, role), contacts between robots (start [s], end [s], robot,
    robot), every fall (`TeamFall`)."""

    outcome: Outcome
    time_s: float
    ended_by: int | None
    robots: list[EpisodeResult]
    role_changes: list[tuple[float, int, Role]] = field(default_factory=list)
    contacts: list[tuple[float, float, int, int]] = field(default_factory=list)
    falls: list[TeamFall] = field(default_factory=list)
    final_ball_m: np.ndarray = field(default_factory=lambda: np.zeros(2))

    @property
    def scored(self) -> bool:
        return self.outcome == "goal"


class SimulatedTeamEpisode:
    """Robots `0 … n−1` of one team at `starts` (poses in F) and a ball at `ball_m`, in MuJoCo; see the
    module docstring. `tables`, `keep_frames` (robot 0 only: its recording), `frame_rate_hz`,
    `pushes` and `getup_tables` as `SimulatedEpisode` (for every robot); every robot's localization
    starts at its true start. `opponents`: the starts of robots of the other side
    (`runtime.sim.team_opponent`; robots n, n+1, ... of the scene), which the team keeps clear of
    where they stand (`_opponents_seen`)."""

    def __init__(
        self,
        robot: Robot,
        field_description: FieldDescription,
        vision: VisionConfig,
        tables: Mapping[str, JointTable],
        starts: Sequence[RobotPose],
        ball_m: np.ndarray,
        seed: int,
        keep_frames: bool = False,
        frame_rate_hz: float = 0.0,
        hysteresis_s: float = HYSTERESIS_S,
        pushes: bool = False,
        getup_tables: Mapping[str, JointTable] | None = None,
        opponents: Sequence[RobotPose] = (),
    ):
        self.robot = robot
        self.starts = list(starts)
        self.opponent_starts = list(opponents)
        everyone = [*self.starts, *self.opponent_starts]
        model = build_team_scene(
            robot, field_description, ball_m, len(everyone), vision.camera, robot.camera_frames[:2]
        ).compile()
        sims = team_sims(robot, model, len(everyone))
        place_team(sims, everyone)
        self.model, self.data = model, sims[0].data
        self.lockstep = Lockstep(sims, after_step=self._after_step)
        self.removed: dict[int, float] = {}
        """Robots the referee took off the field (lying for `REMOVE_FALLEN_S`), and when [s]."""
        dimensions = field_description.dimensions
        self._outside_y_m = dimensions.width_m / 2 + dimensions.border_strip_width_m + 1.5
        self._member_arguments = (robot, field_description, vision, tables, ball_m, seed)
        self._keep_frames, self._frame_rate_hz = keep_frames, frame_rate_hz
        self._pushes, self._getup_tables = pushes, getup_tables
        self.members: list[TeamMember] = []
        self.links: list[TeamLink] = []
        self.opponents: list[Opponent] = []
        self.team_play = TeamPlayParameters.of_primitives(
            [Primitive.from_metadata(name, table.metadata) for name, table in tables.items()], hysteresis_s
        )
        self._geom_robot = np.full(model.ngeom, -1)
        for index in range(len(everyone)):
            prefix = robot_prefix(index)
            for geom in range(model.ngeom):
                if model.body(int(model.geom_bodyid[geom])).name.startswith(prefix):
                    self._geom_robot[geom] = index
        self._steps = 0
        self._touching: dict[tuple[int, int], float] = {}
        self.contacts: list[tuple[float, float, int, int]] = []
        self._outcome: Outcome = "time_out"
        self._ended_by: int | None = None

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def _build_member(self, index: int) -> None:
        """Robot `index`'s episode and team link, in its own thread (its renderer lives there)."""
        robot, field_description, vision, tables, ball_m, seed = self._member_arguments
        member = TeamMember(
            robot,
            field_description,
            vision,
            tables,
            self.starts[index],
            ball_m,
            np.random.default_rng([seed, index]),
            keep_frames=self._keep_frames and index == 0,
            frame_rate_hz=self._frame_rate_hz,
            pushes=self._pushes,
            getup_tables=self._getup_tables,
            sim=self.lockstep.backend(index),
        )
        member.link = TeamLink(
            index, member.world_model, np.array(member.strategy.parameters.goal_m), self.team_play
        )
        member.obstacles = self._opponents_seen
        self.members.append(member)
        self.links.append(member.link)

    def _build_opponent(self, index: int) -> None:
        """Opponent `index` (robot `len(starts) + index` of the scene)."""
        robot, field_description, _, tables, _, _ = self._member_arguments
        sim = self.lockstep.backend(len(self.starts) + index)
        self.opponents.append(Opponent(robot, sim, tables, field_description))

    def _opponents_seen(self) -> list[Mate]:
        """The opponents on the field where they stand, for giving way (from the simulation: the
        robots' vision does not detect robots; a robot detector would give these)."""
        team = len(self.starts)
        return [
            Mate(team + index, np.array([pose.x_m, pose.y_m]), Role.NONE, opponent=True)
            for index, opponent in enumerate(self.opponents)
            if team + index not in self.removed
            for pose in (true_pose(opponent.sim),)
        ]

    def _play_opponent(self, index: int, time_limit_s: float) -> None:
        """Opponent `index`'s loop, in its thread, while a robot of the team plays."""
        team = range(len(self.starts))
        self.opponents[index].run(time_limit_s, lambda: any(i not in self.lockstep.resting for i in team))

    def _play(self, index: int, time_limit_s: float, max_decisions: int) -> None:
        """Robot `index`'s loop, in its thread; its renderer is closed there too."""
        member = self.members[index]
        try:
            member.link.connect([link.port for link in self.links if link is not member.link])
            member.start()
            member.tell_team()
            for _ in range(max_decisions):
                if member.time_s >= time_limit_s:
                    self.lockstep.stop()  # time is up for the whole team
                    return
                ended = member.step()
                if ended == "fell":
                    return  # it lies damped (no get-up, or the sequence gave up); the others play on
                if ended is not None:
                    self._outcome, self._ended_by = ended, index
                    self.lockstep.stop()
                    return
        finally:
            member.close()

    def run(self, time_limit_s: float = 900.0, max_decisions: int = 1000) -> TeamEpisodeResult:
        """Play until a goal, an own goal, the time limit, or every robot fell (module docstring)."""
        count, others = len(self.starts), range(len(self.opponent_starts))
        try:
            outcomes = self.lockstep.run(
                [
                    *(functools.partial(self._play, i, time_limit_s, max_decisions) for i in range(count)),
                    *(functools.partial(self._play_opponent, j, time_limit_s) for j in others),
                ],
                [
                    *(functools.partial(self._build_member, i) for i in range(count)),
                    *(functools.partial(self._build_opponent, j) for j in others),
                ],
            )
        finally:
            for link in self.links:
                link.close()
        errors = [outcome.error for outcome in outcomes if outcome.error is not None]
        if errors:
            raise errors[0]
        return self._result()

    def _result(self) -> TeamEpisodeResult:
        outcome = self._outcome
        down = {index for index, member in enumerate(self.members) if member.down}
        if outcome == "time_out" and len(down) == len(self.members):
            outcome = "fell"
        for started_s, ended_s, a, b in sorted(self._touching_now()):
            self.contacts.append((started_s, ended_s, a, b))
        self.contacts.sort()
        falls = sorted(
            (
                self._fall(index, time_s)
                for index, member in enumerate(self.members)
                for time_s in member.falls_s
            ),
            key=lambda fall: (fall.time_s, fall.robot),
        )
        ball = self.members[0].ball_xy_m() if self.members else np.zeros(2)
        return TeamEpisodeResult(
            outcome,
            self.time_s,
            self._ended_by,
            [
                member.result("fell" if index in down else outcome)
                for index, member in enumerate(self.members)
            ],
            sorted(
                (time_s, index, role)
                for index, link in enumerate(self.links)
                for time_s, role in link.role_changes
            ),
            list(self.contacts),
            falls,
            ball,
        )

    def _fall(self, index: int, time_s: float) -> TeamFall:
        """Robot `index`'s fall at `time_s` with the contact and push before it and whether it got up."""
        window_s = COLLISION_FALL_WINDOW_S
        near = [
            (started_s, b if a == index else a)
            for started_s, ended_s, a, b in self.contacts
            if index in (a, b) and ended_s >= time_s - window_s and started_s <= time_s
        ]
        events = self.members[index].events
        pushes = [e.time_s for e in events if e.what == "push" and time_s - window_s <= e.time_s <= time_s]
        stood = any(e.what == "player_may_continue" and e.time_s > time_s for e in events)
        contact_s, other = max(near) if near else (None, None)
        return TeamFall(time_s, index, contact_s, self._name(other), max(pushes, default=None), stood)

    def _name(self, index: int | None) -> str | None:
        """ "robot i" for robot `index` of the team, "opponent j" for an opponent."""
        if index is None:
            return None
        team = len(self.starts)
        return f"robot {index}" if index < team else f"opponent {index - team}"

    # -- contacts -------------------------------------------------------------------------------

    def _after_step(self) -> None:
        """After a physics step (every `CONTACT_EVERY` steps): which robots touch, and the referee takes
        off the field a robot that has lain for `REMOVE_FALLEN_S`."""
        self._steps += 1
        if self._steps % CONTACT_EVERY:
            return
        self._log_contacts()
        for index, member in enumerate(self.members):
            if index not in self.removed:
                member.tell_team_while_down()
        for index in self.lockstep.resting:
            falls_s = self._falls_s(index)
            if index not in self.removed and falls_s and self.time_s - falls_s[-1] >= REMOVE_FALLEN_S:
                self._remove(index)

    def _falls_s(self, index: int) -> list[float]:
        """When robot `index` of the scene fell (a team member or an opponent) [s]."""
        team = len(self.starts)
        if index < team:
            return self.members[index].falls_s if index < len(self.members) else []
        fell_s = self.opponents[index - team].fell_s if index - team < len(self.opponents) else None
        return [] if fell_s is None else [fell_s]

    def _remove(self, index: int) -> None:
        """Robot `index` lying beyond the touch line, out of everyone's way."""
        sim = self.lockstep.sims[index]
        position, _ = sim.base_pose()
        outside_y_m = self._outside_y_m + 1.5 * index
        place_robot(sim, RobotPose(0.0, outside_y_m - float(position[1]), 0.0))
        self.removed[index] = self.time_s

    def _log_contacts(self) -> None:
        """Which robots touch now."""
        data, now = self.data, float(self.data.time)
        count = int(data.ncon)
        pairs: set[tuple[int, int]] = set()
        if count:
            first = self._geom_robot[data.contact.geom1[:count]]
            second = self._geom_robot[data.contact.geom2[:count]]
            between = (first >= 0) & (second >= 0) & (first != second)
            pairs = {
                (int(min(a, b)), int(max(a, b))) for a, b in zip(first[between], second[between], strict=True)
            }
        for pair in pairs - set(self._touching):
            self._touching[pair] = now
        for pair in set(self._touching) - pairs:
            self.contacts.append((self._touching.pop(pair), now, *pair))

    def _touching_now(self) -> list[tuple[float, float, int, int]]:
        """Contacts still going on at the end, ended now."""
        touching = [(started_s, self.time_s, *pair) for pair, started_s in self._touching.items()]
        self._touching.clear()
        return touching
