"""The load transfer against oracles: the leg torque of a sole force against pinocchio's inverse
dynamics with that external force, and the filtered load change against its closed form."""

from __future__ import annotations

import numpy as np

from controllers.load_transfer import LoadTransfer, leg_torque_of_sole_force_Nm
from runtime.balance.kinematics import MeasuredKinematics
from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from tests.sole_wrench import leg_torque_of_sole_wrench_Nm, random_floating_posture


def test_leg_torque_of_a_sole_force_is_the_inverse_dynamics_of_that_force(tulip: Robot) -> None:
    """−J_v^T F against rnea(q, 0, 0, f_ext) − rnea(q, 0, 0) on the floating model with the torso at
    rest at the origin (the frame the measured kinematics work in), at random postures and forces."""
    rng = np.random.default_rng(3)
    kinematics = MeasuredKinematics(tulip)
    out = np.zeros(6)
    for _ in range(5):
        q = random_floating_posture(tulip, kinematics, rng)
        for j, side in enumerate(SIDES):
            force_N = rng.uniform(-100.0, 100.0, 3)
            expected = leg_torque_of_sole_wrench_Nm(tulip, q, side, force_N, np.zeros(3))
            got = leg_torque_of_sole_force_Nm(kinematics.legs[j].jacobian_sole_in_base, force_N, out)
            assert np.allclose(got, expected, atol=1e-9), (side, got, expected)


def test_the_load_change_follows_its_first_order_filter_and_sums_to_zero() -> None:
    period_s, time_constant_s, weight_N, gain = 0.001, 0.03, 294.0, 0.8
    transfer = LoadTransfer(gain, time_constant_s, period_s)
    blend = period_s / time_constant_s
    for n in range(1, 60):
        transfer.update(0.2, 0.7, weight_N, True)
        expected = gain * 0.5 * weight_N * (1.0 - (1.0 - blend) ** n)
        assert abs(transfer.change_N[1] - expected) < 1e-9
        assert transfer.change_N[0] == -transfer.change_N[1]
    held = float(transfer.change_N[1])
    for n in range(1, 30):  # not both feet down: back to the plan's split
        transfer.update(0.2, 0.7, weight_N, False)
        assert abs(transfer.change_N[1] - held * (1.0 - blend) ** n) < 1e-9
