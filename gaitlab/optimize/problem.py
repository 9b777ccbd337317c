"""The NLP of `gaitlab optimize` (CasADi Opti, IPOPT): decision variables, constraints per
collocation sample, the objective, the solve and the check of its solution."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from controllers.gravity import gravity_blend, right_support_weight
from gaitlab.analysis import GaitAnalysis, analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.checks.result import GaitReport, Status
from gaitlab.errors import OptimizeError
from gaitlab.model.kinematics import LegKinematics, leg_kinematics
from gaitlab.model.stability import SupportPolygon, phase_polygons
from gaitlab.optimize.report import before_value, format_optimize_report
from gaitlab.optimize.variables import (
    CollocationSamples,
    FreeVariable,
    collocation_samples,
    free_variables,
    with_values,
    written_back,
)
from gaitlab.phases.gait import Gait
from gaitlab.phases.load import gait_from_spec, gait_robot
from gaitlab.phases.schema import PhaseFile, PhaseKind
from runtime.config import load_yaml, validate
from runtime.errors import InputError
from runtime.maths.profile import cosine_profile, cosine_profile_acceleration
from runtime.robot.side import Side

GRAVITY_M_S2 = 9.81
"""Gravity of the cart-table ZMP constraint [m/s²]."""
ZMP_SAFETY_M = 0.02
"""Extra margin on the cart-table ZMP, which neglects angular momentum, when durations are free [m]."""
WRITE_DECIMALS = 4
"""Decimals of the values written back into the phase file."""
CLEARANCE_M = 0.005
"""Height the swing sole's corners keep above the ground in the middle of a swing [m]."""


@dataclass
class OptimizeResult:
    """Before/after figures of an optimization, the solver's account, and the new phase file."""

    variables: list[FreeVariable]
    values: np.ndarray
    before: GaitReport
    after: GaitReport
    status: str
    iterations: int
    solve_s: float
    duration_before_s: float
    duration_after_s: float
    file_text: str = ""
    """The phase file with the new values, comments and layout kept."""
    summary: str = ""
    """What a designer reads: variables and figures before and after."""


@dataclass
class _Problem:
    """The Opti instance and what its constraints are built from."""

    opti: ca.Opti
    p: ca.MX
    """Free variables (n_p,)."""
    q: ca.MX
    """Leg joints at each collocation sample (12, K) [rad]."""
    worst_margin: ca.MX
    peak_torque: ca.MX
    """Largest |τ_g| as a fraction of the torque limit."""
    gait: Gait
    legs: LegKinematics
    q_other: np.ndarray
    polygons: list[SupportPolygon]
    samples: CollocationSamples
    durations_free: bool


def _smooth_norm(vector: ca.MX) -> ca.MX:
    """|v| with a finite derivative at v = 0 (the CoM right above a sole), off by at most 1 µm [m]."""
    return ca.sqrt(ca.sumsqr(vector) + 1e-12)


def _swing_middle(gait: Gait, phase: int, tau: float) -> bool:
    """Whether (phase, τ) lies in the middle half of a swing (lift τ ≥ ½, land τ ≤ ½, kicks inside)."""
    phases = gait.phases
    if phases[phase].kind is not PhaseKind.SINGLE_SUPPORT:
        return False
    first = phase == 0 or phases[phase - 1].kind is not PhaseKind.SINGLE_SUPPORT
    last = phase == len(phases) - 1 or phases[phase + 1].kind is not PhaseKind.SINGLE_SUPPORT
    return not ((first and tau < 0.5) or (last and tau > 0.5) or (last and tau == 1.0))


def _initial_joints(
    start: GaitAnalysis, gait: Gait, samples: CollocationSamples, legs: LegKinematics
) -> np.ndarray:
    """(K, 12) leg joints of the CLIK at each collocation sample: the NLP's starting point [rad]."""
    durations = np.array([p.duration_s for p in gait.phases])
    times = np.r_[0.0, np.cumsum(durations)][samples.phase] + samples.tau * durations[samples.phase]
    rows = np.clip(np.round(times * start.trajectory.rate_hz).astype(int), 0, len(start.trajectory) - 1)
    return legs.split(start.ik.q_rad[rows])[0]


