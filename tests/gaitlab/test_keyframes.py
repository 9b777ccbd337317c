"""Keyframe motions (`motion: keyframes`, gaitlab/motion/): located errors, the eq. (2) profile between
keyframes against its closed form, the contact inverse dynamics against pinocchio, expand round trip,
and checks that say which families do not apply."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from gaitlab.cli import main
from gaitlab.motion.contact_dynamics import contact_torques
from gaitlab.motion.load import load_motion
from gaitlab.motion.sample import sample_motion
from gaitlab.motion.table import expand_motion_to_yaml
from runtime.maths.rotations import rpy_to_matrix
from runtime.robot.model import load_robot
from tests.paths import REPOSITORY

EXAMPLES = REPOSITORY / "examples" / "getup"
ROBOT = REPOSITORY / "robots" / "tulip"

MOTION = f"""robot: {ROBOT}
motion: keyframes
starts_from: face_down
keyframes:
  - name: start
    torso_rpy_deg: [0, 0, 0]
    contacts: [left_foot, right_foot]
    symmetric_deg: {{hip_pitch: -15, knee: 30, ankle_pitch: -15}}
  - name: crouch
    duration_s: 2.0
    symmetric_deg: {{hip_pitch: -30, knee: 60, ankle_pitch: -30, shoulder_pitch: -40}}
    joints_deg: {{head_yaw: 20}}
  - name: back
    duration_s: 1.0
    symmetric_deg: {{hip_pitch: -15, knee: 30, ankle_pitch: -15, shoulder_pitch: 0}}
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "motion.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("old", "new", "at", "expected"),
    [
        (
            "joints_deg: {head_yaw: 20}",
            "joints_deg: {head_yew: 20}",
            "head_yew",
            "keyframes[1].joints_deg.head_yew: no joint 'head_yew'",
        ),
        (
            "shoulder_pitch: -40}",
            "shoulder_pitch: -40, elbow: 3}",
            "elbow",
            "keyframes[1].symmetric_deg.elbow: expected a joint X with left_X and right_X",
        ),
        (
            "knee: 60,",
            "knee: 160,",
            "knee: 160",
            "keyframes[1].symmetric_deg.knee: left_knee: expected an angle within [0.0, 150.0] deg, found 160.0",
        ),
        (
            "    duration_s: 1.0\n",
            "",
            "name: back",
            "keyframes[2]: duration_s: expected the time from the previous keyframe [s], found none",
        ),
        (
            "  - name: start\n",
            "  - name: start\n    duration_s: 1.0\n",
            "duration_s",
            "keyframes[0].duration_s: the first keyframe is the start: no duration",
        ),
        (
            "contacts: [left_foot, right_foot]",
            "contacts: [left_foot, left_toe]",
            "left_toe",
            "keyframes[0].contacts[1]: expected a link with collision shapes or a foot",
        ),
        ("starts_from: face_down", "starts_from: sideways", "starts_from", "starts_from:"),
    ],
)
def test_bad_keyframes_are_located_and_exit_2_without_output(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], old: str, new: str, at: str, expected: str
) -> None:
    """The error names file:line:column of the offending key or value (found in the text here), the
    field and what was expected; export writes nothing, expand exits 2 too."""
    assert old in MOTION
    text = MOTION.replace(old, new)
    offset = text.index(at, text.index(new) if new else 0)
    line = text.count("\n", 0, offset) + 1
    column = offset - text.rfind("\n", 0, offset)
    path = write(tmp_path, text)
    out = tmp_path / "out"
    assert main(["export", str(path), "--out", str(out), "--no-progress"]) == 2
    assert f"motion.yaml:{line}:{column}: {expected}" in capsys.readouterr().err
    assert not out.exists() or not list(out.iterdir())
    assert main(["expand", str(path)]) == 2


