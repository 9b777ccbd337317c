"""Building the report: every gait analysed, checked, optionally played in MuJoCo, drawn and written
(see the package docstring)."""

from __future__ import annotations

import re
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

import numpy as np

from gaitlab.analysis import GaitAnalysis, analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.checks.result import CheckResult, GaitReport, Status
from gaitlab.errors import UsageError
from gaitlab.executor import Executor, LocalExecutor, run_all
from gaitlab.export import build_table, gait_files
from gaitlab.files import write_atomically
from gaitlab.phases.gait import Gait
from gaitlab.phases.load import load_gait
from gaitlab.phases.schema import PhaseFile
from gaitlab.present.report import plots as report_plots
from gaitlab.present.report.html import render_gait_page, render_index
from gaitlab.present.report.robustness import sweeps_of
from gaitlab.present.report.summary import INDEX, GaitSummary, Image, Job, ReportResult, SimulationSummary
from gaitlab.robustness_files import read_sweeps
from runtime.errors import InputError, Problem
from runtime.table import SUFFIX, encode_table

if TYPE_CHECKING:
    from runtime.player import PlaybackResult

Loaded = TypeVar("Loaded")

__all__ = [
    "GaitSummary",
    "ReportResult",
    "SimulationSummary",
    "build_report",
    "render_index",
    "write_report",
]


# --------------------------------------------------------------------------------------------------
# Building


def build_report(
    paths: list[Path],
    out_dir: Path,
    simulate: bool = True,
    jobs: int = 1,
    required_margin_m: float | None = None,
) -> Path:
    """Write the HTML report of every gait in `paths` (phase files, or folders searched for `*.yaml`).

    Args:
        paths: phase files or folders of them.
        out_dir: report folder, created when missing; existing pages of the same gaits are replaced.
        simulate: also play every table in MuJoCo (PD + gravity compensation) and report what it did.
        jobs: gaits reported in parallel worker processes.
        required_margin_m: static margin every gait must keep [m], overriding the phase files.

    Returns:
        The path of `index.html`.

    Raises:
        InputError: a path is missing or a phase file is refused (nothing is written then).
    """
    return write_report(paths, out_dir, simulate, jobs, required_margin_m).index


def write_report(
    paths: list[Path],
    out_dir: Path,
    simulate: bool = True,
    jobs: int = 1,
    required_margin_m: float | None = None,
    progress: Callable[[GaitSummary], None] | None = None,
    executor: Executor | None = None,
    robustness: Sequence[Path] = (),
) -> ReportResult:
    """`build_report` returning every gait's summary too; `progress` is called as each gait is done;
    `robustness`: `gaitlab robustness --json` files, whose sweeps the pages of their gaits show."""
    if jobs < 1:
        raise UsageError(f"--jobs: expected a positive number of worker processes, found {jobs}")
    sources = gait_files(paths)
    gaits = _load_all(sources, load_gait)
    sweeps = [sweep for sweeps in _load_all(robustness, read_sweeps) for sweep in sweeps]
    slugs = _unique_slugs([gait.name for gait in gaits])
    pages = [f"{slug}.html" for slug in slugs]
    work = [
        Job(
            source,
            Path(out_dir),
            slug,
            simulate,
            required_margin_m,
            (pages[i - 1], gaits[i - 1].name) if i > 0 else None,
            (pages[i + 1], gaits[i + 1].name) if i + 1 < len(gaits) else None,
            sweeps_of(gaits[i].name, sweeps),
            bool(robustness),
        )
        for i, (source, slug) in enumerate(zip(sources, slugs, strict=True))
    ]
    if jobs > 1 and len(work) > 1:
        report_plots.warm_up()  # forked workers inherit matplotlib and its font cache
    longest_first = sorted(range(len(work)), key=lambda i: -gaits[i].duration_s)  # the pool ends sooner

    def reported(_done: int, _total: int, summary: GaitSummary) -> None:
        if progress:
            progress(summary)

    finished = run_all(
        executor or LocalExecutor(jobs), _report_gait, [work[i] for i in longest_first], reported
    )
    by_gait = dict(zip(longest_first, finished, strict=True))
    summaries = [by_gait[i] for i in range(len(work))]
    index = Path(out_dir) / INDEX
    write_atomically(index, render_index(summaries, simulate).encode())
    return ReportResult(index, tuple(summaries))


def _load_all(sources: Sequence[Path], load: Callable[[Path], Loaded]) -> list[Loaded]:
    """`load` every file first, so that bad input is refused (all problems at once) before any write."""
    loaded: list[Loaded] = []
    problems: list[Problem] = []
    for source in sources:
        try:
            loaded.append(load(source))
        except InputError as error:
            problems.extend(error.problems)
    if problems:
        raise InputError(problems)
    return loaded