def _constrain_sample(problem: _Problem, k: int, phase_index: int, tau: float) -> None:
    """IK, joint limits, static margin, static torque, clearance, ZMP and (durations free) speed."""
    opti, p, q, legs, samples = problem.opti, problem.p, problem.q, problem.legs, problem.samples
    robot = legs.robot
    phase = problem.gait.phases[phase_index]
    stance = legs.rooted_at(phase.stance)
    task, *_ = stance.task_function(q[:, k], problem.q_other)
    desired = samples.task_base[k] + ca.mtimes(ca.DM(samples.task_gain[k]), p)
    opti.subject_to(task - desired == 0)
    lower_q, upper_q = legs.split(robot.limits.lower_rad)[0], legs.split(robot.limits.upper_rad)[0]
    opti.subject_to(opti.bounded(lower_q, q[:, k], upper_q))
    polygon = problem.polygons[phase_index]
    residual = polygon.offsets_m - ca.mtimes(ca.DM(polygon.normals), task[0:2])
    opti.subject_to(problem.worst_margin <= residual)
    left, _ = legs.rooted_at(Side.LEFT).gravity_function(q[:, k], problem.q_other)
    right, _ = legs.rooted_at(Side.RIGHT).gravity_function(q[:, k], problem.q_other)
    if phase.kind is PhaseKind.SINGLE_SUPPORT:
        gravity = right if phase.stance is Side.RIGHT else left
    else:
        d_stance = _smooth_norm(task[0:2])
        d_swing = _smooth_norm(task[0:2] - task[3:5])
        d_left, d_right = (d_stance, d_swing) if phase.stance is Side.LEFT else (d_swing, d_stance)
        gravity = gravity_blend(right_support_weight(d_left, d_right), right, left)
    torque_limit = legs.split(robot.limits.torque_Nm)[0]
    peak = problem.peak_torque
    opti.subject_to(opti.bounded(-peak * torque_limit, gravity, peak * torque_limit))
    if _swing_middle(problem.gait, phase_index, tau):
        _, corners = stance.corners_function(q[:, k], problem.q_other)
        opti.subject_to(corners[:, 2] >= CLEARANCE_M)
    if 0 < tau < 1:
        _constrain_speed_and_zmp(problem, k, phase_index, tau, task, polygon)


def _constrain_speed_and_zmp(
    problem: _Problem, k: int, phase_index: int, tau: float, task: ca.MX, polygon: SupportPolygon
) -> None:
    """The cart-table ZMP inside the polygon by the robot's required ZMP margin and `ZMP_SAFETY_M`;
    with durations free, joint speeds within 90 % of their limits."""
    opti, p, samples, legs = problem.opti, problem.p, problem.samples, problem.legs
    stance = legs.rooted_at(problem.gait.phases[phase_index].stance)
    duration = samples.duration_base[phase_index] + ca.mtimes(
        ca.DM(samples.duration_gain[phase_index][None, :]), p
    )
    delta = samples.delta_base[k] + ca.mtimes(ca.DM(samples.delta_gain[k]), p)
    if problem.durations_free:
        _, rate_shape = cosine_profile(np.array([tau]))
        velocity = delta * float(rate_shape[0]) / duration
        jacobian = stance.jacobian_function(problem.q[:, k], problem.q_other)
        qd = opti.variable(12)
        opti.subject_to(ca.mtimes(jacobian, qd) == velocity)  # rpy rates ≈ ω for the small angles of a gait
        speed_limit = legs.split(legs.robot.limits.velocity_rad_s)[0]
        opti.subject_to(opti.bounded(-0.9 * speed_limit, qd, 0.9 * speed_limit))
        opti.set_initial(qd, 0)
    acceleration = delta[0:3] * float(cosine_profile_acceleration(np.asarray(tau))) / duration**2
    zmp = task[0:2] - task[2] / GRAVITY_M_S2 * acceleration[0:2]
    zmp_residual = polygon.offsets_m - ca.mtimes(ca.DM(polygon.normals), zmp)
    opti.subject_to(zmp_residual >= ZMP_SAFETY_M + legs.robot.required_zmp_margin_m)


def _objective(problem: _Problem, spec: PhaseFile, variables: list[FreeVariable], repair: bool) -> ca.MX:
    """Least change (repair), or the file's weighted objective plus a little of it."""
    p0 = np.array([v.start for v in variables])
    span = np.array([v.upper - v.lower for v in variables])
    change = ca.sumsqr((problem.p - p0) / span)
    weights = spec.optimize.objective if spec.optimize is not None else None
    if repair or weights is None:
        return change if repair else 1e-3 * change
    samples = problem.samples
    total_duration = ca.sum1(samples.duration_base + ca.mtimes(ca.DM(samples.duration_gain), problem.p))
    return (
        1e-3 * change
        - weights.max_margin * problem.worst_margin * 100
        + weights.min_duration * total_duration
        + weights.min_peak_torque * problem.peak_torque
    )


