"""Retiming a whole gait: every phase retimed, the 1 kHz samples checked, failing phases tightened
and retimed again, and the joint table built when every check passes (see the package docstring)."""

from __future__ import annotations

import json
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gaitlab import strict_json
from gaitlab.analysis import Analyser, GaitAnalysis, analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.checks.result import GaitReport, Status
from gaitlab.errors import RetimeError
from gaitlab.model.dynamics import InverseDynamics, dynamics_of
from gaitlab.phases.gait import Gait
from gaitlab.phases.trajectory import DEFAULT_RATE_HZ
from gaitlab.retime.constraints import (
    JOINT_ACCELERATION_LIMIT_RAD_S2,
    ZMP_EXCURSION_M,
    KinematicLimits,
    ZmpModelName,
    zmp_margin_at_rest_m,
)
from gaitlab.retime.path import PathDynamics, PhasePath, path_dynamics, phase_paths
from gaitlab.retime.phase import OutputName, PhaseRetiming, PhaseSettings, PhaseSolution, retime_phase
from gaitlab.retime.samples import (
    LIMIT_TOLERANCE,
    SampleLimits,
    analyse_samples,
    resample,
    retime_checks,
    rounded_duration_s,
    sample_limits,
)
from runtime.table import JointTable

LIMIT_BACKOFF = 0.005
"""A phase whose samples break a speed, acceleration or torque limit by the ratio r > 1 is retimed
with its limits × (1 − LIMIT_BACKOFF)/r: the overshoot and half a percent."""

LIMIT_SCALE_STEP = 0.995
"""The largest limit factor of a retry: even a tiny overshoot tightens by half a percent."""

LIMIT_BACKOFF_LIFT = 0.9
"""Limit factor for a phase whose foot would lift off (f_z ≤ 0) somewhere on its samples."""

ZMP_MARGIN_STEP_M = 0.0005
"""Added to the shortfall when raising the ZMP margin of a phase whose samples broke it [m]."""

MAX_ATTEMPTS = 5
"""Retimings per gait (the first and up to four tightened ones)."""

REST_MARGIN_TOLERANCE_M = 1e-6
"""A required ZMP margin more than this above what a phase has at rest (`zmp_margin_at_rest_m`,
the CoM's static margin at its path's gridpoints) cannot be kept by any timing: the gait is refused.
Within it (the gridpoints lie on a spline through the samples `gaitlab check` saw), the phase is
retimed with the margin it has at rest [m]."""


# ---- inverse dynamics with the stance sole as the fixed root -----------------------------------


# ---- the path of one phase -------------------------------------------------------------------


# ---- toppra constraints ------------------------------------------------------------------------


# ---- retiming one phase --------------------------------------------------------------------------


# ---- the retimed gait ------------------------------------------------------------------------------


@dataclass(frozen=True)
class RetimeResult:
    """A retimed gait, its checks and (if they all pass) its joint table."""

    gait: str
    original_duration_s: float
    retimed_duration_s: float
    required_zmp_margin_m: float
    zmp_excursion_m: float
    """Largest |ZMP − CoM| per axis every sample keeps [m] (inf: not limited)."""
    zmp_model: ZmpModelName
    phases: tuple[PhaseRetiming, ...]
    attempts: int
    report: GaitReport | None
    analysis: GaitAnalysis | None
    limits: SampleLimits | None
    table: JointTable | None
    coefficients_s: float
    """Time for the torque and wrench coefficients along every path (compiled CasADi batches) [s]."""
    toppra_s: float
    """Time in toppra, all attempts: constraint assembly, seidel parameterization, output spline [s]."""
    seconds: float
    message: str = ""

    @property
    def passed(self) -> bool:
        return self.table is not None

    @property
    def speedup(self) -> float:
        return self.original_duration_s / self.retimed_duration_s if self.retimed_duration_s else math.nan

    @property
    def gridpoints(self) -> int:
        return sum(p.gridpoints for p in self.phases)


