"""Dynamic gaits from phase file to checked table, against independent oracles.

- swings: the closed form 64 h s³(1 − s)³ of the symmetric lift, zero velocity and acceleration at
  both ends by finite differences of the sampled sole poses in the world;
- CoM: the trajectory's task puts the planned path in the stance frames (back to the world, equal to
  the plan), and the height profile's rate and acceleration are its finite differences;
- the double-support split: the two soles' wrenches add up to the whole, each centre of pressure
  under its sole, and the torque τ_stance − J_otherᵀ W_other against pinocchio's floating-base RNEA
  with that wrench applied at the other sole (random states, 1e-9);
- checks: the friction cone's force against M (c̈ − g) of the exported CoM by finite differences, the
  capture point against a brute-force signed distance in the world;
- the command line: a gait that fails a check exits 1 naming it, the phase and the time.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from gaitlab.analysis import GaitAnalysis, analyser_for
from gaitlab.checks.registry import run_checks
from gaitlab.cli import main
from gaitlab.contact import joint_torque, split_wrench
from gaitlab.dynamic.analysis import CORRECTION_TOLERANCE_M, correction_step
from gaitlab.dynamic.height import com_height
from gaitlab.dynamic.plan import PlannedMotion, swing_polynomial, swing_runs
from gaitlab.model.support_polygon import signed_distance
from gaitlab.phases.load import load_gait
from gaitlab.phases.trajectory import com_in_world, phase_start_times_s, sample
from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from tests.gaitlab.test_retime import PinocchioTorque

WALK = """robot: tulip
stability: dynamic
dynamic: {{com_bounce_m: {bounce}, com_bounce_phase: 0.2}}
walk:
  steps: 6
  step_length_m: 0.18
  lift_height_m: 0.03
  com_height_m: 0.61
  durations_s: {{initial: 0.6, single_support: 0.45, double_support: 0.05, final: 0.6}}
