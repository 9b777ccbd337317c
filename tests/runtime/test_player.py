"""The player on a runtime-made table: faults end in the latched safe state with nothing non-finite
sent, joints beyond a limit get no outward torque, a topple is detected, pointed joints follow eq. (2)."""

from __future__ import annotations

import numpy as np
import pytest

from runtime.backend import RobotState
from runtime.player import JOINT_MOVE_S, Player, Reference
from runtime.robot.model import Robot
from runtime.safety import SafetyState
from runtime.sim.mujoco_backend import MujocoSim
from runtime.table import JointTable
from tests.runtime.tables import synthetic_table


@pytest.fixture(scope="module")
def stand(tulip: Robot) -> JointTable:
    """Four seconds of the standing posture, made by the runtime alone."""
    return synthetic_table(tulip, 4.0, name="stand")


def _player(tulip: Robot) -> tuple[MujocoSim, Player]:
    sim = MujocoSim(tulip)
    return sim, Player(tulip, sim)


def test_non_finite_sensor_value_sends_damping_and_nothing_non_finite(
    stand: JointTable, tulip: Robot
) -> None:
    _, player = _player(tulip)

    def corrupt(k: int, state: RobotState) -> None:
        if k == 2000:
            state.q_rad[3] = np.nan

    result = player.play([stand], duration_s=2.5, each_period=corrupt)
    assert [e.state for e in result.safety_events] == [SafetyState.NON_FINITE_COMMAND]
    assert result.safety_events[0].time_s == pytest.approx(2.0, abs=2e-3)
    assert np.all(np.isfinite(result.log.tau_sent_Nm))
    assert np.all(result.log.damping[2000:]) and not np.any(result.log.damping[:2000])
    # playing on (as a soccer episode does after every table) keeps the safe state latched
    again = player.play([stand], duration_s=0.5, start=result.last_state)
    assert np.all(again.log.damping) and not np.any(again.log.tau_sent_Nm)


def test_controller_exception_sends_damping_in_the_same_cycle(
    stand: JointTable, tulip: Robot, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The compiled command raising (here made to, on its 1500th call) ends in damping at once."""
    import runtime.player

    _, player = _player(tulip)
    original = runtime.player.command
    calls = {"n": 0}

    def failing(*args, **kwargs):  # type: ignore[no-untyped-def]
        calls["n"] += 1
        if calls["n"] == 1500:
            raise RuntimeError("injected")
        return original(*args, **kwargs)

    monkeypatch.setattr(runtime.player, "command", failing)
    result = player.play([stand], duration_s=2.0)
    assert result.safety_events[0].state is SafetyState.CONTROLLER_ERROR
    assert result.log.damping[1499] and not result.log.damping[1498]  # tick 1499 is the failing one
    assert np.all(result.log.tau_sent_Nm[1499:] == 0.0)


def test_a_joint_pushed_past_its_limit_gets_no_outward_torque(stand: JointTable, tulip: Robot) -> None:
    sim, player = _player(tulip)
    joint = tulip.joint_index("left_hip_yaw")
    dof = int(sim.model.joint("left_hip_yaw").dofadr[0])

    def push(k: int, state: RobotState) -> None:
        sim.data.qfrc_applied[dof] = 60.0 if 1200 <= k < 1800 else 0.0

    result = player.play([stand], duration_s=2.5, each_period=push)
    beyond = result.log.q_rad[:, joint] > tulip.limits.upper_rad[joint]
    assert beyond.any(), "the push did not reach the limit"
    assert np.all(result.log.tau_sent_Nm[beyond, joint] <= 0.0)


def test_a_shove_that_topples_the_robot_is_detected_and_damped(stand: JointTable, tulip: Robot) -> None:
    sim, player = _player(tulip)
    torso = sim.model.body(tulip.base_link).id

    def shove(k: int, state: RobotState) -> None:
        sim.data.xfrc_applied[torso, :3] = [0.0, 400.0, 0.0] if 1500 <= k < 1700 else 0.0

    result = player.play([stand], duration_s=4.0, each_period=shove)
    assert result.fell
    fall = result.safety_events[0]
    assert fall.state is SafetyState.FALL
    k = round(fall.time_s / 0.001)
    assert np.all(result.log.damping[k + 1 :])


def test_pointed_joints_follow_the_cosine_profile(stand: JointTable, tulip: Robot) -> None:
    """The head moved while a table plays: q = q0 + (τ − sin 2πτ / 2π) Δ, q̇ = (1 − cos 2πτ) Δ / T over
    T = JOINT_MOVE_S, then held; the table's own joints are untouched."""
    tables = [stand]
    period = 0.001
    start = tulip.q_standing_rad.copy()
    reference = Reference.of(tables, start, period, 0.1)
    yaw, pitch = tulip.joint_index("head_yaw"), tulip.joint_index("head_pitch")
    moved = reference.with_joint_moves({yaw: 0.8, pitch: -0.3}, start, period, JOINT_MOVE_S)
    rows = round(JOINT_MOVE_S / period)
    tau = np.arange(1, rows + 1) / rows
    for joint, target in ((yaw, 0.8), (pitch, -0.3)):
        delta = target - start[joint]
        expected_q = start[joint] + (tau - np.sin(2 * np.pi * tau) / (2 * np.pi)) * delta
        expected_qd = (1 - np.cos(2 * np.pi * tau)) * delta / JOINT_MOVE_S
        assert moved.q_rad[:rows, joint] == pytest.approx(expected_q, abs=1e-12)
        assert moved.qd_rad_s[:rows, joint] == pytest.approx(expected_qd, abs=1e-12)
        assert np.all(moved.q_rad[rows:, joint] == target) and np.all(moved.qd_rad_s[rows:, joint] == 0)
        # the rate is the derivative of the angle (central differences, O(period²))
        numeric = np.gradient(moved.q_rad[: rows + 1, joint], period)[1:rows]
        assert numeric == pytest.approx(
            moved.qd_rad_s[1:rows, joint], abs=1e-4 * abs(delta) / JOINT_MOVE_S + 1e-9
        )
    others = [k for k in range(tulip.nq) if k not in (yaw, pitch)]
    assert np.array_equal(moved.q_rad[:, others], reference.q_rad[:, others])
