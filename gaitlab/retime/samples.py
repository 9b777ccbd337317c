"""The retimed gait at 1 kHz: resampled along each phase's timing, analysed like any gait, and
checked sample by sample against the limits the retiming enforced."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gaitlab.analysis import Analyser, GaitAnalysis, analyser_for
from gaitlab.checks.result import CheckResult, Status, where
from gaitlab.ik import SIDES_BY_FLAG, IkSolution
from gaitlab.model.dynamics import InverseDynamics, dynamics_of, load_on_stance, motor_torque_ratio
from gaitlab.phases.gait import Gait
from gaitlab.phases.posture import SWING, SWING_RPY, TORSO_RPY
from gaitlab.phases.trajectory import Trajectory, phase_start_times_s, sample
from gaitlab.retime.constraints import JOINT_ACCELERATION_LIMIT_RAD_S2
from gaitlab.retime.phase import PhaseSolution
from runtime.maths.profile import cosine_profile
from runtime.maths.rotations import rpy_to_matrix

LIMIT_TOLERANCE = 1e-9
"""Slack allowed on ratio checks of the exported samples (floating point only)."""


@dataclass(frozen=True)
class SampleLimits:
    """Per-sample limit use of a retimed gait (one row per exported sample)."""

    velocity_ratio: np.ndarray
    """(n, nq) |q̇| / v_max."""
    acceleration_ratio: np.ndarray
    """(n, 12) |q̈_leg| / JOINT_ACCELERATION_LIMIT_RAD_S2."""
    torque_Nm: np.ndarray
    """(n, nq) inverse-dynamics torque with the stance foot fixed, armature included [N·m]."""
    torque_ratio: np.ndarray
    """(n, nq) (|τ + d q̇| + f_c) / (F τ_max), F the gait's `max_torque_fraction` (`motor_torque_ratio`)."""
    zmp_margin_m: np.ndarray
    """(n,) full-dynamics ZMP margin [m] (NaN where the foot would lift)."""
    zmp_excursion_m: np.ndarray
    """(n,) max over x, y of |p − c_xy|, the ZMP's distance from the CoM's ground projection [m]."""


@dataclass(frozen=True)
class RetimedSamples:
    """The retimed gait (phases with their new durations) and its joints at every sample, robot
    order: q [rad], q̇ [rad/s], q̈ [rad/s²] (arms and head still)."""

    gait: Gait
    trajectory: Trajectory
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


