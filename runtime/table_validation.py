"""Validate joint tables against the robot before anything moves."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np

from runtime.errors import InputError, Problem
from runtime.robot.model import Robot
from runtime.table import JointTable, read_table

LIMIT_TOLERANCE_RAD = 1e-6
JOIN_TOLERANCE_RAD = 1e-3
"""Two tables join only where the last row of one and the first of the next agree to this [rad]."""
START_TOLERANCE_RAD = 1e-3
"""A sequence must start at the robot's standing posture to this [rad]."""
STEP_TOLERANCE = 0.05
"""A joint may move between two rows at most (1 + this) times its speed limit times the period: the
limit itself checks qd, this the rows' positions (5 % leaves room for the second-order term of a
motion at its speed limit)."""
STEP_SLACK_RAD = 1e-6
"""Added to every allowed step (rounding of positions written to tables) [rad]."""
RATE_TOLERANCE_FRACTION = 0.02
"""qd must agree with the finite difference of q: the mean speed between two rows, (q[k+1] − q[k]) / T,
within this fraction of the joint's speed limit of the mean of qd[k] and qd[k+1] (the trapezoid rule,
whose error the shipped gaits keep under 0.3 % of the limit)."""


def validate_table(table: JointTable, robot: Robot, path: Path, period_s: float) -> None:
    """Refuse a table made for another robot model, another joint order or rate, with non-finite
    values, or commanding positions, speeds or torques beyond the robot's limits."""
    metadata = table.metadata
    problems: list[Problem] = []

    def refuse(field: str, message: str) -> None:
        problems.append(Problem(path, 0, 0, field, message))

    if metadata.get("robot_model_sha256") != robot.model_hash:
        refuse(
            "robot_model_sha256",
            f"made for robot '{metadata.get('robot')}' model {str(metadata.get('robot_model_sha256'))[:16]}, "
            f"but this is '{robot.name}' model {robot.model_hash[:16]}; export the gait again for this robot",
        )
    if tuple(metadata.get("joint_names", ())) != robot.joint_names:
        refuse("joint_names", f"expected {list(robot.joint_names)}, found {metadata.get('joint_names')}")
    rate = float(metadata.get("rate_hz", 0.0))
    if abs(rate * period_s - 1.0) > 1e-9:
        refuse("rate_hz", f"expected {1.0 / period_s:g} Hz (the control rate), found {rate:g}")
    if problems:
        raise InputError(problems)
    # the inverse dynamics may peak past a motor's limit for an instant (a kick: 114 % of the stance knee's);
    # the guard saturates the command, and `gaitlab check` judges the plan: only finiteness here
    feedforward = ("tau_feedforward_Nm",) if table.has_inverse_dynamics else ()
    for name in ("q_desired_rad", "qd_desired_rad_s", "tau_gravity_Nm", *feedforward, "alpha", "time_s"):
        bad = np.argwhere(~np.isfinite(table.arrays[name]))
        if len(bad):
            refuse(
                name, f"non-finite value at row {bad[0][0]} (t = {table.arrays['time_s'][bad[0][0]]:.3f} s)"
            )
    q = table.arrays["q_desired_rad"]
    limits = robot.limits
    for label, values, low, high in (
        ("q_desired_rad", q, limits.lower_rad - LIMIT_TOLERANCE_RAD, limits.upper_rad + LIMIT_TOLERANCE_RAD),
        ("qd_desired_rad_s", table.arrays["qd_desired_rad_s"], -limits.velocity_rad_s, limits.velocity_rad_s),
        ("tau_gravity_Nm", table.arrays["tau_gravity_Nm"], -limits.torque_Nm, limits.torque_Nm),
    ):
        outside = np.argwhere((values < low) | (values > high))
        if len(outside):
            row, joint = outside[0]
            refuse(
                label,
                f"row {row}: {robot.joint_names[joint]} = {values[row, joint]:.4g}, outside [{low[joint]:.4g}, {high[joint]:.4g}]",
            )
    if problems:
        raise InputError(problems)
    continuity = continuity_problem(q, table.arrays["qd_desired_rad_s"], period_s, robot)
    if continuity is not None:
        raise InputError([Problem(path, 0, 0, *continuity)])


