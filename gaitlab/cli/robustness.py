"""`gaitlab robustness TABLE...`: each table played in MuJoCo under perturbations, open loop and with
the stabilizer (docs/balance.md, docs/monte-carlo.md).

Sweeps (default): `[--perturbation KIND[=VALUES]] [--mode both|open-loop|stabilized]`, one
perturbation at a time stepped until the table fails; exit 1 when a stabilized sweep misses its bar.
Monte Carlo: `--trials N --perturbations SET.yaml [--seed S]`, survival rates with 95 % Wilson
intervals (`gaitlab.cli.montecarlo`). Both run on `--executor local|ray` with `--jobs`; 2 for bad input."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from gaitlab.cli.common import Subcommands, add_jobs_argument
from gaitlab.cli.exit_codes import EXIT_CHECK_FAILED, EXIT_OK
from gaitlab.cli.montecarlo import add_monte_carlo_arguments, run_monte_carlo
from gaitlab.errors import UsageError

if TYPE_CHECKING:
    from gaitlab.robustness import Sweep

MODES = {"both": (False, True), "open-loop": (False,), "stabilized": (True,)}


def register(commands: Subcommands) -> None:
    parser = commands.add_parser(
        "robustness",
        help="perturbed MuJoCo playbacks, open loop vs stabilized: sweeps until a fall, or Monte Carlo (--trials)",
    )
    parser.add_argument(
        "tables", nargs="+", type=Path, metavar="TABLE", help="joint tables, each played alone"
    )
    parser.add_argument("--robot", help="robot name or folder (default: the one the tables were made for)")
    parser.add_argument(
        "--perturbation",
        action="append",
        default=[],
        metavar="KIND[=VALUES]",
        help="sweeps: a kind to sweep, or KIND=V1,V2 to play only those values (the kind's unit); "
        "'bar' (default): the balance acceptance set (docs/balance.md); 'all'",
    )
    parser.add_argument(
        "--mode", choices=list(MODES), default="both", help="sweeps: which controllers (default: both)"
    )
    add_jobs_argument(parser, "worker processes (--executor local)", 1)
    parser.add_argument(
        "--json", type=Path, metavar="OUT", help="write every sweep point (or survival row) as JSON"
    )
    add_monte_carlo_arguments(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gaitlab import strict_json
    from gaitlab.cli.common import executor_from
    from gaitlab.files import write_atomically
    from gaitlab.robustness import SweepTask, format_sweeps, parse_perturbations, run_sweeps, table_labels
    from gaitlab.robustness_files import sweeps_to_json
    from runtime.balance.loop import check_playable
    from runtime.robot.model import load_robot
    from runtime.table_validation import load_sequence, robot_of_tables

    if args.jobs < 1:
        raise UsageError(f"--jobs: expected a number of workers >= 1, found {args.jobs}")
    kinds = parse_perturbations(args.perturbation)
    robot_name = str(args.robot or robot_of_tables(args.tables))
    robot = load_robot(robot_name)
    tables = [load_sequence([path], robot, robot.control_period_s)[0] for path in args.tables]
    if args.trials:
        return run_monte_carlo(args, args.tables)
    modes = MODES[args.mode]
    if True in modes:  # refuse what the stabilizer cannot play before any worker starts
        check_playable(robot, tables)
    gaits = [str(table.metadata["gait"]) for table in tables]
    per_table = [
        (k, None if v is None else tuple(v), stabilized) for k, v in kinds.items() for stabilized in modes
    ]
    tasks = [
        SweepTask(robot_name, gait, path.read_bytes(), kind, stabilized, values)
        for path, gait in zip(args.tables, gaits, strict=True)
        for kind, values, stabilized in per_table
    ]

    def progress(done: int, total: int, sweep: Sweep) -> None:
        mode = "stabilized" if sweep.stabilized else "open loop"
        print(f"  [{done}/{total}] {sweep.table} {sweep.kind} {mode}: holds {sweep.held}", file=sys.stderr)

    sweeps = run_sweeps(executor_from(args, "spawn"), tasks, progress)
    labels = table_labels(args.tables, gaits)  # tasks go table by table, len(per_table) each
    n = len(per_table)
    print(format_sweeps([(label, sweeps[i * n : (i + 1) * n]) for i, label in enumerate(labels)]), end="")
    if args.json is not None:
        write_atomically(args.json, (strict_json.dumps(sweeps_to_json(sweeps), indent=1) + "\n").encode())
        print(f"wrote {args.json}")
    missed = [s for s in sweeps if s.stabilized and s.meets_bar is False]
    return EXIT_CHECK_FAILED if missed else EXIT_OK