def _phase_failures(
    analysis: GaitAnalysis,
    limits: SampleLimits,
    settings: Sequence[PhaseSettings],
    retimed: Sequence[int],
    at_rest_m: Sequence[float],
    required_excursion_m: float,
    required_m: float,
) -> tuple[dict[int, PhaseSettings], dict[int, str]]:
    """For each retimed phase whose samples break a limit: tighter settings, or, where no setting
    can be tighter (its ZMP margin already at what the phase has at rest, `at_rest_m`), why not."""
    index = analysis.trajectory.phase_index
    tighter: dict[int, PhaseSettings] = {}
    stuck: dict[int, str] = {}
    for k in retimed:
        current = settings[k]
        rows = index == k
        if not rows.any():
            continue
        worst_ratio = max(
            float(limits.velocity_ratio[rows].max()),
            float(limits.acceleration_ratio[rows].max()),
            float(limits.torque_ratio[rows].max()),
        )
        margin = limits.zmp_margin_m[rows]
        lowest = -np.inf if np.isnan(margin).any() else float(margin.min())
        farthest = float(np.nanmax(limits.zmp_excursion_m[rows]))
        scale, zmp_margin, excursion = current.limit_scale, current.zmp_margin_m, current.zmp_excursion_m
        if worst_ratio > 1.0 + LIMIT_TOLERANCE:
            scale *= min(LIMIT_SCALE_STEP, (1 - LIMIT_BACKOFF) / worst_ratio)
        if lowest < required_m:
            if np.isfinite(lowest):
                zmp_margin = min(zmp_margin + required_m - lowest + ZMP_MARGIN_STEP_M, at_rest_m[k])
            else:  # the foot would lift: slow down
                scale *= LIMIT_BACKOFF_LIFT
        if farthest > required_excursion_m * (1 + LIMIT_TOLERANCE):
            shortfall = farthest - required_excursion_m + ZMP_MARGIN_STEP_M
            excursion = max(excursion - shortfall, 0.25 * required_excursion_m)
        if (scale, zmp_margin, excursion) != (
            current.limit_scale,
            current.zmp_margin_m,
            current.zmp_excursion_m,
        ):
            tighter[k] = PhaseSettings(scale, zmp_margin, excursion)
        elif lowest < required_m or farthest > required_excursion_m * (1 + LIMIT_TOLERANCE):
            stuck[k] = (
                f"its samples keep a ZMP margin of {lowest * 1000:.2f} mm (|ZMP - CoM| {farthest * 1000:.1f} mm) "
                f"with the toppra margin already at what the phase has at rest, {at_rest_m[k] * 1000:.2f} mm"
            )
    return tighter, stuck


@dataclass
class _Loop:
    """The state of the tightening loop: per-phase settings and solutions, and what came of them."""

    settings: list[PhaseSettings]
    solutions: list[PhaseSolution | None]
    attempts: int = 0
    toppra_s: float = 0.0
    retimed: GaitAnalysis | None = None
    limits: SampleLimits | None = None
    message: str = ""

    def keep(self, problem: _Problem, k: int, why: str) -> None:
        """Phase k keeps its designed timing, for the reason `why`."""
        self.solutions[k] = PhaseSolution.designed(problem.paths[k], self.settings[k], why)

    def retimed_phases(self) -> list[int]:
        return [k for k, s in enumerate(self.solutions) if s is not None and not s.kept]


@dataclass(frozen=True)
class _Problem:
    """What every attempt of one gait's retiming shares."""

    gait: Gait
    analyser: Analyser
    dynamics: InverseDynamics
    original: GaitAnalysis
    paths: list[PhasePath]
    along: list[PathDynamics | None]
    kinematic: KinematicLimits
    zmp_model: ZmpModelName
    output: OutputName
    rate_hz: float
    at_rest_m: list[float]
    """Per phase, the ZMP margin it has at rest (`zmp_margin_at_rest_m`; inf for a hold) [m]."""
    designed_breaks: list[str]
    """Per phase, the limits its designed timing breaks (`_designed_breaks`)."""


