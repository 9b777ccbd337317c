"""`gaitlab getup --tables DIR`: get-up trials in MuJoCo from random lying poses (docs/getup.md); exit 1
when fewer than `--required` stand up within `--time-limit`."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from gaitlab.cli.common import Subcommands, add_jobs_argument, number
from gaitlab.cli.exit_codes import EXIT_CHECK_FAILED, EXIT_OK


def register(commands: Subcommands) -> None:
    getup = commands.add_parser(
        "getup", help="get-up trials in MuJoCo from random lying poses (face down, face up, sides)"
    )
    getup.add_argument("--tables", type=Path, required=True, help="folder with the exported get-up tables")
    getup.add_argument("--robot", default="tulip", help="robot name or folder (default: tulip)")
    getup.add_argument("--count", type=int, default=20, help="number of trials (default: 20)")
    getup.add_argument("--seed", type=int, default=0, help="seed of the first trial's pose (default: 0)")
    getup.add_argument(
        "--time-limit",
        type=number("a time limit > 0 [s]", 0.0, above=True),
        default=15.0,
        help="seconds to stand up (default: 15)",
    )
    getup.add_argument("--required", type=int, default=18, help="trials that must stand up (default: 18)")
    add_jobs_argument(getup, "trials run in parallel", 1)
    getup.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gaitlab.executor import LocalExecutor
    from gaitlab.getup_trials import TrialTask, get_up_tables, trial_of
    from runtime.robot.model import load_robot

    robot = load_robot(args.robot)
    _, refused = get_up_tables(robot, args.tables)
    for name, why in refused.items():
        print(f"refused {name}: {why}")
    tasks = [
        TrialTask(robot.folder, args.tables, index, args.seed, args.time_limit) for index in range(args.count)
    ]
    found = dict(LocalExecutor(args.jobs).map_unordered(trial_of, tasks))
    trials = [found[index] for index in range(len(tasks))]
    stood = 0
    worst_asked = 0.0
    print(
        f"{'trial':>5s} {'start':10s} {'stood':5s} {'time [s]':>8s} {'τ sent':>7s} {'τ asked':>7s}  why / events"
    )
    for trial in trials:
        run = trial.run
        stood += run.stood
        worst_asked = max(worst_asked, run.torque_asked_peak_ratio)
        time_text = f"{run.time_to_stand_s:8.2f}" if run.time_to_stand_s is not None else "       -"
        steps = " → ".join(event.what for event in run.events)
        print(
            f"{trial.index:5d} {trial.start.name.lower():10s} {'yes' if run.stood else 'NO':5s} {time_text} "
            f"{run.torque_peak_ratio:7.2f} {run.torque_asked_peak_ratio:7.2f}  "
            f"{'' if run.stood else run.why + ' | '}{steps}"
        )
    ok = stood >= args.required
    print(
        f"{stood} of {len(trials)} stood up within {args.time_limit:g} s (required {args.required}); "
        f"largest torque asked {worst_asked:.2f} of a motor limit"
        + ("" if math.isfinite(worst_asked) else " (non-finite)")
    )
    return EXIT_OK if ok else EXIT_CHECK_FAILED
