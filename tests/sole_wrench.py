"""Oracles for a wrench on a sole: random postures of the floating model with the torso at rest at
the origin (the frame the measured kinematics work in), and the leg torques that hold a sole under a
ground wrench, from pinocchio's inverse dynamics with that external force."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from runtime.balance.kinematics import MeasuredKinematics
from runtime.robot.model import Robot


def random_floating_posture(
    tulip: Robot, kinematics: MeasuredKinematics, rng: np.random.Generator
) -> np.ndarray:
    """Joint angles within 0.2 rad of standing, loaded into `kinematics`: pinocchio's configuration of
    the floating model, its base at the origin."""
    q_rad = tulip.q_standing_rad + rng.uniform(-0.2, 0.2, tulip.nq)
    kinematics.update(q_rad, np.zeros(tulip.nq))
    model = tulip.pinocchio_floating_base
    q = pin.neutral(model)
    for i, name in enumerate(tulip.joint_names):
        q[model.joints[model.getJointId(name)].idx_q] = q_rad[i]
    return q


def leg_torque_of_sole_wrench_Nm(
    tulip: Robot, q: np.ndarray, side: str, force_N: np.ndarray, moment_Nm: np.ndarray
) -> np.ndarray:
    """rnea(q, 0, 0, W) − rnea(q, 0, 0) at the leg's joints of `side` (6,) [N·m], W the ground's force
    `force_N` at the sole origin and moment `moment_Nm` about it, both in the world frame."""
    model = tulip.pinocchio_floating_base
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    frame = model.frames[model.getFrameId(tulip.sole_frame(side))]
    sole = data.oMf[model.getFrameId(tulip.sole_frame(side))].translation
    wrench_world = pin.Force(force_N, moment_Nm + np.cross(sole, force_N))
    external = [pin.Force.Zero() for _ in range(model.njoints)]
    external[frame.parentJoint] = data.oMi[frame.parentJoint].actInv(wrench_world)
    zero = np.zeros(model.nv)
    difference = pin.rnea(model, data, q, zero, zero, external) - pin.rnea(model, data, q, zero, zero)
    return difference[[model.joints[model.getJointId(n)].idx_v for n in tulip.leg_joints(side)]]