"""


@pytest.fixture(scope="module")
def walk(tmp_path_factory: pytest.TempPathFactory) -> GaitAnalysis:
    path = tmp_path_factory.mktemp("dynamic") / "dynamic_walk.yaml"
    path.write_text(WALK.format(bounce=0.015))
    gait = load_gait(path)
    return analyser_for(gait).analyse(gait)


def test_symmetric_swing_is_the_closed_form_lift() -> None:
    height = 0.04
    coefficients = swing_polynomial(np.array([0.5]), np.array([[0.0], [height], [0.0]]))
    s = np.linspace(0.0, 1.0, 101)
    value = (s[:, None] ** np.arange(len(coefficients))) @ coefficients
    np.testing.assert_allclose(value[:, 0], 64 * height * s**3 * (1 - s) ** 3, atol=1e-14)


def test_swings_land_and_lift_off_at_rest(walk: GaitAnalysis) -> None:
    trajectory = walk.trajectory
    starts = phase_start_times_s(walk.gait)
    ends = starts + [p.duration_s for p in walk.gait.phases]
    for first, last in swing_runs(walk.gait):
        stance_left = walk.gait.phases[first].stance.value == "left"
        sole = (
            trajectory.transform_right_sole_to_world
            if stance_left
            else trajectory.transform_left_sole_to_world
        )[:, :3, 3]
        for moment, direction in ((starts[first], 1), (ends[last], -1)):
            k = round(moment * trajectory.rate_hz)
            # zero velocity and acceleration: the sole leaves (and reaches) its rest pose as t³
            near = np.linalg.norm(sole[k + direction * 5] - sole[k])
            far = np.linalg.norm(sole[k + direction * 10] - sole[k])
            assert 0 < near < 1e-4 and 7.0 < far / near < 8.5, (moment, near, far)
        apex = round((starts[first] + ends[last]) / 2 * trajectory.rate_hz)
        assert sole[apex, 2] == pytest.approx(0.03, abs=1e-6)


def test_trajectory_carries_the_planned_com(walk: GaitAnalysis) -> None:
    motion = walk.gait.motion
    assert isinstance(motion, PlannedMotion)
    trajectory = walk.trajectory
    position, velocity, _ = motion.plan.sample(trajectory.time_s)
    np.testing.assert_allclose(com_in_world(trajectory)[:, :2], position, atol=1e-12)
    rotation = trajectory.transform_stance_to_world[:, :2, :2]
    np.testing.assert_allclose(
        np.einsum("nij,nj->ni", rotation, trajectory.task_rate[:, :2]), velocity, atol=1e-12
    )
    # and the CLIK's joint motion puts the whole-body CoM there
    assert np.abs(walk.position_com_in_stance_m - trajectory.task[:, :3]).max() < 1e-4


def test_com_height_rate_and_acceleration_are_its_derivatives(walk: GaitAnalysis) -> None:
    gait = walk.gait
    h = 1e-5
    time = np.linspace(0.05, gait.duration_s - 0.05, 2001)
    height, rate, acceleration = com_height(gait, swing_runs(gait), 0.015, 0.2, time)
    above, _, _ = com_height(gait, swing_runs(gait), 0.015, 0.2, time + h)
    below, _, _ = com_height(gait, swing_runs(gait), 0.015, 0.2, time - h)
    np.testing.assert_allclose((above - below) / (2 * h), rate, atol=1e-6)
    np.testing.assert_allclose((above - 2 * height + below) / h**2, acceleration, atol=2e-3)
    ends, _, _ = com_height(gait, swing_runs(gait), 0.015, 0.2, np.array([0.0, gait.duration_s]))
    flat, _, _ = com_height(gait, swing_runs(gait), 0.0, 0.2, np.array([0.0, gait.duration_s]))
    np.testing.assert_allclose(ends, flat, atol=1e-12)  # starts and ends at the phases' heights
    assert np.ptp(height - com_height(gait, swing_runs(gait), 0.0, 0.2, time)[0]) == pytest.approx(
        0.015, abs=1e-4
    )


def test_double_support_split_adds_up_and_stays_under_the_soles() -> None:
    rng = np.random.default_rng(3)
    n = 50
    other = np.column_stack([rng.uniform(-0.2, 0.2, n), rng.choice([-0.18, 0.18], n), np.zeros(n)])
    share = rng.uniform(0, 1, n)
    lateral = rng.uniform(-0.03, 0.03, n)
    normal = np.column_stack([-other[:, 1], other[:, 0]]) / np.linalg.norm(other[:, :2], axis=1)[:, None]
    zmp = share[:, None] * other[:, :2] + lateral[:, None] * normal
    force = np.column_stack([rng.normal(0, 30, (n, 2)), rng.uniform(200, 400, n)])
    yaw = rng.normal(0, 2, n)
    zmp_3d = np.column_stack([zmp, np.zeros(n)])
    moment = np.cross(zmp_3d, force) + np.column_stack([np.zeros((n, 2)), yaw])  # about the stance origin
    split = split_wrench(zmp, force, moment, other)
    np.testing.assert_allclose(split.share_on_other, share, atol=1e-12)
    # the stance sole carries the rest at its centre shifted by the same δ; both add up to the whole
    offset = np.column_stack([zmp - share[:, None] * other[:, :2], np.zeros(n)])
    stance_force = force - split.force_other_N
    stance_moment = np.cross(offset, stance_force) + np.column_stack([np.zeros((n, 2)), (1 - share) * yaw])
    total = stance_moment + split.moment_other_Nm + np.cross(other, split.force_other_N)
    np.testing.assert_allclose(total, moment, atol=1e-9)
    # the other sole's centre of pressure: (−n_y, n_x) / f_z about its origin is δ, within its sole
    cop = (
        np.column_stack([-split.moment_other_Nm[:, 1], split.moment_other_Nm[:, 0]])
        / split.force_other_N[:, 2:3]
    )
    np.testing.assert_allclose(cop, offset[:, :2], atol=1e-9)


def test_double_support_torque_matches_pinocchio_with_the_other_sole_loaded(
    tulip: Robot, walk: GaitAnalysis
) -> None:
    analyser = analyser_for(walk.gait)
    rng = np.random.default_rng(11)
    legs = analyser.legs
    columns = np.array([tulip.joint_index(name) for name in legs.leg_joint_names])
    n = 6
    q = np.tile(tulip.q_standing_rad, (n, 1))
    q[:, columns] += rng.normal(0.0, 0.2, (n, 12))
    qd, qdd = np.zeros_like(q), np.zeros_like(q)
    qd[:, columns] = rng.normal(0.0, 1.0, (n, 12))
    qdd[:, columns] = rng.normal(0.0, 4.0, (n, 12))
    reference = PinocchioTorque(tulip)
    for stance in SIDES:
        left = np.full(n, stance == "left")
        other_position = analyser.sample_functions[stance == "left"](*legs.split(q))[1]
        force = rng.normal(0.0, 50.0, (n, 3))
        moment = rng.normal(0.0, 5.0, (n, 3))
        split = split_wrench(np.zeros((n, 2)), np.zeros((n, 3)), np.zeros((n, 3)), other_position)
        split = type(split)(split.share_on_other, force, moment, split.offset_m)
        mine = joint_torque(analyser, q, qd, qdd, left, np.ones(n, dtype=bool), split)
        for k in range(n):
            expected = pinocchio_with_wrench(
                reference,
                q[k],
                qd[k],
                qdd[k],
                stance,
                other_position[k],
                force[k],
                moment[k],
            )
            np.testing.assert_allclose(
                mine[k], expected, rtol=0, atol=1e-9 * max(1.0, np.abs(expected).max())
            )


def pinocchio_with_wrench(reference, q, qd, qdd, stance, other_position, force, moment):
    """Pinocchio's RNEA with the stance sole at rest as the world and the wrench (force at the other
    sole's origin, moment about it, stance-frame axes) on the other foot."""
    model, data = reference.model, reference.data
    motion = reference.motion(q, qd, qdd, stance)
    pin.framesForwardKinematics(model, data, motion[0])
    other = "right" if stance == "left" else "left"
    frame = model.frames[reference.sole[other]]
    np.testing.assert_allclose(data.oMf[reference.sole[other]].translation, other_position, atol=1e-9)
    wrench_in_world = pin.Force(force, moment + np.cross(other_position, force))  # about the world origin
    external = [pin.Force.Zero() for _ in range(model.njoints)]
    external[frame.parentJoint] = data.oMi[frame.parentJoint].actInv(wrench_in_world)
    return reference.joint_torques(motion, external)


