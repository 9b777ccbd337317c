"""The inverse-dynamics feed-forward of a version-1 joint table, computed offline, for the compliant
gains of the stabilizer (docs/balance.md).

Joint tables of format version 2 carry this column (`tau_feedforward_Nm`, written by `gaitlab export`);
version-1 tables carry only the static gravity torque. Until every table is version 2, `gaitlab play`
and `gaitlab robustness` add the column in memory with `with_feedforward` (no file is written).

In single support the stance sole carries the whole contact wrench: the torques are the inverse
dynamics of the robot rooted at that sole (`gaitlab.model.dynamics.InverseDynamics`, matched to
pinocchio's RNEA). In double support the split is physical: with the ZMP p projected on the segment
between the sole centres, p = (1 − s) c_stance + s c_other + δ, the other sole carries the share s of
the contact force and of its yaw moment, at its centre shifted by δ, and the stance sole the rest, so
both centres of pressure stay under their soles and the wrenches add up to the whole:

    τ = τ_stance-rooted(q, q̇, q̈) − J_otherᵀ W_other + armature ⊙ q̈,

J_other the geometric Jacobian of the other sole in the stance frame (rows 3:6 and 9:12 of the task
Jacobian) and W_other its force and moment about its sole origin. The α blend of the two rooted
solutions that `tau_gravity_Nm` uses puts each foot's share at the ZMP between the feet, outside
both soles (up to 22 N·m off at TULip's ankles in double support): stiff joints hide that, the
compliant ones do not.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from gaitlab.analysis import Analyser
from gaitlab.ik import SIDES_BY_FLAG
from gaitlab.model.dynamics import dynamics_of
from gaitlab.model.per_robot import per_robot
from runtime.balance.loop import FEEDFORWARD_COLUMN
from runtime.robot.model import Robot
from runtime.table import JointTable


def split_wrench(
    position_zmp_in_stance_m: np.ndarray,
    force_contact_in_stance_N: np.ndarray,
    moment_contact_about_stance_origin_Nm: np.ndarray,
    position_other_in_stance_m: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(share s (n,), force (n, 3) [N], moment about its origin (n, 3) [N·m]) of the other sole in
    double support (module docstring); everything in the stance sole frame, the soles on z = 0."""
    zmp = position_zmp_in_stance_m
    other = position_other_in_stance_m[:, :2]
    share = np.clip(np.einsum("ij,ij->i", zmp, other) / np.einsum("ij,ij->i", other, other), 0.0, 1.0)
    offset = np.zeros((len(zmp), 3))
    offset[:, :2] = zmp - share[:, None] * other
    force = share[:, None] * force_contact_in_stance_N
    zmp_3d = np.column_stack([zmp, np.zeros(len(zmp))])
    yaw = moment_contact_about_stance_origin_Nm[:, 2] - np.cross(zmp_3d, force_contact_in_stance_N)[:, 2]
    moment = np.cross(offset, force)
    moment[:, 2] += share * yaw
    return share, force, moment


def feedforward_torque(robot: Robot, table: JointTable) -> np.ndarray:
    """(n, nq) contact-consistent inverse-dynamics torques [N·m] of a table's planned motion, robot
    order (q̈ from the table's q̇ by central differences)."""
    analyser = per_robot(robot, Analyser)
    dynamics, _ = dynamics_of(analyser)
    arrays = table.arrays
    q, qd = arrays["q_desired_rad"], arrays["qd_desired_rad_s"]
    qdd = np.gradient(qd, 1.0 / table.rate_hz, axis=0)
    stance_is_left = arrays["stance_is_left"].astype(bool)
    torque = dynamics.rooted(q, qd, qdd, stance_is_left)
    rows = np.flatnonzero(arrays["contact_left"] & arrays["contact_right"])
    if len(rows):
        wrench = analyser.zmp.evaluate(q[rows], qd[rows], qdd[rows], stance_is_left[rows])
        q_leg, q_other = analyser.legs.split(q[rows])
        jacobian = np.empty((len(rows), 12, 12))
        for is_left, _ in SIDES_BY_FLAG:
            mine = np.flatnonzero(stance_is_left[rows] == is_left)
            if len(mine):
                (jacobian[mine],) = analyser.clik.jacobian_batches[is_left](q_leg[mine], q_other[mine])
        other_in_world = np.where(
            stance_is_left[rows, None, None],
            arrays["transform_right_sole_to_world"][rows],
            arrays["transform_left_sole_to_world"][rows],
        )
        stance_in_world = np.where(
            stance_is_left[rows, None, None],
            arrays["transform_left_sole_to_world"][rows],
            arrays["transform_right_sole_to_world"][rows],
        )
        other = np.einsum(
            "nji,nj->ni", stance_in_world[:, :3, :3], other_in_world[:, :3, 3] - stance_in_world[:, :3, 3]
        )
        _, force, moment = split_wrench(
            wrench.position_zmp_in_stance,
            wrench.force_contact_in_stance,
            wrench.moment_contact_about_stance_origin,
            other,
        )
        other_sole = np.concatenate([jacobian[:, 3:6], jacobian[:, 9:12]], axis=1)
        legs = np.array([robot.joint_index(name) for name in robot.leg_joint_names])
        torque[np.ix_(rows, legs)] -= np.einsum(
            "nki,nk->ni", other_sole, np.concatenate([force, moment], axis=1)
        )
    return torque + robot.armature_kgm2 * qdd


def with_feedforward(robot: Robot, table: JointTable) -> JointTable:
    """`table` with its `tau_feedforward_Nm` column (computed when the table lacks it)."""
    if FEEDFORWARD_COLUMN in table.arrays:
        return table
    return replace(table, arrays={**table.arrays, FEEDFORWARD_COLUMN: feedforward_torque(robot, table)})
