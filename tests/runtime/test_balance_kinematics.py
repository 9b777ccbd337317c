"""The balance loop's compiled kinematics (`runtime.balance.kinematics`) against pinocchio at random
postures and rates: the CoM and its velocity, each sole's pose and velocity, each leg's Jacobian;
and the loop's 6×6 solve against numpy's."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from runtime.balance.corrections import solve6
from runtime.balance.kinematics import MeasuredKinematics
from runtime.robot.model import Robot
from runtime.robot.side import SIDES

TOLERANCE = 1e-12


def _pinocchio(
    robot: Robot, q_rad: np.ndarray, qd_rad_s: np.ndarray
) -> tuple[pin.Model, pin.Data, np.ndarray]:
    """pinocchio's floating-base model at the posture, the torso at rest at the origin."""
    model = robot.pinocchio_floating_base
    data = model.createData()
    q, v = pin.neutral(model), np.zeros(model.nv)
    for i, name in enumerate(robot.joint_names):
        joint = model.joints[model.getJointId(name)]
        q[joint.idx_q], v[joint.idx_v] = q_rad[i], qd_rad_s[i]
    com = pin.centerOfMass(model, data, q, v)
    pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    pin.computeJointJacobians(model, data, q)
    return model, data, com


def test_the_compiled_kinematics_match_pinocchio(tulip: Robot) -> None:
    rng = np.random.default_rng(7)
    kinematics = MeasuredKinematics(tulip)
    worst = 0.0
    for _ in range(25):
        q = tulip.q_standing_rad + rng.normal(0.0, 0.4, tulip.nq)
        qd = rng.normal(0.0, 2.0, tulip.nq)
        kinematics.update(q, qd)
        model, data, com = _pinocchio(tulip, q, qd)
        errors = [
            np.abs(kinematics.position_com_in_base_m - com).max(),
            np.abs(kinematics.velocity_com_in_base_m_s - data.vcom[0]).max(),
        ]
        for leg, side in zip(kinematics.legs, SIDES, strict=True):
            frame = model.getFrameId(tulip.sole_frame(side))
            columns = [model.joints[model.getJointId(n)].idx_v for n in tulip.leg_joints(side)]
            velocity = pin.getFrameVelocity(model, data, frame, pin.LOCAL_WORLD_ALIGNED).linear
            jacobian = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)[:, columns]
            errors += [
                np.abs(leg.rotation_sole_to_base - data.oMf[frame].rotation).max(),
                np.abs(leg.position_sole_in_base_m - data.oMf[frame].translation).max(),
                np.abs(leg.velocity_sole_in_base_m_s - velocity).max(),
                np.abs(leg.jacobian_sole_in_base - jacobian).max(),
            ]
        worst = max(worst, *errors)
    print(f"compiled kinematics against pinocchio: worst {worst:.2e}")
    assert worst < TOLERANCE


def test_the_planned_poses_are_the_soles_of_the_planned_posture(tulip: Robot) -> None:
    rng = np.random.default_rng(8)
    planned, full = MeasuredKinematics(tulip), MeasuredKinematics(tulip)
    q = tulip.q_standing_rad + rng.normal(0.0, 0.3, tulip.nq)
    planned.update_poses(q)
    full.update(q, np.zeros(tulip.nq))
    for only_pose, measured in zip(planned.legs, full.legs, strict=True):
        assert np.array_equal(only_pose.rotation_sole_to_base, measured.rotation_sole_to_base)
        assert np.array_equal(only_pose.position_sole_in_base_m, measured.position_sole_in_base_m)


@pytest.mark.parametrize("seed", range(5))
def test_the_six_by_six_solve_matches_numpy(seed: int, tulip: Robot) -> None:
    """On leg Jacobians of random postures and on random matrices (one needing row exchanges)."""
    rng = np.random.default_rng(seed)
    kinematics = MeasuredKinematics(tulip)
    kinematics.update(tulip.q_standing_rad + rng.normal(0.0, 0.3, tulip.nq), np.zeros(tulip.nq))
    matrices = [leg.jacobian_sole_in_base.copy() for leg in kinematics.legs]
    matrices.append(rng.normal(size=(6, 6)))
    matrices.append(np.roll(np.eye(6) + 0.1 * rng.normal(size=(6, 6)), 1, axis=0))
    for matrix in matrices:
        b = rng.normal(size=6)
        expected = np.linalg.solve(matrix, b)
        before = matrix.copy()
        solve6(matrix.ravel(), b, np.zeros(42))
        assert np.allclose(b, expected, rtol=1e-10, atol=1e-12)
        assert np.array_equal(matrix, before)
