"""robot.yaml version 2: TULip's numbers stay exactly expressible, Kestrel's example is robot init's
output with the armature filled in, and faults are located."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from gaitlab.robot_init import robot_init
from runtime.errors import InputError
from runtime.robot.default_gains import stable
from runtime.robot.model import load_robot
from runtime.robot.resolve_v2 import resolve_v2
from tests.paths import REPOSITORY, ROBOTS
from tests.small_urdfs import line_of

EXAMPLES = REPOSITORY / "docs" / "robot-yaml-v2"
ARMATURE_LINE = 'default_drive: {armature_kgm2: 0.045}  # filled in: robots/kestrel/README.md, "Actuators"'


def _folder(tmp_path: Path, robot: str, yaml_text: str) -> Path:
    folder = tmp_path / robot
    shutil.copytree(ROBOTS / robot, folder)
    (folder / "robot.yaml").write_text(yaml_text)
    return folder


def test_tulip_in_version_2_gives_todays_tables_exactly(tmp_path: Path) -> None:
    resolved = resolve_v2(_folder(tmp_path, "tulip", (EXAMPLES / "tulip.yaml").read_text()))
    today = load_robot("tulip")
    assert resolved.joint_names == today.joint_names and resolved.leg_joint_names == today.leg_joint_names
    for name in ("lower_rad", "upper_rad", "velocity_rad_s", "torque_Nm", "continuous_torque_Nm"):
        assert np.array_equal(getattr(resolved, name), getattr(today.limits, name)), name
    for name in ("armature_kgm2", "damping_Nms_per_rad", "friction_Nm", "kp_Nm_per_rad", "kd_Nms_per_rad"):
        assert np.array_equal(getattr(resolved, name), getattr(today, name)), name
    assert np.array_equal(resolved.motor_resolution_rad, today.motor_resolution_rad)
    assert resolved.joint_resolution_rad == today.joint_resolution_rad
    assert np.array_equal(resolved.q_standing_rad, today.q_standing_rad)
    for side in ("left", "right"):
        assert resolved.soles[side].name == today.sole_frame(side) and resolved.soles[side].is_urdf_link
        assert np.array_equal(
            resolved.contact_corners_in_sole_m[side], today.contact_corners_in_sole_m(side)[:, :2]
        )
    assert resolved.limit_source == ("motor",) * 16 and resolved.warnings == ()


def test_kestrel_robot_yaml_is_robot_init_output_with_the_armature_filled_in(tmp_path: Path) -> None:
    folder = tmp_path / "kestrel"
    shutil.copytree(ROBOTS / "kestrel", folder)
    (folder / "robot.yaml").unlink()
    robot_init(folder / "kestrel.urdf", "kestrel", folder)
    written = (folder / "robot.yaml").read_text()
    assert (
        written.replace("default_drive: {armature_kgm2: 0}", ARMATURE_LINE)
        == (ROBOTS / "kestrel" / "robot.yaml").read_text()
    )


def test_kestrel_resolves_with_stable_uncapped_gains_and_urdf_limits(tmp_path: Path) -> None:
    resolved = resolve_v2(_folder(tmp_path, "kestrel", (ROBOTS / "kestrel" / "robot.yaml").read_text()))
    assert resolved.limit_source == ("urdf",) * 21 and resolved.warnings == ()
    tree = resolved.tree
    assert np.array_equal(resolved.torque_Nm, [tree.joints[n].effort for n in resolved.joint_names])
    assert np.array_equal(resolved.continuous_torque_Nm, resolved.torque_Nm)
    assert np.all(resolved.damping_Nms_per_rad == 1.084)  # the URDF's <dynamics>
    assert set(resolved.gain_designs) == set(resolved.joint_names)
    for design in resolved.gain_designs.values():
        a, b = design.a_b(0.001)
        assert not design.capped and stable(2 * a, 2 * b)
    assert np.allclose(resolved.soles["left"].transform_sole_to_link[:3, 3], [0.015, 0, -0.04])
    mounted = resolved.rotation_imu_to_base
    assert np.allclose(mounted @ [0, 0, 1], [0, 0, -1], atol=1e-6)  # upside down
    assert np.allclose(mounted @ [1, 0, 0], [0, 1, 0], atol=1e-6)  # turned 90°


def test_no_armature_warns_and_the_ankles_are_capped(tmp_path: Path) -> None:
    text = (ROBOTS / "kestrel" / "robot.yaml").read_text().replace(ARMATURE_LINE, "")
    resolved = resolve_v2(_folder(tmp_path, "kestrel", text))
    assert any("armature 0 (not given, not in the URDF) for leg_l3" in str(w) for w in resolved.warnings)
    capped = sorted(name for name, design in resolved.gain_designs.items() if design.capped)
    assert capped == ["leg_l5", "leg_l6", "leg_r5", "leg_r6"]


@pytest.mark.parametrize(
    ("old", "new", "needle", "message"),
    [
        (
            "    hip_pitch: leg_l1",
            "    hip_pitch: leg_r1",
            "hip_pitch: leg_r1",
            "is not between base_link and foot_l",
        ),
        (
            "locked_joints: []",
            "locked_joints: [leg_l4]",
            "locked_joints: [leg",
            "is not an arm, head or other joint",
        ),
        (
            ARMATURE_LINE,
            "default_drive: {motor: MX106, gear_ratio: 225, gear_efficiency: 0.8}",
            "default_drive: {motor",
            "unknown motor 'MX106'",
        ),
        (
            "  yaw: head_pan",
            "  yaw: head_pann",
            "yaw: head_pann",
            "no joint 'head_pann' in kestrel.urdf (did you mean 'head_pan'?)",
        ),
    ],
)
def test_faults_name_the_field(tmp_path: Path, old: str, new: str, needle: str, message: str) -> None:
    text = (ROBOTS / "kestrel" / "robot.yaml").read_text()
    assert old in text
    text = text.replace(old, new, 1)
    with pytest.raises(InputError) as caught:
        resolve_v2(_folder(tmp_path, "kestrel", text))
    problems = [p for p in caught.value.problems if message in p.message]
    assert problems and problems[0].line == line_of(text, needle), str(caught.value)


def test_a_moving_joint_left_out_is_named_at_its_urdfline_of(tmp_path: Path) -> None:
    text = (
        (ROBOTS / "kestrel" / "robot.yaml").read_text().replace("other_joints: [waist]", "other_joints: []")
    )
    with pytest.raises(InputError) as caught:
        resolve_v2(_folder(tmp_path, "kestrel", text))
    (problem,) = caught.value.problems
    urdf = (ROBOTS / "kestrel" / "kestrel.urdf").read_text()
    assert problem.field == "joint[waist]" and problem.line == line_of(urdf, '<joint name="waist"')


@pytest.mark.parametrize("robot", ["tulip", "kestrel"])
def test_robot_init_output_resolves_as_it_is(tmp_path: Path, robot: str) -> None:
    """What robot init writes from the URDF alone is accepted by the version-2 checker without edits."""
    folder = tmp_path / robot
    shutil.copytree(ROBOTS / robot, folder)
    (folder / "robot.yaml").unlink(missing_ok=True)
    robot_init(folder / f"{robot}.urdf", robot, folder)
    resolved = resolve_v2(folder)
    if (
        robot == "kestrel"
    ):  # role order: hip yaw, roll, pitch, knee, ankle pitch, roll, whatever the URDF's order
        assert resolved.leg_joint_names[:6] == ("leg_l3", "leg_l2", "leg_l1", "leg_l4", "leg_l5", "leg_l6")
    assert resolved.limit_source == ("urdf",) * len(resolved.joint_names)
    if robot == "tulip":
        assert resolved.joint_names == load_robot("tulip").joint_names  # the same joint order as today
        assert resolved.soles["left"].name == "left_sole" and resolved.soles["left"].is_urdf_link