def test_friction_cone_force_is_mass_times_com_acceleration(walk: GaitAnalysis) -> None:
    dynamics = walk.dynamics
    assert dynamics is not None
    com = dynamics.position_com_in_world_m
    dt = 1.0 / walk.trajectory.rate_hz
    acceleration = (com[2:] - 2 * com[1:-1] + com[:-2]) / dt**2
    mass = walk.robot.pinocchio_fixed_base.inertias
    total = sum(inertia.mass for inertia in mass)
    gravity = np.array([0.0, 0.0, -9.81])
    rotation = walk.trajectory.transform_stance_to_world[1:-1, :3, :3]
    force_world = np.einsum("nij,nj->ni", rotation, walk.force_contact_in_stance_N[1:-1])
    inside = walk.trajectory.phase_index[2:] == walk.trajectory.phase_index[:-2]
    error = np.abs(force_world - total * (acceleration - gravity))[inside]
    assert np.percentile(error, 99) < 2.0  # N, of ~294 N: finite differences of a 1 kHz CoM


def test_capture_point_check_against_brute_force(walk: GaitAnalysis) -> None:
    report = run_checks(walk)
    check = next(r for r in report.results if r.name == "capture_point_at_touchdown")
    dynamics = walk.dynamics
    assert dynamics is not None
    trajectory = walk.trajectory
    both = trajectory.contact_left & trajectory.contact_right
    touchdowns = np.flatnonzero(both[1:] & ~both[:-1]) + 1
    assert len(touchdowns) == 6  # every swing ends on the ground
    worst = np.inf
    for k in touchdowns:
        com, velocity = dynamics.position_com_in_world_m[k], dynamics.velocity_com_in_world_m_s[k]
        dcm = com[:2] + velocity[:2] / np.sqrt(9.81 / com[2])
        polygon = walk.polygons[trajectory.phase_index[k]].vertices_xy_m
        pose = trajectory.transform_stance_to_world[k]
        worst = min(worst, signed_distance(polygon @ pose[:2, :2].T + pose[:2, 3], dcm).distance_m)
    assert check.worst == pytest.approx(worst, abs=1e-9)
    assert check.status.value == "pass"


