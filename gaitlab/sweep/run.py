"""Running a sweep: every variant checked and exported on an executor, each result journaled as it
arrives, the results table and the summary page written at the end.

A variant is shipped to its worker as its phase file's text and the options (`VariantTask`); the
worker analyses, checks and exports it in memory and sends back one record (the variables, every
check's worst value, pass/fail, speed, duration, peak torque, robustness) and, when asked, the
table's bytes. A variant that is refused (it cannot be composed or reached) or that raises is
recorded with status "error" and its message, once; a variant whose worker died is retried by the
executor, and recorded as an error when its retries are spent too.

Layout of `--out`: `sweep.json` (what the sweep is; a resumed sweep must match), `variants/` (every
variant's phase file), `journal.jsonl` (one record per finished variant), `tables/` (joint tables),
then `results.parquet`, `results.csv` and `index.html` with its figures once every variant is done.
"""

from __future__ import annotations

import json
import math
import os
import socket
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gaitlab.errors import UsageError
from gaitlab.executor import Executor, WorkerLostError
from gaitlab.files import write_atomically
from gaitlab.sweep.journal import Journal, Record
from gaitlab.sweep.spec import Sweep
from runtime.errors import InputError

HEADER = "sweep.json"
JOURNAL = "journal.jsonl"
TORQUE_CHECKS = ("static_torque", "joint_torque")
"""The torque check of a static gait (gravity) and of a dynamic one (inverse dynamics): the peak ratio."""


@dataclass(frozen=True)
class VariantTask:
    """One variant as shipped to a worker: its phase file's text and what to send back."""

    index: int
    variant: str
    variables: tuple[tuple[str, float], ...]
    text: bytes
    table: str
    """none, passing or all: when to send the table's bytes back."""
    trials: int = 0
    seed: int = 0
    perturbations: str = ""
    """The perturbation set file when robustness is asked (it names the set in messages)."""
    perturbations_text: bytes = b""
    """Its contents: the worker reads no file."""


@dataclass(frozen=True)
class VariantOutcome:
    record: Record
    table: bytes | None


def _evaluate(task: VariantTask) -> VariantOutcome:
    import numpy as np

    from gaitlab.analysis import analyser_for
    from gaitlab.checks.registry import run_checks
    from gaitlab.export import build_table
    from gaitlab.phases.load import load_gait
    from runtime.table import encode_table

    gait = load_gait(Path(f"{task.variant}.yaml"), task.text)
    analysis = analyser_for(gait).analyse(gait)
    report = run_checks(analysis)
    displacement = analysis.trajectory.net_displacement
    distance = math.hypot(displacement.dx_m, displacement.dy_m)
    torque = next(r for r in report.results if r.name in TORQUE_CHECKS)
    record: Record = {
        "status": "pass" if report.passed else "fail",
        "checks": {r.name: r.worst for r in report.results},
        "failed_checks": [r.name for r in report.results if r.status.value == "fail"],
        "duration_s": gait.duration_s,
        "distance_m": distance,
        "speed_m_s": distance / gait.duration_s,
        "heading_change_deg": math.degrees(displacement.dyaw_rad),
        "peak_torque_ratio": torque.worst,
        "static_margin_m": float(np.min(analysis.static_margin.margin_m)),
        "zmp_margin_m": float(np.min(analysis.zmp_margin.margin_m)),
        "required_static_margin_m": gait.required_static_margin_m,
    }
    send = task.table == "all" or (task.table == "passing" and report.passed)
    table = encode_table(build_table(analysis, report)) if send or (task.trials and report.passed) else None
    if task.trials and report.passed and table is not None:
        record["robustness"] = _robustness(task, gait.name, gait.robot_name, table)
    return VariantOutcome(record, table if send else None)


def _robustness(task: VariantTask, gait: str, robot: str, table: bytes) -> dict[str, Any]:
    from gaitlab.robustness import batches, draw_trials, perturbation_set, run_batch, survival

    perturbations = perturbation_set(task.perturbations, text=task.perturbations_text)
    trials = draw_trials(perturbations, task.trials, task.seed)
    (batch,) = batches({gait: (robot, table)}, perturbations, trials, len(trials))
    every = next(s for s in survival(run_batch(batch)) if s.perturbation == "all")
    low, high = every.interval
    return {"trials": every.trials, "survived": every.survived, "rate": every.rate, "low": low, "high": high}


