"""A robot folder with a mistake is refused: file, element and what is wrong; exit code 2, no traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from gaitlab.cli import main


def _edit(path: Path, old: str, new: str, count: int = 1) -> None:
    text = path.read_text()
    assert old in text, f"fixture text {old!r} not in {path.name}"
    path.write_text(text.replace(old, new, count))


def _refused(folder: Path, capsys: pytest.CaptureFixture[str]) -> str:
    code = main(["robot", "info", str(folder)])
    captured = capsys.readouterr()
    assert code == 2
    assert "Traceback" not in captured.err
    assert captured.out == ""
    return captured.err


def _line_of(path: Path, needle: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if needle in line)


def test_missing_joint_in_urdf(robot_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    urdf = robot_copy / "tulip.urdf"
    _edit(urdf, '<joint name="left_knee"', '<joint name="left_kne"')
    err = _refused(robot_copy, capsys)
    line = _line_of(robot_copy / "robot.yaml", "  left_knee:")
    assert (
        f"robot.yaml:{line}:3: joints.left_knee: no joint 'left_knee' in tulip.urdf (did you mean 'left_kne'?)"
        in err
    )
    assert (
        f"tulip.urdf:{_line_of(urdf, 'left_kne')}:1: joint[left_kne]: moving joint not listed in robot.yaml"
        in err
    )


def test_negative_mass(robot_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    urdf = robot_copy / "tulip.urdf"
    _edit(urdf, '<mass value="2.6"/>', '<mass value="-2.6"/>')
    err = _refused(robot_copy, capsys)
    line = _line_of(urdf, '<mass value="-2.6"/>')
    assert f"tulip.urdf:{line}:7: link[left_thigh].inertial.mass: mass must be positive, found -2.6 kg" in err


def test_inertia_violating_the_triangle_inequality(
    robot_copy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    urdf = robot_copy / "tulip.urdf"
    _edit(urdf, 'ixx="0.2548" iyy="0.2088" izz="0.1108"', 'ixx="0.9" iyy="0.2088" izz="0.1108"')
    err = _refused(robot_copy, capsys)
    assert "link[torso].inertial.inertia: principal moments" in err and "triangle inequality" in err


def test_unknown_key_with_suggestion(robot_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    yaml = robot_copy / "robot.yaml"
    _edit(yaml, "required_static_margin_m:", "required_static_margin:")
    err = _refused(robot_copy, capsys)
    line = _line_of(yaml, "required_static_margin:")
    assert f"robot.yaml:{line}:1: required_static_margin: unknown key 'required_static_margin'" in err
    assert "(did you mean 'required_static_margin_m'?)" in err


def test_missing_foot_corner(robot_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    yaml = robot_copy / "robot.yaml"
    _edit(
        yaml,
        "[[0.10, 0.05], [-0.10, 0.05], [-0.10, -0.05], [0.10, -0.05]]",
        "[[0.10, 0.05], [-0.10, 0.05], [-0.10, -0.05]]",
    )
    err = _refused(robot_copy, capsys)
    line = _line_of(yaml, "contact_corners_in_sole_m: [[0.10, 0.05], [-0.10, 0.05], [-0.10, -0.05]]")
    assert (
        f"robot.yaml:{line}:5: feet.left.contact_corners_in_sole_m: List should have at least 4 items" in err
    )


def test_missing_foot(robot_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    yaml = robot_copy / "robot.yaml"
    text = yaml.read_text()
    start = text.index("  right:\n    link: right_foot")
    end = text.index("motors:")
    yaml.write_text(text[:start] + "\n" + text[end:])
    err = _refused(robot_copy, capsys)
    assert "feet.right: Field required" in err


def test_unknown_motor(robot_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    yaml = robot_copy / "robot.yaml"
    _edit(yaml, "left_knee: {motor: RE35_90W", "left_knee: {motor: RE35_90")
    err = _refused(robot_copy, capsys)
    assert "joints.left_knee.motor: unknown motor 'RE35_90' (did you mean 'RE35_90W'?)" in err


def test_effort_that_disagrees_with_the_motor(robot_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    urdf = robot_copy / "tulip.urdf"
    _edit(urdf, 'upper="2.6179938780" effort="40.2264"', 'upper="2.6179938780" effort="80"')
    err = _refused(robot_copy, capsys)
    assert (
        "joint[left_knee].limit.effort: expected 40.23 (derived from robot.yaml motor and gear), found 80"
        in err
    )


def test_malformed_xml(robot_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    urdf = robot_copy / "tulip.urdf"
    _edit(urdf, "</robot>", "</robo>")
    err = _refused(robot_copy, capsys)
    assert f"tulip.urdf:{_line_of(urdf, '</robo>')}:3: malformed XML: mismatched tag" in err


def test_joint_with_an_unknown_parent_link(robot_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    urdf = robot_copy / "tulip.urdf"
    _edit(urdf, '<parent link="left_thigh"/>', '<parent link="left_thight"/>')
    err = _refused(robot_copy, capsys)
    assert "joint[left_knee].parent: no link named 'left_thight' (did you mean 'left_thigh'?)" in err


def test_unknown_robot_name(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "info", "tulipp"]) == 2
    assert "no robot 'tulipp' (did you mean 'tulip'?)" in capsys.readouterr().err
