"""A dynamic gait's plan corrected for the full multibody dynamics, and what its checks and table need.

The pendulum model of `gaitlab.dynamic.lipm` leaves out the swinging legs and the turning torso; on
TULip their rate of angular momentum moves the ZMP by up to ~80 mm at 0.4 s swings. The correction
(the "dynamics filter" of Kajita et al. 2003): run the CLIK on the planned motion, take the ZMP of
the final joint motion from the full dynamics (`gaitlab.zmp`), and plan again with the model's ZMP
aimed at reference − e and every polygon edge holding for the corrected ZMP, where
e = ZMP(full dynamics) − ZMP(model) of the joint motion, averaged over each grid interval. The model
error e depends on the CoM changes a round makes (the first correction moves it by ~25 mm on the
fast walk), but the rounds contract by a near-constant ratio, so the update is over-relaxed by the
measured ratio: two or three rounds settle e to `CORRECTION_TOLERANCE_M` (at most
`MAX_CORRECTION_ROUNDS`; the round that would only confirm it is left out when `CONTRACTION_BOUND`
vouches for it). The rounds run at `CORRECTION_RATE_HZ`; the checks judge the last
round's plan at the table's rate.

Joint torques (for the torque check and the table's feed-forward): `gaitlab.contact`, the inverse
dynamics with the contact wrench split physically between the soles in double support. Gearbox
friction counts in the torque ratio.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from gaitlab.analysis import Analyser, GaitAnalysis
from gaitlab.contact import planned_contact
from gaitlab.dynamic.plan import PlannedMotion
from gaitlab.ik import IkSolution
from gaitlab.model.dynamics import motor_torque_ratio
from gaitlab.phases.gait import Gait
from gaitlab.phases.trajectory import Trajectory

MAX_CORRECTION_ROUNDS = 6
CORRECTION_TOLERANCE_M = 1e-3
"""Rounds stop once the model-error estimate e of the current plan differs from the e it was made
with by less than this anywhere [m]: the ZMP then follows its reference to about this."""
CORRECTION_RATE_HZ = 200.0
"""The correction rounds run the CLIK and the full-dynamics ZMP at 200 Hz (2 samples per planning
interval; the CLIK's gain of 200/s is deadbeat at that step), only the final motion at the table's
rate: the error estimate is an interval mean, and the rounds cost a fifth of a 1 kHz run each."""
MAX_RATIO = 0.5
"""Bound on the estimated contraction ratio |ρ| of the rounds (β = 1 / (1 − ρ) ∈ [0.67, 2])."""
CONTRACTION_BOUND = 0.5
"""Once a round has been over-relaxed with the secant's ρ, the change of the estimate shrinks by at
least this factor per round (at most 0.3 on every shipped dynamic gait, `tests/bench`): a round whose
change is below `CORRECTION_TOLERANCE_M` / `CONTRACTION_BOUND` replans once more and stops without
running the round that would measure the next change, this bound standing in for it. The plan is the
one the measuring round would have confirmed (one round of CLIK and ZMP fewer, same tables)."""


@dataclass(frozen=True)
class DynamicAnalysis:
    """What the checks of a dynamic gait need of its final joint motion (robot joint order)."""

    torque_ratio: np.ndarray
    """(n, nq) (|τ + d q̇| + f_c) / τ_max: inverse dynamics with gearbox friction, against the motor limit."""
    position_com_in_world_m: np.ndarray
    velocity_com_in_world_m_s: np.ndarray
    correction_rounds: int
    correction_change_m: float
    """How much the last round changed the model-error estimate [m]: measured, or, when the rounds
    stopped on `CONTRACTION_BOUND` (`correction_change_is_bound`), that bound times the last measured
    change."""
    correction_change_is_bound: bool = False


def _per_interval(time_s: np.ndarray, values: np.ndarray, knots_s: np.ndarray) -> np.ndarray:
    """(N + 1, 2) knot values: the mean of `values` over the half-intervals around each knot."""
    edges = np.r_[knots_s[0], (knots_s[1:] + knots_s[:-1]) / 2, knots_s[-1] + 1e-9]
    bins = np.clip(np.searchsorted(edges, time_s, side="right") - 1, 0, len(knots_s) - 1)
    counts = np.bincount(bins, minlength=len(knots_s)).astype(float)
    out = np.empty((len(knots_s), values.shape[1]))
    for axis in range(values.shape[1]):
        sums = np.bincount(bins, values[:, axis], minlength=len(knots_s))
        out[:, axis] = np.where(
            counts > 0, sums / np.maximum(counts, 1), np.interp(knots_s, time_s, values[:, axis])
        )
    return out


def _joint_motion(analyser: Analyser, gait: Gait, trajectory: Trajectory) -> tuple[np.ndarray, IkSolution]:
    """(q̈, CLIK solution) of a trajectory."""
    ik = analyser.clik.solve(
        trajectory,
        analyser.robot.q_standing_rad,
        gait.ik_gains.position_per_s,
        gait.ik_gains.orientation_per_s,
    )
    return np.gradient(ik.qd_rad_s, 1.0 / trajectory.rate_hz, axis=0), ik


def _model_error(
    analyser: Analyser, motion: PlannedMotion, trajectory: Trajectory, ik: IkSolution, qdd: np.ndarray
) -> np.ndarray:
    """(N + 1, 2) full-dynamics ZMP − model ZMP of the joint motion, mean per planning interval [m]."""
    zmp = analyser.zmp.zmp_in_stance(ik.q_rad, ik.qd_rad_s, qdd, trajectory.stance_is_left)
    pose = trajectory.transform_stance_to_world
    world = np.einsum("nij,nj->ni", pose[:, :2, :2], np.nan_to_num(zmp)) + pose[:, :2, 3]
    time = trajectory.time_s
    return _per_interval(time, world - motion.model_zmp_xy_m(time), motion.grid.time_s)


def correction_step(analyser: Analyser, gait: Gait, motion: PlannedMotion, rate_hz: float) -> np.ndarray:
    """(N + 1, 2) F(e) − e of `motion`, planned with the correction e: the model error of its joint
    motion at `CORRECTION_RATE_HZ` (or `rate_hz` if lower) less e, per knot [m]."""
    trajectory = motion.sample(gait, min(rate_hz, CORRECTION_RATE_HZ))
    qdd, ik = _joint_motion(analyser, gait, trajectory)
    return _model_error(analyser, motion, trajectory, ik, qdd) - motion.correction_xy_m


def analyse_dynamic(analyser: Analyser, gait: Gait, rate_hz: float) -> GaitAnalysis:
    """Correct the gait's planned motion for the full dynamics and analyse the result (module docstring)."""
    if not isinstance(gait.motion, PlannedMotion) or gait.dynamic is None:
        raise ValueError("analyse_dynamic needs a gait planned by gaitlab.dynamic")
    robot = analyser.robot
    motion: PlannedMotion = gait.motion
    correction = motion.correction_xy_m
    previous: np.ndarray | None = None
    rounds = 0
    bound = False
    while True:
        step = correction_step(analyser, gait, motion, rate_hz)
        change = float(np.abs(step).max())
        if rounds == MAX_CORRECTION_ROUNDS or change < CORRECTION_TOLERANCE_M:
            break
        # e ← e + β (F(e) − e). The rounds contract by a near-constant ratio ρ, negative: the
        # corrected plan overshoots (ρ ≈ −0.24 on the fast walk, −0.17 on the turn). The secant
        # estimate of ρ from the last two steps gives β = 1 / (1 − ρ), which lands on the fixed point.
        ratio = 0.0 if previous is None else float(np.vdot(step, previous) / np.vdot(previous, previous))
        correction = correction + step / (1.0 - float(np.clip(ratio, -MAX_RATIO, MAX_RATIO)))
        motion = motion.replanned(correction)
        rounds += 1
        if previous is not None and change * CONTRACTION_BOUND < CORRECTION_TOLERANCE_M:
            change, bound = change * CONTRACTION_BOUND, True  # the next round's change, bounded
            break
        previous = step
    gait = replace(gait, motion=motion)
    trajectory = motion.sample(gait, rate_hz)
    qdd, ik = _joint_motion(analyser, gait, trajectory)
    analysis = analyser.analyse_joints(gait, trajectory, ik, qdd)
    contact = planned_contact(analysis)
    com = analysis.to_world(analysis.position_com_in_stance_m)
    return replace(
        analysis,
        contact=contact,
        dynamics=DynamicAnalysis(
            torque_ratio=motor_torque_ratio(robot, contact.tau_Nm, ik.qd_rad_s),
            position_com_in_world_m=com,
            velocity_com_in_world_m_s=np.gradient(com, 1.0 / rate_hz, axis=0),
            correction_rounds=rounds,
            correction_change_m=change,
            correction_change_is_bound=bound,
        ),
    )