def resample(
    original: GaitAnalysis, solutions: Sequence[PhaseSolution], analyser: Analyser, rate_hz: float
) -> RetimedSamples:
    """The retimed gait at `rate_hz`: each phase's duration rounded up to whole sample periods (a
    uniform slow-down by less than one period, which keeps every constraint: each one's feasible
    (u, x) set is convex and contains rest); q = q(s(t)), q̇ = q′ ṡ, q̈ = q′ s̈ + q″ ṡ² from
    `PathTiming` (or toppra's spline, output="spline"), and the task vector at s(t), from which the
    swing sole's planned pose in the world follows as in `gaitlab.phases.trajectory.sample`. A phase
    that keeps its designed timing (`PhaseSolution.kept`) has the samples of `original`, the analysis
    of the gait as designed at `rate_hz`."""
    gait, legs = original.gait, analyser.legs
    retimed = retimed_gait(gait, [rounded_duration_s(sol.duration_s, rate_hz) for sol in solutions])
    bookkeeping = sample(retimed, rate_hz)
    starts, designed_starts = phase_start_times_s(retimed), phase_start_times_s(gait)
    n = len(bookkeeping)
    original_leg, original_qd_leg = legs.split(original.ik.q_rad)[0], legs.split(original.ik.qd_rad_s)[0]
    original_qdd_leg = legs.split(original.qdd_rad_s2)[0]
    q_leg, qd_leg, qdd_leg = np.empty((n, 12)), np.zeros((n, 12)), np.zeros((n, 12))
    q_other = np.empty((n, legs.n_other))
    task, task_rate = np.empty((n, 12)), np.zeros((n, 12))
    for k, (solution, phase) in enumerate(zip(solutions, retimed.phases, strict=True)):
        rows = np.flatnonzero(bookkeeping.phase_index == k)
        local = np.clip(bookkeeping.time_s[rows] - starts[k], 0.0, phase.duration_s)
        path = solution.path
        q_other[rows] = path.q_other_rad
        designed_s = gait.phases[k].duration_s
        delta = phase.end.vector - phase.start.vector
        if solution.kept:
            same = np.minimum(
                np.round((designed_starts[k] + local) * rate_hz).astype(int), len(original_leg) - 1
            )
            q_leg[rows], qd_leg[rows] = original_leg[same], original_qd_leg[same]
            qdd_leg[rows] = original_qdd_leg[same]
            task[rows] = original.trajectory.task[same]
            task_rate[rows] = original.trajectory.task_rate[same]
            continue
        if solution.timing is None:
            q_leg[rows] = path.q_leg_grid[0]
            tau = local / phase.duration_s
            sigma, rate = cosine_profile(tau)
            task[rows] = phase.start.vector + sigma[:, None] * delta
            task_rate[rows] = rate[:, None] * delta / phase.duration_s
            continue
        scale = solution.duration_s / phase.duration_s  # ≤ 1: the rounding slows down
        t = np.minimum(local * scale, solution.duration_s)
        s, sd, sdd = solution.timing(np.minimum(t, solution.timing.duration_s))
        sd, sdd = scale * sd, scale**2 * sdd
        if solution.spline is not None:
            q_leg[rows] = solution.spline(t)
            qd_leg[rows] = scale * solution.spline(t, 1)
            qdd_leg[rows] = scale**2 * solution.spline(t, 2)
        else:
            q_leg[rows] = path.spline(s)
            dq = path.spline(s, 1)
            qd_leg[rows] = dq * sd[:, None]
            qdd_leg[rows] = path.spline(s, 2) * (sd**2)[:, None] + dq * sdd[:, None]
        task[rows] = phase.start.vector + (s / designed_s)[:, None] * delta
        task_rate[rows] = (sd / designed_s)[:, None] * delta
    swing_to_stance = np.zeros((n, 4, 4))
    swing_to_stance[:, :3, :3] = rpy_to_matrix(task[:, SWING_RPY])
    swing_to_stance[:, :3, 3] = task[:, SWING]
    swing_to_stance[:, 3, 3] = 1.0
    swing_to_world = bookkeeping.transform_stance_to_world @ swing_to_stance
    left = bookkeeping.stance_is_left[:, None, None]
    trajectory = dataclasses.replace(
        bookkeeping,
        task=task,
        task_rate=task_rate,
        transform_left_sole_to_world=np.where(left, bookkeeping.transform_stance_to_world, swing_to_world),
        transform_right_sole_to_world=np.where(left, swing_to_world, bookkeeping.transform_stance_to_world),
    )
    zero_other = np.zeros_like(q_other)
    return RetimedSamples(
        retimed,
        trajectory,
        legs.join(q_leg, q_other),
        legs.join(qd_leg, zero_other),
        legs.join(qdd_leg, zero_other),
    )


def _orientation_error(actual: np.ndarray, desired: np.ndarray) -> np.ndarray:
    """(n, 3) e_o = ½ Σ columns (actual × desired) (eq. 8)."""
    return 0.5 * np.cross(actual.transpose(0, 2, 1), desired.transpose(0, 2, 1)).sum(axis=1)


