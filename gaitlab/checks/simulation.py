"""The simulation checks of `gaitlab check --simulate`: the table, played in MuJoCo through the
project's own runtime (`play_on_mujoco`: the Player, PD + the table's feed-forward), does what it plans.

- `sim_table_accepted` (only when it fails): the runtime refuses the table, which is not played;
- `sim_no_fall`: no fall and no safety event (count, limit 0);
- `sim_displacement`: the ground truth displacement within 5 % of the planned one (at least 20 mm,
  for gaits that stay in place) [m];
- `sim_heading`: the heading change within 5 % of the planned one (at least 5 deg) [rad];
- `sim_survival` (with trials): the fraction of Monte Carlo trials of a perturbation set that the
  table survives (`gaitlab.robustness`), at least the required fraction.

Times are robot time, from the start of the 1 s start-up ramp; the phase is the table's at that time.
A table file (a retimed one) is checked by the checks its metadata carries plus these
(`table_file_report`).
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from gaitlab.checks.result import CheckResult, GaitReport, Status, Where, report_from_dict
from runtime.errors import InputError
from runtime.player import RAMP_S, PlaybackResult
from runtime.robot.model import Robot
from runtime.table import JointTable

DISPLACEMENT_TOLERANCE = 0.05
"""Largest displacement and heading error, as a fraction of the planned ones."""
MIN_DISPLACEMENT_TOLERANCE_M = 0.02
MIN_HEADING_TOLERANCE_RAD = math.radians(5)


@dataclass(frozen=True)
class SurvivalRequirement:
    """How many perturbed trials a table must survive: `trials` of the set file `perturbations`
    (its path, naming it), drawn from `seed`, at least `fraction` survived."""

    perturbations: str
    text: bytes
    """The set file's contents (shipped to the worker, which reads no file)."""
    trials: int
    seed: int = 1
    fraction: float = 0.9


def _where(table: JointTable, time_s: float, detail: str) -> Where:
    phases = table.metadata["phases"]
    t = time_s - RAMP_S
    index = max([i for i, p in enumerate(phases) if p["start_s"] <= t] or [0])
    return Where(time_s, index, str(phases[index]["name"]), detail)


def _result(
    name: str, ok: bool, worst: float, limit: float, unit: str, where: Where, text: str
) -> CheckResult:
    return CheckResult(name, Status.PASS if ok else Status.FAIL, worst, limit, unit, where, text)


def playback_checks(table: JointTable, result: PlaybackResult) -> list[CheckResult]:
    """The no-fall, displacement and heading checks of one MuJoCo playback of `table`."""
    from runtime.playback import planned_displacement

    dx, dy, dyaw = planned_displacement([table])
    end = Where(result.duration_s, len(table.metadata["phases"]) - 1, table.metadata["phases"][-1]["name"])
    events = result.safety_events
    fall = _where(table, events[0].time_s, events[0].detail) if events else end
    checks = [
        _result(
            "sim_no_fall",
            not result.fell and not events,
            float(bool(result.fell) + len(events)),
            0.0,
            "count",
            fall,
            "falls and safety events (damping, stale state, faults) when played in MuJoCo",
        )
    ]
    got = result.displacement_xy_m if result.displacement_xy_m is not None else np.full(2, np.nan)
    error = float(np.hypot(got[0] - dx, got[1] - dy))
    limit = max(DISPLACEMENT_TOLERANCE * math.hypot(dx, dy), MIN_DISPLACEMENT_TOLERANCE_M)
    detail = f"walked ({got[0]:+.3f}, {got[1]:+.3f}) m of the planned ({dx:+.3f}, {dy:+.3f}) m"
    checks.append(
        _result(
            "sim_displacement",
            error <= limit,
            error,
            limit,
            "m",
            Where(end.time_s, end.phase_index, end.phase_name, detail),
            "distance between the displacement in MuJoCo and the planned one",
        )
    )
    heading = abs(float(result.heading_change_rad) - dyaw)
    limit = max(DISPLACEMENT_TOLERANCE * abs(dyaw), MIN_HEADING_TOLERANCE_RAD)
    detail = f"turned {math.degrees(result.heading_change_rad):+.1f} deg of the planned {math.degrees(dyaw):+.1f} deg"
    checks.append(
        _result(
            "sim_heading",
            heading <= limit,
            heading,
            limit,
            "rad",
            Where(end.time_s, end.phase_index, end.phase_name, detail),
            "difference between the heading change in MuJoCo and the planned one",
        )
    )
    return checks