def _unique_slugs(names: Sequence[str]) -> list[str]:
    """File-name-safe page names, one per gait; repeated gait names get `-2`, `-3`, … in order."""
    slugs: list[str] = []
    for name in names:
        base = re.sub(r"[^A-Za-z0-9_.-]", "_", name).strip(".") or "gait"
        slug, count = base, 1
        while slug.lower() in {s.lower() for s in slugs} or slug.lower() == "index":
            count += 1
            slug = f"{base}-{count}"
        slugs.append(slug)
    return slugs


def _report_gait(job: Job) -> GaitSummary:
    """Analyse, check, optionally simulate, draw and write one gait's page and figures."""
    started = time.perf_counter()
    gait = load_gait(job.source)
    analysis = analyser_for(gait).analyse(gait)
    report = run_checks(analysis, job.required_margin_m)
    required = gait.required_static_margin_m if job.required_margin_m is None else job.required_margin_m
    displacement = analysis.trajectory.net_displacement
    simulation: SimulationSummary | None = None
    refused = ""
    images = _draw(job, analysis, required)
    if job.simulate:
        simulation, refused, result = _simulate(analysis, report)
        if result is not None and simulation is not None:
            images += _draw_simulation(job, analysis, result, simulation)
        images += _draw_speed_sweep(job, gait)
    summary = GaitSummary(
        gait=gait.name,
        page=f"{job.slug}.html",
        description=gait.description,
        duration_s=gait.duration_s,
        planned_xy_m=(displacement.dx_m, displacement.dy_m),
        planned_heading_change_rad=displacement.dyaw_rad,
        required_static_margin_m=required,
        worst_static_margin_m=float(np.min(analysis.static_margin.margin_m)),
        worst_zmp_margin_m=float(np.min(analysis.zmp_margin.margin_m)),
        static_torque_ratio=_result(
            report, "static_torque" if gait.dynamic is None else "joint_torque"
        ).worst,
        failed_checks=tuple(r.name for r in report.results if r.status is Status.FAIL),
        simulation=simulation,
        simulation_refused=refused,
        seconds=0.0,
    )
    page = render_gait_page(job, analysis, report, summary, images)
    write_atomically(job.out_dir / summary.page, page.encode())
    return _with_seconds(summary, time.perf_counter() - started)


def _with_seconds(summary: GaitSummary, seconds: float) -> GaitSummary:
    return replace(summary, seconds=seconds)


def _result(report: GaitReport, name: str) -> CheckResult:
    return next(r for r in report.results if r.name == name)


def _simulate(
    analysis: GaitAnalysis, report: GaitReport
) -> tuple[SimulationSummary | None, str, PlaybackResult | None]:
    """Export the table to a temporary folder, load and validate it as `gaitlab play` does, play it
    in MuJoCo. Returns (summary, refusal reason, the PlaybackResult) — refusal leaves the others None."""
    from runtime.playback import planned_displacement
    from runtime.sim.playback import play_on_mujoco
    from runtime.table_validation import load_sequence

    robot = analysis.robot
    table = build_table(analysis, report)
    with tempfile.TemporaryDirectory(prefix="gaitlab-report-") as folder:
        path = Path(folder) / f"{analysis.gait.name}{SUFFIX}"
        write_atomically(path, encode_table(table))
        try:
            tables = load_sequence([path], robot, robot.control_period_s)
        except InputError as error:
            reasons = "; ".join(f"{p.field}: {p.message}" if p.field else p.message for p in error.problems)
            return None, f"the runtime refuses this table: {reasons}", None
    result = play_on_mujoco(robot, tables)
    dx, dy, dyaw = planned_displacement(tables)
    displacement = result.displacement_xy_m
    summary = SimulationSummary(
        displacement_xy_m=None if displacement is None else (float(displacement[0]), float(displacement[1])),
        planned_xy_m=(float(dx), float(dy)),
        heading_change_rad=float(result.heading_change_rad),
        planned_heading_change_rad=float(dyaw),
        tracking_rms_rad=float(result.tracking_rms_rad),
        torque_peak_ratio=float(result.torque_peak_ratio),
        torque_peak_joint=result.torque_peak_joint,
        torque_saturation_share=tuple(
            (robot.joint_names[i], float(result.torque_saturation_share[i]))
            for i in np.argsort(-result.torque_saturation_share, kind="stable")
            if result.torque_saturation_share[i] > 0
        ),
        fell=bool(result.fell),
        max_slip_m=None if result.max_slip_m is None else float(result.max_slip_m),
        safety_events=tuple(
            f"{event.state.value} at t = {event.time_s:.3f} s: {event.detail}"
            for event in result.safety_events
        ),
        duration_s=float(result.duration_s),
        real_time_factor=float(result.real_time_factor),
    )
    return summary, "", result