def analyse_samples(gait: Gait, analyser: Analyser, samples: RetimedSamples) -> GaitAnalysis:
    """Everything `Analyser.analyse` computes, for a given joint trajectory instead of the CLIK's.

    The "IK residuals" are those of the retimed joints against the task at the retimed progress s(t).
    """
    legs, trajectory = analyser.legs, samples.trajectory
    _, placements = dynamics_of(analyser)
    n = len(trajectory)
    q_leg, q_other = legs.split(samples.q)
    com, swing_position = np.empty((n, 3)), np.empty((n, 3))
    swing_rotation, torso_rotation = np.empty((n, 3, 3)), np.empty((n, 3, 3))
    for is_left, _ in SIDES_BY_FLAG:
        rows = np.flatnonzero(trajectory.stance_is_left == is_left)
        if len(rows) == 0:
            continue
        out = analyser.sample_functions[is_left](q_leg[rows], q_other[rows])
        com[rows], swing_position[rows], swing_rotation[rows] = out[0], out[1], out[2]
        torso_rotation[rows] = placements[is_left](q_leg[rows], q_other[rows])[1]
    task = trajectory.task
    position_error = np.linalg.norm(np.hstack([task[:, :3] - com, task[:, SWING] - swing_position]), axis=1)
    orientation_error = np.linalg.norm(
        np.hstack(
            [
                _orientation_error(torso_rotation, rpy_to_matrix(task[:, TORSO_RPY])),
                _orientation_error(swing_rotation, rpy_to_matrix(task[:, SWING_RPY])),
            ]
        ),
        axis=1,
    )
    ik = IkSolution(samples.q, samples.qd, position_error, orientation_error, np.zeros(n))
    return analyser.analyse_joints(gait, trajectory, ik, samples.qdd)


def sample_limits(analysis: GaitAnalysis, dynamics: InverseDynamics) -> SampleLimits:
    """Limit use at every exported sample (see `SampleLimits`)."""
    robot, ik = analysis.robot, analysis.ik
    legs = dynamics.legs
    trajectory = analysis.trajectory
    load = load_on_stance(
        analysis.alpha, trajectory.stance_is_left, trajectory.contact_left & trajectory.contact_right
    )
    torque = dynamics.torque(ik.q_rad, ik.qd_rad_s, analysis.qdd_rad_s2, trajectory.stance_is_left, load)
    zmp_margin = np.where(
        np.isnan(analysis.position_zmp_in_stance_m).any(axis=1), np.nan, analysis.zmp_margin.margin_m
    )
    return SampleLimits(
        velocity_ratio=np.abs(ik.qd_rad_s) / robot.limits.velocity_rad_s,
        acceleration_ratio=np.abs(legs.split(analysis.qdd_rad_s2)[0]) / JOINT_ACCELERATION_LIMIT_RAD_S2,
        torque_Nm=torque,
        torque_ratio=motor_torque_ratio(robot, torque, ik.qd_rad_s) / analysis.gait.max_torque_fraction,
        zmp_margin_m=zmp_margin,
        zmp_excursion_m=np.abs(
            analysis.position_zmp_in_stance_m - analysis.position_com_in_stance_m[:, :2]
        ).max(axis=1),
    )


def _ratio_result(
    analysis: GaitAnalysis, name: str, ratio: np.ndarray, joints: Sequence[str], description: str
) -> CheckResult:
    ranked = np.where(np.isnan(ratio), np.inf, ratio)
    k, j = np.unravel_index(int(np.argmax(ranked)), ranked.shape)
    worst = float(ranked[k, j])
    return CheckResult(
        name,
        Status.PASS if worst <= 1.0 + LIMIT_TOLERANCE else Status.FAIL,
        worst,
        1.0,
        "ratio",
        where(analysis, int(k), joints[int(j)]),
        description,
    )


def boundary_samples(gait: Gait, rate_hz: float, count: int) -> np.ndarray:
    """Sample indices at the start of every phase and at the end of the gait. (A sample exactly at a
    phase boundary can carry the previous phase's index: `sample` compares times with summed
    durations in floating point.)"""
    starts = np.r_[phase_start_times_s(gait), gait.duration_s]
    return np.minimum(np.round(starts * rate_hz).astype(int), count - 1)


