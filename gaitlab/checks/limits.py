"""Joint limit checks: positions and speeds, and the torques against the motors: the gravity torque
(static gaits) and the inverse dynamics of the planned motion with gearbox friction (every gait: it is
what the table feeds forward, so a plan that asks more than a motor gives fails here, not silently)."""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np

from gaitlab.analysis import GaitAnalysis
from gaitlab.checks.result import CheckResult, Status, Where, ratio_at_most_one, where
from gaitlab.contact import PlannedContact, planned_contact
from gaitlab.model.dynamics import motor_torque_ratio
from runtime.robot.model import Robot


def joint_position_result(
    robot: Robot, q_rad: np.ndarray, where_of: Callable[[int, str], Where]
) -> CheckResult:
    """`joint_position_limits` of the joint angles `q_rad` (samples × joints) [rad]: the smallest distance
    to a limit (a NaN angle counts as beyond it); `where_of(k, detail)` places sample k."""
    room = np.minimum(q_rad - robot.limits.lower_rad, robot.limits.upper_rad - q_rad)
    row, column = np.unravel_index(int(np.argmin(np.where(np.isnan(room), -np.inf, room))), room.shape)
    k, j = int(row), int(column)
    return CheckResult(
        "joint_position_limits",
        Status.PASS if np.all(room >= 0) else Status.FAIL,
        float(room[k, j]),
        0.0,
        "rad",
        where_of(k, f"{robot.joint_names[j]} at {np.degrees(q_rad[k, j]):.1f} deg"),
        "distance to the nearest joint position limit",
    )


def limit_checks(analysis: GaitAnalysis, required_margin_m: float) -> list[CheckResult]:
    """`joint_position_limits` and `joint_velocity_limits`."""
    robot, ik = analysis.robot, analysis.ik
    return [
        joint_position_result(robot, ik.q_rad, functools.partial(where, analysis)),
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


def joint_torque_check(
    analysis: GaitAnalysis, contact: PlannedContact, torque_ratio: np.ndarray, limit: float
) -> CheckResult:
    """`joint_torque`: the leg joints' `torque_ratio` (n, nq), `motor_torque_ratio` of the planned
    contact's inverse dynamics, at most `limit` at every sample."""
    robot = analysis.robot
    legs = [robot.joint_index(name) for name in robot.leg_joint_names]
    torque = torque_ratio[:, legs]
    row, column = np.unravel_index(int(np.argmax(torque)), torque.shape)
    k, joint = int(row), legs[int(column)]
    return CheckResult(
        "joint_torque",
        Status.PASS if torque[k, column] <= limit else Status.FAIL,
        float(torque[k, column]),
        limit,
        "ratio",
        where(
            analysis,
            k,
            f"{robot.joint_names[joint]}: {contact.tau_Nm[k, joint]:+.2f} N·m of ±{robot.limits.torque_Nm[joint]:.2f}",
        ),
        "inverse dynamics with gearbox friction / motor torque limit",
    )


def motion_torque_checks(analysis: GaitAnalysis, required_margin_m: float) -> list[CheckResult]:
    """`joint_torque` of a static gait: its planned motion's inverse dynamics (the table's feed-forward)
    within the gait's `max_torque_fraction` of the motor limits (a dynamic gait's, within
    `dynamic.max_torque_fraction` of them, is in `gaitlab.checks.dynamic`)."""
    contact = planned_contact(analysis)
    ratio = motor_torque_ratio(analysis.robot, contact.tau_Nm, analysis.ik.qd_rad_s)
    return [joint_torque_check(analysis, contact, ratio, analysis.gait.max_torque_fraction)]
