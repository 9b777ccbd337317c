"""The robot's nominal standing posture as a task vector (pinocchio forward kinematics)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from gaitlab.model.per_robot import per_robot
from gaitlab.phases.posture import Posture
from runtime.maths.rotations import invert, matrix_to_rpy
from runtime.robot.model import Robot
from runtime.robot.side import Side


def standing_posture(robot: Robot, stance: Side) -> Posture:
    """The standing posture of robot.yaml expressed in the `stance` sole frame (a copy of the one
    computed per robot model)."""
    return Posture(per_robot(robot, _standing_postures)[stance].vector.copy())


def _standing_postures(robot: Robot) -> dict[Side, Posture]:
    """The standing posture in either sole frame, from the fixed-base model's kinematics."""
    model = robot.pinocchio_fixed_base
    data = model.createData()
    q = robot.to_pinocchio(robot.q_standing_rad)
    pin.framesForwardKinematics(model, data, q)
    com_in_base = robot.position_com_in_base_m(robot.q_standing_rad)
    postures = {}
    for stance in Side:
        stance_in_base = data.oMf[model.getFrameId(robot.sole_frame(stance))].homogeneous
        swing_in_base = data.oMf[model.getFrameId(robot.sole_frame(stance.other))].homogeneous
        base_to_stance = invert(stance_in_base)
        swing_in_stance = base_to_stance @ swing_in_base
        postures[stance] = Posture.of(
            base_to_stance[:3, :3] @ com_in_base + base_to_stance[:3, 3],
            swing_in_stance[:3, 3],
            matrix_to_rpy(base_to_stance[:3, :3]),
            matrix_to_rpy(swing_in_stance[:3, :3]),
        )
    return postures


def standing_width_m(robot: Robot) -> float:
    """Distance between the sole centres when standing [m]."""
    return float(np.linalg.norm(standing_posture(robot, Side.RIGHT).position_swing_in_stance_m[:2]))
