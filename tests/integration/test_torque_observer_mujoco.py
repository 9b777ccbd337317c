"""The torque-scale observer (`controllers.torque_observer`) in MuJoCo: with every motor's torque
constant scaled (the actuators' gear, `gaitlab robustness`'s `torque` kind), the stabilized robot's
estimate against that truth."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runtime.backend import RobotState
from runtime.balance.loop import BalanceLoop
from runtime.player import RAMP_S, Player
from runtime.robot.model import Robot
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.perturbations import perturbed_model
from runtime.table_validation import load_sequence

WALK = "walk_forward_short"
STANDING_S = (1.5, 2.5)
"""Robot times [s] of the walk's first double support (after the 1 s ramp): the robot stands still,
three time constants of the estimate after the start."""
TOLERANCE = 0.03
"""How far the estimate may be off while standing: the table's inverse dynamics is the model's, the
torques MuJoCo needs differ by the contacts' softness and the joints' friction (a few per cent)."""


@pytest.mark.parametrize("scale", [0.7, 1.0])
def test_the_estimate_finds_the_motors_torque_scale(
    exported_tables: Path, tulip: Robot, scale: float
) -> None:
    tables = load_sequence([exported_tables / f"{WALK}.table.npz"], tulip, tulip.control_period_s)
    ramp_rows = round(RAMP_S / tulip.control_period_s)
    sim = MujocoSim(tulip, perturbed_model(tulip, tables, "torque", scale, ramp_rows))
    balance = BalanceLoop.of(tulip)
    estimates: list[tuple[float, float]] = []

    def record(k: int, state: RobotState) -> None:
        estimates.append((state.time_s, balance.torque_scale.scale))

    result = Player(tulip, sim, balance=balance).play(tables, duration_s=STANDING_S[1], each_period=record)
    assert not result.fell
    times, values = np.array(estimates).T
    standing = values[(times >= STANDING_S[0]) & (times <= STANDING_S[1])]
    assert standing.size > 900
    assert np.max(np.abs(standing - scale)) <= TOLERANCE
