"""`gaitlab export`: phase files → joint tables (runtime/table.py, docs/joint-tables.md).

Each gait is analysed and checked in memory, then written atomically: an interrupted export leaves
no partial table, and the same input always gives byte-identical files. A batch runs gaits in
parallel worker processes (`jobs`) and reports progress on stderr.
"""

from __future__ import annotations

import csv
import io
import json
import sys
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitlab import __version__, strict_json
from gaitlab.analysis import GaitAnalysis, analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.checks.result import GaitReport
from gaitlab.contact import planned_contact
from gaitlab.executor import Executor, LocalExecutor, Progress, run_all
from gaitlab.files import write_atomically
from gaitlab.phases.load import load_gait
from gaitlab.phases.trajectory import phase_start_times_s
from runtime.errors import InputError
from runtime.table import SUFFIX, JointTable, encode_table

FORMATS = ("npz", "csv")


def build_table(analysis: GaitAnalysis, report: GaitReport) -> JointTable:
    """The joint table of an analysed, checked gait (the newest format: with the planned contact)."""
    gait, robot, trajectory, ik = analysis.gait, analysis.robot, analysis.trajectory, analysis.ik
    contact = planned_contact(analysis)
    displacement = trajectory.net_displacement
    starts = phase_start_times_s(gait)
    arrays = {
        "time_s": trajectory.time_s,
        "phase_index": trajectory.phase_index,
        "stance_is_left": trajectory.stance_is_left,
        "contact_left": trajectory.contact_left,
        "contact_right": trajectory.contact_right,
        "alpha": analysis.alpha,
        "q_desired_rad": ik.q_rad,
        "qd_desired_rad_s": ik.qd_rad_s,
        "tau_gravity_Nm": analysis.tau_gravity_Nm,
        "position_com_in_world_m": analysis.to_world(analysis.position_com_in_stance_m),
        "position_zmp_in_world_m": analysis.to_world(analysis.position_zmp_in_stance_m),
        "static_margin_m": analysis.static_margin.margin_m,
        "zmp_margin_m": analysis.zmp_margin.margin_m,
        "transform_left_sole_to_world": trajectory.transform_left_sole_to_world,
        "transform_right_sole_to_world": trajectory.transform_right_sole_to_world,
        "tau_feedforward_Nm": contact.tau_feedforward_Nm,
        "force_left_in_world_N": contact.force_left_in_world_N,
        "force_right_in_world_N": contact.force_right_in_world_N,
        "cop_left_in_world_m": contact.cop_left_in_world_m,
        "cop_right_in_world_m": contact.cop_right_in_world_m,
    }
    metadata = {
        "tool": "gaitlab",
        "tool_version": __version__,
        "gait": gait.name,
        "description": gait.description,
        "robot": robot.name,
        "robot_model_sha256": robot.model_hash,
        "source_file": gait.source.name,
        "source_sha256": gait.source_sha256,
        "rate_hz": trajectory.rate_hz,
        "duration_s": gait.duration_s,
        "joint_names": list(robot.joint_names),
        "units": {"length": "m", "angle": "rad", "time": "s", "torque": "N·m"},
        "net_displacement": {
            "dx_m": displacement.dx_m,
            "dy_m": displacement.dy_m,
            "dyaw_rad": displacement.dyaw_rad,
        },
        "required_static_margin_m": gait.required_static_margin_m,
        "stability": gait.stability.value,
        "phases": [
            {
                "name": p.name,
                "kind": p.kind.value,
                "stance": p.stance.value,
                "start_s": float(s),
                "duration_s": p.duration_s,
            }
            for p, s in zip(gait.phases, starts, strict=True)
        ],
        "checks": report.to_dict(),
    }
    return JointTable(arrays, json.loads(strict_json.dumps(metadata)))


def encode_csv(table: JointTable) -> bytes:
    """The table as CSV: one row per sample, joint columns named `<array>.<joint>`; metadata in a header comment."""
    names = table.joint_names
    columns: list[tuple[str, np.ndarray]] = []
    for name, array in table.arrays.items():
        if array.ndim == 1:
            columns.append((name, array))
        elif name.endswith(("_rad", "_rad_s", "_Nm")):
            columns.extend((f"{name}.{joint}", array[:, j]) for j, joint in enumerate(names))
        elif array.ndim == 2:
            columns.extend((f"{name}.{'xyz'[j]}", array[:, j]) for j in range(array.shape[1]))
        else:
            columns.extend((f"{name}.{i}{j}", array[:, i, j]) for i in range(3) for j in range(4))
    text = io.StringIO()
    text.write("# " + strict_json.dumps(table.metadata, sort_keys=True) + "\n")
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow([name for name, _ in columns])
    data = np.column_stack([values.astype(float) for _, values in columns])
    for row in data:
        writer.writerow([repr(float(v)) for v in row])
    return text.getvalue().encode()


@dataclass(frozen=True)
class ExportResult:
    """One exported gait."""

    source: Path
    outputs: tuple[Path, ...]
    report: GaitReport
    seconds: float


def export_one(
    source: Path, out_dir: Path, formats: tuple[str, ...], required_margin_m: float | None
) -> ExportResult:
    """Analyse, check and write one gait. Tables are written even when a check fails (the metadata says so)."""
    started = time.perf_counter()
    gait = load_gait(source)
    analysis = analyser_for(gait).analyse(gait)
    report = run_checks(analysis, required_margin_m)
    table = build_table(analysis, report)
    outputs = []
    for kind in formats:
        path = out_dir / (f"{gait.name}{SUFFIX}" if kind == "npz" else f"{gait.name}.table.csv")
        write_atomically(path, encode_table(table) if kind == "npz" else encode_csv(table))
        outputs.append(path)
    return ExportResult(source, tuple(outputs), report, time.perf_counter() - started)


def gait_files(paths: Iterable[Path]) -> list[Path]:
    """Phase files named or found (recursively, `*.yaml`) in folders, sorted; refuses missing paths."""
    found: list[Path] = []
    for path in paths:
        if path.is_dir():
            found.extend(sorted(path.rglob("*.yaml")))
        elif path.is_file():
            found.append(path)
        else:
            raise InputError.single(path, "no such file or folder")
    if not found:
        raise InputError.single(Path(*paths) if paths else Path("."), "no phase files (*.yaml) found")
    return found


def _job(arguments: tuple[Path, Path, tuple[str, ...], float | None]) -> ExportResult | InputError:
    try:
        return export_one(*arguments)
    except InputError as error:
        return error


def export_all(
    sources: list[Path],
    out_dir: Path,
    formats: tuple[str, ...] = ("npz",),
    jobs: int = 1,
    required_margin_m: float | None = None,
    progress: Progress[ExportResult | InputError] | None = None,
    executor: Executor | None = None,
) -> list[ExportResult | InputError]:
    """Export every source; results in source order. Bad input is returned per file, not raised.

    Runs on `executor` (default: `jobs` local worker processes)."""
    work = [(source, out_dir, formats, required_margin_m) for source in sources]
    return run_all(executor or LocalExecutor(jobs), _job, work, progress)


def print_progress(done: int, total: int, result: ExportResult | InputError) -> None:
    """A one-line progress bar per finished gait on stderr."""
    width = 24
    filled = round(width * done / total)
    if isinstance(result, InputError):
        label = f"{result.problems[0].file.name}: bad input"
    else:
        verdict = "ok" if result.report.passed else "CHECK FAILED"
        label = f"{result.report.gait} {verdict} ({result.seconds:.2f} s)"
    print(f"[{'#' * filled}{'.' * (width - filled)}] {done}/{total} {label}", file=sys.stderr)