def run_variant(task: VariantTask) -> VariantOutcome:
    """Evaluate one variant (in a worker). Never raises: a failure is the variant's record."""
    started = time.perf_counter()
    try:
        outcome = _evaluate(task)
    except InputError as error:
        outcome = VariantOutcome(
            {"status": "error", "error": "; ".join(p.message for p in error.problems)}, None
        )
    except Exception as error:  # recorded, not hidden: the variant failed by itself
        trace = traceback.format_exception_only(error)[-1].strip()
        outcome = VariantOutcome({"status": "error", "error": trace}, None)
    outcome.record.update(
        index=task.index,
        variant=task.variant,
        variables=dict(task.variables),
        seconds=time.perf_counter() - started,
        worker=f"{socket.gethostname()}:{os.getpid()}",
    )
    return outcome


def _header(sweep: Sweep) -> dict[str, Any]:
    return {
        "spec": str(sweep.spec_path),
        "base": str(sweep.base_path),
        "sha256": sweep.sha256,
        "variables": list(sweep.names),
        "variants": len(sweep.variants),
    }


def prepare(sweep: Sweep, out_dir: Path, resume: bool) -> Journal:
    """Make `out_dir` for a new sweep, or check that it holds this sweep when resuming; the journal."""
    header = out_dir / HEADER
    if resume:
        if not header.is_file():
            raise UsageError(f"--resume: {out_dir} holds no sweep ({HEADER} is missing)")
        found = json.loads(header.read_text())
        if found.get("sha256") != sweep.sha256:
            raise UsageError(
                f"--resume: {out_dir} holds another sweep ({found.get('spec')}); the spec or its base file changed"
            )
        return Journal(out_dir / JOURNAL)
    if out_dir.exists() and any(out_dir.iterdir()):
        kind = "a sweep" if header.exists() else "files"
        raise UsageError(
            f"--out: {out_dir} already holds {kind}; pass --resume to finish it, or choose another folder"
        )
    for index in range(len(sweep.variants)):
        write_atomically(
            out_dir / "variants" / f"{sweep.variant_id(index)}.yaml", sweep.variant_text(index).encode()
        )
    write_atomically(header, (json.dumps(_header(sweep), indent=1) + "\n").encode())
    return Journal(out_dir / JOURNAL)


def tasks_of(sweep: Sweep) -> list[VariantTask]:
    robustness = sweep.spec.robustness
    extra: dict[str, Any] = {}
    if robustness is not None:
        path = Path(robustness.perturbations)
        path = path if path.is_absolute() else (sweep.spec_path.parent / path).resolve()
        extra = {
            "trials": robustness.trials,
            "seed": robustness.seed,
            "perturbations": str(path),
            "perturbations_text": path.read_bytes(),
        }
    return [
        VariantTask(
            index,
            sweep.variant_id(index),
            tuple(zip(sweep.names, values, strict=True)),
            sweep.variant_text(index).encode(),
            sweep.spec.tables,
            **extra,
        )
        for index, values in enumerate(sweep.variants)
    ]


Progress = Callable[[int, int, Record], None]


def run_sweep(
    sweep: Sweep, out_dir: Path, executor: Executor, resume: bool = False, progress: Progress | None = None
) -> list[Record]:
    """Run every variant not yet journaled; every variant's record, in variant order."""
    journal = prepare(sweep, out_dir, resume)
    todo = [task for task in tasks_of(sweep) if task.index not in journal.records]
    total = len(sweep.variants)

    def record(outcome: VariantOutcome) -> None:
        if outcome.table is not None:
            write_atomically(out_dir / "tables" / f"{outcome.record['variant']}.table.npz", outcome.table)
        if journal.append(outcome.record) and progress is not None:
            progress(len(journal.records), total, outcome.record)

    try:
        for _, outcome in executor.map_unordered(run_variant, todo):
            record(outcome)
    except WorkerLostError as lost:
        for position in lost.indices:
            task = todo[position]
            error = {"status": "error", "error": f"worker died {lost.attempts} time(s): {lost.detail}"}
            record(
                VariantOutcome(
                    {
                        **error,
                        "index": task.index,
                        "variant": task.variant,
                        "variables": dict(task.variables),
                    },
                    None,
                )
            )
    from gaitlab.sweep.results import write_results

    records = [journal.records[index] for index in range(total)]
    write_results(sweep, records, out_dir)
    return records
