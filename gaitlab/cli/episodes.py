"""`gaitlab episodes`: the dribble-and-kick challenge in MuJoCo from random starts; exit 1 on a fall
or an own goal (docs/soccer.md)."""

from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Literal

from gaitlab.cli.common import (
    DURATION_S,
    Subcommands,
    add_executor_arguments,
    add_jobs_argument,
    executor_from,
    number,
)
from gaitlab.cli.exit_codes import EXIT_CHECK_FAILED, EXIT_OK
from gaitlab.errors import UsageError

if TYPE_CHECKING:
    from gaitlab.episodes import EpisodeSummary
    from gaitlab.executor import Executor

MAX_TEAM = 4
"""Most robots `--robots` takes (an adult-size team; measured with 2)."""
MAX_OPPONENTS = 2
"""Most robots `--opponents` takes (measured with 1)."""
DETECTION_RANGES_M = ((0.0, 1.0), (1.0, 2.0), (2.0, 4.0), (4.0, math.inf))
"""Ranges of the ball-detection summary [m]."""


def register(commands: Subcommands) -> None:
    episodes = commands.add_parser(
        "episodes",
        help="soccer episodes in MuJoCo from random starts: vision, localization and strategy pick the tables",
    )
    episodes.add_argument(
        "--tables",
        type=Path,
        default=Path("build/tables"),
        help="folder of exported (and retimed) tables (default: build/tables)",
    )
    episodes.add_argument(
        "--count", type=int, default=10, help="episodes, each from its own random start (default: 10)"
    )
    episodes.add_argument("--seed", type=int, default=1, help="seed of the starts and the noise (default: 1)")
    episodes.add_argument(
        "--time-limit", type=DURATION_S, default=900.0, help="simulated time per episode [s] (default: 900)"
    )
    episodes.add_argument(
        "--role", choices=["attacker", "defender"], default="attacker", help="strategy (default: attacker)"
    )
    add_jobs_argument(episodes, "episodes run in parallel (worker processes)", 2)
    add_executor_arguments(episodes)
    episodes.add_argument(
        "--record", type=Path, metavar="OUT.rrd", help="rerun recording of the first episode"
    )
    episodes.add_argument("--json", type=Path, metavar="OUT.json", help="write every episode's figures here")
    episodes.add_argument(
        "--pose-error",
        type=number("a finite number"),
        nargs=3,
        metavar=("DX", "DY", "DYAW_DEG"),
        help="start the localization this far off the true start [m, m, deg] (default: at the start)",
    )
    episodes.add_argument(
        "--frame-rate",
        type=number("a finite number of 0 or more", minimum=0.0),
        default=0.0,
        metavar="HZ",
        help="frames while the tables play, with their planned motion as odometry between frames "
        "(vision while walking); 0: only after every decision (default: 0)",
    )
    episodes.add_argument(
        "--push",
        action="store_true",
        help="push the robot (every robot of a team) over at random; it gets up with the get-up tables in --tables and plays on "
        "(docs/getup.md)",
    )
    episodes.add_argument(
        "--robots",
        type=int,
        default=1,
        metavar="N",
        help=f"robots of one team in one scene, 1 to {MAX_TEAM}: robot 0 starts where it would alone, the "
        "others at random; roles by time to the ball, team messages over loopback UDP (default: 1)",
    )
    episodes.add_argument(
        "--opponents",
        type=int,
        default=0,
        metavar="N",
        help=f"robots of the other side in the scene, 0 to {MAX_OPPONENTS}: moving obstacles that block the "
        "way to the goal the team attacks (never kick), colliding physically; the team keeps clear of "
        "them (default: 0)",
    )
    episodes.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    pose_error = None
    if args.pose_error is not None:
        dx, dy, dyaw_deg = args.pose_error
        pose_error = (dx, dy, math.radians(dyaw_deg))
    return run_episodes(
        args.tables,
        args.count,
        args.seed,
        args.time_limit,
        args.role,
        args.jobs,
        args.record,
        args.json,
        pose_error,
        executor=executor_from(args, "spawn"),
        frame_rate_hz=args.frame_rate,
        push=args.push,
        robots=args.robots,
        opponents=args.opponents,
    )