def _designed_breaks(
    original: GaitAnalysis, limits: SampleLimits, excursion_m: float, phases: int
) -> list[str]:
    """Per phase, which limit of the retiming other than the ZMP margin its designed timing breaks
    (speed, acceleration, torque with friction, |ZMP − CoM|), or "": where a phase may keep its
    designed timing. (Its ZMP margin is what `gaitlab check` accepted.)"""
    index = original.trajectory.phase_index
    broken = []
    for k in range(phases):
        rows = index == k
        found = [
            f"{name} at {ratio[rows].max():.2f}x its limit"
            for name, ratio in (
                ("speed", limits.velocity_ratio),
                ("acceleration", limits.acceleration_ratio),
                ("torque", limits.torque_ratio),
            )
            if rows.any() and ratio[rows].max() > 1.0 + LIMIT_TOLERANCE
        ]
        farthest = float(np.nanmax(limits.zmp_excursion_m[rows])) if rows.any() else 0.0
        if farthest > excursion_m * (1 + LIMIT_TOLERANCE):
            found.append(f"|ZMP - CoM| {farthest * 1000:.1f} mm of {excursion_m * 1000:.1f} mm")
        broken.append(", ".join(found))
    return broken


def _solve(problem: _Problem, loop: _Loop, k: int) -> None:
    """Retime phase k with its settings. Where toppra finds no timing, or none faster than designed,
    the phase keeps its designed timing if that keeps the limits (`_designed_breaks`); otherwise it
    takes the slower timing, or has none (`error`)."""
    solution = retime_phase(
        problem.paths[k],
        problem.along[k],
        problem.analyser.robot,
        problem.kinematic,
        problem.original.polygons[k],
        loop.settings[k],
        problem.zmp_model,
        problem.output,
        problem.gait.max_torque_fraction,
    )
    loop.toppra_s += solution.toppra_s
    loop.solutions[k] = solution
    settings, designed_s = solution.settings, problem.paths[k].phase.duration_s
    why = ""
    if solution.error:
        why = (
            f"no feasible timing within the limits ({solution.error}; limit scale {settings.limit_scale:.3f}, "
            f"ZMP margin {settings.zmp_margin_m * 1000:.2f} mm)"
        )
    elif not solution.path.hold and rounded_duration_s(solution.duration_s, problem.rate_hz) >= designed_s:
        limiting = max(solution.active, key=lambda name: solution.active[name] if name != "none" else -1)
        why = (
            f"the fastest timing within the limits, {solution.duration_s:.3f} s (limited by {limiting}), "
            f"is not faster than designed"
        )
    if why and not problem.designed_breaks[k]:
        loop.keep(problem, k, why)


def _retime_until_the_samples_hold(
    problem: _Problem, loop: _Loop, required_m: float, excursion_m: float, max_attempts: int
) -> None:
    """Retime the phases that need it, check the 1 kHz samples, tighten the phases that broke a limit,
    and again, until every retimed phase's samples hold. A phase that cannot be retimed faster within
    the limits keeps its designed timing (`_solve`), and so does one that cannot be tightened further
    or still breaks a limit when the attempts run out, if its designed timing keeps the limits;
    otherwise the gait has no table (loop.message says why), as where the required ZMP margin is more
    than a phase has even at rest: no timing can keep it."""
    impossible = [
        f"phase {p.index} '{p.phase.name}': no feasible timing (broken even at rest by the zmp constraint: "
        f"the phase has a margin of {problem.at_rest_m[p.index] * 1000:.1f} mm at rest, "
        f"ZMP margin {required_m * 1000:.1f} mm required)"
        for p in problem.paths
        if problem.at_rest_m[p.index] < required_m - REST_MARGIN_TOLERANCE_M
    ]
    if impossible:
        loop.message = "; ".join(impossible)
        return
    todo = set(range(len(problem.paths)))
    while True:
        loop.attempts += 1
        for k in sorted(todo):
            _solve(problem, loop, k)
        failed = [s for s in loop.solutions if s is not None and s.error and not s.kept]
        if failed:
            loop.message = "; ".join(
                f"phase {s.path.index} '{s.path.phase.name}': no feasible timing ({s.error}; limit scale "
                f"{s.settings.limit_scale:.3f}, ZMP margin {s.settings.zmp_margin_m * 1000:.1f} mm), and its "
                f"designed timing breaks {problem.designed_breaks[s.path.index]}"
                for s in failed
            )
            return
        retimed, limits = _analyse(problem, loop)
        tighter, stuck = _phase_failures(
            retimed,
            limits,
            loop.settings,
            loop.retimed_phases(),
            problem.at_rest_m,
            excursion_m,
            required_m,
        )
        ran_out = bool(tighter) and loop.attempts >= max_attempts
        if ran_out:
            stuck.update(
                {k: f"its samples still break a limit after {loop.attempts} attempts" for k in tighter}
            )
        unkeepable = [k for k in stuck if problem.designed_breaks[k]]
        if unkeepable:
            loop.message = "; ".join(
                f"phase {k} '{problem.paths[k].phase.name}': {stuck[k]}, and its designed timing breaks "
                f"{problem.designed_breaks[k]}"
                for k in unkeepable
            )
            return
        for k, why in stuck.items():
            loop.keep(problem, k, why)
        if ran_out or not tighter:
            if stuck:  # the designed samples replace the broken ones
                _analyse(problem, loop)
            return
        for k, value in tighter.items():
            loop.settings[k] = value
        todo = set(tighter)


