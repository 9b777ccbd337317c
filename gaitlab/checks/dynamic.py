"""Stability and torque checks of a dynamic gait (`gaitlab check`), in place of the static ones
(`gaitlab.checks.registry` picks this family for `stability: dynamic`).

- `zmp_margin`: the ZMP of the final joint motion (full dynamics) inside the support polygon by the
  gait's `dynamic.zmp_margin_m`, at every sample (the static-margin check is dropped: the CoM leaves
  the polygon on purpose);
- `capture_point_at_touchdown`: the divergent component of motion ξ = c + ċ/ω, ω = √(g / c_z), of
  the whole-body CoM at the first sample of every double support that follows a swing, inside that
  double support's polygon: the robot could stop on the feet it has just put down;
- `friction_cone`: |f_xy| / (μ f_z) ≤ 1 for the ground's force on the robot, μ the robot's
  `ground_friction_coefficient` (in double support both soles carry the same ratio, the load being
  split in proportion);
- `joint_torque`: the inverse dynamics with gearbox friction within `dynamic.max_torque_fraction`
  of every motor's limit (instead of the static torque).
"""

from __future__ import annotations

import numpy as np

from gaitlab.analysis import GaitAnalysis
from gaitlab.checks.result import CheckResult, Status, at_least, where
from gaitlab.checks.stability import zmp_margin_check
from gaitlab.model.stability import margins


def _touchdowns(analysis: GaitAnalysis) -> np.ndarray:
    """Samples where a swing ends: the first sample of a both-feet phase after a single-support sample."""
    both = analysis.trajectory.contact_left & analysis.trajectory.contact_right
    return np.flatnonzero(both[1:] & ~both[:-1]) + 1


def dynamic_checks(analysis: GaitAnalysis, required_margin_m: float) -> list[CheckResult]:
    """The dynamic-gait checks of the module docstring (`required_margin_m`, the static margin, does not
    apply: the ZMP margin is the gait's `dynamic.zmp_margin_m`)."""
    gait, robot, dynamics, contact = analysis.gait, analysis.robot, analysis.dynamics, analysis.contact
    if dynamics is None or contact is None or gait.dynamic is None or gait.dynamic.zmp_margin_m is None:
        raise ValueError("dynamic_checks needs a dynamic gait analysed by gaitlab.dynamic.analysis")
    results: list[CheckResult] = []
    results.append(zmp_margin_check(analysis, gait.dynamic.zmp_margin_m))
    touchdowns = _touchdowns(analysis)
    if len(touchdowns):
        trajectory = analysis.trajectory
        com = dynamics.position_com_in_world_m[touchdowns]
        omega = np.sqrt(-float(robot.pinocchio_fixed_base.gravity.linear[2]) / com[:, 2])
        dcm = com[:, :2] + dynamics.velocity_com_in_world_m_s[touchdowns, :2] / omega[:, None]
        pose = trajectory.transform_stance_to_world[touchdowns]
        dcm_in_stance = np.einsum("nji,nj->ni", pose[:, :2, :2], dcm - pose[:, :2, 3])
        margin = margins(dcm_in_stance, trajectory.phase_index[touchdowns], analysis.polygons)
        values = np.full(len(trajectory), np.inf)
        values[touchdowns] = margin.margin_m
        k = int(np.argmin(values))
        results.append(
            at_least(
                analysis,
                "capture_point_at_touchdown",
                values,
                0.0,
                "m",
                "capture point (DCM) inside the new support polygon when a foot lands",
                f"edge {margin.edge_index[int(np.argmin(margin.margin_m))]}",
            )
        )
    mu = robot.ground_friction_coefficient
    force = analysis.force_contact_in_stance_N
    ratio = np.where(force[:, 2] > 0, np.hypot(force[:, 0], force[:, 1]) / (mu * force[:, 2]), np.inf)
    k = int(np.argmax(ratio))
    results.append(
        CheckResult(
            "friction_cone",
            Status.PASS if ratio[k] <= 1.0 else Status.FAIL,
            float(ratio[k]),
            1.0,
            "ratio",
            where(analysis, k, f"|f_xy| {np.hypot(*force[k, :2]):.1f} N of μ f_z = {mu * force[k, 2]:.1f} N"),
            f"tangential contact force / (μ = {mu:g} × normal force)",
        )
    )
    legs = [robot.joint_index(name) for name in robot.leg_joint_names]
    torque = dynamics.torque_ratio[:, legs]
    row, column = np.unravel_index(int(np.argmax(torque)), torque.shape)
    k, j = int(row), int(column)
    joint = legs[j]
    limit = gait.dynamic.max_torque_fraction
    results.append(
        CheckResult(
            "joint_torque",
            Status.PASS if torque[k, j] <= limit else Status.FAIL,
            float(torque[k, j]),
            limit,
            "ratio",
            where(
                analysis,
                k,
                f"{robot.joint_names[joint]}: {contact.tau_Nm[k, joint]:+.2f} N·m of ±{robot.limits.torque_Nm[joint]:.2f}",
            ),
            "inverse dynamics with gearbox friction / motor torque limit",
        )
    )
    return results
