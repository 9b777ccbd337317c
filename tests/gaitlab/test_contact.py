"""The planned contact of a static gait's table (format version 2) against independent oracles:
`tau_feedforward_Nm` against pinocchio's RNEA (single support: rooted at the stance sole; double
support: with the other sole's planned wrench applied), the soles' forces adding up to M (c̈ − g)
of the CoM by finite differences, each centre of pressure inside its own sole (brute force), and
the force-weighted centres of pressure at the table's ZMP."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from gaitlab.analysis import GaitAnalysis, analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.cli import main
from gaitlab.export import build_table
from gaitlab.phases.load import load_gait
from runtime.robot.model import Robot
from runtime.robot.side import SIDES, Side
from runtime.table import JointTable
from tests.gaitlab.test_dynamic_gaits import pinocchio_with_wrench
from tests.gaitlab.test_retime import PinocchioTorque
from tests.paths import REPOSITORY

STEP = REPOSITORY / "gaits" / "tulip" / "primitives" / "step_forward.yaml"


@pytest.fixture(scope="module")
def step() -> tuple[GaitAnalysis, JointTable]:
    gait = load_gait(STEP)
    analysis = analyser_for(gait).analyse(gait)
    return analysis, build_table(analysis, run_checks(analysis))


def _rows(table: JointTable) -> tuple[np.ndarray, np.ndarray]:
    """Every 97th sample in single support and in double support."""
    both = table.arrays["contact_left"] & table.arrays["contact_right"]
    rows = np.arange(0, len(table), 97)
    return rows[~both[rows]], rows[both[rows]]


def test_single_support_feedforward_is_pinocchio_rnea_on_the_stance_sole(
    step: tuple[GaitAnalysis, JointTable], tulip: Robot
) -> None:
    analysis, table = step
    single, _ = _rows(table)
    assert len(single) > 10
    reference = PinocchioTorque(tulip)
    q, qd, qdd = analysis.ik.q_rad, analysis.ik.qd_rad_s, analysis.qdd_rad_s2
    for k in single:
        stance = Side.LEFT if table.arrays["stance_is_left"][k] else Side.RIGHT
        expected = reference(q[k], qd[k], qdd[k], stance) + tulip.damping_Nms_per_rad * qd[k]
        np.testing.assert_allclose(table.arrays["tau_feedforward_Nm"][k], expected, rtol=0, atol=1e-8)
        swing = "right" if stance is Side.LEFT else "left"
        assert np.all(table.arrays[f"force_{swing}_in_world_N"][k] == 0.0)


def test_double_support_feedforward_is_pinocchio_rnea_with_the_planned_wrench(
    step: tuple[GaitAnalysis, JointTable], tulip: Robot
) -> None:
    """The other sole's wrench from the table: its force at its centre of pressure, and its share of
    the total yaw moment about the ZMP (the table holds no yaw moment; the analysis does)."""
    analysis, table = step
    _, both = _rows(table)
    assert len(both) > 10
    reference = PinocchioTorque(tulip)
    q, qd, qdd = analysis.ik.q_rad, analysis.ik.qd_rad_s, analysis.qdd_rad_s2
    for k in both:
        stance = Side.LEFT if table.arrays["stance_is_left"][k] else Side.RIGHT
        other = "right" if stance is Side.LEFT else "left"
        world_to_stance = np.linalg.inv(analysis.trajectory.transform_stance_to_world[k])
        rotation = world_to_stance[:3, :3]
        force = rotation @ table.arrays[f"force_{other}_in_world_N"][k]
        cop = world_to_stance[:3, :3] @ table.arrays[f"cop_{other}_in_world_m"][k] + world_to_stance[:3, 3]
        sole = analysis.position_swing_in_stance_m[k]
        cop[2] = sole[2]  # the sole is on the ground to the CLIK's residual (~1e-9 m): its plane
        total = analysis.force_contact_in_stance_N[k]
        zmp = np.r_[analysis.position_zmp_in_stance_m[k], 0.0]
        yaw = analysis.moment_contact_about_stance_origin_Nm[k, 2] - np.cross(zmp, total)[2]
        moment = np.cross(cop - sole, force) + np.array([0.0, 0.0, force[2] / total[2] * yaw])
        expected = pinocchio_with_wrench(reference, q[k], qd[k], qdd[k], stance, sole, force, moment)
        expected = expected + tulip.damping_Nms_per_rad * qd[k]
        scale = max(1.0, float(np.abs(expected).max()))  # the wrench passes through world poses
        np.testing.assert_allclose(table.arrays["tau_feedforward_Nm"][k], expected, rtol=0, atol=1e-9 * scale)


def test_sole_forces_add_up_to_mass_times_com_acceleration(step: tuple[GaitAnalysis, JointTable]) -> None:
    _, table = step
    arrays = table.arrays
    com = arrays["position_com_in_world_m"]
    dt = 1.0 / table.rate_hz
    acceleration = (com[2:] - 2 * com[1:-1] + com[:-2]) / dt**2
    mass = sum(inertia.mass for inertia in analyser_for(step[0].gait).robot.pinocchio_fixed_base.inertias)
    total = (arrays["force_left_in_world_N"] + arrays["force_right_in_world_N"])[1:-1]
    inside = arrays["phase_index"][2:] == arrays["phase_index"][:-2]
    error = np.abs(total - mass * (acceleration - [0.0, 0.0, -9.81]))[inside]
    assert np.percentile(error, 99) < 2.0  # N, of ~294 N: finite differences of a 1 kHz CoM


def test_each_centre_of_pressure_lies_under_its_sole_and_they_average_to_the_zmp(
    step: tuple[GaitAnalysis, JointTable], tulip: Robot
) -> None:
    _, table = step
    arrays = table.arrays
    weighted = np.zeros((len(table), 2))
    for side in SIDES:
        force, cop = arrays[f"force_{side}_in_world_N"], arrays[f"cop_{side}_in_world_m"]
        pose = arrays[f"transform_{side}_sole_to_world"]
        in_sole = np.einsum("nji,nj->ni", pose[:, :3, :3], cop - pose[:, :3, 3])
        corners = tulip.contact_corners_in_sole_m(side)
        loaded = force[:, 2] > 1.0
        assert np.all(np.abs(in_sole[loaded, 2]) < 1e-9) and np.all(np.abs(cop[:, 2]) < 1e-9)
        assert np.all(in_sole[loaded, 0] <= corners[:, 0].max() + 1e-9)
        assert np.all(in_sole[loaded, 0] >= corners[:, 0].min() - 1e-9)
        assert np.all(np.abs(in_sole[loaded, 1]) <= np.abs(corners[:, 1]).max() + 1e-9)
        weighted += force[:, 2:3] * cop[:, :2]
    normal = arrays["force_left_in_world_N"][:, 2] + arrays["force_right_in_world_N"][:, 2]
    np.testing.assert_allclose(weighted / normal[:, None], arrays["position_zmp_in_world_m"], atol=1e-9)


def test_joint_torque_check_of_a_static_gait_is_its_feedforward_against_the_motors(
    step: tuple[GaitAnalysis, JointTable], tulip: Robot
) -> None:
    """The check judges what the table feeds forward (checked against pinocchio above): the worst leg
    joint's (|τ_ff| + Coulomb friction) / motor limit over every sample."""
    analysis, table = step
    check = next(r for r in run_checks(analysis).results if r.name == "joint_torque")
    legs = [tulip.joint_index(name) for name in tulip.leg_joint_names]
    ratio = (np.abs(table.arrays["tau_feedforward_Nm"]) + tulip.friction_Nm) / tulip.limits.torque_Nm
    k = int(np.argmax(ratio[:, legs].max(axis=1)))
    assert check.worst == pytest.approx(ratio[:, legs].max(), rel=1e-12)
    assert check.where.time_s == pytest.approx(table.arrays["time_s"][k])
    assert check.limit == 1.0 and check.status.value == "pass"


