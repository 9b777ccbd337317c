"""Joint tables made by the runtime tests themselves, without the offline pipeline: the standing
posture held, or a sideways sway of the body over both flat feet (hip and ankle roll in parallel)."""

from __future__ import annotations

import numpy as np

from runtime.joint_control import gravity_compensation
from runtime.maths.profile import cosine_profile
from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from runtime.table import JointTable, columns_of


def synthetic_table(
    robot: Robot, seconds: float, sway_rad: float = 0.0, name: str = "synthetic"
) -> JointTable:
    """`seconds` at the control rate from the standing posture and back to it; with `sway_rad`, both
    hip rolls turn by +sway and both ankle rolls by −sway along eq. (2) there and back, so the body
    moves sideways over flat feet. τ_g is the online gravity compensation at each row. A version-1
    table: the runtime plays those too (no inverse dynamics without the offline pipeline)."""
    rate_hz = 1.0 / robot.control_period_s
    n = round(seconds * rate_hz) + 1
    time_s = np.arange(n) / rate_hz
    half = seconds / 2
    tau = np.where(time_s <= half, time_s / half, (seconds - time_s) / half)
    shape, rate = cosine_profile(np.clip(tau, 0.0, 1.0))
    sign = np.where(time_s <= half, 1.0, -1.0)
    q = np.tile(robot.q_standing_rad, (n, 1))
    qd = np.zeros((n, robot.nq))
    for side in SIDES:
        for joint, direction in (
            (robot.leg_joint(side, "hip_roll"), 1.0),
            (robot.leg_joint(side, "ankle_roll"), -1.0),
        ):
            j = robot.joint_index(joint)
            q[:, j] += direction * sway_rad * shape
            qd[:, j] = direction * sway_rad * sign * rate / half
    gravity = gravity_compensation(robot)
    tau_g = np.array([gravity.torque_Nm(row) for row in q])
    alpha = np.array([gravity.alpha(row) for row in q])
    eye = np.tile(np.eye(4), (n, 1, 1))
    arrays = {
        "time_s": time_s,
        "phase_index": np.zeros(n, np.int32),
        "stance_is_left": np.zeros(n, bool),
        "contact_left": np.ones(n, bool),
        "contact_right": np.ones(n, bool),
        "alpha": alpha,
        "q_desired_rad": q,
        "qd_desired_rad_s": qd,
        "tau_gravity_Nm": tau_g,
        "position_com_in_world_m": np.zeros((n, 3)),
        "position_zmp_in_world_m": np.zeros((n, 2)),
        "static_margin_m": np.zeros(n),
        "zmp_margin_m": np.zeros(n),
        "transform_left_sole_to_world": eye,
        "transform_right_sole_to_world": eye,
    }
    assert set(arrays) == set(columns_of(1))
    metadata = {
        "format_version": 1,
        "gait": name,
        "robot": robot.name,
        "robot_model_sha256": robot.model_hash,
        "rate_hz": rate_hz,
        "duration_s": seconds,
        "joint_names": list(robot.joint_names),
        "net_displacement": {"dx_m": 0.0, "dy_m": 0.0, "dyaw_rad": 0.0},
        "phases": [
            {"name": name, "kind": "double_support", "stance": "right", "start_s": 0.0, "duration_s": seconds}
        ],
    }
    return JointTable(arrays, metadata)