def _analyse(problem: _Problem, loop: _Loop) -> tuple[GaitAnalysis, SampleLimits]:
    """The current solutions resampled at the rate, analysed, and their limit use (also kept in `loop`)."""
    done = [s for s in loop.solutions if s is not None]
    samples = resample(problem.original, done, problem.analyser, problem.rate_hz)
    loop.retimed = analyse_samples(samples.gait, problem.analyser, samples)
    loop.limits = sample_limits(loop.retimed, problem.dynamics)
    return loop.retimed, loop.limits


def _phase_retimings(paths: list[PhasePath], loop: _Loop, rate_hz: float) -> tuple[PhaseRetiming, ...]:
    return tuple(
        PhaseRetiming(
            name=p.phase.name,
            kind=p.phase.kind.value,
            stance=p.phase.stance.value,
            original_duration_s=p.phase.duration_s,
            retimed_duration_s=math.nan
            if s is None or (s.error and not s.kept)
            else rounded_duration_s(s.duration_s, rate_hz),
            gridpoints=0 if p.hold else len(p.s_grid),
            active=dict(s.active) if s is not None else {},
            limit_scale=loop.settings[p.index].limit_scale,
            zmp_margin_m=loop.settings[p.index].zmp_margin_m,
            zmp_excursion_m=loop.settings[p.index].zmp_excursion_m,
            hold=p.hold,
            discretization=s.discretization if s is not None else "interpolation",
            kept=s.kept if s is not None else "",
        )
        for p, s in zip(paths, loop.solutions, strict=True)
    )


DYNAMIC_NOT_RETIMED = (
    "a dynamic gait, not retimed: its CoM plan sets its timing (gaitlab export writes its table)"
)


