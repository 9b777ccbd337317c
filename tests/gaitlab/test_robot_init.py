"""`gaitlab robot init`: legs and roles from the axes in any hip order, refusals that name the chain,
a rotated IMU, frames, a flat-footed posture, and a robot.yaml that validates."""

from __future__ import annotations

import importlib.util
import itertools
import math
import shutil
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from gaitlab.cli import main
from gaitlab.robot_init import find_legs, inspect_urdf
from runtime.config import load_yaml, validate
from runtime.errors import InputError
from runtime.robot.description_v2 import LEG_ROLES, RobotDescriptionV2
from runtime.robot.frames import add_pose_frame, imu_mounting_rotation, quat_torso_to_world_wxyz
from runtime.robot.urdf_tree import read_urdf_tree
from tests.paths import ROBOTS
from tests.small_urdfs import humanoid_urdf, write

KESTREL = ROBOTS / "kestrel"


def _generator():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("kestrel_generate", KESTREL / "generate.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up while the file runs
    spec.loader.exec_module(module)
    return module


def test_kestrel_files_are_what_its_generator_writes(tmp_path: Path) -> None:
    _generator().write(tmp_path)
    assert (tmp_path / "kestrel.urdf").read_bytes() == (KESTREL / "kestrel.urdf").read_bytes()
    for mesh in (tmp_path / "meshes").iterdir():
        assert mesh.read_bytes() == (KESTREL / "meshes" / mesh.name).read_bytes(), mesh.name


def test_kestrel_roles_are_its_makers_design() -> None:
    """The generator lists each leg as hip pitch, hip roll, hip yaw, knee, ankle pitch, ankle roll."""
    design = ("hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")
    legs = find_legs(read_urdf_tree(KESTREL / "kestrel.urdf"))
    chains = {"left": [], "right": []}
    for side, _body, joint in _generator()._legs():
        chains["left" if side == "l" else "right"].append(joint.name)
    for side, leg in legs.items():
        assert leg.roles == dict(zip(design, chains[side], strict=True))
        assert leg.hip_order == "pitch–roll–yaw" and leg.start_link == "pelvis"


def test_tulip_roles_are_its_names() -> None:
    legs = find_legs(read_urdf_tree(ROBOTS / "tulip" / "tulip.urdf"))
    for side, leg in legs.items():
        assert leg.roles == {role: f"{side}_{role}" for role in LEG_ROLES}


@pytest.mark.parametrize("hip", list(itertools.permutations(("yaw", "roll", "pitch"))))
@pytest.mark.parametrize("ankle", [("pitch", "roll"), ("roll", "pitch")])
def test_any_hip_and_ankle_order(tmp_path: Path, hip: tuple[str, ...], ankle: tuple[str, ...]) -> None:
    tree = read_urdf_tree(
        write(tmp_path, humanoid_urdf(hip_order=hip, lower_leg=("pitch", *ankle), names="J{k}{side}"))
    )
    legs = find_legs(tree)
    kinds = [*hip, "knee", *(f"ankle_{a}" for a in ankle)]
    for side, leg in legs.items():
        expected = {
            (f"hip_{k}" if k in ("yaw", "roll", "pitch") else k): f"J{i}{side}"
            for i, k in enumerate(kinds, 1)
        }
        assert leg.roles == expected
        assert leg.foot_link == f"{side}_link6"


def test_a_three_joint_leg_is_refused_with_the_chain(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write(tmp_path, humanoid_urdf(hip_order=("pitch",), lower_leg=("pitch", "pitch")))
    with pytest.raises(InputError) as caught:
        find_legs(read_urdf_tree(path))
    message = str(caught.value)
    assert "6 joints per leg required; found 3 in the chain from torso to left_link3" in message
    assert "found 3 in the chain from torso to right_link3" in message
    code = main(["robot", "init", str(path), "--name", "small", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err and "6 joints per leg required" in err
    assert not (tmp_path / "out" / "robot.yaml").exists()


def test_a_tilted_hip_axis_is_a_question_not_a_guess(tmp_path: Path) -> None:
    text = humanoid_urdf().replace('name="left_j1"', 'name="left_j1"', 1)
    text = text.replace(
        '<child link="left_link1"/><origin xyz="0 0.1 -0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>',
        '<child link="left_link1"/><origin xyz="0 0.1 -0.1" rpy="0 0 0"/><axis xyz="0 0.7071 0.7071"/>',
    )
    inspection = inspect_urdf(read_urdf_tree(write(tmp_path, text)))
    assert inspection.legs["left"].roles is None and inspection.legs["right"].roles is not None
    assert any(q.startswith("legs.left:") and "left_j1: tilted" in q for q in inspection.questions)


def test_rotated_imu_mounting_and_the_torso_orientation(tmp_path: Path) -> None:
    """IMU upside down and turned 90°: the torso's orientation comes back through the mounting rotation."""
    path = write(tmp_path, humanoid_urdf(imu_rpy="3.14159265359 0 1.57079632679"))
    tree = read_urdf_tree(path)
    inspection = inspect_urdf(tree)
    assert inspection.imu is not None and inspection.imu.link == "imu_frame"
    assert np.allclose(inspection.imu.rpy_in_base_deg, (180, 0, 90), atol=1e-3) or np.allclose(
        inspection.imu.rpy_in_base_deg, (-180, 0, 90), atol=1e-3
    )
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    data = model.createData()
    rng = np.random.default_rng(2)
    mounting = imu_mounting_rotation(tree, "imu_frame")
    for _ in range(5):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        pin.framesForwardKinematics(model, data, q)
        imu = pin.Quaternion(data.oMf[model.getFrameId("imu_frame")].rotation).coeffs()  # xyzw
        torso = data.oMf[model.getFrameId("torso")].rotation
        w, x, y, z = quat_torso_to_world_wxyz(np.array([imu[3], imu[0], imu[1], imu[2]]), mounting)
        assert np.allclose(pin.Quaternion(w, x, y, z).toRotationMatrix(), torso, atol=1e-12)
        rng.random()


def test_frames_cameras_and_upper_body_of_kestrel() -> None:
    inspection = inspect_urdf(read_urdf_tree(KESTREL / "kestrel.urdf"))
    assert set(inspection.frames) == {
        "base_link",
        "imu_link",
        "camera_link",
        "camera_optical_frame",
        "ft_sensor_l",
        "ft_sensor_r",
    }
    assert [(c.link, c.convention) for c in inspection.cameras] == [
        ("camera_link", "body"),
        ("camera_optical_frame", "optical"),
    ]
    assert inspection.arms == {
        "left": ["arm_l1", "arm_l2", "arm_l3"],
        "right": ["arm_r1", "arm_r2", "arm_r3"],
    }
    assert inspection.head == {"yaw": "head_pan", "pitch": "head_tilt"}
    assert inspection.other_joints == ["waist"]
    assert inspection.imu is not None and inspection.imu.link == "imu_link"


@pytest.mark.parametrize("knee_axis", ["0 1 0", "0 -1 0"])
def test_standing_posture_keeps_the_soles_flat_and_the_torso_upright(tmp_path: Path, knee_axis: str) -> None:
    text = humanoid_urdf().replace(
        '<child link="left_link4"/><origin xyz="0 0 -0.3" rpy="0 0 0"/><axis xyz="0 1 0"/>',
        f'<child link="left_link4"/><origin xyz="0 0 -0.3" rpy="0 0 0"/><axis xyz="{knee_axis}"/>',
    )
    path = write(tmp_path, text)
    inspection = inspect_urdf(read_urdf_tree(path), knee_bend_deg=30.0)
    posture = inspection.standing_posture_deg
    assert posture["left_j4"] == (30.0 if knee_axis == "0 1 0" else -30.0)
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    q = pin.neutral(model)
    for name, angle in posture.items():
        q[model.joints[model.getJointId(name)].idx_q] = math.radians(angle)
    for side in ("left", "right"):
        sole = inspection.soles[side]
        assert sole is not None
        frame = add_pose_frame(model, f"{side}_sole", f"{side}_link6", sole.transform_sole_to_foot)
        data = model.createData()
        pin.framesForwardKinematics(model, data, q)
        assert np.allclose(
            data.oMf[frame].rotation, np.eye(3), atol=1e-12
        )  # level sole under an upright torso
        shank = data.oMf[model.getFrameId(f"{side}_link4")].rotation
        assert abs(math.degrees(math.atan2(shank[0, 2], shank[2, 2]))) == pytest.approx(15.0)


def test_init_writes_a_robot_yaml_that_validates(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "kestrel"
    assert main(["robot", "init", str(KESTREL / "kestrel.urdf"), "--name", "kestrel", "--out", str(out)]) == 0
    assert (
        "fill in: gains: leg_l6" in capsys.readouterr().out
    )  # no armature: the ankles cannot carry the robot
    document = load_yaml(out / "robot.yaml")
    description = validate(RobotDescriptionV2, document)
    assert (out / description.urdf).resolve() == (KESTREL / "kestrel.urdf").resolve()
    assert description.legs.left.hip_pitch == "leg_l1" and description.other_joints == ["waist"]
    assert main(["robot", "init", str(KESTREL / "kestrel.urdf"), "--name", "kestrel", "--out", str(out)]) == 2
    assert "--force" in capsys.readouterr().err


def _kestrel_init(folder: Path, *options: str) -> int:
    """`gaitlab robot init` on a copy of Kestrel's URDF and meshes in `folder`."""
    shutil.copytree(KESTREL, folder, ignore=shutil.ignore_patterns("robot.yaml"), dirs_exist_ok=True)
    return main(
        ["robot", "init", str(folder / "kestrel.urdf"), "--name", "kestrel", "--out", str(folder), *options]
    )


def test_standing_posture_solved_by_the_ik_for_a_com_height(tmp_path: Path) -> None:
    from gaitlab.robot_info import standing_summary
    from runtime.robot.model import floor_placement_of_base, load_robot

    assert _kestrel_init(tmp_path, "--com-height-m", "0.42") == 0
    robot = load_robot(tmp_path)
    com = standing_summary(robot).position_com_in_world_m  # pinocchio's CoM, the base placed on the floor
    assert com[2] == pytest.approx(0.42, abs=1e-4)  # the posture is written to 1e-4 deg
    model = robot.pinocchio_fixed_base
    data = model.createData()
    pin.framesForwardKinematics(model, data, robot.to_pinocchio(robot.q_standing_rad))
    base = floor_placement_of_base(robot, robot.q_standing_rad)
    for side in ("left", "right"):
        sole = base * data.oMf[model.getFrameId(robot.sole_frame(side))]
        assert np.allclose(sole.rotation, np.eye(3), atol=1e-6)  # flat on the floor
    assert np.allclose(base.rotation, np.eye(3), atol=1e-6)  # torso upright
    assert _kestrel_init(tmp_path, "--force", "--com-height-m", "0.9") == 2  # out of reach: said, exit 2
