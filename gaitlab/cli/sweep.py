"""`gaitlab sweep SPEC.yaml --out DIR`: every variant of a gait checked and exported, a results table
and a summary page; exit 1 when no variant passes, 2 for bad input."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from gaitlab.cli.common import Subcommands, add_executor_arguments, add_jobs_argument, executor_from
from gaitlab.cli.exit_codes import EXIT_CHECK_FAILED, EXIT_OK


def register(commands: Subcommands) -> None:
    sweep = commands.add_parser(
        "sweep", help="check and export every variant of a gait over a grid or random draws of its variables"
    )
    sweep.add_argument("spec", type=Path, metavar="SPEC.yaml", help="the sweep spec (docs/sweeps.md)")
    sweep.add_argument("--out", type=Path, required=True, help="folder of the results (created)")
    sweep.add_argument(
        "--resume",
        action="store_true",
        help="finish a sweep in --out: run only the variants not yet recorded",
    )
    add_jobs_argument(sweep, "variants run in parallel (worker processes)", 1)
    add_executor_arguments(sweep)
    sweep.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=sys.stderr.isatty(),
        help="progress bar on stderr",
    )
    sweep.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gaitlab.cli.progress import ProgressBar
    from gaitlab.sweep.run import prepare, run_sweep
    from gaitlab.sweep.spec import load_sweep

    sweep = load_sweep(args.spec)
    executor = executor_from(args)
    done_before = len(prepare(sweep, args.out, args.resume).records) if args.resume else 0
    bar = ProgressBar(skipped=done_before)

    def show(done: int, total: int, record: dict[str, object]) -> None:
        if args.progress:
            bar.show(done, total, f"{record['variant']} {record['status']}")

    records = run_sweep(sweep, args.out, executor, args.resume, show)
    passed = sum(r["status"] == "pass" for r in records)
    errors = sum(r["status"] == "error" for r in records)
    print(
        f"{len(records)} variant(s) of {sweep.gait_name}: {passed} pass, {len(records) - passed - errors} fail a check, "
        f"{errors} refused or failed; {args.out / 'index.html'}"
    )
    return EXIT_OK if passed else EXIT_CHECK_FAILED
