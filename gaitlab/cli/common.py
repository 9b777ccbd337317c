"""Arguments and steps shared by several commands."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, TypeAlias

from gaitlab.cli.exit_codes import EXIT_BAD_INPUT, EXIT_CHECK_FAILED, EXIT_OK
from gaitlab.errors import UsageError

if TYPE_CHECKING:
    from gaitlab.checks.result import GaitReport
    from gaitlab.executor import Executor, Progress, StartMethod
    from gaitlab.export import ExportResult
    from runtime.errors import InputError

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
    """PATH..., --jobs, --executor, --address, --required-margin and --progress: what check and export share."""
    parser.add_argument("paths", nargs="+", type=Path, metavar="PATH", help="phase files or folders of them")
    add_jobs_argument(parser, "gaits analysed in parallel (worker processes)", 1)
    add_executor_arguments(parser)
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


def add_executor_arguments(parser: argparse.ArgumentParser) -> None:
    """--executor local|ray and --address: where a fan-out command runs its tasks (docs/distributed.md)."""
    parser.add_argument(
        "--executor",
        choices=["local", "ray"],
        default="local",
        help="local: --jobs worker processes here (default); ray: every CPU of a Ray cluster",
    )
    parser.add_argument(
        "--address",
        help="with --executor ray: auto (the cluster `ray start` runs here, or $RAY_ADDRESS; the default), "
        "HOST:PORT of a head node, or local (a private instance with --jobs CPUs)",
    )


def executor_from(args: argparse.Namespace, start_method: StartMethod = "fork") -> Executor:
    """The executor `--executor`, `--address` and `--jobs` ask for."""
    from gaitlab.executor import LocalExecutor

    if args.executor == "local":
        if args.address is not None:
            raise UsageError("--address: only with --executor ray")
        return LocalExecutor(args.jobs, start_method)
    from gaitlab.distributed import AUTO, LOCAL, RayExecutor, connect

    executor = RayExecutor(args.address or AUTO, args.jobs if args.address == LOCAL else None)
    connect(executor.address, executor.cpus)  # an unreachable cluster is refused before anything is written
    return executor


def export_or_check(
    args: argparse.Namespace, formats: tuple[str, ...], out_dir: Path
) -> tuple[list[GaitReport], int]:
    """Analyse and check every gait (and write `formats` to `out_dir`): the reports and the exit code."""
    from gaitlab.export import ExportResult, export_all, gait_files

    sources = gait_files(args.paths)
    executor = executor_from(args)
    simulate = (getattr(args, "simulate", False), getattr(args, "survival", None))
    results = export_all(
        sources,
        out_dir,
        formats,
        args.jobs,
        args.required_margin,
        export_progress(args.progress),
        executor,
        simulate,
    )
    bad = [r for r in results if not isinstance(r, ExportResult)]
    for error in bad:
        print(f"gaitlab: error: {error}", file=sys.stderr)
    reports = [r.report for r in results if isinstance(r, ExportResult)]
    code = EXIT_BAD_INPUT if bad else EXIT_OK if all(r.passed for r in reports) else EXIT_CHECK_FAILED
    return reports, code


def export_progress(enabled: bool) -> Progress[ExportResult | InputError] | None:
    """The progress line of an export or check batch (None when `enabled` is false)."""
    if not enabled:
        return None
    from gaitlab.cli.progress import ProgressBar
    from gaitlab.export import progress_label

    bar = ProgressBar()
    return lambda done, total, result: bar.show(done, total, progress_label(result))
