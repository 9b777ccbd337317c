"""A quick reachability test of task-space postures, before any inverse kinematics.

Each leg reaches at most thigh + shank from its hip (the hip-pitch axis) to its ankle (the
ankle-roll axis). The hip follows from the CoM and torso orientation by treating the CoM as fixed
in the torso at its standing offset, which is off by the few millimetres the legs move the CoM; a
posture is refused only when a leg would have to be longer than it is by more than `SLACK_M`. The
inverse kinematics (gaitlab check) is the exact test.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from gaitlab.phases.posture import COM, SWING, SWING_RPY, TORSO_RPY
from runtime.maths.rotations import rpy_to_matrix
from runtime.robot.model import Robot
from runtime.robot.side import Side

SLACK_M = 0.01
"""Allowance for the fixed-CoM approximation [m]."""


@dataclass(frozen=True)
class LegReach:
    """Leg geometry: hips in the base frame, ankles in the sole frames, reach [m]."""

    position_hip_in_base_m: dict[Side, np.ndarray]
    position_ankle_in_sole_m: dict[Side, np.ndarray]
    reach_m: dict[Side, float]
    position_com_in_base_m: np.ndarray

    @classmethod
    def of(cls, robot: Robot) -> LegReach:
        model = robot.pinocchio_fixed_base
        data = model.createData()
        pin.framesForwardKinematics(model, data, pin.neutral(model))

        def origin(joint: str) -> np.ndarray:
            return data.oMi[model.getJointId(joint)].translation.copy()

        hips, ankles, reach = {}, {}, {}
        for side in Side:
            hip, knee, ankle = (
                origin(robot.leg_joint(side, role)) for role in ("hip_pitch", "knee", "ankle_roll")
            )
            sole = data.oMf[model.getFrameId(robot.sole_frame(side))]
            hips[side] = hip
            ankles[side] = sole.actInv(ankle)
            reach[side] = float(np.linalg.norm(knee - hip) + np.linalg.norm(ankle - knee))
        return cls(hips, ankles, reach, robot.position_com_in_base_m(robot.q_standing_rad))

    def leg_lengths_m(self, task: np.ndarray, stance: Side) -> dict[Side, np.ndarray]:
        """Hip-to-ankle distance of each leg for task vectors (n, 12) in the `stance` frame [m]."""
        torso = rpy_to_matrix(task[:, TORSO_RPY])
        base = task[:, COM] - torso @ self.position_com_in_base_m
        swing = rpy_to_matrix(task[:, SWING_RPY])
        ankle = {
            stance: np.broadcast_to(self.position_ankle_in_sole_m[stance], base.shape),
            stance.other: task[:, SWING] + swing @ self.position_ankle_in_sole_m[stance.other],
        }
        return {
            side: np.linalg.norm(base + torso @ self.position_hip_in_base_m[side] - ankle[side], axis=1)
            for side in Side
        }
