"""`gaitlab gaits init ROBOT --out DIR`: the shipped behaviours scaled to a robot, each checked."""

from __future__ import annotations

import argparse
from pathlib import Path

from gaitlab.cli.common import Subcommands, add_jobs_argument
from gaitlab.cli.exit_codes import EXIT_CHECK_FAILED, EXIT_OK


def register(commands: Subcommands) -> None:
    gaits = commands.add_parser("gaits", help="gait files for a robot").add_subparsers(
        dest="gaits_command", required=True
    )
    init = gaits.add_parser(
        "init", help="the shipped behaviours scaled to a robot's legs, feet and hips, each checked"
    )
    init.add_argument("robot", help="robot name or robot folder")
    init.add_argument("--out", type=Path, required=True, help="folder to write the phase files into")
    init.add_argument("--force", action="store_true", help="overwrite existing files")
    add_jobs_argument(init, "gaits checked in parallel (worker processes)", 1)
    init.set_defaults(run=run_init)


def run_init(args: argparse.Namespace) -> int:
    from gaitlab.gaits_init import gaits_init

    results = gaits_init(args.robot, args.out, args.force, args.jobs)
    for result in results:
        failures = result.failures()
        print(f"{'ok  ' if not failures else 'FAIL'} {result.path}")
        for failure in failures:
            print(f"       {failure}")
    failed = sum(1 for r in results if r.failures())
    print(f"{len(results) - failed} of {len(results)} behaviours pass gaitlab check")
    return EXIT_CHECK_FAILED if failed else EXIT_OK
