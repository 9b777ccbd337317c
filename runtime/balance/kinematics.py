"""What the stabilizer needs from the measured joint angles each control period (pinocchio).

Everything is in the torso (base link) frame B: the whole-body CoM and its velocity (the torso held
still), each sole's pose and the velocity of its origin, and the 6×6 geometric Jacobian of each sole
over its own leg's joints (linear rows first), with which a change of a sole's position relative to
the torso becomes a change of that leg's joint angles. The stabilizer turns these into the CoM
relative to each sole, in a frame that is level (the IMU's tilt) and turned to the sole's heading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from runtime.robot.model import Robot
from runtime.robot.side import SIDES


@dataclass
class LegState:
    """One sole relative to the torso, written in place each period."""

    rotation_sole_to_base: np.ndarray
    """(3, 3)."""
    position_sole_in_base_m: np.ndarray
    velocity_sole_in_base_m_s: np.ndarray
    jacobian_sole_in_base: np.ndarray
    """(6, 6): sole (linear; angular) velocity in B over this leg's joints, hip yaw to ankle roll."""


class MeasuredKinematics:
    """Forward kinematics of one robot from measured joints (preallocated; not thread-safe)."""

    def __init__(self, robot: Robot):
        model = robot.pinocchio_floating_base
        self.model = model
        self.data = model.createData()
        self.q = pin.neutral(model)
        self.v = np.zeros(model.nv)
        self._q_index = np.array([model.joints[model.getJointId(n)].idx_q for n in robot.joint_names])
        self._v_index = np.array([model.joints[model.getJointId(n)].idx_v for n in robot.joint_names])
        self._sole = [model.getFrameId(robot.sole_frame(side)) for side in SIDES]
        self._leg_columns = [
            np.array([model.joints[model.getJointId(n)].idx_v for n in robot.leg_joints(side)])
            for side in SIDES
        ]
        self.position_com_in_base_m = np.zeros(3)
        self.velocity_com_in_base_m_s = np.zeros(3)
        self.legs = [LegState(np.eye(3), np.zeros(3), np.zeros(3), np.zeros((6, 6))) for _ in SIDES]
        self._jacobian = np.zeros((6, model.nv))

    def update(self, q_rad: np.ndarray, qd_rad_s: np.ndarray) -> None:
        """Measured joint angles [rad] and rates [rad/s] in robot order; the torso at rest at B."""
        model, data = self.model, self.data
        self.q[self._q_index] = q_rad
        self.v[self._v_index] = qd_rad_s
        pin.forwardKinematics(model, data, self.q, self.v)
        pin.updateFramePlacements(model, data)
        self.position_com_in_base_m[:] = pin.centerOfMass(model, data, self.q, self.v)
        self.velocity_com_in_base_m_s[:] = data.vcom[0]
        pin.computeJointJacobians(model, data, self.q)
        for leg, frame, columns in zip(self.legs, self._sole, self._leg_columns, strict=True):
            placement = data.oMf[frame]
            leg.rotation_sole_to_base[:] = placement.rotation
            leg.position_sole_in_base_m[:] = placement.translation
            leg.velocity_sole_in_base_m_s[:] = pin.getFrameVelocity(
                model, data, frame, pin.LOCAL_WORLD_ALIGNED
            ).linear
            self._jacobian[:] = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
            leg.jacobian_sole_in_base[:] = self._jacobian[:, columns]

    def update_poses(self, q_rad: np.ndarray) -> None:
        """Only the soles' poses (rotation and position in B) at joint angles `q_rad` [rad]: what the
        planned posture is needed for (no CoM, velocities or Jacobians)."""
        model, data = self.model, self.data
        self.q[self._q_index] = q_rad
        pin.forwardKinematics(model, data, self.q)
        for leg, frame in zip(self.legs, self._sole, strict=True):
            placement = pin.updateFramePlacement(model, data, frame)
            leg.rotation_sole_to_base[:] = placement.rotation
            leg.position_sole_in_base_m[:] = placement.translation


def rotation_of_tilt(roll_rad: float, pitch_rad: float) -> np.ndarray:
    """Ry(pitch) Rx(roll): the torso's attitude without its yaw (R = Rz Ry Rx)."""
    cr, sr, cp, sp = math.cos(roll_rad), math.sin(roll_rad), math.cos(pitch_rad), math.sin(pitch_rad)
    return np.array([[cp, sp * sr, sp * cr], [0.0, cr, -sr], [-sp, cp * sr, cp * cr]])