def test_joints_follow_the_cosine_profile_between_keyframes(tmp_path: Path) -> None:
    motion = load_motion(write(tmp_path, MOTION))
    samples = sample_motion(motion, 1000.0)
    knee = load_robot(ROBOT).joint_index("left_knee")
    delta = np.radians(60 - 30)
    for tau in (0.0, 0.25, 0.5, 0.75, 1.0):  # eq. (2): s = τ − sin 2πτ / 2π, closed form
        k = round(tau * 2000)
        assert samples.q_rad[k, knee] == pytest.approx(
            np.radians(30) + delta * (tau - np.sin(2 * np.pi * tau) / (2 * np.pi)), abs=1e-12
        )
        assert samples.qd_rad_s[k, knee] == pytest.approx(
            delta * (1 - np.cos(2 * np.pi * tau)) / 2.0, abs=1e-12
        )
        assert samples.qdd_rad_s2[k, knee] == pytest.approx(
            delta * 2 * np.pi * np.sin(2 * np.pi * tau) / 4.0, abs=1e-9
        )
    assert samples.segment_index[2500] == 2 and samples.time_s[-1] == pytest.approx(3.0)
    assert samples.q_rad[-1, knee] == pytest.approx(np.radians(30), abs=1e-12)


def point_jacobian_by_finite_differences(robot, q, link, point_in_world, step=1e-7):  # type: ignore[no-untyped-def]
    """∂(point fixed on `link`)/∂v by central differences of pinocchio's forward kinematics."""
    model = robot.pinocchio_floating_base
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    frame = model.getFrameId(link)
    local = data.oMf[frame].actInv(point_in_world)
    columns = []
    for i in range(model.nv):
        dv = np.zeros(model.nv)
        dv[i] = step
        ends = []
        for sign in (1, -1):
            pin.framesForwardKinematics(model, data, pin.integrate(model, q, sign * dv))
            ends.append(data.oMf[frame].act(local))
        columns.append((ends[0] - ends[1]) / (2 * step))
    return np.array(columns).T


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.yaml")), ids=lambda p: p.stem)
def test_contact_torques_close_the_equation_of_motion(path: Path) -> None:
    """M(q) a + h(q, v) (pinocchio's CRBA and non-linear effects, not the RNEA the code uses) equals
    Sᵀ(τ − armature q̈) + Σ Jᵢᵀ fᵢ + the uncarried base wrench, with the point Jacobians Jᵢ by finite
    differences of the kinematics."""
    motion = load_motion(path)
    robot = load_robot(ROBOT)
    samples = sample_motion(motion, 10.0)
    result = contact_torques(robot, motion, samples)
    model = robot.pinocchio_floating_base
    data = model.createData()
    joints = 6 + robot.pinocchio_q_index
    for k in range(0, len(samples.time_s), 5):
        q = pin.neutral(model)
        q[3:7] = pin.Quaternion(rpy_to_matrix(samples.rpy_torso_in_world_rad[k])).coeffs()
        q[7:] = robot.to_pinocchio(samples.q_rad[k])
        v, a = np.zeros(model.nv), np.zeros(model.nv)
        v[joints], a[joints] = samples.qd_rad_s[k], samples.qdd_rad_s2[k]
        mass = pin.crba(model, data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        generalized = mass @ a + pin.nonLinearEffects(model, data, q, v)
        links, positions, forces = result.points[k]
        contact = sum(
            (
                point_jacobian_by_finite_differences(robot, q, link, position).T @ force
                for link, position, force in zip(links, positions, forces, strict=True)
            ),
            np.zeros(model.nv),
        )
        weight = pin.computeTotalMass(model) * 9.81
        assert generalized[:6] - contact[:6] == pytest.approx(result.residual[k], abs=1e-6 * weight)
        tau = result.tau_Nm[k] - robot.armature_kgm2 * samples.qdd_rad_s2[k]
        assert generalized[joints] - contact[joints] == pytest.approx(tau, abs=1e-6 * weight)


def test_torques_of_a_robot_held_at_the_torso_are_its_fixed_base_inverse_dynamics(tmp_path: Path) -> None:
    """With the torso the only contact, the contact forces do no work on the joints: τ is the inverse
    dynamics of the fixed-base model (pinocchio RNEA) with gravity turned into the torso's axes."""
    text = MOTION.replace("contacts: [left_foot, right_foot]", "contacts: [torso]").replace(
        "torso_rpy_deg: [0, 0, 0]", "torso_rpy_deg: [10, 80, 30]"
    )
    motion = load_motion(write(tmp_path, text))
    robot = load_robot(ROBOT)
    samples = sample_motion(motion, 100.0)
    result = contact_torques(robot, motion, samples)
    model = robot.pinocchio_fixed_base.copy()
    data = model.createData()
    rotation = rpy_to_matrix(np.radians([10, 80, 30]))
    model.gravity.linear = rotation.T @ np.array([0, 0, -9.81])
    for k in range(0, len(samples.time_s), 13):
        expected = (
            robot.from_pinocchio(
                pin.rnea(
                    model,
                    data,
                    robot.to_pinocchio(samples.q_rad[k]),
                    robot.to_pinocchio(samples.qd_rad_s[k]),
                    robot.to_pinocchio(samples.qdd_rad_s2[k]),
                )
            )
            + robot.armature_kgm2 * samples.qdd_rad_s2[k]
        )
        assert result.tau_Nm[k] == pytest.approx(expected, abs=1e-9)


def test_standing_on_both_feet_the_forces_carry_the_weight_inside_the_friction_cone(tmp_path: Path) -> None:
    motion = load_motion(write(tmp_path, MOTION))
    robot = load_robot(ROBOT)
    samples = sample_motion(motion, 20.0)
    result = contact_torques(robot, motion, samples)
    weight = pin.computeTotalMass(robot.pinocchio_floating_base) * 9.81
    assert np.abs(result.residual).max() < 1e-6 * weight
    feet = result.force_feet_in_world_N
    tangential = np.linalg.norm(feet[..., :2], axis=-1)
    assert np.all(tangential <= motion.friction_coefficient * feet[..., 2] + 1e-9)
    static = (np.abs(samples.qdd_rad_s2).max(axis=1) == 0) & (np.abs(samples.qd_rad_s).max(axis=1) == 0)
    assert static.any()
    assert feet[static, :, 2].sum(axis=1) == pytest.approx(np.full(static.sum(), weight), rel=1e-6)


def test_expand_reloads_to_the_same_samples(tmp_path: Path) -> None:
    for path in sorted(EXAMPLES.glob("*.yaml")):
        motion = load_motion(path)
        expanded = tmp_path / path.name
        expanded.write_text(expand_motion_to_yaml(motion).replace("robot: tulip", f"robot: {ROBOT}"))
        again = load_motion(expanded)
        first, second = sample_motion(motion, 100.0), sample_motion(again, 100.0)
        assert np.array_equal(first.q_rad, second.q_rad)
        assert np.array_equal(first.rpy_torso_in_world_rad, second.rpy_torso_in_world_rad)
        assert [k.contacts for k in again.keyframes] == [k.contacts for k in motion.keyframes]
        assert [k.tips for k in again.keyframes] == [k.tips for k in motion.keyframes]
        assert again.dynamics == motion.dynamics


def test_check_says_which_families_do_not_apply(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, MOTION)
    assert main(["check", str(path), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "n/a  static_margin       does not apply" in out and "n/a  zmp_margin" in out
    assert "1 of 1 gaits pass every check" in out
    assert main(["check", str(path), "--no-progress", "--format", "json"]) == 0
    checks = json.loads(capsys.readouterr().out)["gaits"][0]["checks"]
    statuses = {c["name"]: c["status"] for c in checks}
    assert statuses["static_margin"] == "not_applicable"
    assert {
        statuses[n]
        for n in (
            "joint_position_limits",
            "joint_velocity_limits",
            "joint_torque",
            "contact_support",
            "contact_geometry",
        )
    } == {"pass"}
