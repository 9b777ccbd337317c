"""The planned contact of a joint motion: the ground's force and centre of pressure under each sole,
and the joint torques that motion needs with that contact (the table's `tau_feedforward_Nm`).

In single support the stance sole carries the whole contact wrench: the torques are the inverse
dynamics of the robot rooted at that sole (`gaitlab.model.dynamics.InverseDynamics`, matched to
pinocchio's RNEA), plus armature ⊙ q̈. In double support the split is not determined by the motion;
this one is physical: with the ZMP p projected on the segment between the sole centres,
p = (1 − s) c_stance + s c_other + δ, the other sole carries the share s of the contact force and of
its yaw moment, at its centre shifted by δ, and the stance sole the rest, likewise: both centres of
pressure stay under their soles (for |δ| within the soles), and the wrenches add up to the whole.
The torques are then

    τ = τ_stance-rooted(q, q̇, q̈) − J_otherᵀ W_other + armature ⊙ q̈,

with J_other the geometric Jacobian of the other sole in the stance frame (rows 3:6 and 9:12 of the
task Jacobian, `gaitlab.model.kinematics`) and W_other its force and moment about its sole origin.
Blending the two rooted inverse dynamics instead (as `gaitlab.retime` does for its constraint) puts
each foot's share of the wrench at the global ZMP, between the feet: on TULip's 30 ms transfers that
misstates the ankle torques by up to 17 N·m.

The feed-forward a player adds to its PD is τ + d ⊙ q̇: the viscous gearbox friction d
(`robot.yaml`) is the motors' to overcome as well.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitlab.analysis import Analyser, GaitAnalysis
from gaitlab.model.dynamics import dynamics_of
from gaitlab.model.per_robot import per_robot


@dataclass(frozen=True)
class WrenchSplit:
    """The other sole's part of the ground's wrench in double support (stance frame)."""

    share_on_other: np.ndarray
    """(n,) s ∈ [0, 1]: the other sole's share of the contact force."""
    force_other_N: np.ndarray
    """(n, 3) force on the other sole [N]."""
    moment_other_Nm: np.ndarray
    """(n, 3) moment on the other sole about its sole origin [N·m]."""
    offset_m: np.ndarray
    """(n, 3) δ: each sole's centre of pressure relative to its sole centre [m] (z = 0)."""


@dataclass(frozen=True)
class PlannedContact:
    """Per sample: joint torques of the motion and the ground's force on each sole (world frame)."""

    tau_Nm: np.ndarray
    """(n, nq) inverse dynamics with armature, contact split as in the module docstring [N·m]."""
    tau_feedforward_Nm: np.ndarray
    """(n, nq) τ + d ⊙ q̇: what a player feeds forward [N·m]."""
    load_on_stance: np.ndarray
    """(n,) share of the contact force on the stance sole (1 in single support)."""
    force_left_in_world_N: np.ndarray
    """(n, 3) the ground's force on the left sole [N] (zero while it swings)."""
    force_right_in_world_N: np.ndarray
    cop_left_in_world_m: np.ndarray
    """(n, 3) centre of pressure of the left sole on the ground [m] (under its sole centre while it swings)."""
    cop_right_in_world_m: np.ndarray


def split_wrench(
    position_zmp_in_stance_m: np.ndarray,
    force_contact_in_stance_N: np.ndarray,
    moment_contact_about_stance_origin_Nm: np.ndarray,
    position_other_in_stance_m: np.ndarray,
) -> WrenchSplit:
    """Split the contact wrench of samples (n, …) between the soles (module docstring). The ZMP and
    the other sole are on the ground (z = 0 in the stance frame)."""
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
    return WrenchSplit(share, force, moment, offset)


def joint_torque(
    analyser: Analyser,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    qdd_rad_s2: np.ndarray,
    stance_is_left: np.ndarray,
    both_feet_down: np.ndarray,
    split: WrenchSplit,
    rooted_Nm: np.ndarray | None = None,
) -> np.ndarray:
    """(n, nq) joint torques [N·m], robot order, armature included; `split` holds the other sole's
    wrench at the `both_feet_down` samples (in their order). `rooted_Nm`: the inverse dynamics rooted
    at the stance sole of these samples when the caller has it (`GaitAnalysis.torque_rooted_at_stance_Nm`)."""
    robot = analyser.robot
    if rooted_Nm is None:
        dynamics, _ = dynamics_of(analyser)
        torque = dynamics.rooted(q_rad, qd_rad_s, qdd_rad_s2, stance_is_left)
    else:
        torque = rooted_Nm.copy()
    rows = np.flatnonzero(both_feet_down)
    jacobian = analyser.clik.jacobians(q_rad[rows], stance_is_left[rows])
    other_sole = np.concatenate([jacobian[:, 3:6], jacobian[:, 9:12]], axis=1)
    wrench = np.concatenate([split.force_other_N, split.moment_other_Nm], axis=1)
    legs = np.array([robot.joint_index(name) for name in robot.leg_joint_names])
    torque[np.ix_(rows, legs)] -= np.einsum("nki,nk->ni", other_sole, wrench)
    return torque + robot.armature_kgm2 * qdd_rad_s2


def planned_contact(analysis: GaitAnalysis) -> PlannedContact:
    """The planned contact of an analysed joint motion (the CLIK's or a retimed one): `analysis.contact`
    when the analysis has it (a dynamic gait's), else computed from its ZMP and contact wrench."""
    if analysis.contact is not None:
        return analysis.contact
    analyser = per_robot(analysis.robot, Analyser)
    trajectory, ik = analysis.trajectory, analysis.ik
    n = len(trajectory)
    zmp = np.nan_to_num(analysis.position_zmp_in_stance_m)
    force = analysis.force_contact_in_stance_N
    both = trajectory.contact_left & trajectory.contact_right
    split = split_wrench(
        zmp[both],
        force[both],
        analysis.moment_contact_about_stance_origin_Nm[both],
        analysis.position_swing_in_stance_m[both],
    )
    tau = joint_torque(
        analyser,
        ik.q_rad,
        ik.qd_rad_s,
        analysis.qdd_rad_s2,
        trajectory.stance_is_left,
        both,
        split,
        analysis.torque_rooted_at_stance_Nm,
    )
    force_other = np.zeros((n, 3))
    force_other[both] = split.force_other_N
    cop_stance = np.zeros((n, 3))
    cop_stance[:, :2] = zmp
    cop_stance[both] = split.offset_m
    cop_other = analysis.position_swing_in_stance_m.copy()
    cop_other[both, :2] += split.offset_m[:, :2]
    cop_other[:, 2] = 0.0
    force_stance = force - force_other
    rotation = trajectory.transform_stance_to_world[:, :3, :3]

    def to_world(vectors: np.ndarray) -> np.ndarray:
        return np.einsum("nij,nj->ni", rotation, vectors)

    stance_cop_world, other_cop_world = analysis.to_world(cop_stance), analysis.to_world(cop_other)
    left = trajectory.stance_is_left[:, None]
    load = np.ones(n)
    load[both] = 1.0 - split.share_on_other
    return PlannedContact(
        tau_Nm=tau,
        tau_feedforward_Nm=tau + analysis.robot.damping_Nms_per_rad * ik.qd_rad_s,
        load_on_stance=load,
        force_left_in_world_N=np.where(left, to_world(force_stance), to_world(force_other)),
        force_right_in_world_N=np.where(left, to_world(force_other), to_world(force_stance)),
        cop_left_in_world_m=np.where(left, stance_cop_world, other_cop_world),
        cop_right_in_world_m=np.where(left, other_cop_world, stance_cop_world),
    )
