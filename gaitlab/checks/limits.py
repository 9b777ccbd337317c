"""Joint limit checks: positions and speeds, and (static gaits) the gravity torque against the motors."""

from __future__ import annotations

import numpy as np

from gaitlab.analysis import GaitAnalysis
from gaitlab.checks.result import CheckResult, Status, ratio_at_most_one, where


def limit_checks(analysis: GaitAnalysis, required_margin_m: float) -> list[CheckResult]:
    """`joint_position_limits` and `joint_velocity_limits`."""
    robot, ik = analysis.robot, analysis.ik
    room = np.minimum(ik.q_rad - robot.limits.lower_rad, robot.limits.upper_rad - ik.q_rad)
    row, column = np.unravel_index(int(np.argmin(np.where(np.isnan(room), -np.inf, room))), room.shape)
    k, j = int(row), int(column)
    return [
        CheckResult(
            "joint_position_limits",
            Status.PASS if np.all(room >= 0) else Status.FAIL,
            float(room[k, j]),
            0.0,
            "rad",
            where(analysis, k, f"{robot.joint_names[j]} at {np.degrees(ik.q_rad[k, j]):.1f} deg"),
            "distance to the nearest joint position limit",
        ),
        ratio_at_most_one(
            analysis,
            "joint_velocity_limits",
            ik.qd_rad_s,
            robot.limits.velocity_rad_s,
            "rad/s",
            "|q̇| / speed limit",
        ),
    ]


def static_torque_checks(analysis: GaitAnalysis, required_margin_m: float) -> list[CheckResult]:
    """`static_torque`: |τ_g| within the motor limits (a static gait; a dynamic one checks its inverse
    dynamics, `gaitlab.checks.dynamic`)."""
    return [
        ratio_at_most_one(
            analysis,
            "static_torque",
            analysis.tau_gravity_Nm,
            analysis.robot.limits.torque_Nm,
            "N·m",
            "|τ_g| / motor torque limit",
        )
    ]
