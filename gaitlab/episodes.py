"""Soccer episodes in batches (`gaitlab episodes`): the dribble-and-kick challenge from random starts, in MuJoCo with rendered vision.

Each episode builds the field scene with the robot and the ball at a seeded random start, and runs
`runtime.sim.simulated_episode.SimulatedEpisode` (the attacker of the paper's Fig. 4, or the defender)
until a goal, an own goal, a fall or the time limit. Episodes run on an executor (default: `--jobs` worker processes); one of
them can be recorded for rerun (`--record`: camera, detections, particle cloud, chosen gaits). The
joint tables come from `gaitlab export` and `gaitlab retime`: for every gait of `RETIMED_GAITS` its
dynamic version `<gait>_dynamic.table.npz` when there is one (the fastest), else the retimed table
`<gait>_retimed.table.npz`, else `<gait>.table.npz`; the kicks and the standing table as exported.
The strategy picks tables by what they do (their net displacement), whichever their names.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from gaitlab.errors import UsageError
from gaitlab.executor import Executor, LocalExecutor, run_all

if TYPE_CHECKING:
    from gaitlab.team_episodes import TeamSummary

DEFAULT_GAITS = (
    "step_forward",
    "walk_forward_short",
    "walk_forward",
    "step_backward",
    "step_left",
    "step_right",
    "step_diagonal_left",
    "step_diagonal_right",
    "turn_left_15",
    "turn_right_15",
    "turn_left",
    "turn_right",
    "kick_left",
    "kick_right",
)
"""The tables the strategy chooses from: the motion primitives, the long walk and turns, the kicks."""
DYNAMIC_ONLY_GAITS = (
    "walk_forward_medium",
    "side_step_left",
    "side_step_right",
    "walk_diagonal_left",
    "walk_diagonal_right",
    "walk_backward",
)
"""Dynamic gaits the strategy also chooses from when their table `<gait>_dynamic` is there: longer
moves than the primitives (1 m forward, 0.2 m sideways, 0.5 m diagonally, 1 m backward) that the
static tables were too slow for (the first has no static version)."""
KICKS = ("kick_left", "kick_right")
RETIMED_GAITS = tuple(gait for gait in DEFAULT_GAITS if gait not in KICKS)
"""The gaits played retimed. The kicks keep their designed timing: retiming slows their strike (the 20 mm
ZMP-excursion limit), and the ball then travels less far (measured on the earlier 0.35 s strike: 0.54 s,
0.8 m instead of 1.35 m)."""
WRONG_GUESS_STD_M = 0.2
WRONG_GUESS_STD_RAD = math.radians(10)
STAND = "stand"
RETIMED = "_retimed"
DYNAMIC = "_dynamic"
SUFFIX = ".table.npz"


def gait_sources(robot_gaits: Path, gaits: tuple[str, ...] = DEFAULT_GAITS) -> list[Path]:
    """The phase file of every gait in `robot_gaits` (e.g. gaits/tulip) or its `primitives/` folder."""
    sources = []
    for gait in gaits:
        candidates = (robot_gaits / f"{gait}.yaml", robot_gaits / "primitives" / f"{gait}.yaml")
        found = next((path for path in candidates if path.is_file()), None)
        if found is None:
            raise UsageError(f"{robot_gaits}: no phase file for the gait {gait}")
        sources.append(found)
    return sources


def gaits_to_retime(folder: Path) -> tuple[str, ...]:
    """The gaits of `RETIMED_GAITS` without a dynamic table in `folder`: the ones episodes play retimed."""
    return tuple(gait for gait in RETIMED_GAITS if not (folder / f"{gait}{DYNAMIC}{SUFFIX}").is_file())


def find_tables(folder: Path, gaits: tuple[str, ...] = DEFAULT_GAITS) -> dict[str, Path]:
    """Table file per gait (dynamic preferred, then retimed) plus the standing table, keyed by table
    name; and the tables of `DYNAMIC_ONLY_GAITS` that are there."""
    if not folder.is_dir():
        raise UsageError(
            f"{folder}: no such folder of joint tables (run `gaitlab export` and `gaitlab retime`)"
        )
    found: dict[str, Path] = {}
    missing = []
    for gait in (*gaits, STAND):
        for name in (gait + DYNAMIC, gait + RETIMED, gait) if gait in RETIMED_GAITS else (gait,):
            path = folder / f"{name}{SUFFIX}"
            if path.is_file():
                found[name] = path
                break
        else:
            missing.append(gait)
    for gait in DYNAMIC_ONLY_GAITS:
        if (path := folder / f"{gait}{DYNAMIC}{SUFFIX}").is_file():
            found[gait + DYNAMIC] = path
    if missing:
        raise UsageError(
            f"{folder}: no joint table for {', '.join(missing)} (expected <gait>{RETIMED}{SUFFIX} or <gait>{SUFFIX}; "
            "run `gaitlab export gaits/ --out DIR` and `gaitlab retime gaits/ --out DIR`)"
        )
    return found


def find_getup_tables(folder: Path, robot_name: str) -> tuple[dict[str, Path], dict[str, str]]:
    """The get-up tables in `folder` the runtime accepts for the robot, and why the others are refused."""
    from gaitlab.getup_trials import get_up_tables
    from runtime.robot.model import load_robot

    accepted, refused = get_up_tables(load_robot(robot_name), folder)
    return {name: folder / f"{name}{SUFFIX}" for name in accepted}, refused


@dataclass(frozen=True)
class EpisodeSpec:
    """One episode to run: its start in F (robot x, y [m], yaw [rad]; ball x, y [m]) and settings."""

    index: int
    robot_xy_yaw: tuple[float, float, float]
    ball_xy_m: tuple[float, float]
    seed: int
    time_limit_s: float
    role: Literal["attacker", "defender"]
    robot_name: str
    field_name: str
    tables: dict[str, str]
    record: str | None = None
    pose_error: tuple[float, float, float] | None = None
    """Where the localization starts, off the true start: (dx [m], dy [m], dyaw [rad]) in F, with a
    spread of `WRONG_GUESS_STD_M` and `WRONG_GUESS_STD_RAD`; None: at the true start."""
    frame_rate_hz: float = 0.0
    """Frames while the tables play [Hz]; 0: only after every decision (`SimulatedEpisode`)."""
    push: bool = False
    """Random pushes that topple the robot (`runtime.sim.pushes`)."""
    getup_tables: dict[str, str] = field(default_factory=dict)
    """The get-up tables the runtime accepted, by name: with them a fall is got up from."""
    mates_xy_yaw: tuple[tuple[float, float, float], ...] = ()
    """The team-mates' starts in F (x, y [m], yaw [rad]): none for one robot; else a team episode in
    one scene (`gaitlab.team_episodes`), the robot above being robot 0."""
    opponents_xy_yaw: tuple[tuple[float, float, float], ...] = ()
    """Opponents' starts in F (x, y [m], yaw [rad]): robots of the other side in the scene, moving
    obstacles (`runtime.sim.team_opponent`); with any, the episode is a team episode."""


@dataclass(frozen=True)
class EpisodeSummary:
    """What one episode did: outcome, simulated and wall time [s], tables, kicks, final positions in F."""

    index: int
    robot_xy_yaw: tuple[float, float, float]
    ball_xy_m: tuple[float, float]
    outcome: str
    time_s: float
    wall_s: float
    tables: int
    kicks: int
    decisions: int
    final_robot_xy_yaw: tuple[float, float, float]
    final_ball_xy_m: tuple[float, float]
    localization_error_m: float
    """Distance between the estimated and the true robot position at the end [m]."""
    record: str | None
    ball_detections: list[tuple[float, float, bool]]
    """Every ball the camera saw: (true distance from R [m], error of the detected ground point [m],
    whether perception used it: it refuses a ball whose size and ground distances disagree)."""
    pose_errors: list[tuple[float, str, float, float]]
    """When each decision was carried out: (time [s], its table or "" for a head motion, position error
    [m], |heading error| [rad]) of the pose estimate."""
    loop_wall_s: dict[str, float]
    """Wall time per part of the loop [s]: tables (MuJoCo physics and the controller, and the frames
    while playing), render (both head cameras, every frame), observe (render + vision + localization
    + ball filter after a decision), frames while playing (the same while a table plays), vision (the
    on-board part of every frame: detection, stereo, localization, ball filter), strategy."""
    frames: int
    """Frames perceived, after decisions and while the tables played."""
    tracking: list[tuple[float, float, float, float]]
    """Every 0.1 s: (time [s], position error [m], |heading error| [rad], ball error [m] or NaN
    without an estimate) of the world model against the truth (`SimulatedEpisode.tracking`)."""
    camera_rates_rad_s: list[float]
    """The left camera's true angular speed at every frame taken while a table played [rad/s]."""
    camera_pose_errors: list[tuple[float, float]]
    """At those frames: the measured camera pose in R against the truth, (position [m], angle [rad])."""
    events: list[tuple[float, str, str]] = field(default_factory=list)
    """Pushes, falls and every step of getting up: (time [s], what, detail)."""

    @property
    def falls(self) -> int:
        return sum(what == "fell" for _, what, _ in self.events) or int(self.outcome == "fell")

    @property
    def got_up(self) -> int:
        return sum(what == "player_may_continue" for _, what, _ in self.events)

    team: TeamSummary | None = None
    """A team episode's robots, roles, messages, contacts and falls (the fields above are robot 0's,
    or summed over the robots: tables, kicks, decisions, frames, wall per part; detections and
    tracking of all robots)."""

    def line(self) -> str:
        x, y, yaw = self.robot_xy_yaw
        bx, by = self.ball_xy_m
        return (
            f"episode {self.index:2d}: robot ({x:+.2f}, {y:+.2f}, {math.degrees(yaw):+4.0f} deg) ball ({bx:+.2f}, {by:+.2f}): "
            f"{self.outcome:8s} {self.time_s:6.0f} s simulated ({self.wall_s:4.0f} s wall, {self.time_s / self.wall_s:4.1f}x real time), "
            f"{self.tables} tables, {self.kicks} kicks, pose error {self.localization_error_m:.2f} m"
            + (
                f"; pushes {sum(w == 'push' for _, w, _ in self.events)}, falls {self.falls}, got up {self.got_up}"
                if self.events
                else ""
            )
            + ("" if self.team is None else self.team.line())
        )