def _save(job: Job, name: str, drawn: tuple[bytes, tuple[int, int]], alt: str, caption: str) -> Image:
    png, size = drawn
    file = f"{job.slug}/{name}.png"
    write_atomically(job.out_dir / file, png)
    return Image(file, size, alt, caption)


def _draw(job: Job, analysis: GaitAnalysis, required_margin_m: float) -> list[Image]:
    plots = report_plots
    return [
        _save(
            job,
            "top_view",
            plots.top_view(analysis),
            "top view: support polygons, footprints, CoM and ZMP paths",
            "World frame seen from above. Filled: the support polygon of each single-support phase "
            "(colour of the stance foot); dashed grey: double-support polygons (convex hull of both "
            "feet). Outlines: footprints at the start of every phase. Black: CoM ground projection; "
            "orange: ZMP from full dynamics.",
        ),
        _save(
            job,
            "margins",
            plots.margins(analysis, required_margin_m),
            "static and ZMP margins over time",
            "Distance inside the support polygon (positive inside) of the CoM ground projection "
            "(static margin, against the required margin) and of the ZMP (against the polygon edge). "
            "Shading: single support, by stance foot; dotted lines: phase boundaries.",
        ),
        _save(
            job,
            "joint_angles",
            plots.joint_angles(analysis),
            "leg joint angles against their limits",
            "Leg joint angles from the IK; dashed: URDF position limits, green band: allowed range.",
        ),
        _save(
            job,
            "joint_velocities",
            plots.joint_velocities(analysis),
            "leg joint velocities against their limits",
            "Leg joint velocities; dashed: ± the speed limit (motor speed over the gear ratio).",
        ),
        _save(
            job,
            "static_torques",
            plots.static_torques(analysis),
            "static torques against the motor torque limits",
            "Gravity torques τ_g the controller feeds forward; dashed: ± the motor torque limit "
            "(stall torque through the gearbox).",
        ),
        _save(
            job,
            "alpha",
            plots.alpha(analysis),
            "alpha over time",
            "The blend of the two gravity models in τ_g = α G_R + (1 − α) G_L.",
        ),
    ]


def _draw_simulation(
    job: Job, analysis: GaitAnalysis, result: PlaybackResult, simulation: SimulationSummary
) -> list[Image]:
    images = []
    if result.log.sole_position_m:
        images.append(
            _save(
                job,
                "sim_path",
                report_plots.simulated_path(analysis, result, simulation.planned_xy_m),
                "planned against simulated ground path",
                "Point midway between the soles, from the start: as planned and in MuJoCo.",
            )
        )
    images.append(
        _save(
            job,
            "sim_joints",
            report_plots.simulated_joints(analysis, result),
            "tracking error and torque peak per joint in MuJoCo",
            "Per joint in MuJoCo: tracking error RMS (after the 1 s start-up ramp) and the peak "
            "torque sent relative to the motor limit. Blue: left leg, red: right leg, grey: arms and head.",
        )
    )
    return images


# --------------------------------------------------------------------------------------------------
# HTML


# --------------------------------------------------------------------------------------------------
# Command line


SWEEP_FRACTIONS = (0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2)
"""Step lengths of the speed sweep on a dynamic forward walk's page, as fractions of its own."""


def _draw_speed_sweep(job: Job, gait: Gait) -> list[Image]:
    """Speed against step length, for a dynamic walk straight ahead (`gaitlab.dynamic.sweep`)."""
    from gaitlab.dynamic.sweep import step_length_sweep
    from runtime.config import load_yaml, validate

    walk = validate(PhaseFile, load_yaml(job.source)).walk
    if gait.dynamic is None or walk is None or walk.direction_deg or walk.turn_deg or not walk.step_length_m:
        return []
    points = step_length_sweep(job.source, [round(f * walk.step_length_m, 4) for f in SWEEP_FRACTIONS])
    return [
        _save(
            job,
            "sim_speed_sweep",
            report_plots.speed_against_step_length(gait.name, points, walk.step_length_m),
            "mean speed against step length, planned and in MuJoCo",
            "The same phase file with its step length swept (everything else kept): each gait planned, "
            "checked and played in MuJoCo. Line: planned mean speed (net distance over the whole duration) "
            "of the gaits that pass their checks; markers: the speed walked in MuJoCo, filled where the run "
            "meets the bars (no fall, within 5 % of the distance and 5° of the heading, no leg joint above "
            "90 % of its torque limit), with the torque peak; crosses: refused or failing a check. Dotted: "
            "this file's step length.",
        )
    ]