def run_episodes(
    tables_folder: Path,
    count: int,
    seed: int,
    time_limit_s: float,
    role: Literal["attacker", "defender"],
    jobs: int,
    record: Path | None,
    json_out: Path | None,
    pose_error: tuple[float, float, float] | None = None,
    robot_name: str = "tulip",
    field_name: str = "robocup_2012_adult",
    executor: Executor | None = None,
    frame_rate_hz: float = 0.0,
    push: bool = False,
    robots: int = 1,
    opponents: int = 0,
) -> int:
    """Run the episodes, print each as it ends and the score; write `json_out`. Exit 1 on a fall or an
    own goal."""
    from gaitlab.episodes import episode_specs, find_getup_tables, find_tables, run_episodes, validate_tables

    if count < 1:
        raise UsageError(f"--count must be at least 1, found {count}")
    if not 0 < time_limit_s < math.inf:
        raise UsageError(f"--time-limit must be positive, found {time_limit_s}")
    if not 1 <= robots <= MAX_TEAM:
        raise UsageError(f"--robots must be 1 to {MAX_TEAM}, found {robots}")
    if not 0 <= opponents <= MAX_OPPONENTS:
        raise UsageError(f"--opponents must be 0 to {MAX_OPPONENTS}, found {opponents}")
    if (robots > 1 or opponents) and (role != "attacker" or pose_error is not None):
        raise UsageError(
            "--role and --pose-error are for one robot: a team's robots take their roles themselves"
        )
    tables = find_tables(tables_folder)
    validate_tables(tables, robot_name)
    getup_tables: dict[str, Path] = {}
    if push:
        getup_tables, refused = find_getup_tables(tables_folder, robot_name)
        for name, why in refused.items():
            print(f"get-up table {name} refused: {why}", file=sys.stderr)
    specs = episode_specs(
        count,
        seed,
        time_limit_s,
        role,
        robot_name,
        field_name,
        tables,
        record,
        pose_error,
        frame_rate_hz,
        push,
        getup_tables,
        robots,
        opponents,
    )
    players = f"team-of-{robots}" if robots > 1 or opponents else role
    players += f" against {opponents} opponent(s)" if opponents else ""
    print(
        f"{count} {players} episode(s) in MuJoCo, up to {time_limit_s:.0f} s each, {jobs} worker(s); tables from {tables_folder}/",
        flush=True,
    )
    started = time.perf_counter()
    summaries = run_episodes(
        specs, jobs, progress=lambda summary: print(summary.line(), flush=True), executor=executor
    )
    wall = time.perf_counter() - started
    _print_score(summaries, count, time_limit_s, wall, jobs)
    if json_out is not None:
        from gaitlab import strict_json
        from gaitlab.files import write_atomically

        document = {"episodes": [asdict(s) for s in summaries], "wall_s": wall}
        write_atomically(json_out, (strict_json.dumps(document, indent=1) + "\n").encode())
    falls = sum(map(_fell, summaries))
    own_goals = sum(s.outcome == "own_goal" for s in summaries)
    return EXIT_CHECK_FAILED if falls or own_goals else EXIT_OK


def _fell(summary: EpisodeSummary) -> bool:
    """Whether the robot fell and stayed down, or a robot of the team stayed down or fell without a
    push before it (`TeamSummary.failed`)."""
    return summary.outcome == "fell" or (summary.team is not None and summary.team.failed)


