"""The CLIK of eqs. (7)–(10): tracks the task, does not drift, and is checked by an independent FK."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from gaitlab.ik import Clik, complete_pivoting_order, has_cholesky_factor
from gaitlab.phases.load import gait_robot, load_gait
from gaitlab.phases.trajectory import sample
from runtime.maths.rotations import matrix_to_rpy
from tests.paths import REPOSITORY

GAITS = REPOSITORY / "gaits" / "tulip"


@pytest.fixture(scope="module")
def walk() -> tuple:
    gait = load_gait(GAITS / "walk_backward.yaml")  # upright: walk_forward leans 10° (CLIK error ~5e-6 rad)
    robot = gait_robot(gait)
    trajectory = sample(gait)
    clik = Clik(robot)
    return robot, trajectory, clik, clik.solve(trajectory, robot.q_standing_rad, 50.0, 50.0)


def test_feedback_prevents_the_drift_of_open_loop_integration(walk: tuple) -> None:
    robot, trajectory, clik, closed = walk
    open_loop = clik.solve(trajectory, robot.q_standing_rad, 0.0, 0.0)
    print(
        f"CLIK over {trajectory.time_s[-1]:.1f} s: max position error {closed.position_error_m.max():.2e} m "
        f"with feedback, {open_loop.position_error_m.max():.2e} m without"
    )
    assert closed.position_error_m.max() < 2e-5
    assert closed.orientation_error_rad.max() < 1e-6
    assert open_loop.position_error_m[-1] > 20 * closed.position_error_m[-1]
    late = closed.position_error_m[len(trajectory) // 2 :]
    assert late.max() < 2e-5  # bounded: no growth over the second half


def test_joint_trajectory_reproduces_the_task_by_independent_forward_kinematics(walk: tuple) -> None:
    robot, trajectory, _, solution = walk
    model = robot.pinocchio_floating_base
    data = model.createData()
    for k in range(0, len(trajectory), 997):
        q = pin.neutral(model)
        q[7:] = robot.to_pinocchio(solution.q_rad[k])
        pin.framesForwardKinematics(model, data, q)
        stance = "left" if trajectory.stance_is_left[k] else "right"
        swing = "right" if stance == "left" else "left"
        stance_pose = data.oMf[model.getFrameId(robot.sole_frame(stance))]
        swing_pose = stance_pose.actInv(data.oMf[model.getFrameId(robot.sole_frame(swing))])
        com = stance_pose.actInv(pin.centerOfMass(model, data, q))
        torso = stance_pose.rotation.T @ data.oMf[model.getFrameId(robot.base_link)].rotation
        task = trajectory.task[k]
        assert np.allclose(com, task[0:3], atol=3e-5)
        assert np.allclose(swing_pose.translation, task[3:6], atol=3e-5)
        assert np.allclose(matrix_to_rpy(torso), task[6:9], atol=1e-6)
        assert np.allclose(matrix_to_rpy(swing_pose.rotation), task[9:12], atol=1e-6)


def test_joint_rates_match_the_differentiated_angles(walk: tuple) -> None:
    _, trajectory, _, solution = walk
    finite = np.diff(solution.q_rad, axis=0) * trajectory.rate_hz
    assert np.allclose(finite, solution.qd_rad_s[:-1], atol=1e-9)  # Euler: q_{k+1} = q_k + q̇_k Δt
    assert solution.solve_residual.max() < 1e-9


def test_static_pivot_order_is_complete_pivoting() -> None:
    matrix = np.array([[1e-3, 2.0, 0.0], [3.0, 0.0, 1.0], [0.0, 1.0, 5.0]])
    rows, columns = complete_pivoting_order(matrix)
    assert rows[0] == 2 and columns[0] == 2  # the largest entry |5| comes first
    assert sorted(rows) == [0, 1, 2] and sorted(columns) == [0, 1, 2]


def test_clik_matches_a_per_sample_pinocchio_numpy_clik(walk: tuple) -> None:
    from tests.gaitlab.clik_reference import ReferenceClik

    robot, trajectory, _, solution = walk
    span = slice(0, 3000)  # initial phase, a lift and a landing: both stance frames seen
    reference = ReferenceClik(robot).run(
        trajectory.task[span],
        trajectory.task_rate[span],
        trajectory.stance_is_left[span],
        robot.q_standing_rad,
        (50.0, 50.0),
        1e-3,
    )
    assert np.abs(reference - solution.q_rad[span]).max() < 1e-9


def test_near_a_straight_knee_the_ik_reports_where_and_why(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from gaitlab.analysis import analyser_for
    from gaitlab.checks.registry import run_checks
    from gaitlab.cli import main

    path = tmp_path / "too_tall.yaml"
    path.write_text("robot: tulip\nwalk: {steps: 2, step_length_m: 0.1, com_height_m: 0.65}\n")
    assert main(["check", str(path), "--no-progress"]) == 1
    line = next(line for line in capsys.readouterr().out.splitlines() if "ik_tracking" in line)
    assert "FAIL" in line and "straight knee" in line and "phase" in line
    gait = load_gait(path)
    analysis = analyser_for(gait).analyse(gait)
    assert analysis.ik.lost_at is not None
    assert np.all(np.isfinite(analysis.ik.q_rad)) and np.abs(analysis.ik.q_rad).max() < np.pi  # no garbage
    assert not run_checks(analysis).passed


def test_smallest_singular_values_match_the_svd(walk: tuple) -> None:
    """σ_min from the Gram matrix's eigenvalues against numpy's SVD, on the walk and on rough postures
    (random joint offsets of 0.3 rad): within its rounding bound, and 1e-9 relative from the check's
    1e-3 floor up; at a straight knee, where the task Jacobian is singular, both are near zero."""
    robot, trajectory, clik, solution = walk
    rng = np.random.default_rng(3)
    q = solution.q_rad[::10]
    left = trajectory.stance_is_left[::10]
    for name, postures in (("walk", q), ("rough", q + rng.normal(0.0, 0.3, q.shape))):
        values = clik.jacobian_singular_values(postures, left)
        exact, largest = values[:, -1], values[:, 0]
        error = np.abs(clik.smallest_singular_values(postures, left) - exact)
        # the Gram matrix rounds σ² by about ε σ_max², so σ by ε σ_max² / (2 σ)
        assert np.all(error <= 4 * np.finfo(float).eps * largest**2 / exact), name
        assert np.all(error[exact >= 1e-3] <= 1e-9 * exact[exact >= 1e-3]), name
    straight = q[:1].copy()
    straight[0, [robot.joint_index(robot.leg_joint(side, "knee")) for side in ("left", "right")]] = 0.0
    assert clik.jacobian_singular_values(straight, left[:1])[0, -1] < 1e-6
    assert clik.smallest_singular_values(straight, left[:1])[0] < 1e-6


def test_the_screened_smallest_singular_values_keep_the_minimum(walk: tuple) -> None:
    """The screen leaves out only samples above the minimum: against solving every sample, the same
    least value at the same sample, bit for bit, and every value it solves is the full solve's; on
    the walk, on rough postures, and on postures with a straight knee (a near-zero minimum)."""
    robot, trajectory, clik, solution = walk
    rng = np.random.default_rng(5)
    q = solution.q_rad[::10]
    left = trajectory.stance_is_left[::10]
    straight = q.copy()
    knees = [robot.joint_index(robot.leg_joint(side, "knee")) for side in ("left", "right")]
    straight[len(q) // 3, knees] = 0.0
    for name, postures in (
        ("walk", q),
        ("rough", q + rng.normal(0.0, 0.3, q.shape)),
        ("straight", straight),
    ):
        full = clik.smallest_singular_values(postures, left)
        screened = clik.smallest_singular_values_near_minimum(postures, left)
        solved = np.isfinite(screened)
        assert int(np.argmin(screened)) == int(np.argmin(full)), name
        assert screened.min() == full.min(), name
        assert np.array_equal(screened[solved], full[solved]), name
        assert np.all(full[~solved] > full.min()), name
    assert np.isfinite(clik.smallest_singular_values_near_minimum(q, left)).sum() < len(q) / 2


def test_the_batched_cholesky_test_against_the_eigenvalues() -> None:
    """`has_cholesky_factor` says positive definite exactly where the least eigenvalue of gram − shift·I is
    positive (random Gram matrices, shifts around their least eigenvalue, none within 1e-9 of it)."""
    rng = np.random.default_rng(7)
    jacobian = rng.standard_normal((2000, 12, 12))
    gram = np.matmul(jacobian.transpose(0, 2, 1), jacobian)
    least = np.linalg.eigvalsh(gram)[:, 0]
    shift = least * rng.uniform(0.5, 1.5, len(gram))
    clear = np.abs(shift - least) > 1e-9 * np.trace(gram, axis1=1, axis2=2)
    expected = least - shift > 0
    assert np.array_equal(has_cholesky_factor(gram, shift)[clear], expected[clear])
    assert 0.3 < expected.mean() < 0.7


def test_the_compiled_run_loop_equals_casadis_chunked_mapaccum_bit_for_bit(walk: tuple) -> None:
    """`solve` runs each stance run as one generated C loop; without a C compiler it runs CasADi's
    mapaccum chunk by chunk. Both integrate the same steps: the same floats, the loss detection included."""
    robot, trajectory, clik, solution = walk
    assert clik.run_functions is not None
    chunked = Clik(robot)
    chunked.__dict__["run_functions"] = None  # as without a compiler
    for gains in ((50.0, 50.0), (0.0, 0.0)):
        expected = chunked.solve(trajectory, robot.q_standing_rad, *gains)
        got = clik.solve(trajectory, robot.q_standing_rad, *gains) if gains != (50.0, 50.0) else solution
        for name in ("q_rad", "qd_rad_s", "position_error_m", "orientation_error_rad", "solve_residual"):
            assert np.array_equal(getattr(got, name), getattr(expected, name)), name
        assert got.lost_at == expected.lost_at
