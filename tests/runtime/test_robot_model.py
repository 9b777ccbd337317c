"""The TULip description: the paper's mass and height, physical inertias, derived limits."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from runtime.config import load_yaml, validate
from runtime.robot.description import (
    RobotDescription,
    armature_kgm2,
    torque_limit_Nm,
    velocity_limit_rad_s,
)
from runtime.robot.model import Robot
from runtime.robot.resolve_v1 import leg_joint_names_v1
from runtime.robot.side import Side
from tests.paths import ROBOTS


def _description(robot: Robot) -> RobotDescription:
    """TULip's robot.yaml (version 1) as written."""
    return validate(RobotDescription, load_yaml(ROBOTS / "tulip" / "robot.yaml"))


def test_every_body_is_physically_consistent(tulip: Robot) -> None:
    for inertia in tulip.pinocchio_floating_base.inertias[1:]:
        principal = np.linalg.eigvalsh(inertia.inertia)
        assert inertia.mass > 0
        assert principal[0] > 0
        assert principal[2] <= principal[0] + principal[1] + 1e-12


def test_joint_order_is_left_leg_right_leg_then_the_rest(tulip: Robot) -> None:
    assert tulip.joint_names[:12] == leg_joint_names_v1(Side.LEFT) + leg_joint_names_v1(Side.RIGHT)
    assert tulip.leg_joint_names == tulip.joint_names[:12]
    assert tulip.nq == 16


def test_four_90W_motors_and_eight_60W_motors_on_the_legs(tulip: Robot) -> None:
    motors = [_description(tulip).joints[name].motor for name in tulip.leg_joint_names]
    assert motors.count("RE35_90W") == 4
    assert motors.count("RE30_60W") == 8


def test_gear_ratios_within_the_papers_66_to_111(tulip: Robot) -> None:
    ratios = [_description(tulip).joints[name].gear_ratio for name in tulip.leg_joint_names]
    assert min(ratios) >= 66 and max(ratios) <= 111


def test_limits_follow_from_motor_data_and_gears(tulip: Robot) -> None:
    description = _description(tulip)
    knee = description.joints["left_knee"]
    motor = description.motors[knee.motor]
    index = tulip.joint_index("left_knee")
    expected_torque = (
        motor.torque_constant_Nm_per_A * motor.peak_current_A * knee.gear_ratio * knee.gear_efficiency
    )
    assert tulip.limits.torque_Nm[index] == pytest.approx(expected_torque, rel=1e-12)
    assert torque_limit_Nm(knee, motor) == pytest.approx(expected_torque, rel=1e-12)
    assert velocity_limit_rad_s(knee, motor) == pytest.approx(
        motor.no_load_speed_rpm / knee.gear_ratio * np.pi / 30
    )
    assert armature_kgm2(knee, motor) == pytest.approx(motor.rotor_inertia_kgm2 * knee.gear_ratio**2)
    urdf_joint = tulip.tree.joints["left_knee"]
    assert urdf_joint.effort == pytest.approx(expected_torque, rel=0.02)


def test_whole_body_com_counts_the_base_link(tulip: Robot) -> None:
    masses = [inertia.mass for inertia in tulip.pinocchio_floating_base.inertias[1:]]
    positions = []
    model = tulip.pinocchio_floating_base
    data = model.createData()
    q = pin.neutral(model)
    q[7:] = tulip.to_pinocchio(tulip.q_standing_rad)
    pin.forwardKinematics(model, data, q)
    for joint_id in range(1, model.njoints):
        positions.append(data.oMi[joint_id].act(model.inertias[joint_id].lever))
    expected = np.average(positions, axis=0, weights=masses)
    assert np.allclose(tulip.position_com_in_base_m(tulip.q_standing_rad), expected, atol=1e-12)


def test_standing_posture_is_within_joint_limits(tulip: Robot) -> None:
    q = tulip.q_standing_rad
    assert np.all(q >= tulip.limits.lower_rad) and np.all(q <= tulip.limits.upper_rad)


def test_pinocchio_order_mapping_round_trips(tulip: Robot) -> None:
    q = np.arange(tulip.nq, dtype=float)
    assert np.array_equal(tulip.from_pinocchio(tulip.to_pinocchio(q)), q)
    model = tulip.pinocchio_fixed_base
    for i, name in enumerate(tulip.joint_names):
        assert model.joints[model.getJointId(name)].idx_q == tulip.pinocchio_q_index[i]
