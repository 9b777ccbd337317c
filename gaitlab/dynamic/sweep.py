"""Speed against step length: a walk's phase file with its step length swept, each gait planned,
checked and played in MuJoCo through the runtime, and held to the bars of a certified walk.

The bars of a certified walk: no fall and no safety event, the distance within 5 % of the planned one and the
heading within 5° of the planned one, and no leg joint above 90 % of its torque limit at any
control period (the torque the runtime sent: PD plus feed-forward). The mean speed is the distance
walked in MuJoCo over the table's duration, start and stop included.
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitlab.analysis import analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.checks.result import Status
from gaitlab.export import build_table
from gaitlab.files import write_atomically
from gaitlab.optimize.variables import with_values
from gaitlab.phases.load import gait_from_spec
from gaitlab.phases.schema import PhaseFile
from runtime.config import load_yaml, validate
from runtime.errors import InputError
from runtime.player import PlaybackResult
from runtime.robot.model import Robot
from runtime.table import SUFFIX, encode_table

TORQUE_BAR = 0.90
DISTANCE_BAR = 0.05
HEADING_BAR_RAD = math.radians(5.0)


@dataclass(frozen=True)
class SweepPoint:
    """One step length of a sweep. Speeds [m/s]; None where the gait was refused or not played."""

    step_length_m: float
    planned_speed_m_s: float | None
    checks_passed: bool
    simulated_speed_m_s: float | None
    torque_peak_ratio: float | None
    meets_bars: bool
    note: str


def meets_the_bars(
    planned_xy_m: np.ndarray, planned_yaw_rad: float, result: PlaybackResult, robot: Robot
) -> tuple[float, bool, str]:
    """(torque peak ratio, whether the run meets the bars, why not) of a MuJoCo run."""
    legs = [robot.joint_index(name) for name in robot.leg_joint_names]
    torque = float(np.nanmax(np.abs(result.log.tau_sent_Nm[:, legs]) / robot.limits.torque_Nm[legs]))
    got = np.zeros(2) if result.displacement_xy_m is None else result.displacement_xy_m
    planned = float(np.linalg.norm(planned_xy_m))
    reasons = []
    if result.fell or result.safety_events:
        reasons.append("fell" if result.fell else "safety event")
    if torque > TORQUE_BAR:
        reasons.append(f"torque {100 * torque:.0f} %")
    if planned > 0 and np.linalg.norm(got - planned_xy_m) > DISTANCE_BAR * planned:
        reasons.append(f"{np.linalg.norm(got - planned_xy_m) * 1000:.0f} mm off")
    if abs(result.heading_change_rad - planned_yaw_rad) > HEADING_BAR_RAD:
        reasons.append(f"heading {math.degrees(result.heading_change_rad - planned_yaw_rad):+.1f} deg")
    return torque, not reasons, ", ".join(reasons)


def step_length_sweep(source: Path, lengths_m: Sequence[float], simulate: bool = True) -> list[SweepPoint]:
    """Every step length of `lengths_m` in the `walk:` of phase file `source`, everything else kept."""
    from runtime.playback import planned_displacement
    from runtime.sim.playback import play_on_mujoco
    from runtime.table_validation import load_sequence

    document = load_yaml(source)
    spec = validate(PhaseFile, document)
    if spec.walk is None:
        raise InputError([document.problem((), "a step-length sweep needs a `walk:`")])
    points = []
    for length in lengths_m:
        changed = with_values(spec, {("walk", "step_length_m"): float(length)})
        try:
            gait = gait_from_spec(changed, document)
        except InputError as error:
            points.append(
                SweepPoint(float(length), None, False, None, None, False, error.problems[0].message)
            )
            continue
        analysis = analyser_for(gait).analyse(gait)
        report = run_checks(analysis)
        displacement = analysis.trajectory.net_displacement
        planned_xy = np.array([displacement.dx_m, displacement.dy_m])
        planned_speed = float(np.linalg.norm(planned_xy)) / gait.duration_s
        failed = ", ".join(r.name for r in report.results if r.status is Status.FAIL)
        if not simulate or not report.passed:
            points.append(SweepPoint(float(length), planned_speed, report.passed, None, None, False, failed))
            continue
        robot = analysis.robot
        with tempfile.TemporaryDirectory(prefix="gaitlab-sweep-") as folder:
            path = Path(folder) / f"{gait.name}{SUFFIX}"
            write_atomically(path, encode_table(build_table(analysis, report)))
            tables = load_sequence([path], robot, robot.control_period_s)
        result = play_on_mujoco(robot, tables)
        dx, dy, dyaw = planned_displacement(tables)
        torque, passed, why = meets_the_bars(np.array([dx, dy]), dyaw, result, robot)
        walked = 0.0 if result.distance_m is None else result.distance_m
        points.append(
            SweepPoint(float(length), planned_speed, True, walked / gait.duration_s, torque, passed, why)
        )
    return points


def format_sweep(points: Sequence[SweepPoint]) -> str:
    """A table of a sweep's figures."""
    lines = ["  step [m]  planned [m/s]  checks  MuJoCo [m/s]  torque peak  bars"]
    for p in points:
        planned = "refused" if p.planned_speed_m_s is None else f"{p.planned_speed_m_s:.3f}"
        simulated = "-" if p.simulated_speed_m_s is None else f"{p.simulated_speed_m_s:.3f}"
        torque = "-" if p.torque_peak_ratio is None else f"{100 * p.torque_peak_ratio:.1f} %"
        verdict = "met" if p.meets_bars else f"not met ({p.note})" if p.note else "not met"
        lines.append(
            f"  {p.step_length_m:8.3f}  {planned:>13s}  {'pass' if p.checks_passed else 'FAIL':>6s}  "
            f"{simulated:>12s}  {torque:>11s}  {verdict}"
        )
    return "\n".join(lines)