def _solve(problem: _Problem) -> tuple[np.ndarray, str, int, float]:
    """IPOPT: the free variables' values, the return status, iterations and solve time [s]."""
    opti = problem.opti
    opti.solver(
        "ipopt", {"print_time": False}, {"print_level": 0, "max_iter": 1000, "tol": 1e-8, "sb": "yes"}
    )
    started = time.perf_counter()
    try:
        solution = opti.solve()
    except RuntimeError:
        stats = opti.stats()
        raise OptimizeError(
            f"IPOPT did not solve ({stats.get('return_status')}, {stats.get('iter_count')} iterations); "
            f"{_most_violated(opti)}; nothing written"
        ) from None
    values = np.array(solution.value(problem.p)).reshape(-1)
    stats = solution.stats()
    return values, stats["return_status"], int(stats["iter_count"]), time.perf_counter() - started


def optimize_phase_file(path: Path, repair: bool = False) -> OptimizeResult:
    """Optimize (or, with `repair`, minimally change) the free variables of phase file `path`.

    Returns the result with the new file text when the optimized gait passes every check; raises
    `OptimizeError` (nothing to write) when IPOPT fails or the solution fails a check, and
    `InputError` for a bad phase file.
    """
    document = load_yaml(path)
    spec = validate(PhaseFile, document)
    if spec.optimize is not None and spec.optimize.objective.max_speed > 0 and not repair:
        from gaitlab.optimize.speed import optimize_speed

        return optimize_speed(path, spec, document)
    variables = free_variables(spec, document)
    gait = gait_from_spec(spec, document, check=False)
    robot = gait_robot(gait)
    analyser = analyser_for(gait)
    start = analyser.analyse(gait)
    before = run_checks(start)
    samples = collocation_samples(spec, document, variables)
    legs = leg_kinematics(robot)
    opti = ca.Opti()
    problem = _Problem(
        opti=opti,
        p=opti.variable(len(variables)),
        q=opti.variable(12, len(samples.phase)),
        worst_margin=opti.variable(),
        peak_torque=opti.variable(),
        gait=gait,
        legs=legs,
        q_other=legs.split(robot.q_standing_rad)[1],
        polygons=phase_polygons(gait, robot),
        samples=samples,
        durations_free=any(v.is_duration for v in variables),
    )
    opti.subject_to(
        opti.bounded(
            np.array([v.lower for v in variables]), problem.p, np.array([v.upper for v in variables])
        )
    )
    for k, (i, tau) in enumerate(zip(samples.phase, samples.tau, strict=True)):
        _constrain_sample(problem, k, int(i), float(tau))
    required = gait.required_static_margin_m
    opti.subject_to(problem.worst_margin >= required)
    reserve = gait.max_torque_fraction  # the static torque bounds the planned one from below
    opti.subject_to(opti.bounded(0, problem.peak_torque, reserve))
    opti.minimize(_objective(problem, spec, variables, repair))
    opti.set_initial(problem.p, np.array([v.start for v in variables]))
    opti.set_initial(problem.q, _initial_joints(start, gait, samples, legs).T)
    opti.set_initial(problem.worst_margin, max(required, float(before_value(before, "static_margin"))))
    opti.set_initial(problem.peak_torque, min(reserve, float(before_value(before, "static_torque"))))
    values, status, iterations, solve_s = _solve(problem)
    rounded = np.round(values, WRITE_DECIMALS)
    new_spec = with_values(spec, {v.path: float(x) for v, x in zip(variables, rounded, strict=True)})
    try:
        new_gait = gait_from_spec(new_spec, document)
    except InputError as error:
        raise OptimizeError(f"the optimized variables give a gait that does not load: {error}") from None
    after = run_checks(analyser.analyse(new_gait))
    result = OptimizeResult(
        variables, rounded, before, after, status, iterations, solve_s, gait.duration_s, new_gait.duration_s
    )
    result.summary = format_optimize_report(result, repair)
    if not after.passed:
        failed = ", ".join(
            f"{r.name} (worst {r.worst:.4g} {r.unit}, limit {r.limit:.4g})"
            for r in after.results
            if r.status is Status.FAIL
        )
        raise OptimizeError(
            f"{result.summary}\nthe optimized gait fails gaitlab check: {failed}; nothing written"
        )
    result.file_text = written_back(path, variables, rounded)
    return result


def _most_violated(opti: ca.Opti) -> str:
    """Name the most violated constraint of the last iterate (from IPOPT's debug values)."""
    try:
        g = np.array(opti.debug.value(opti.g)).reshape(-1)
        lower = np.array(opti.debug.value(opti.lbg)).reshape(-1)
        upper = np.array(opti.debug.value(opti.ubg)).reshape(-1)
    except RuntimeError:
        return "no iterate to inspect"
    violation = np.maximum(lower - g, g - upper)
    k = int(np.argmax(violation))
    return f"most violated constraint #{k}: {opti.debug.g_describe(k)} by {violation[k]:.3g}"
