"""A robot as its own URDF has it (Kestrel: servo-number joint names, soles as poses on mesh feet, an
IMU mounted upside down and turned 90°) runs through the same runtime as TULip."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from runtime.errors import InputError
from runtime.player import Player
from runtime.robot.model import Robot, load_robot
from runtime.robot.side import SIDES
from runtime.sim.mujoco_backend import MujocoSim
from runtime.table import encode_table
from runtime.table_validation import robot_of_tables
from tests.runtime.tables import synthetic_table


@pytest.fixture(scope="module")
def kestrel() -> Robot:
    return load_robot("kestrel")


def _rotation(quat_wxyz: np.ndarray) -> np.ndarray:
    w, x, y, z = quat_wxyz
    return pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()


def test_a_sole_given_as_a_pose_is_a_frame_of_every_model(kestrel: Robot) -> None:
    sim = MujocoSim(kestrel)
    sim.reset(kestrel.q_standing_rad, clearance_m=0.0)
    for side in SIDES:
        name = kestrel.sole_frame(side)
        assert name not in kestrel.tree.links  # added by robot.yaml, not in the URDF
        assert kestrel.pinocchio_fixed_base.existFrame(name)
        assert sim.sole_position_m(side)[2] == pytest.approx(0.0, abs=1e-9)  # on the floor


def test_the_rotated_imu_reads_as_the_torso(kestrel: Robot) -> None:
    sim = MujocoSim(kestrel)
    state = sim.reset(kestrel.q_standing_rad)
    _, base_quat = sim.base_pose()  # ground truth: the free joint's orientation
    assert np.allclose(_rotation(state.quat_torso_to_world_wxyz), _rotation(base_quat), atol=1e-9)
    imu_quat = sim.data.sensordata[sim.model.sensor("imu_quat").adr[0] :][:4]
    assert (
        abs(_rotation(imu_quat)[2, 2]) > 0.99 and _rotation(imu_quat)[2, 2] < 0
    )  # the IMU itself is upside down


def test_kestrel_stands_through_the_player_and_its_accelerometer_reads_gravity(kestrel: Robot) -> None:
    sim = MujocoSim(kestrel)
    result = Player(kestrel, sim).play([synthetic_table(kestrel, 2.0)])
    assert not result.fell and not result.safety_events
    assert result.tracking_rms_rad < np.radians(0.5)
    up_in_torso = _rotation(sim.base_pose()[1]).T @ np.array([0.0, 0.0, 9.81])  # at rest: the floor's push
    assert np.allclose(result.last_state.accel_m_s2, up_in_torso, atol=0.1)


def test_play_finds_the_robot_in_the_tables(tulip: Robot, kestrel: Robot, tmp_path: Path) -> None:
    paths = []
    for robot in (tulip, kestrel):
        paths.append(tmp_path / f"{robot.name}.table.npz")
        paths[-1].write_bytes(encode_table(synthetic_table(robot, 0.1)))
    assert robot_of_tables(paths[:1]) == "tulip"
    with pytest.raises(
        InputError, match=re.escape("made for robot 'kestrel', but tulip.table.npz for 'tulip'")
    ):
        robot_of_tables(paths)


def test_version_1_without_the_leg_names_says_a_role_map_is_needed(robot_copy: Path) -> None:
    for name in ("robot.yaml", "tulip.urdf"):
        path = robot_copy / name
        path.write_text(re.sub(r"\bleft_knee\b", "knee_l", path.read_text()))
    with pytest.raises(InputError) as refused:
        load_robot(robot_copy)
    (problem,) = refused.value.problems
    assert problem.message.startswith("missing leg joints left_knee: robot.yaml version 1 needs")
    assert "version 2" in problem.message and "legs:" in problem.message and "robot init" in problem.message