def _print_score(
    summaries: list[EpisodeSummary], count: int, time_limit_s: float, wall_s: float, jobs: int
) -> None:
    goals = [s for s in summaries if s.outcome == "goal"]
    falls = sum(map(_fell, summaries))
    own_goals = sum(s.outcome == "own_goal" for s in summaries)
    simulated = sum(s.time_s for s in summaries)
    print(
        f"scored {len(goals)} of {count} within {time_limit_s:.0f} s"
        + (f" (goal times {', '.join(f'{s.time_s:.0f}' for s in goals)} s)" if goals else "")
        + f"; falls {falls}, own goals {own_goals}; {simulated:.0f} s simulated in {wall_s:.0f} s wall "
        f"({simulated / wall_s:.1f}x real time with {jobs} worker(s))"
    )
    seen = [d for s in summaries for d in s.ball_detections]
    for near_m, far_m in DETECTION_RANGES_M:
        errors = sorted(e for distance, e, used in seen if used and near_m <= distance < far_m)
        refused = sum(not used and near_m <= distance < far_m for distance, _, used in seen)
        if errors:
            print(
                f"  ball used at {near_m:.0f}-{far_m:.0f} m: {len(errors)} times, ground point off by "
                f"{100 * errors[len(errors) // 2]:.1f} cm (median), {100 * errors[-1]:.1f} cm (worst); "
                f"{refused} partly hidden detection(s) refused"
            )
    _print_tracking(summaries)
    pushed = [s for s in summaries if s.events]
    if pushed:
        fallen = [s for s in pushed if s.falls]
        print(
            f"  pushes: {sum(w == 'push' for s in pushed for _, w, _ in s.events)}, falls {sum(s.falls for s in pushed)}, "
            f"got up {sum(s.got_up for s in pushed)}; fell at least once and still scored: "
            f"{sum(s.outcome == 'goal' for s in fallen)} of {len(fallen)}"
        )
    _print_team(summaries)
    for summary in summaries:
        if summary.record:
            print(f"wrote {summary.record} (open with: rerun {summary.record})")
    sys.stdout.flush()


def _print_tracking(summaries: list[EpisodeSummary]) -> None:
    """The estimates against the truth every 0.1 s of every episode: median and 95th percentile."""
    import numpy as np

    rows = np.array([row for s in summaries for row in s.tracking], dtype=float).reshape(-1, 4)
    if not len(rows):
        return
    ball = rows[:, 3][np.isfinite(rows[:, 3])]
    position, heading = np.percentile(rows[:, 1], [50, 95]), np.degrees(np.percentile(rows[:, 2], [50, 95]))
    line = (
        f"  estimates against the truth every 0.1 s: position {100 * position[0]:.1f} / {100 * position[1]:.1f} cm, "
        f"heading {heading[0]:.1f} / {heading[1]:.1f} deg"
    )
    if len(ball):
        ball_cm = 100 * np.percentile(ball, [50, 95])
        line += f", ball {ball_cm[0]:.1f} / {ball_cm[1]:.1f} cm"
    print(line + " (median / 95 %)")


def _print_team(summaries: list[EpisodeSummary]) -> None:
    """Team episodes: median time to goal, role changes, contacts between robots and falls after them."""
    teams = [s.team for s in summaries if s.team is not None]
    if not teams:
        return
    falls = [fall for team in teams for fall in team.falls]
    causes = sorted({fall.cause for fall in falls})
    by_cause = ", ".join(f"{cause}: {sum(f.cause == cause for f in falls)}" for cause in causes)
    goals = sorted(s.time_s for s in summaries if s.outcome == "goal")
    median = (
        f"{goals[len(goals) // 2] if len(goals) % 2 else sum(goals[len(goals) // 2 - 1 : len(goals) // 2 + 1]) / 2:.0f} s"
        if goals
        else "-"
    )
    print(
        f"  team: median time to goal {median}; {sum(len(t.role_changes) for t in teams)} role changes, "
        f"{sum(len(t.contacts) for t in teams)} contacts between robots, {len(falls)} falls"
        + (f" ({by_cause}; {sum(f.stood_up for f in falls)} got up)" if falls else "")
    )