def test_a_static_gaits_torque_reserve_is_the_joint_torque_limit(
    step: tuple[GaitAnalysis, JointTable],
) -> None:
    """`max_torque_fraction` of a static gait: the same worst ratio, judged against the reserve."""
    analysis, _ = step
    worst = next(r for r in run_checks(analysis).results if r.name == "joint_torque").worst
    for fraction, status in ((0.99 * worst, "fail"), (1.01 * worst, "pass")):
        reserved = replace(analysis, gait=replace(analysis.gait, max_torque_fraction=fraction))
        check = next(r for r in run_checks(reserved).results if r.name == "joint_torque")
        assert check.worst == worst and check.limit == fraction and check.status.value == status


def test_a_static_kick_whose_strike_asks_more_than_the_motors_fails_its_check(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The kick as it was before its redesign (a 0.35 s strike over 0.20 m, CoM at 0.62 m): its static
    torque is within the motors, its inverse dynamics asks 115 % of the stance knee's, and `gaitlab
    check` exits 1 naming that joint, the phase and the time."""
    shipped = (REPOSITORY / "gaits" / "tulip" / "kick_right.yaml").read_text()
    path = tmp_path / "fast_kick.yaml"
    path.write_text(
        shipped.replace("reach_m: 0.24", "reach_m: 0.20")
        .replace("com_height_m: 0.63", "com_height_m: 0.62")
        .replace("kick: 0.42,", "kick: 0.35,")
    )
    assert main(["check", str(path), "--no-progress"]) == 1
    lines = capsys.readouterr().out.splitlines()
    static = next(line for line in lines if "static_torque" in line)
    torque = next(line for line in lines if "joint_torque" in line)
    assert static.split()[0] == "ok"
    assert torque.split()[0] == "FAIL" and "phase 2 'kick'" in torque and "left_knee" in torque
    assert float(torque.split()[2]) > 1.1


def test_the_one_compiled_pass_of_the_analysis_equals_the_separate_functions(
    step: tuple[GaitAnalysis, JointTable],
) -> None:
    """`Analyser.motion_functions` (kinematics, gravity, ZMP and inverse dynamics in one pass) against
    the functions that compute each apart, which the tests hold to pinocchio."""
    from gaitlab.model.dynamics import dynamics_of

    analysis, _ = step
    analyser = analyser_for(analysis.gait)
    q, qd, qdd = analysis.ik.q_rad, analysis.ik.qd_rad_s, analysis.qdd_rad_s2
    left = analysis.trajectory.stance_is_left
    legs = analyser.legs
    for is_left in (True, False):
        rows = np.flatnonzero(left == is_left)
        out = analyser.sample_functions[is_left](*legs.split(q[rows]))
        fields = (
            analysis.position_com_in_stance_m,
            analysis.position_swing_in_stance_m,
            analysis.rotation_swing_to_stance,
            analysis.corners_swing_in_stance_m,
        )
        for field, value in zip(fields, out[:4], strict=True):
            np.testing.assert_allclose(field[rows], value, rtol=0, atol=1e-12)
        np.testing.assert_allclose(
            analysis.gravity_left_Nm[rows], legs.join(out[4], out[5]), rtol=0, atol=1e-10
        )
        np.testing.assert_allclose(
            analysis.gravity_right_Nm[rows], legs.join(out[6], out[7]), rtol=0, atol=1e-10
        )
    zmp = analyser.zmp.evaluate(q, qd, qdd, left)
    np.testing.assert_allclose(
        analysis.position_zmp_in_stance_m, zmp.position_zmp_in_stance, rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(
        analysis.force_contact_in_stance_N, zmp.force_contact_in_stance, rtol=0, atol=1e-9
    )
    np.testing.assert_allclose(
        analysis.moment_contact_about_stance_origin_Nm,
        zmp.moment_contact_about_stance_origin,
        rtol=0,
        atol=1e-9,
    )
    dynamics, _ = dynamics_of(analyser)
    np.testing.assert_allclose(
        analysis.torque_rooted_at_stance_Nm, dynamics.rooted(q, qd, qdd, left), rtol=0, atol=1e-9
    )