def continuity_problem(
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    period_s: float,
    robot: Robot,
    rows: tuple[str, ...] | None = None,
) -> tuple[str, str] | None:
    """The first discontinuity of rows played one period apart, as (field, message), or None.

    A step |q[k+1] − q[k]| beyond what the speed limit allows in one period (`STEP_TOLERANCE`), or a
    qd whose trapezoid mean disagrees with the finite difference of q (`RATE_TOLERANCE_FRACTION`).
    `rows` names the rows in messages (default: their index)."""
    speed_limit = robot.limits.velocity_rad_s
    step = np.diff(q_rad, axis=0)
    allowed_step = (1.0 + STEP_TOLERANCE) * speed_limit * period_s + STEP_SLACK_RAD
    mismatch = step / period_s - 0.5 * (qd_rad_s[1:] + qd_rad_s[:-1])
    allowed_mismatch = RATE_TOLERANCE_FRACTION * speed_limit

    def rows_of(k: int) -> str:
        return f"rows {rows[k]} → {rows[k + 1]}" if rows else f"rows {k} → {k + 1}"

    jumps = np.argwhere(np.abs(step) > allowed_step)
    if len(jumps):
        k, j = jumps[0]
        return (
            "q_desired_rad",
            f"{rows_of(k)}: {robot.joint_names[j]} moves {step[k, j]:+.4g} rad "
            f"({q_rad[k, j]:.4f} → {q_rad[k + 1, j]:.4f}) in one period of {period_s * 1e3:g} ms; its speed "
            f"limit {speed_limit[j]:.4g} rad/s allows {allowed_step[j]:.4g} rad (+{STEP_TOLERANCE:.0%})",
        )
    inconsistent = np.argwhere(np.abs(mismatch) > allowed_mismatch)
    if len(inconsistent):
        k, j = inconsistent[0]
        return (
            "qd_desired_rad_s",
            f"{rows_of(k)}: {robot.joint_names[j]} moves at {step[k, j] / period_s:.4g} rad/s by q but "
            f"qd says {qd_rad_s[k, j]:.4g} → {qd_rad_s[k + 1, j]:.4g} rad/s; they must agree within "
            f"{allowed_mismatch[j]:.3g} rad/s ({RATE_TOLERANCE_FRACTION:.0%} of its speed limit)",
        )
    return None


def check_sequence(tables: list[tuple[Path, JointTable]], robot: Robot, period_s: float) -> None:
    """Tables of a sequence must start at the standing posture and join at matching postures, and
    be continuous across the join as the player plays it (a joined table's first row is skipped: the
    previous table's last row is followed by its second)."""
    first_path, first = tables[0]
    offset = np.abs(first.arrays["q_desired_rad"][0] - robot.q_standing_rad).max()
    if offset > START_TOLERANCE_RAD:
        raise InputError.single(first_path, f"first row is {offset:.4f} rad from the standing posture")
    for (_, before), (path, after) in itertools.pairwise(tables):
        gap = np.abs(before.arrays["q_desired_rad"][-1] - after.arrays["q_desired_rad"][0]).max()
        if gap > JOIN_TOLERANCE_RAD:
            raise InputError.single(
                path,
                f"does not start where the previous table ends ({gap:.4f} rad apart); tables join only at standing postures",
            )
        if len(after) < 2:
            continue
        joined = [(before, -1, "last of the previous table"), (after, 1, "1")]
        continuity = continuity_problem(
            np.array([t.arrays["q_desired_rad"][k] for t, k, _ in joined]),
            np.array([t.arrays["qd_desired_rad_s"][k] for t, k, _ in joined]),
            period_s,
            robot,
            rows=tuple(label for _, _, label in joined),
        )
        if continuity is not None:
            raise InputError([Problem(path, 0, 0, continuity[0], f"at the join: {continuity[1]}")])


def load_sequence(paths: list[Path], robot: Robot, period_s: float) -> list[JointTable]:
    """Read and validate tables, and check that they chain; refuses before anything moves."""
    tables = []
    for path in paths:
        table = read_table(path)
        validate_table(table, robot, path, period_s)
        tables.append((path, table))
    check_sequence(tables, robot, period_s)
    return [table for _, table in tables]


def robot_of_tables(paths: list[Path]) -> str:
    """The robot the tables were made for (their metadata's `robot`); refuses tables of different robots."""
    names = {path: read_table(path).metadata.get("robot") for path in paths}
    first = names[paths[0]]
    if not isinstance(first, str) or not first:
        raise InputError.single(paths[0], "the table's metadata names no robot; give --robot")
    for path, name in names.items():
        if name != first:
            raise InputError.single(path, f"made for robot '{name}', but {paths[0].name} for '{first}'")
    return first