def test_dynamic_walk_passes_its_checks_and_replaces_the_static_ones(walk: GaitAnalysis) -> None:
    report = run_checks(walk)
    names = [r.name for r in report.results]
    assert "static_margin" not in names and "static_torque" not in names
    assert {"zmp_margin", "capture_point_at_touchdown", "friction_cone", "joint_torque"} <= set(names)
    assert report.passed, [r for r in report.results if r.status.value == "fail"]
    zmp = next(r for r in report.results if r.name == "zmp_margin")
    assert zmp.limit == walk.gait.dynamic.zmp_margin_m  # type: ignore[union-attr]


def test_a_dynamic_gait_that_fails_a_check_exits_1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "too_weak.yaml"
    path.write_text(WALK.format(bounce=0.0).replace("dynamic: {", "dynamic: {max_torque_fraction: 0.3, "))
    assert main(["check", str(path), "--no-progress"]) == 1
    out = capsys.readouterr().out
    line = next(line for line in out.splitlines() if "joint_torque" in line)
    assert line.split()[0] == "FAIL" and "phase" in line and "N·m" in line


def test_sampling_a_dynamic_gait_is_its_planned_motion(walk: GaitAnalysis) -> None:
    again = sample(walk.gait, walk.trajectory.rate_hz)
    np.testing.assert_array_equal(again.task, walk.trajectory.task)


def test_lower_rates_are_every_kth_sample_of_the_table_rate_exactly(walk: GaitAnalysis) -> None:
    """The motion samples its swings once at the table's rate; the correction rounds' 200 Hz and the
    load-time checks' 100 Hz take every k-th sample: bit for bit what sampling at that rate gives."""
    from dataclasses import fields

    from gaitlab.dynamic.plan import swing_trajectory, with_com

    motion = walk.gait.motion
    assert isinstance(motion, PlannedMotion)
    for rate_hz in (100.0, 200.0, 250.0, 300.0):
        fresh = with_com(swing_trajectory(walk.gait, rate_hz, motion.settings), motion.plan)
        mine = motion.sample(walk.gait, rate_hz)
        assert mine.rate_hz == fresh.rate_hz and len(mine) == len(fresh)
        for item in fields(fresh):
            ours, theirs = getattr(mine, item.name), getattr(fresh, item.name)
            if isinstance(theirs, np.ndarray):
                np.testing.assert_array_equal(ours, theirs, err_msg=f"{rate_hz} Hz {item.name}")
            else:
                assert ours == theirs, (rate_hz, item.name)


def test_the_correction_round_left_out_would_have_confirmed_the_plan() -> None:
    """The rounds stop on `CONTRACTION_BOUND` without measuring the last change (as on the shipped
    step forward): measure it, the round left out run on the final plan, and hold it to the tolerance
    and to the bound reported in its place."""
    gait = load_gait(Path(__file__).resolve().parents[2] / "gaits/tulip/primitives/step_forward_dynamic.yaml")
    analysis = analyser_for(gait).analyse(gait)
    dynamics, motion = analysis.dynamics, analysis.gait.motion
    assert dynamics is not None and dynamics.correction_change_is_bound
    assert isinstance(motion, PlannedMotion)
    measured = float(np.abs(correction_step(analyser_for(gait), analysis.gait, motion, 1000.0)).max())
    assert measured < CORRECTION_TOLERANCE_M
    assert measured <= dynamics.correction_change_m
