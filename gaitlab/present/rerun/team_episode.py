"""A rerun recording of a team episode in MuJoCo (`gaitlab episodes --robots 2 --record`).

Robot 0 is recorded as in the one-robot recording (`gaitlab.present.rerun.episode`: its camera,
detections, particles, decisions, estimate errors, under `field/robot`, `camera`, `strategy/decisions`,
`plots`). Added for the team (timeline `time`, the simulated time [s]):

    field/robot{i}/truth, /estimate   robot i ≥ 1 as robot 0: its true pose every 0.1 s, its estimate after each decision
    field/robot{i}/trail       its whole true path (static)
    field/robot{i}/messages    where robot i's team messages put it (a white arrow), as sent
    field/robot/messages       the same for robot 0
    strategy/robot{i}          robot i's decisions ("robot i: state: table (why)"), pushes, falls, get-up steps
    strategy/team/roles        every role change ("robot i: attacker")
    strategy/team/messages     every team message sent (sender, sequence, pose, ball, role)
    strategy/team/contacts     contacts between robots and falls (with their cause, and whether the robot got up)
    plots/role/robot{i}        1 while robot i attacks, 2 while it defends
    field/opponent{j}/truth, /trail   opponent j (`--opponents`): its true pose every 0.1 s, its whole path (red)
    strategy/opponent{j}       opponent j's decisions
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from gaitlab.present.rerun.episode import ARROW_M, ESTIMATE_RGB, TIMELINE, log_events, record_episode
from runtime.soccer.team_message import Role

if TYPE_CHECKING:
    import rerun as rr

    from runtime.sim.simulated_team_episode import SimulatedTeamEpisode, TeamEpisodeResult, TeamMember
    from runtime.sim.team_opponent import Opponent

MATE_RGB = ((40, 230, 90), (80, 160, 255), (230, 90, 230), (240, 240, 80))
"""True-pose colour of robot 0, 1, 2, 3 (robot 0 as in the one-robot recording)."""
MESSAGE_RGB = (255, 255, 255)
OPPONENT_RGB = (240, 60, 40)
"""True-pose colour of the opponents."""


def record_team_episode(team: SimulatedTeamEpisode, result: TeamEpisodeResult, out: Path) -> Path:
    """Write the recording of a finished team episode (robot 0 run with `keep_frames`) to `out`."""
    return record_episode(team.members[0], result.robots[0], out, lambda rec: _log_team(rec, team, result))


def _entity(index: int) -> str:
    return "field/robot" if index == 0 else f"field/robot{index}"


def _log_team(rec: rr.RecordingStream, team: SimulatedTeamEpisode, result: TeamEpisodeResult) -> None:
    import rerun as rr

    for index, member in enumerate(team.members):
        if index:
            _log_mate(rec, index, member)
        _log_messages(rec, index, member)
        rec.log(
            f"plots/role/robot{index}",
            rr.SeriesLines(names=[f"robot {index} role (1 attacker, 2 defender)"]),
            static=True,
        )
    for index, opponent in enumerate(team.opponents):
        _log_opponent(rec, index, opponent)
    for time_s, index, role in result.role_changes:
        rec.set_time(TIMELINE, duration=time_s)
        rec.log("strategy/team/roles", rr.TextLog(f"robot {index}: {role.name.lower()}"))
        rec.log(f"plots/role/robot{index}", rr.Scalars(float(role)))
    for started_s, ended_s, a, b in result.contacts:
        rec.set_time(TIMELINE, duration=started_s)
        rec.log(
            "strategy/team/contacts",
            rr.TextLog(f"robots {a} and {b} touch for {ended_s - started_s:.2f} s", level="WARN"),
        )
    for fall in result.falls:
        rec.set_time(TIMELINE, duration=fall.time_s)
        why = fall.cause + ("" if fall.contact_s is None else f" at {fall.contact_s:.1f} s")
        rec.log(
            "strategy/team/contacts",
            rr.TextLog(
                f"robot {fall.robot} fell ({why}; {'got up' if fall.stood_up else 'stayed down'})",
                level="ERROR",
            ),
        )


def _log_path(
    rec: rr.RecordingStream,
    entity: str,
    colour: tuple[int, int, int],
    label: str,
    rows: Sequence[tuple[float, ...]],
) -> None:
    """A robot's true pose (rows of time [s], x [m], y [m], yaw [rad], ...) under `entity`/truth, and its
    whole path under `entity`/trail."""
    import rerun as rr

    if not rows:
        return
    path = np.array(rows)
    time = rr.TimeColumn(TIMELINE, duration=path[:, 0])
    position, yaw = path[:, 1:3], path[:, 3]
    rec.log(
        f"{entity}/truth",
        rr.Arrows2D.from_fields(radii=0.03, colors=colour, labels=[label], draw_order=30),
        static=True,
    )
    rec.send_columns(
        f"{entity}/truth",
        [time],
        rr.Arrows2D.columns(origins=position, vectors=ARROW_M * np.column_stack([np.cos(yaw), np.sin(yaw)])),
    )
    rec.log(  # its whole path (the blueprint shows robot 0's trail up to the cursor only)
        f"{entity}/trail",
        rr.LineStrips2D([position], radii=0.015, colors=colour, draw_order=10),
        static=True,
    )


def _log_opponent(rec: rr.RecordingStream, index: int, opponent: Opponent) -> None:
    """Opponent `index`'s true pose, trail and decisions."""
    import rerun as rr

    _log_path(rec, f"field/opponent{index}", OPPONENT_RGB, f"opponent {index}", opponent.path)
    for time_s, decision in opponent.decisions:
        rec.set_time(TIMELINE, duration=time_s)
        rec.log(
            f"strategy/opponent{index}",
            rr.TextLog(f"opponent {index}: {decision.table or 'stand'} ({decision.reason})"),
        )
    if opponent.fell_s is not None:
        rec.set_time(TIMELINE, duration=opponent.fell_s)
        rec.log("strategy/team/contacts", rr.TextLog(f"opponent {index} fell", level="ERROR"))


