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
    for name in ("q_desired_rad", "qd_desired_rad_s", "tau_gravity_Nm", "alpha", "time_s"):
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


def check_sequence(tables: list[tuple[Path, JointTable]], robot: Robot) -> None:
    """Tables of a sequence must start at the standing posture and join at matching postures."""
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


def load_sequence(paths: list[Path], robot: Robot, period_s: float) -> list[JointTable]:
    """Read and validate tables, and check that they chain; refuses before anything moves."""
    tables = []
    for path in paths:
        table = read_table(path)
        validate_table(table, robot, path, period_s)
        tables.append((path, table))
    check_sequence(tables, robot)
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
