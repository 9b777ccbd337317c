"""The Monte Carlo mode of `gaitlab robustness TABLE... --trials N --seed S --perturbations SET.yaml`:
survival rate with a 95 % Wilson interval per gait and per perturbation, the trials on any executor.

`gaitlab robustness` itself (the single-perturbation sweeps) adds these arguments with
`add_monte_carlo_arguments` and hands over to `run_monte_carlo` when `--trials` is given."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING

from gaitlab.cli.common import add_executor_arguments, executor_from
from gaitlab.cli.exit_codes import EXIT_OK
from gaitlab.errors import UsageError

if TYPE_CHECKING:
    from gaitlab.robustness import Survival


def add_monte_carlo_arguments(parser: argparse.ArgumentParser) -> None:
    """--trials, --seed, --perturbations, --chunk and the executor's arguments (with --jobs)."""
    parser.add_argument(
        "--trials", type=int, default=0, help="Monte Carlo: perturbed MuJoCo playbacks per table"
    )
    parser.add_argument("--seed", type=int, default=1, help="Monte Carlo: seed of the draws (default: 1)")
    parser.add_argument("--perturbations", type=Path, help="Monte Carlo: the perturbation set file")
    parser.add_argument(
        "--chunk", type=int, help="Monte Carlo: trials per task (default: spread over twice the workers)"
    )
    add_executor_arguments(parser)


def format_survival(rows: list[Survival], trials: int, set_name: str, seed: int) -> str:
    """A table per gait: survived/trials, rate and its 95 % Wilson interval per perturbation."""
    lines = []
    for gait in dict.fromkeys(row.gait for row in rows):
        lines.append(f"{gait}: {trials} trials of '{set_name}' (seed {seed})")
        lines.append(f"  {'perturbation':24s} {'survived':>9s} {'rate':>6s}  95 % Wilson interval")
        for row in (r for r in rows if r.gait == gait):
            low, high = row.interval
            lines.append(
                f"  {row.perturbation:24s} {row.survived:>4d}/{row.trials:<4d} {100 * row.rate:5.0f} %  "
                f"[{100 * low:.0f}, {100 * high:.0f}] %"
            )
    return "\n".join(lines) + "\n"


def run_monte_carlo(args: argparse.Namespace, table_paths: list[Path]) -> int:
    """Draw the trials, play them on the executor, print the survival table (and write --json)."""
    from gaitlab.robustness import MAX_TRIALS, batches, draw_trials, perturbation_set, run_trials, survival
    from runtime.table import read_table

    if not 1 <= args.trials <= MAX_TRIALS:
        raise UsageError(f"--trials: expected 1 to {MAX_TRIALS}, found {args.trials}")
    if args.perturbations is None:
        raise UsageError("--trials: name the perturbation set with --perturbations FILE")
    perturbations = perturbation_set(str(args.perturbations))
    tables = {}
    for path in table_paths:
        table = read_table(path)
        tables[str(table.metadata["gait"])] = (str(table.metadata["robot"]), path.read_bytes())
    executor = executor_from(args, "spawn")
    chunk = args.chunk or max(1, math.ceil(args.trials / (2 * max(1, args.jobs))))
    trials = draw_trials(perturbations, args.trials, args.seed)
    rows = survival(run_trials(executor, batches(tables, perturbations, trials, chunk)))
    print(format_survival(rows, args.trials, perturbations.name, args.seed), end="")
    if getattr(args, "json", None) is not None:
        from gaitlab import strict_json
        from gaitlab.files import write_atomically

        document = [
            {
                "gait": r.gait,
                "perturbation": r.perturbation,
                "trials": r.trials,
                "survived": r.survived,
                "rate": r.rate,
                "wilson_95": list(r.interval),
            }
            for r in rows
        ]
        write_atomically(args.json, (strict_json.dumps(document, indent=1) + "\n").encode())
    return EXIT_OK