def _log_mate(rec: rr.RecordingStream, index: int, member: TeamMember) -> None:
    """Robot `index`'s true pose, trail, estimates and decisions."""
    import rerun as rr

    entity = _entity(index)
    _log_path(rec, entity, MATE_RGB[index % len(MATE_RGB)], f"robot {index}", member.path)
    log_events(rec, member, f"strategy/robot{index}")
    for step in member.steps:
        rec.set_time(TIMELINE, duration=step.time_s)
        decision = step.decision
        what = decision.table or f"head to yaw {np.degrees(decision.head_yaw_rad):+.0f}°"
        rec.log(
            f"strategy/robot{index}",
            rr.TextLog(f"robot {index}: {decision.state.value}: {what} ({decision.reason})"),
        )
        rec.set_time(TIMELINE, duration=step.ended_s)
        estimate = step.robot_estimate
        rec.log(
            f"{entity}/estimate",
            rr.Arrows2D(
                origins=[[estimate.x_m, estimate.y_m]],
                vectors=[[ARROW_M * np.cos(estimate.yaw_rad), ARROW_M * np.sin(estimate.yaw_rad)]],
                radii=0.015,
                colors=ESTIMATE_RGB,
                draw_order=31,
            ),
        )


def _log_messages(rec: rr.RecordingStream, index: int, member: TeamMember) -> None:
    """Every message robot `index` sent: a text line, and its pose and ball on the map."""
    import rerun as rr

    for time_s, message in member.link.sent:
        rec.set_time(TIMELINE, duration=time_s)
        ball = (
            f"ball ({message.ball_x_m:+.2f}, {message.ball_y_m:+.2f}) seen {message.ball_age_s:.1f} s ago"
            if message.ball_valid
            else "no ball"
        )
        rec.log(
            "strategy/team/messages",
            rr.TextLog(
                f"robot {index} #{message.sequence} ({Role(message.role).name.lower()}"
                f"{', fallen' if message.fallen else ''}): at "
                f"({message.x_m:+.2f}, {message.y_m:+.2f}, {np.degrees(message.yaw_rad):+.0f}°), {ball}"
            ),
        )
        rec.log(
            f"{_entity(index)}/messages",
            rr.Arrows2D(
                origins=[[message.x_m, message.y_m]],
                vectors=[[0.3 * np.cos(message.yaw_rad), 0.3 * np.sin(message.yaw_rad)]],
                radii=0.01,
                colors=MESSAGE_RGB,
                labels=[f"robot {index} says"],
                draw_order=32,
            ),
        )