def run_episode(spec: EpisodeSpec) -> EpisodeSummary:
    """Run one episode (in this process, where MuJoCo renders headless unless MUJOCO_GL says otherwise;
    it must be set before mujoco is first imported) and summarize it."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    if spec.mates_xy_yaw or spec.opponents_xy_yaw:
        from gaitlab.team_episodes import run_team_episode

        return run_team_episode(spec)
    import numpy as np

    from runtime.robot.model import load_robot
    from runtime.sim.simulated_episode import SimulatedEpisode
    from runtime.soccer.field import RobotPose, load_field
    from runtime.soccer.vision import load_vision_config
    from runtime.table import read_table

    started = time.perf_counter()
    robot = load_robot(spec.robot_name)
    tables = {name: read_table(Path(path)) for name, path in spec.tables.items()}  # validated by the caller
    getup_tables = {name: read_table(Path(path)) for name, path in spec.getup_tables.items()}
    episode = SimulatedEpisode(
        robot,
        load_field(spec.field_name),
        load_vision_config(spec.robot_name),
        tables,
        RobotPose(*spec.robot_xy_yaw),
        np.array(spec.ball_xy_m),
        np.random.default_rng(spec.seed),
        **_initial_guess(spec),
        role=spec.role,
        keep_frames=spec.record is not None,
        frame_rate_hz=spec.frame_rate_hz,
        pushes=spec.push,
        getup_tables=getup_tables if spec.push else None,
    )
    try:
        result = episode.run(spec.time_limit_s)
    finally:
        episode.close()
    if spec.record is not None:
        from gaitlab.present.rerun.episode import record_episode

        record_episode(episode, result, Path(spec.record))
    truth, ball = episode.truth()
    return EpisodeSummary(
        spec.index,
        spec.robot_xy_yaw,
        spec.ball_xy_m,
        result.outcome,
        result.time_s,
        time.perf_counter() - started,
        result.tables,
        result.kicks,
        len(result.steps),
        (truth.x_m, truth.y_m, truth.yaw_rad),
        (float(ball[0]), float(ball[1])),
        result.steps[-1].position_error_m,
        spec.record,
        list(episode.ball_detections),
        [
            (step.ended_s, step.decision.table or "", step.position_error_m, step.heading_error_rad)
            for step in result.steps
        ],
        dict(episode.wall_s),
        episode.frames_seen,
        list(episode.tracking),
        list(episode.camera_rates_rad_s),
        list(episode.camera_pose_errors),
        [(event.time_s, event.what, event.detail) for event in episode.events],
    )


def _initial_guess(spec: EpisodeSpec) -> dict[str, Any]:
    """Keyword arguments of `SimulatedEpisode` for the localization's start."""
    if spec.pose_error is None:
        return {}
    from runtime.soccer.field import RobotPose

    x, y, yaw = spec.robot_xy_yaw
    dx, dy, dyaw = spec.pose_error
    return {
        "initial_guess": RobotPose(x + dx, y + dy, yaw + dyaw),
        "initial_std_m": WRONG_GUESS_STD_M,
        "initial_std_rad": WRONG_GUESS_STD_RAD,
    }


