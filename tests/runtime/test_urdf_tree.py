"""The full URDF tree: zero-posture transforms and axes against pinocchio, frames, located faults."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from runtime.errors import InputError
from runtime.robot.urdf_tree import read_urdf_tree, rotation_from_rpy
from tests.paths import ROBOTS
from tests.small_urdfs import humanoid_urdf, line_of, write

URDFS = [ROBOTS / "tulip" / "tulip.urdf", ROBOTS / "kestrel" / "kestrel.urdf"]


@pytest.mark.parametrize("path", URDFS, ids=lambda p: p.parent.name)
def test_link_poses_and_axes_match_pinocchio(path: Path) -> None:
    tree = read_urdf_tree(path)
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    rng = np.random.default_rng(3)
    q = pin.neutral(model) + rng.uniform(-0.5, 0.5, model.nq)
    pin.framesForwardKinematics(model, data, q)
    angles = {model.names[i]: float(q[model.joints[i].idx_q]) for i in range(1, model.njoints)}
    for link in tree.links:
        expected = data.oMf[model.getFrameId(link, pin.BODY)].homogeneous
        assert np.allclose(tree.transform_link_to_root(link, angles), expected, atol=1e-9), link
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    for name in tree.moving_joints():
        joint_id = model.getJointId(name)
        axis_local = tree.joints[name].axis
        expected = data.oMi[joint_id].rotation @ axis_local
        assert np.allclose(tree.axis_in_root(name), expected, atol=1e-12), name


def test_rpy_is_urdf_fixed_axis_convention() -> None:
    rpy = np.array([0.3, -0.7, 1.9])
    assert np.allclose(rotation_from_rpy(rpy), pin.rpy.rpyToMatrix(rpy), atol=1e-15)


def test_massless_frames_and_point_masses_are_frames(tmp_path: Path) -> None:
    tree = read_urdf_tree(write(tmp_path, humanoid_urdf()))
    assert tree.links["imu_frame"].is_frame  # no <inertial>
    assert tree.links["optical"].is_frame  # mass 0, zero inertia
    assert tree.links["left_ft"].is_frame  # 0.2 kg, zero inertia: a point mass
    assert not tree.links["left_link3"].is_frame
    assert tree.body_of("left_ft") == "left_link6"
    assert tree.rigid_links("torso") == ["torso", "imu_frame", "optical"]


@pytest.mark.parametrize(
    ("old", "new", "needle", "message"),
    [
        (
            '<mass value="0"/>',
            '<mass value="-1"/>',
            '<mass value="-1"/>',
            "mass must be positive, found -1 kg",
        ),
        (
            '<mass value="0"/><inertia ixx="0"',
            '<mass value="0"/><inertia ixx="0.1"',
            'name="optical"',
            "inertia without mass",
        ),
        ('<box size="0.2 0.1 0.02"/>', '<capsule radius="0.1" length="0.2"/>', "<capsule", "found <capsule>"),
    ],
)
def test_faults_name_line_and_field(tmp_path: Path, old: str, new: str, needle: str, message: str) -> None:
    text = humanoid_urdf().replace(old, new, 1)
    path = write(tmp_path, text)
    with pytest.raises(InputError) as caught:
        read_urdf_tree(path)
    problem = caught.value.problems[0]
    assert problem.line == line_of(text, needle) and message in problem.message, str(caught.value)


def test_a_cycle_below_a_root_is_refused(tmp_path: Path) -> None:
    text = humanoid_urdf().replace(
        "</robot>",
        '<link name="a"/><link name="b"/>'
        '<joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>'
        '<joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>',
    )
    with pytest.raises(InputError, match="links in a cycle"):
        read_urdf_tree(write(tmp_path, text))


def test_the_loader_of_today_accepts_massless_frames(robot_copy: Path) -> None:
    """A camera optical frame of mass 0 and an F/T frame with mass and no inertia, as public URDFs write them."""
    from runtime.robot.model import load_robot

    urdf = robot_copy / "tulip.urdf"
    frames = (
        '<link name="optical"><inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>'
        '</inertial></link><joint name="optical_joint" type="fixed"><parent link="left_camera"/>'
        '<child link="optical"/><origin rpy="-1.5708 0 -1.5708"/></joint>'
        '<link name="ft"><inertial><mass value="0.1"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>'
        '</inertial></link><joint name="ft_joint" type="fixed"><parent link="left_foot"/><child link="ft"/></joint>'
    )
    urdf.write_text(urdf.read_text().replace("</robot>", frames + "</robot>"))
    robot = load_robot(robot_copy)
    mass = sum(inertia.mass for inertia in robot.pinocchio_floating_base.inertias)
    assert mass == pytest.approx(30.1) and "optical" in robot.tree.links
