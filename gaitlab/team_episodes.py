"""Team episodes in batches (`gaitlab episodes --robots 2`): robots of one team and a ball in one MuJoCo
scene (`runtime.sim.simulated_team_episode`), summarized as `gaitlab.episodes.EpisodeSummary` with a
`TeamSummary`.

Robot 0 starts where the one-robot episode of the same seed and index starts, with the same ball; the
team-mates start at seeded random places (`EpisodeSpec.mates_xy_yaw`), the opponents (`--opponents`)
at seeded random places in the half they defend (`EpisodeSpec.opponents_xy_yaw`). So `gaitlab episodes --robots 1`
and `--robots 2` with the same `--seed` compare one robot with the same robot helped by a team-mate.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from gaitlab.episodes import EpisodeSpec, EpisodeSummary
    from runtime.sim.simulated_team_episode import SimulatedTeamEpisode, TeamEpisodeResult
    from runtime.soccer.field import RobotPose


@dataclass(frozen=True)
class RobotSummary:
    """One robot of a team episode: start and end in F (x, y [m], yaw [rad]), its outcome ("fell" or
    the team's), tables, kicks, decisions, the pose error at the end [m], team messages sent and read."""

    start_xy_yaw: tuple[float, float, float]
    outcome: str
    tables: int
    kicks: int
    decisions: int
    final_xy_yaw: tuple[float, float, float]
    localization_error_m: float
    messages_sent: int
    messages_received: int


@dataclass(frozen=True)
class OpponentSummary:
    """An opponent of a team episode (`runtime.sim.team_opponent`): start and end in F (x, y [m], yaw
    [rad]), decisions, when it fell [s] (None: it did not)."""

    start_xy_yaw: tuple[float, float, float]
    final_xy_yaw: tuple[float, float, float]
    decisions: int
    fell_s: float | None


@dataclass(frozen=True)
class FallSummary:
    """A fall of a robot of the team (`runtime.sim.simulated_team_episode.TeamFall`): when [s], which
    robot, what came before it in `COLLISION_FALL_WINDOW_S` ("contact with robot j", "push" or
    "unexplained"; the contact's start [s] or None), whether it stood up again."""

    time_s: float
    robot: int
    cause: str
    contact_s: float | None
    stood_up: bool

    @property
    def explained(self) -> bool:
        """Whether something that happened to the robot comes before it: a contact or a push."""
        return self.cause != "unexplained"


@dataclass(frozen=True)
class TeamSummary:
    """A team episode: every robot, which robot's table ended it (None: the time), every role change
    (time [s], robot, "attacker" | "defender"), every contact between two robots (start [s], end [s],
    robot, robot; the opponents are robots n, n+1, ... after the n of the team), every fall of a robot
    of the team with its cause (`FallSummary`), the opponents."""

    robots: list[RobotSummary]
    ended_by: int | None
    role_changes: list[tuple[float, int, str]]
    contacts: list[tuple[float, float, int, int]]
    falls: list[FallSummary]
    opponents: list[OpponentSummary]

    @property
    def failed(self) -> bool:
        """A robot ended lying, or fell without a push before it (a push is `--push`'s doing)."""
        return any(robot.outcome == "fell" for robot in self.robots) or any(
            fall.cause != "push" for fall in self.falls
        )

    def line(self) -> str:
        """The team's part of an episode's line."""
        kicks = "/".join(str(robot.kicks) for robot in self.robots)
        falls = "".join(
            f"; robot {fall.robot} fell at {fall.time_s:.0f} s ({fall.cause}"
            + (f" at {fall.contact_s:.1f} s" if fall.contact_s is not None else "")
            + (", got up)" if fall.stood_up else ", stayed down)")
            for fall in self.falls
        )
        opponents = "".join(
            f"; opponent {index} fell at {opponent.fell_s:.0f} s"
            for index, opponent in enumerate(self.opponents)
            if opponent.fell_s is not None
        )
        return (
            f"; team: kicks {kicks} by robot, {len(self.role_changes)} role changes, "
            f"{len(self.contacts)} contacts between robots" + falls + opponents
        )


def run_team_episode(spec: EpisodeSpec) -> EpisodeSummary:
    """Run one team episode in this process (MUJOCO_GL as `run_episode`) and summarize it."""
    import numpy as np

    from runtime.robot.model import load_robot
    from runtime.sim.simulated_team_episode import SimulatedTeamEpisode
    from runtime.soccer.field import RobotPose, load_field
    from runtime.soccer.vision import load_vision_config
    from runtime.table import read_table

    started = time.perf_counter()
    robot = load_robot(spec.robot_name)
    tables = {name: read_table(Path(path)) for name, path in spec.tables.items()}  # validated by the caller
    team = SimulatedTeamEpisode(
        robot,
        load_field(spec.field_name),
        load_vision_config(spec.robot_name),
        tables,
        [RobotPose(*spec.robot_xy_yaw), *(RobotPose(*mate) for mate in spec.mates_xy_yaw)],
        np.array(spec.ball_xy_m),
        spec.seed,
        keep_frames=spec.record is not None,
        frame_rate_hz=spec.frame_rate_hz,
        pushes=spec.push,
        getup_tables={name: read_table(Path(path)) for name, path in spec.getup_tables.items()}
        if spec.push
        else None,
        opponents=[RobotPose(*other) for other in spec.opponents_xy_yaw],
    )
    result = team.run(spec.time_limit_s)
    if spec.record is not None:
        from gaitlab.present.rerun.team_episode import record_team_episode

        record_team_episode(team, result, Path(spec.record))
    return _summary(spec, team, result, time.perf_counter() - started)


def _xy_yaw(pose: RobotPose) -> tuple[float, float, float]:
    return (pose.x_m, pose.y_m, pose.yaw_rad)


def _summary(
    spec: EpisodeSpec, team: SimulatedTeamEpisode, result: TeamEpisodeResult, wall_s: float
) -> EpisodeSummary:
    from gaitlab.episodes import EpisodeSummary
    from runtime.sim.team_opponent import true_pose

    members = team.members
    robots = []
    for index, (member, own) in enumerate(zip(members, result.robots, strict=True)):
        truth, _ = member.truth()
        robots.append(
            RobotSummary(
                spec.robot_xy_yaw if index == 0 else spec.mates_xy_yaw[index - 1],
                own.outcome,
                own.tables,
                own.kicks,
                len(own.steps),
                (truth.x_m, truth.y_m, truth.yaw_rad),
                own.steps[-1].position_error_m if own.steps else math.nan,
                len(member.link.sent),
                member.link.received,
            )
        )
    wall_parts: dict[str, float] = {}
    for member in members:
        for part, seconds in member.wall_s.items():
            wall_parts[part] = wall_parts.get(part, 0.0) + seconds
    ball = result.final_ball_m
    return EpisodeSummary(
        spec.index,
        spec.robot_xy_yaw,
        spec.ball_xy_m,
        result.outcome,
        result.time_s,
        wall_s,
        sum(robot.tables for robot in robots),
        sum(robot.kicks for robot in robots),
        sum(robot.decisions for robot in robots),
        robots[0].final_xy_yaw,
        (float(ball[0]), float(ball[1])),
        robots[0].localization_error_m,
        spec.record,
        [detection for member in members for detection in member.ball_detections],
        [
            (step.ended_s, step.decision.table or "", step.position_error_m, step.heading_error_rad)
            for step in result.robots[0].steps
        ],
        wall_parts,
        sum(member.frames_seen for member in members),
        [row for member in members for row in member.tracking],
        [rate for member in members for rate in member.camera_rates_rad_s],
        [error for member in members for error in member.camera_pose_errors],
        sorted(
            (event.time_s, event.what, f"robot {index}: {event.detail}")
            for index, member in enumerate(members)
            for event in member.events
        ),
        team=TeamSummary(
            robots,
            result.ended_by,
            [(time_s, index, role.name.lower()) for time_s, index, role in result.role_changes],
            list(result.contacts),
            [
                FallSummary(fall.time_s, fall.robot, fall.cause, fall.contact_s, fall.stood_up)
                for fall in result.falls
            ],
            [
                OpponentSummary(
                    start, _xy_yaw(true_pose(opponent.sim)), len(opponent.decisions), opponent.fell_s
                )
                for start, opponent in zip(spec.opponents_xy_yaw, team.opponents, strict=True)
            ],
        ),
    )