def episode_specs(
    count: int,
    seed: int,
    time_limit_s: float,
    role: Literal["attacker", "defender"],
    robot_name: str,
    field_name: str,
    tables: dict[str, Path],
    record: Path | None,
    pose_error: tuple[float, float, float] | None = None,
    frame_rate_hz: float = 0.0,
    push: bool = False,
    getup_tables: dict[str, Path] | None = None,
    robots: int = 1,
    opponents: int = 0,
) -> list[EpisodeSpec]:
    """`count` episodes from `runtime.sim.episode.random_starts(seed)`; the first is recorded if `record`.
    With `robots` > 1 the team-mates start at seeded random places (`mate_starts`), the first robot
    where it would start alone; `opponents` at seeded random places in the half they defend
    (`opponent_starts`)."""
    from runtime.sim.episode import random_starts
    from runtime.sim.team_episode import mate_starts, opponent_starts
    from runtime.soccer.field import load_field

    field_description = load_field(field_name)
    starts = random_starts(field_description, count, seed)
    mates = [
        mate_starts(field_description, robot, ball, robots - 1, seed * 1000 + index)
        for index, (robot, ball) in enumerate(starts)
    ]
    others = [
        opponent_starts(field_description, [robot, *team], ball, opponents, seed * 1000 + index)
        for (robot, ball), team, index in zip(starts, mates, range(count), strict=True)
    ]
    return [
        EpisodeSpec(
            index,
            (robot.x_m, robot.y_m, robot.yaw_rad),
            (float(ball[0]), float(ball[1])),
            seed * 1000 + index,
            time_limit_s,
            role,
            robot_name,
            field_name,
            {name: str(path) for name, path in tables.items()},
            str(record) if record is not None and index == 0 else None,
            pose_error,
            frame_rate_hz,
            push,
            {name: str(path) for name, path in (getup_tables or {}).items()},
            tuple((mate.x_m, mate.y_m, mate.yaw_rad) for mate in mates[index]),
            tuple((other.x_m, other.y_m, other.yaw_rad) for other in others[index]),
        )
        for index, (robot, ball) in enumerate(starts)
    ]


def run_episodes(
    specs: list[EpisodeSpec],
    jobs: int,
    progress: Callable[[EpisodeSummary], None] | None = None,
    executor: Executor | None = None,
) -> list[EpisodeSummary]:
    """Run `specs` (default: on `jobs` fresh worker processes); `progress` sees each episode as it ends."""
    os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering; must precede the first mujoco import

    def finished(_done: int, _total: int, summary: EpisodeSummary) -> None:
        if progress is not None:
            progress(summary)

    return run_all(executor or LocalExecutor(max(1, jobs), "spawn"), run_episode, specs, finished)


def validate_tables(tables: dict[str, Path], robot_name: str) -> None:
    """Read and check every table against the robot before any episode starts (InputError: exit 2)."""
    from runtime.robot.model import load_robot
    from runtime.table import read_table
    from runtime.table_validation import validate_table

    robot = load_robot(robot_name)
    for path in tables.values():
        validate_table(read_table(path), robot, path, robot.control_period_s)
