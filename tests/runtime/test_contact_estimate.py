"""A foot's load from its leg's joint torques (`runtime.balance.contact_estimate`) against pinocchio's
inverse dynamics with a known wrench on the sole, and the stand-in for blind corner sensors."""

from __future__ import annotations

import numpy as np

from runtime.balance.contact_estimate import (
    BLEND,
    CONTACT_ESTIMATE,
    MARGIN,
    TOUCHDOWN,
    USED,
    stand_in_for_blind_sensors,
    update_load_estimate,
)
from runtime.balance.corrections import solve6
from runtime.balance.kinematics import MeasuredKinematics
from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from tests.sole_wrench import leg_torque_of_sole_wrench_Nm, random_floating_posture


def test_the_load_estimate_is_the_vertical_force_whose_torques_the_leg_exerts(tulip: Robot) -> None:
    """Δτ = rnea(q, 0, 0, W) − rnea(q, 0, 0) for a random wrench W (force and moment) on the sole,
    torso at rest at the origin: the estimate with no planned load is e_zᵀ F, whatever the moment."""
    rng = np.random.default_rng(5)
    kinematics = MeasuredKinematics(tulip)
    block = np.zeros(CONTACT_ESTIMATE.size)
    block[BLEND] = 1.0
    for _ in range(5):
        q = random_floating_posture(tulip, kinematics, rng)
        for j, side in enumerate(SIDES):
            force_N, moment_Nm = rng.uniform(-200.0, 200.0, 3), rng.uniform(-20.0, 20.0, 3)
            vertical = rng.normal(size=3)
            vertical /= np.linalg.norm(vertical)
            extra = leg_torque_of_sole_wrench_Nm(tulip, q, side, force_N, moment_Nm)
            per_torque = np.r_[vertical, 0.0, 0.0, 0.0]
            solve6(kinematics.legs[j].jacobian_sole_in_base.ravel().copy(), per_torque, np.zeros(42))
            got = update_load_estimate(block, j, per_torque, extra, 0.0)
            assert abs(got - vertical @ force_N) < 1e-9, (side, got, vertical @ force_N)


def test_the_estimate_stands_in_only_beyond_the_margin() -> None:
    block = np.zeros(CONTACT_ESTIMATE.size)
    block[BLEND], block[MARGIN], block[TOUCHDOWN] = 1.0, 60.0, 40.0
    vertical, torque = np.zeros(6), np.zeros(6)
    update_load_estimate(block, 0, vertical, torque, 150.0)  # the left foot carries 150 N
    update_load_estimate(block, 1, vertical, torque, 90.0)
    force, contact = np.array([20.0, 40.0]), np.array([0.0, 1.0])
    stand_in_for_blind_sensors(block, force, contact)
    # left: 150 > 20 + 60, stands in, and touches (150 > 40 + 60); right: 90 < 40 + 60, the reading
    assert force.tolist() == [150.0, 40.0] and contact.tolist() == [1.0, 1.0]
    assert block[USED : USED + 2].tolist() == [1.0, 0.0]
    update_load_estimate(block, 0, vertical, torque, 90.0)
    force, contact = np.array([0.0, 40.0]), np.array([0.0, 1.0])
    stand_in_for_blind_sensors(block, force, contact)
    # 90 N stands in for a blind foot's 0 N but is not a touchdown (90 < 40 + 60)
    assert force.tolist() == [90.0, 40.0] and contact.tolist() == [0.0, 1.0]
