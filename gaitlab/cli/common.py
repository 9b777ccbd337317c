"""Arguments and steps shared by several commands."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, TypeAlias

from gaitlab.cli.exit_codes import EXIT_BAD_INPUT, EXIT_CHECK_FAILED, EXIT_OK

if TYPE_CHECKING:
    from gaitlab.checks.result import GaitReport

Subcommands: TypeAlias = "argparse._SubParsersAction[argparse.ArgumentParser]"
"""The type of the `commands` object each module's `register` adds its parser to."""


def number(
    what: str, minimum: float = -math.inf, above: bool = False, infinite: bool = False
) -> Callable[[str], float]:
    """An argparse type: a float at least `minimum` (greater than it with `above`), finite unless
    `infinite` (then "inf" is accepted, and means off); NaN never. `what` names it in the error
    (argparse prints it and exits 2)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, found {text!r}") from None
        allowed = (value > minimum if above else value >= minimum) and (infinite or math.isfinite(value))
        if math.isnan(value) or not allowed:
            raise argparse.ArgumentTypeError(f"expected {what}, found {text}")
        return value

    return parse


DISTANCE_M = number("a finite distance >= 0 [m]", 0.0)
DURATION_S = number("a finite duration > 0 [s]", 0.0, above=True)


def add_batch_arguments(parser: argparse.ArgumentParser) -> None:
    """PATH..., --jobs, --required-margin and --progress: what check and export share."""
    parser.add_argument("paths", nargs="+", type=Path, metavar="PATH", help="phase files or folders of them")
    add_jobs_argument(parser, "gaits analysed in parallel (worker processes)", 1)
    parser.add_argument(
        "--required-margin", type=DISTANCE_M, help="static margin every gait must keep [m] (overrides files)"
    )
    parser.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=sys.stderr.isatty(),
        help="progress bar on stderr",
    )


def add_jobs_argument(parser: argparse.ArgumentParser, help_text: str, default: int) -> None:
    parser.add_argument("--jobs", type=int, default=default, help=f"{help_text} (default: {default})")


def export_or_check(
    args: argparse.Namespace, formats: tuple[str, ...], out_dir: Path
) -> tuple[list[GaitReport], int]:
    """Analyse and check every gait (and write `formats` to `out_dir`): the reports and the exit code."""
    from gaitlab.export import ExportResult, export_all, gait_files, print_progress

    sources = gait_files(args.paths)
    progress = print_progress if args.progress else None
    results = export_all(sources, out_dir, formats, args.jobs, args.required_margin, progress)
    bad = [r for r in results if not isinstance(r, ExportResult)]
    for error in bad:
        print(f"gaitlab: error: {error}", file=sys.stderr)
    reports = [r.report for r in results if isinstance(r, ExportResult)]
    code = EXIT_BAD_INPUT if bad else EXIT_OK if all(r.passed for r in reports) else EXIT_CHECK_FAILED
    return reports, code