def survival_check(table_bytes: bytes, table: JointTable, requirement: SurvivalRequirement) -> CheckResult:
    """The Monte Carlo survival check (trials run here, one after the other)."""
    from gaitlab.robustness import batches, draw_trials, perturbation_set, run_batch, survival

    perturbations = perturbation_set(requirement.perturbations, text=requirement.text)
    trials = draw_trials(perturbations, requirement.trials, requirement.seed)
    gait = str(table.metadata["gait"])
    (batch,) = batches(
        {gait: (str(table.metadata["robot"]), table_bytes)}, perturbations, trials, len(trials)
    )
    every = next(s for s in survival(run_batch(batch)) if s.perturbation == "all")
    low, high = every.interval
    detail = (
        f"{every.survived} of {every.trials} trials of '{perturbations.name}' survived "
        f"(95 % Wilson interval {100 * low:.0f}–{100 * high:.0f} %)"
    )
    end = table.metadata["phases"][-1]
    return _result(
        "sim_survival",
        every.rate >= requirement.fraction,
        every.rate,
        requirement.fraction,
        "ratio",
        Where(float(table.metadata["duration_s"]), len(table.metadata["phases"]) - 1, end["name"], detail),
        "fraction of perturbed MuJoCo playbacks that neither fall nor end off the plan",
    )


def simulation_checks(
    robot: Robot, table: JointTable, table_bytes: bytes, requirement: SurvivalRequirement | None = None
) -> list[CheckResult]:
    """Play `table` in MuJoCo (and its perturbed trials when `requirement` is given): the checks.
    A table the runtime refuses (`runtime.table_validation`) fails `sim_table_accepted`, unplayed."""
    from runtime.sim.playback import play_on_mujoco
    from runtime.table_validation import check_sequence, validate_table

    name = Path(f"{table.metadata.get('gait')}.table.npz")
    try:
        validate_table(table, robot, name, robot.control_period_s)
        check_sequence([(name, table)], robot, robot.control_period_s)
    except InputError as error:
        reasons = "; ".join(f"{p.field}: {p.message}" if p.field else p.message for p in error.problems)
        end = Where(0.0, 0, str(table.metadata["phases"][0]["name"]), f"the runtime refuses it: {reasons}")
        return [_result("sim_table_accepted", False, 1.0, 0.0, "count", end, "the runtime accepts the table")]
    checks = playback_checks(table, play_on_mujoco(robot, [table]))
    if requirement is not None:
        checks.append(survival_check(table_bytes, table, requirement))
    return checks


def table_file_report(
    source: Path, text: bytes, simulate: bool, requirement: SurvivalRequirement | None
) -> GaitReport:
    """The checks a table file (its bytes `text`, found at `source`) carries in its metadata, and
    with `simulate` its simulation checks."""
    from runtime.robot.model import load_robot
    from runtime.table import read_table

    with tempfile.TemporaryDirectory(prefix="gaitlab-check-") as folder:
        path = Path(folder) / source.name
        path.write_bytes(text)
        try:
            table = read_table(path)
        except InputError as error:
            raise InputError([replace(p, file=source) for p in error.problems]) from None
    carried = report_from_dict(table.metadata.get("checks", {}), str(source))
    if not simulate:
        return carried
    robot = load_robot(str(table.metadata.get("robot")))
    return replace(
        carried, results=carried.results + tuple(simulation_checks(robot, table, text, requirement))
    )
