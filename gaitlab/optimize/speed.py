"""`gaitlab optimize` with the `max_speed` objective: the fastest gait that passes every check.

The mean speed of a gait, its net displacement over its whole duration (start and stop included),
is known in closed form from the variables; whether a gait passes its checks is not: a dynamic gait
is planned, corrected for the full dynamics and checked (`gaitlab check`) as a whole. So the search
is a pattern search over the free variables that only ever accepts gaits passing every check:
from the file's values (which must pass), each variable is moved up and down by a step (a quarter
of its range at first), the fastest of those moves that still passes is kept, and the steps halve
when none is faster, down to 1 % of each range or `MAX_EVALUATIONS` gaits. Speed grows with
the step length and falls with the period and the double support, so the search ends on the edge
where a check (the joint torques, on TULip) starts to fail. Every value is rounded to
`WRITE_DECIMALS` before it is evaluated, so the file written back is the gait that was checked.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitlab.analysis import analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.checks.result import GaitReport, Status
from gaitlab.errors import OptimizeError
from gaitlab.optimize.problem import WRITE_DECIMALS, OptimizeResult
from gaitlab.optimize.variables import FreeVariable, free_variable, with_values, written_back
from gaitlab.phases.load import gait_from_spec
from gaitlab.phases.schema import PhaseFile
from runtime.config import YamlDocument
from runtime.errors import InputError

SPEED_VARIABLES = (
    "walk.step_length_m",
    "walk.step_period_s",
    "walk.double_support_fraction",
    "walk.com_height_m",
    "walk.lift_height_m",
    "walk.durations_s.initial",
    "walk.durations_s.final",
    "walk.durations_s.single_support",
    "walk.durations_s.double_support",
    "dynamic.com_bounce_m",
    "dynamic.com_bounce_phase",
    "dynamic.zmp_shift_m",
)
"""What `max_speed` may free."""
MAX_EVALUATIONS = 80
FIRST_STEP = 0.25
"""First step of each variable, as a fraction of its range."""
LAST_STEP = 0.01


@dataclass(frozen=True)
class Evaluation:
    """One candidate: its mean speed [m/s], and its checks (None: the file did not load)."""

    speed_m_s: float
    duration_s: float
    report: GaitReport | None
    problem: str = ""

    @property
    def passed(self) -> bool:
        return self.report is not None and self.report.passed


def speed_variables(spec: PhaseFile, document: YamlDocument) -> list[FreeVariable]:
    """The free variables of a `max_speed` file, validated: known, set explicitly, inside their bounds."""
    if spec.optimize is None or spec.walk is None:
        raise InputError([document.problem(("optimize",), "max_speed optimizes a `walk:`")])
    objective = spec.optimize.objective
    if objective.max_margin or objective.min_duration or objective.min_peak_torque:
        raise InputError(
            [
                document.problem(
                    ("optimize", "objective"), "max_speed is optimized on its own: set the other weights to 0"
                )
            ]
        )
    found = []
    for name, (lower, upper) in spec.optimize.free.items():
        if name not in SPEED_VARIABLES:
            raise InputError(
                [
                    document.problem(
                        ("optimize", "free", name),
                        f"'{name}' cannot be freed for max_speed; free {', '.join(SPEED_VARIABLES)}",
                    )
                ]
            )
        found.append(free_variable(spec, document, name, lower, upper))
    if not found:
        raise InputError([document.problem(("optimize", "free"), "no free variables")])
    return found


class _Search:
    """Evaluations of candidate values, cached by value."""

    def __init__(self, spec: PhaseFile, document: YamlDocument, variables: list[FreeVariable]):
        self.spec, self.document, self.variables = spec, document, variables
        self.cache: dict[tuple[float, ...], Evaluation] = {}

    def __call__(self, values: np.ndarray) -> Evaluation:
        key = tuple(float(v) for v in values)
        if key not in self.cache:
            self.cache[key] = self._evaluate(values)
        return self.cache[key]

    def _evaluate(self, values: np.ndarray) -> Evaluation:
        spec = with_values(self.spec, {v.path: float(x) for v, x in zip(self.variables, values, strict=True)})
        try:
            gait = gait_from_spec(spec, self.document)
        except InputError as error:
            return Evaluation(0.0, 0.0, None, str(error.problems[0].message))
        analysis = analyser_for(gait).analyse(gait)
        displacement = analysis.trajectory.net_displacement
        speed = math.hypot(displacement.dx_m, displacement.dy_m) / gait.duration_s
        return Evaluation(speed, gait.duration_s, run_checks(analysis))


def _failed(report: GaitReport | None, problem: str) -> str:
    if report is None:
        return f"does not load: {problem}"
    return ", ".join(
        f"{r.name} (worst {r.worst:.4g} {r.unit}, limit {r.limit:.4g})"
        for r in report.results
        if r.status is Status.FAIL
    )


def optimize_speed(path: Path, spec: PhaseFile, document: YamlDocument) -> OptimizeResult:
    """Search the fastest variables that pass every check (module docstring); the result carries the
    file with them written back, comments and layout kept. Raises `OptimizeError` when the file's own
    values fail (nothing to start from) or no candidate passes."""
    variables = speed_variables(spec, document)
    search = _Search(spec, document, variables)
    lower = np.array([v.lower for v in variables])
    upper = np.array([v.upper for v in variables])
    started = time.perf_counter()
    x = np.round(np.array([v.start for v in variables]), WRITE_DECIMALS)
    best = first = search(x)
    if not first.passed:
        raise OptimizeError(
            f"the file's own values fail: {_failed(first.report, first.problem)}; max_speed starts from a "
            "gait that passes every check; nothing written"
        )
    step = FIRST_STEP * (upper - lower)
    while np.any(step > LAST_STEP * (upper - lower)) and len(search.cache) < MAX_EVALUATIONS:
        trials = []
        for i in range(len(variables)):
            for sign in (1.0, -1.0):
                trial = x.copy()
                trial[i] = np.round(np.clip(x[i] + sign * step[i], lower[i], upper[i]), WRITE_DECIMALS)
                if trial[i] != x[i]:
                    trials.append(trial)
        candidates = [(search(trial), trial) for trial in trials[: MAX_EVALUATIONS - len(search.cache)]]
        better = [(c, t) for c, t in candidates if c.passed and c.speed_m_s > best.speed_m_s + 1e-6]
        if better:
            best, x = max(better, key=lambda pair: pair[0].speed_m_s)
        else:
            step = step / 2
    solve_s = time.perf_counter() - started
    if best.report is None:
        raise OptimizeError("no candidate passed; nothing written")
    result = OptimizeResult(
        variables,
        x,
        first.report,  # type: ignore[arg-type]
        best.report,
        "pattern search",
        len(search.cache),
        solve_s,
        first.duration_s,
        best.duration_s,
    )
    result.summary = _summary(result, first, best)
    result.file_text = written_back(path, variables, x)
    return result


def _summary(result: OptimizeResult, first: Evaluation, best: Evaluation) -> str:
    lines = [f"max_speed: pattern search, {result.iterations} gaits checked, {result.solve_s:.1f} s"]
    lines.append(f"  {'variable':36s} {'before':>10s} {'after':>10s}   bounds")
    for variable, value in zip(result.variables, result.values, strict=True):
        lines.append(
            f"  {variable.name:36s} {variable.start:10.4f} {value:10.4f}   [{variable.lower:g}, {variable.upper:g}]"
        )
    lines.append(f"  {'mean speed [m/s]':36s} {first.speed_m_s:10.4f} {best.speed_m_s:10.4f}")
    lines.append(f"  {'duration [s]':36s} {first.duration_s:10.2f} {best.duration_s:10.2f}")
    binding = min(
        (r for r in result.after.results if r.status is Status.PASS and r.unit == "ratio"),
        key=lambda r: r.limit - r.worst,
    )
    lines.append(
        f"  closest check: {binding.name} {binding.worst:.4g} of {binding.limit:.4g} ({binding.where.detail})"
    )
    lines.append("  checks: before pass, after pass")
    return "\n".join(lines)