def retime_gait(
    gait: Gait,
    zmp_margin_m: float | None = None,
    zmp_model: ZmpModelName = "full",
    rate_hz: float = DEFAULT_RATE_HZ,
    max_attempts: int = MAX_ATTEMPTS,
    output: OutputName = "constant_acceleration",
    zmp_excursion_m: float | None = None,
) -> RetimeResult:
    """Retime `gait`: the fastest timing within the limits, checked at `rate_hz`.

    `zmp_margin_m` [m] is the ZMP margin every exported sample must keep (default: the larger of the
    gait's required static margin and the robot's `required_zmp_margin_m`, which `gaitlab check`'s
    zmp_margin asks of every sample). The result holds the retimed table (named `<gait>_retimed`) if, and
    only if, every check passes. Raises `RetimeError` for a gait retiming cannot handle (moving
    arms, an unknown `zmp_model`, a dynamic gait).
    """
    from gaitlab.export import build_table

    started = time.perf_counter()
    if gait.dynamic is not None:
        raise RetimeError(f"{gait.name}: {DYNAMIC_NOT_RETIMED}")
    if zmp_model not in ("full", "point_mass"):
        raise RetimeError(f"zmp_model: expected 'full' or 'point_mass', found {zmp_model!r}")
    analyser = analyser_for(gait)
    required = (
        max(gait.required_static_margin_m, analyser.robot.required_zmp_margin_m)
        if zmp_margin_m is None
        else float(zmp_margin_m)
    )
    excursion = ZMP_EXCURSION_M if zmp_excursion_m is None else float(zmp_excursion_m)
    dynamics, _ = dynamics_of(analyser)
    original = analyser.analyse(gait, rate_hz)
    paths = phase_paths(original)
    started_dynamics = time.perf_counter()
    along = path_dynamics(paths, analyser, dynamics)
    coefficients_s = time.perf_counter() - started_dynamics
    problem = _Problem(
        gait,
        analyser,
        dynamics,
        original,
        paths,
        along,
        KinematicLimits(analyser.robot, analyser.legs.leg_joint_names),
        zmp_model,
        output,
        rate_hz,
        [
            math.inf if d is None else zmp_margin_at_rest_m(d, polygon)
            for d, polygon in zip(along, original.polygons, strict=True)
        ],
        _designed_breaks(original, sample_limits(original, dynamics), excursion, len(paths)),
    )
    loop = _Loop(
        [PhaseSettings(1.0, min(required, at_rest), excursion) for at_rest in problem.at_rest_m],
        [None] * len(paths),
    )
    _retime_until_the_samples_hold(problem, loop, required, excursion, max_attempts)
    phases = _phase_retimings(paths, loop, rate_hz)
    report: GaitReport | None = None
    table: JointTable | None = None
    retimed, limits = loop.retimed, loop.limits
    if retimed is not None and limits is not None and not loop.message:
        base = run_checks(retimed, gait.required_static_margin_m)
        kept = np.array([s is not None and bool(s.kept) for s in loop.solutions])
        retimed_rows = ~kept[retimed.trajectory.phase_index]
        report = GaitReport(
            base.gait,
            base.source,
            base.results + retime_checks(retimed, limits, required, excursion, retimed_rows),
        )
        if report.passed:
            table = _with_retime_metadata(
                build_table(retimed, report), gait, required, excursion, zmp_model, phases, loop.attempts
            )
        else:
            loop.message = "check failed: " + ", ".join(
                r.name for r in report.results if r.status is Status.FAIL
            )
    return RetimeResult(
        gait=gait.name,
        original_duration_s=gait.duration_s,
        retimed_duration_s=retimed.gait.duration_s if retimed is not None else math.nan,
        required_zmp_margin_m=required,
        zmp_excursion_m=excursion,
        zmp_model=zmp_model,
        phases=phases,
        attempts=loop.attempts,
        report=report,
        analysis=retimed,
        limits=limits,
        table=table,
        coefficients_s=coefficients_s,
        toppra_s=loop.toppra_s,
        seconds=time.perf_counter() - started,
        message=loop.message,
    )


def _with_retime_metadata(
    table: JointTable,
    gait: Gait,
    required_zmp_margin_m: float,
    zmp_excursion_m: float,
    zmp_model: ZmpModelName,
    phases: Sequence[PhaseRetiming],
    attempts: int,
) -> JointTable:
    metadata = dict(table.metadata)
    metadata["retimed_from"] = {
        "gait": gait.name,
        "duration_s": gait.duration_s,
        "phase_durations_s": [p.original_duration_s for p in phases],
        "method": "toppra (TOPP-RA, seidel), rest at every phase boundary",
        "zmp_model": zmp_model,
        "required_zmp_margin_m": required_zmp_margin_m,
        "zmp_excursion_m": zmp_excursion_m,
        "joint_acceleration_limit_rad_s2": JOINT_ACCELERATION_LIMIT_RAD_S2,
        "limit_scale": [p.limit_scale for p in phases],
        "zmp_margin_m": [p.zmp_margin_m for p in phases],
        "limiting_constraint": [p.limiting for p in phases],
        "kept_designed_timing": [p.kept or None for p in phases],
        "attempts": attempts,
    }
    return JointTable(table.arrays, json.loads(strict_json.dumps(metadata)))


# ---- report and command line ------------------------------------------------------------------------
