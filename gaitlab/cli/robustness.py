"""`gaitlab robustness TABLE... [--perturbation KIND[=VALUES]] [--jobs N] [--json OUT]`: each table
played in MuJoCo under single perturbations swept in magnitude until it falls, open loop and with the
stabilizer (docs/balance.md). Exit 1 when a stabilized sweep misses its bar, 2 for bad input."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from gaitlab.cli.common import Subcommands, add_jobs_argument
from gaitlab.cli.exit_codes import EXIT_CHECK_FAILED, EXIT_OK
from gaitlab.errors import UsageError

if TYPE_CHECKING:
    from gaitlab.robustness import Sweep

MODES = {"both": (False, True), "open-loop": (False,), "stabilized": (True,)}


def register(commands: Subcommands) -> None:
    parser = commands.add_parser(
        "robustness",
        help="sweep perturbations in MuJoCo until the robot falls, open loop vs stabilized",
    )
    parser.add_argument(
        "tables", nargs="+", type=Path, metavar="TABLE", help="joint tables, each swept alone"
    )
    parser.add_argument("--robot", default="tulip")
    parser.add_argument(
        "--perturbation",
        action="append",
        default=[],
        metavar="KIND[=VALUES]",
        help="a kind to sweep, or KIND=V1,V2 to play only those values; 'bar' (default): the issue-14 set; 'all'",
    )
    parser.add_argument(
        "--mode", choices=list(MODES), default="both", help="which controllers (default: both)"
    )
    add_jobs_argument(parser, "sweeps run in parallel (worker processes)", 1)
    parser.add_argument(
        "--json", type=Path, metavar="OUT", help="write every trial as JSON (the report reads it)"
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gaitlab.executor import LocalExecutor
    from gaitlab.files import write_atomically
    from gaitlab.robustness import format_sweeps, parse_perturbations, run_sweeps, sweeps_to_json
    from runtime.balance.loop import BalanceLoop
    from runtime.robot.model import load_robot
    from runtime.table_validation import load_sequence

    kinds = parse_perturbations(args.perturbation)
    if args.jobs < 1:
        raise UsageError(f"--jobs: expected a number of workers >= 1, found {args.jobs}")
    robot = load_robot(args.robot)
    for path in args.tables:  # refuse a bad or foreign table before any worker starts
        load_sequence([path], robot, robot.control_period_s)
    modes = MODES[args.mode]
    if True in modes:
        BalanceLoop.of(robot)  # the robot must have a stabilizer section

    def progress(done: int, total: int, sweep: Sweep) -> None:
        mode = "stabilized" if sweep.stabilized else "open loop"
        print(
            f"  [{done}/{total}] {sweep.table} {sweep.kind} {mode}: holds {sweep.held} ({len(sweep.trials)} runs)",
            file=sys.stderr,
        )

    executor = LocalExecutor(args.jobs)
    sweeps = run_sweeps(args.robot, args.tables, kinds, modes, executor, progress)
    print(format_sweeps(sweeps))
    if args.json is not None:
        write_atomically(args.json, json.dumps(sweeps_to_json(sweeps), indent=1).encode())
        print(f"wrote {args.json}")
    missed = [s for s in sweeps if s.stabilized and s.meets_bar is False]
    return EXIT_CHECK_FAILED if missed else EXIT_OK
