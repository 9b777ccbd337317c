"""`gaitlab check PATH... [--format text|json|junit] [--simulate [--trials N --perturbations FILE]]`:
every check of every gait (phase files, or joint tables by the checks they carry), with `--simulate`
also played in MuJoCo; exit 1 if one fails."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from gaitlab.cli.common import Subcommands, add_batch_arguments, export_or_check
from gaitlab.errors import UsageError

if TYPE_CHECKING:
    from gaitlab.checks.simulation import SurvivalRequirement


def register(commands: Subcommands) -> None:
    check = commands.add_parser(
        "check", help="verify gaits: stability margins, limits, torques, clearance, IK"
    )
    add_batch_arguments(check)
    check.add_argument("--format", choices=["text", "json", "junit"], default="text")
    check.add_argument("--output", type=Path, help="write the report to this file")
    check.add_argument(
        "--simulate",
        action="store_true",
        help="also play every table in MuJoCo: no fall, displacement and heading within 5 %% of the plan",
    )
    check.add_argument(
        "--trials", type=int, default=0, help="with --simulate: perturbed MuJoCo trials per gait"
    )
    check.add_argument("--perturbations", type=Path, help="with --trials: the perturbation set file")
    check.add_argument("--seed", type=int, default=1, help="with --trials: seed of the draws (default: 1)")
    check.add_argument(
        "--required-survival",
        type=float,
        default=0.9,
        help="with --trials: fraction of trials a gait must survive (default: 0.9)",
    )
    check.set_defaults(run=run)


def _survival(args: argparse.Namespace) -> SurvivalRequirement | None:
    """The survival requirement of --trials, validated (the perturbation set is loaded to check it)."""
    if args.trials == 0:
        if args.perturbations is not None:
            raise UsageError("--perturbations: only with --trials N")
        return None
    from gaitlab.checks.simulation import SurvivalRequirement
    from gaitlab.export import read_source
    from gaitlab.robustness import MAX_TRIALS, perturbation_set

    if not args.simulate:
        raise UsageError("--trials: only with --simulate")
    if not 1 <= args.trials <= MAX_TRIALS:
        raise UsageError(f"--trials: expected 1 to {MAX_TRIALS}, found {args.trials}")
    if args.perturbations is None:
        raise UsageError("--trials: name the perturbation set with --perturbations FILE")
    if not 0 < args.required_survival <= 1:
        raise UsageError(
            f"--required-survival: expected a fraction in (0, 1], found {args.required_survival}"
        )
    path = args.perturbations.resolve()
    text = read_source(path)
    perturbation_set(str(path), text=text)
    return SurvivalRequirement(str(path), text, args.trials, args.seed, args.required_survival)


def run(args: argparse.Namespace) -> int:
    from gaitlab.checks.formats import format_reports

    args.survival = _survival(args)
    reports, code = export_or_check(args, (), Path("."))
    text = format_reports(reports, args.format)
    if args.output is None:
        sys.stdout.write(text)
    else:
        from gaitlab.files import write_atomically

        write_atomically(args.output, text.encode())
    return code