def retime_checks(
    analysis: GaitAnalysis,
    limits: SampleLimits,
    required_zmp_margin_m: float,
    zmp_excursion_m: float,
    retimed_rows: np.ndarray,
) -> tuple[CheckResult, ...]:
    """The checks retiming adds to `run_checks`, on the exported samples: speed, acceleration, torque
    and |ZMP − CoM| everywhere; the ZMP margin and rest at the phase boundaries on the samples of the
    retimed phases (`retimed_rows`, (n,) bool): a phase that keeps its designed timing keeps the ZMP
    margin `gaitlab check` accepted, and its CLIK's speed at its ends (~1e-4 rad/s)."""
    robot = analysis.robot
    legs = analyser_for(analysis.gait).legs
    rest = boundary_samples(analysis.gait, analysis.trajectory.rate_hz, len(analysis.trajectory))
    speed_at_rest = np.where(retimed_rows[rest], np.abs(analysis.ik.qd_rad_s[rest]).max(axis=1), 0.0)
    r = int(np.argmax(speed_at_rest))
    excursion = np.where(np.isnan(limits.zmp_excursion_m), np.inf, limits.zmp_excursion_m)
    e = int(np.argmax(excursion))
    results = [
        _ratio_result(
            analysis, "retime_velocity_limits", limits.velocity_ratio, robot.joint_names, "|q̇| / speed limit"
        ),
        _ratio_result(
            analysis,
            "retime_acceleration_limits",
            limits.acceleration_ratio,
            legs.leg_joint_names,
            f"|q̈| / {JOINT_ACCELERATION_LIMIT_RAD_S2:g} rad/s² (legs)",
        ),
        _ratio_result(
            analysis,
            "retime_torque_limits",
            limits.torque_ratio,
            robot.joint_names,
            "(|τ + d q̇| + f_c) / motor torque limit; τ from inverse dynamics, stance foot fixed",
        ),
        CheckResult(
            "retime_zmp_excursion",
            Status.PASS if excursion[e] <= zmp_excursion_m * (1 + LIMIT_TOLERANCE) else Status.FAIL,
            float(excursion[e]),
            zmp_excursion_m,
            "m",
            where(analysis, e, "max over x, y of |ZMP − CoM|"),
            "ZMP (full dynamics) near the CoM's ground projection, what the runtime can play",
        ),
        CheckResult(
            "rest_at_phase_boundaries",
            Status.PASS if speed_at_rest[r] <= 1e-9 else Status.FAIL,
            float(speed_at_rest[r]),
            1e-9,
            "rad/s",
            where(analysis, int(rest[r]), "largest |q̇| at a phase boundary"),
            "every retimed phase starts and ends at rest",
        ),
    ]
    if retimed_rows.any():
        margin = np.where(np.isnan(limits.zmp_margin_m), -np.inf, limits.zmp_margin_m)
        k = int(np.argmin(np.where(retimed_rows, margin, np.inf)))
        results.insert(
            3,
            CheckResult(
                "retime_zmp_margin",
                Status.PASS if margin[k] >= required_zmp_margin_m - 1e-12 else Status.FAIL,
                float(margin[k]),
                required_zmp_margin_m,
                "m",
                where(analysis, k, f"edge {analysis.zmp_margin.edge_index[k]}"),
                "ZMP (full dynamics) inside the support polygon by the required margin (retimed phases)",
            ),
        )
    return tuple(results)


def rounded_duration_s(duration_s: float, rate_hz: float) -> float:
    """A duration rounded up to whole sample periods (at least one) [s]."""
    return max(1, math.ceil(duration_s * rate_hz - 1e-6)) / rate_hz


def retimed_gait(gait: Gait, durations: Sequence[float]) -> Gait:
    phases = tuple(dataclasses.replace(p, duration_s=d) for p, d in zip(gait.phases, durations, strict=True))
    return dataclasses.replace(gait, name=f"{gait.name}_retimed", phases=phases)
