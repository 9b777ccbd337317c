"""`gaitlab report PATH... --out DIR`: a static HTML page per gait (plots, checks, MuJoCo playback)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from gaitlab.cli.common import (
    DISTANCE_M,
    Subcommands,
    add_executor_arguments,
    add_jobs_argument,
    executor_from,
)
from gaitlab.cli.exit_codes import EXIT_CHECK_FAILED, EXIT_OK

if TYPE_CHECKING:
    from gaitlab.present.report.build import GaitSummary


def register(commands: Subcommands) -> None:
    report = commands.add_parser("report", help="static HTML report per gait: plots, checks, MuJoCo playback")
    report.add_argument("paths", nargs="+", type=Path, metavar="PATH", help="phase files or folders of them")
    report.add_argument(
        "--out", type=Path, required=True, help="report folder: index.html and one page per gait"
    )
    report.add_argument(
        "--simulate",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="also play every table in MuJoCo",
    )
    add_jobs_argument(report, "gaits reported in parallel (worker processes)", 1)
    add_executor_arguments(report)
    report.add_argument(
        "--required-margin", type=DISTANCE_M, help="static margin every gait must keep [m] (overrides files)"
    )
    report.add_argument(
        "--robustness",
        type=Path,
        action="append",
        default=[],
        metavar="FILE",
        help="a `gaitlab robustness --json` file (repeatable): the pages of its tables' gaits show its sweeps",
    )
    report.set_defaults(run=run)


def _line(summary: GaitSummary) -> None:
    text = f"{summary.gait}: checks {'pass' if summary.checks_passed else 'FAIL'}"
    if summary.simulation_refused:
        text += ", not played (table refused)"
    elif summary.simulation is not None:
        sim = summary.simulation
        walked = "?" if sim.distance_m is None else f"{sim.distance_m:.3f} m"
        text += f", MuJoCo {walked} of {sim.planned_distance_m:.3f} m" + (" FELL" if sim.fell else "")
    print(f"{text} ({summary.seconds:.1f} s)", file=sys.stderr)


def run(args: argparse.Namespace) -> int:
    """Exit 0 when every gait passes its checks (and, when simulated, plays without a fall, a safety
    event or a refusal), else 1."""
    from gaitlab.present.report.build import write_report

    result = write_report(
        list(args.paths),
        Path(args.out),
        args.simulate,
        args.jobs,
        args.required_margin,
        progress=_line,
        executor=executor_from(args),
        robustness=args.robustness,
    )
    print(f"report of {len(result.gaits)} gait(s): {result.index}")
    return EXIT_OK if result.passed else EXIT_CHECK_FAILED
