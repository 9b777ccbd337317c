"""`gaitlab export`: phase files → joint tables (runtime/table.py, docs/joint-tables.md).

Each gait is analysed and checked in memory, then written atomically: an interrupted export leaves
no partial table, and the same input always gives byte-identical files. A batch runs gaits in
parallel worker processes (`jobs`) and reports progress on stderr.
"""

from __future__ import annotations

import csv
import io
import json
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitlab import __version__, strict_json
from gaitlab.analysis import GaitAnalysis, analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.checks.result import GaitReport
from gaitlab.checks.simulation import SurvivalRequirement, simulation_checks, table_file_report
from gaitlab.contact import planned_contact
from gaitlab.executor import Executor, LocalExecutor, Progress
from gaitlab.files import OutputClaims, write_atomically
from gaitlab.motion.load import is_keyframe_file
from gaitlab.phases.load import load_gait
from gaitlab.phases.trajectory import phase_start_times_s
from runtime.config import load_yaml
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


@dataclass(frozen=True)
class ExportTask:
    """One gait as shipped to a worker, which may be on another machine: where the phase file was
    found (it names the gait in reports and errors), its contents, and the options."""

    source: Path
    text: bytes
    formats: tuple[str, ...]
    required_margin_m: float | None
    simulate: bool = False
    """Also play the table in MuJoCo (`gaitlab.checks.simulation`); a table file (`*.table.npz`, such
    as a retimed one) is checked by the checks it carries and by simulation."""
    survival: SurvivalRequirement | None = None


@dataclass(frozen=True)
class Encoded:
    """What a worker sends back: the checks and every output file's name and contents."""

    source: Path
    files: tuple[tuple[str, bytes], ...]
    report: GaitReport
    seconds: float


def read_source(source: Path) -> bytes:
    """The contents of a phase file (InputError when it cannot be read)."""
    try:
        return Path(source).read_bytes()
    except OSError as error:
        raise InputError.single(source, f"cannot read file: {error.strerror}") from None


def encode_one(task: ExportTask) -> Encoded:
    """Analyse and check one gait and encode its tables; nothing is written."""
    started = time.perf_counter()
    if task.source.name.endswith(SUFFIX):
        report = table_file_report(task.source, task.text, task.simulate, task.survival)
        return Encoded(task.source, (), report, time.perf_counter() - started)
    if is_keyframe_file(load_yaml(task.source, task.text)):
        return _encode_motion(task, started)
    gait = load_gait(task.source, task.text)
    analysis = analyser_for(gait).analyse(gait)
    report = run_checks(analysis, task.required_margin_m)
    table = build_table(analysis, report)
    if task.simulate:
        extra = simulation_checks(analysis.robot, table, encode_table(table), task.survival)
        report = GaitReport(report.gait, report.source, report.results + tuple(extra))
        table = build_table(analysis, report)
    return Encoded(task.source, _files(gait.name, table, task.formats), report, time.perf_counter() - started)


def _encode_motion(task: ExportTask, started: float) -> Encoded:
    """`encode_one` of a keyframe motion (`gaitlab.motion`): its checks and table."""
    from gaitlab.motion.checks import motion_checks
    from gaitlab.motion.load import load_motion
    from gaitlab.motion.table import analyse_motion, build_motion_table

    analysis = analyse_motion(load_motion(task.source, task.text))
    report = motion_checks(analysis)
    table = build_motion_table(analysis, report)
    if analysis.motion.dynamics == "simulated":
        from gaitlab.motion.simulated import simulated_checks

        extra = simulated_checks(analysis.robot, table, analysis.motion.starts_from.value)
        report = GaitReport(report.gait, report.source, report.results + tuple(extra))
        table = build_motion_table(analysis, report)
    files = _files(analysis.motion.name, table, task.formats)
    return Encoded(task.source, files, report, time.perf_counter() - started)


def _files(name: str, table: JointTable, formats: tuple[str, ...]) -> tuple[tuple[str, bytes], ...]:
    """The output files of one table: (file name, contents) per format."""
    return tuple(
        (f"{name}{SUFFIX}", encode_table(table))
        if kind == "npz"
        else (f"{name}.table.csv", encode_csv(table))
        for kind in formats
    )


def _written(encoded: Encoded, out_dir: Path) -> ExportResult:
    outputs = []
    for name, data in encoded.files:
        write_atomically(out_dir / name, data)
        outputs.append(out_dir / name)
    return ExportResult(encoded.source, tuple(outputs), encoded.report, encoded.seconds)


def _claimed(encoded: Encoded, out_dir: Path, claims: OutputClaims) -> ExportResult | InputError:
    """Write a worker's files, or refuse them all when one was already written from another source."""
    refusals = [claims.refusal(out_dir / name, encoded.source) for name, _ in encoded.files]
    return next((r for r in refusals if r is not None), None) or _written(encoded, out_dir)


def export_one(
    source: Path, out_dir: Path, formats: tuple[str, ...], required_margin_m: float | None
) -> ExportResult:
    """Analyse, check and write one gait. Tables are written even when a check fails (the metadata says so)."""
    return _written(encode_one(ExportTask(source, read_source(source), formats, required_margin_m)), out_dir)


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


def _job(task: ExportTask) -> Encoded | InputError:
    try:
        return encode_one(task)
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
    simulate: tuple[bool, SurvivalRequirement | None] = (False, None),
) -> list[ExportResult | InputError]:
    """Export every source; results in source order. Bad input is returned per file, not raised.

    Runs on `executor` (default: `jobs` local worker processes); the workers get the files' contents
    and send the tables back, which are written here as they arrive."""
    if formats:
        for source in sources:
            if source.name.endswith(SUFFIX):
                raise InputError.single(source, "a joint table is checked (gaitlab check), not exported")
    tasks = [
        ExportTask(source, read_source(source), formats, required_margin_m, *simulate) for source in sources
    ]
    results: dict[int, ExportResult | InputError] = {}
    claims = OutputClaims()
    for index, outcome in (executor or LocalExecutor(jobs)).map_unordered(_job, tasks):
        results[index] = outcome if isinstance(outcome, InputError) else _claimed(outcome, out_dir, claims)
        if progress is not None:
            progress(len(results), len(tasks), results[index])
    return [results[index] for index in range(len(tasks))]


def progress_label(result: ExportResult | InputError) -> str:
    """What the progress line says of one finished gait."""
    if isinstance(result, InputError):
        return f"{result.problems[0].file.name}: bad input"
    verdict = "ok" if result.report.passed else "CHECK FAILED"
    return f"{result.report.gait} {verdict} ({result.seconds:.2f} s)"
