"""The get-up sequence in MuJoCo through the project's Player: the robot lies on its body shapes, the
on-board sequence reads the side down from the IMU as MuJoCo has it, plays the roll table, reads the
side again, and logs every step. (The 20-pose bar is `gaitlab getup`, docs/getup.md.)"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gaitlab.export import ExportResult, export_all, gait_files
from runtime.getup import ROLL_TABLE, GetUp, Lying, Step, lying_side
from runtime.player import Player
from runtime.robot.model import load_robot
from runtime.sim import getup_run
from runtime.sim.getup_run import LyingStart, get_up, lay_down
from runtime.sim.mujoco_backend import MujocoSim
from runtime.table import read_table
from tests.paths import REPOSITORY


@pytest.fixture(scope="module")
def roll_table(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("getup")
    source = REPOSITORY / "examples" / "getup" / f"{ROLL_TABLE}.yaml"
    results = export_all(gait_files([source]), out, ("npz",))
    assert isinstance(results[0], ExportResult)
    return out / f"{ROLL_TABLE}.table.npz"


def test_a_robot_laid_face_down_rests_on_its_body_shapes() -> None:
    robot = load_robot("tulip")
    sim = MujocoSim(robot)
    state = lay_down(sim, LyingStart.FACE_DOWN, np.random.default_rng(1))
    position, quat = sim.base_pose()
    assert 0.05 < position[2] < 0.3  # on the floor, not through it (the torso box is 0.18 m deep)
    assert lying_side(quat) is Lying.FACE_DOWN
    assert lying_side(state.quat_torso_to_world_wxyz) is Lying.FACE_DOWN  # the IMU agrees with the truth


def test_from_the_side_the_sequence_rolls_then_reads_the_side_again(
    roll_table: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(getup_run, "JOINT_SPREAD", 0.0)
    robot = load_robot("tulip")
    sim = MujocoSim(robot)
    state = lay_down(sim, LyingStart.LEFT_SIDE, np.random.default_rng(0))
    assert lying_side(sim.base_pose()[1]) is Lying.LEFT_SIDE
    sequence = GetUp()
    sequence.fell(state.time_s, "laid down on the left side")
    run = get_up(sim, Player(robot, sim), {ROLL_TABLE: read_table(roll_table)}, state, sequence, 10.0)
    whats = [event.what for event in run.events]
    assert whats[:5] == ["fell", "damping", "lying_still", "side_down", "getting_up"]
    assert run.events[3].detail == Lying.LEFT_SIDE.value and run.events[4].detail == f"playing {ROLL_TABLE}"
    # after the roll the side is read again, and it is MuJoCo's; no get-up table is given, so it gives up
    sides = [event.detail for event in run.events if event.what == "side_down"]
    assert len(sides) == 2
    assert sides[1] == lying_side(sim.base_pose()[1]).value  # type: ignore[union-attr]
    assert sequence.step is Step.GAVE_UP and whats[-1] == "gave_up" and not run.stood
    assert run.torque_peak_ratio <= 1.0


def test_a_random_push_topples_a_standing_robot_and_is_an_event() -> None:
    """`gaitlab episodes --push`'s pushes: held in its standing posture by PD, TULip is toppled by the
    first push (the fall the get-up then starts from)."""
    from controllers.pd import pd_torque
    from runtime.backend import CommandMode, JointCommand
    from runtime.maths.rotations import tilt_of_quat_wxyz
    from runtime.safety import FALL_TILT_RAD
    from runtime.sim.pushes import PUSH_FORCE_N, RandomPushes

    robot = load_robot("tulip")
    sim = MujocoSim(robot)
    state = sim.reset(robot.q_standing_rad)
    pushes = RandomPushes(sim, np.random.default_rng(3))
    zero = np.zeros(robot.nq)
    events, max_tilt = [], 0.0
    for k in range(round((pushes.next_s + 2.0) / sim.period_s)):
        if (event := pushes.apply(state.time_s)) is not None:
            events.append(event)
            tilt_before = tilt_of_quat_wxyz(state.quat_torso_to_world_wxyz)
        torque = pd_torque(
            robot.q_standing_rad, zero, state.q_rad, state.qd_rad_s, robot.kp_Nm_per_rad, robot.kd_Nms_per_rad
        )
        state = sim.step(JointCommand(k, CommandMode.TORQUE, torque))
        max_tilt = max(max_tilt, tilt_of_quat_wxyz(state.quat_torso_to_world_wxyz))
    assert len(events) == 1 and events[0].what == "push"
    assert PUSH_FORCE_N[0] <= float(events[0].detail.split(" N")[0]) <= PUSH_FORCE_N[1]
    assert tilt_before < 0.1 and max_tilt > FALL_TILT_RAD
    assert not sim.data.xfrc_applied.any()  # the push ended
