"""Every shipped gait, played from its exported table in MuJoCo with PD + the table's feed-forward
(its inverse dynamics, the default), does what it says; the kicks move the ball; gravity
compensation earns its place, the inverse dynamics tracks better still, and the offline τ_g column
equals the runtime's own computation."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from gaitlab.cli import main
from runtime.joint_control import GravitySource, gravity_compensation
from runtime.playback import planned_displacement, play_on
from runtime.robot.model import Robot
from runtime.sim.ball import ball_position_m, scene_with_ball
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.playback import play_on_mujoco
from runtime.table import encode_table, read_table
from runtime.table_validation import load_sequence
from tests.paths import REPOSITORY

GAITS = sorted(p.stem for p in (REPOSITORY / "gaits" / "tulip").glob("*.yaml"))
MAX_SLIP_M = 0.02


def _tables(exported: Path, robot: Robot, *names: str) -> list:
    return load_sequence([exported / f"{name}.table.npz" for name in names], robot, robot.control_period_s)


@pytest.mark.parametrize("name", GAITS)
def test_shipped_gait_does_what_it_says(name: str, exported_tables: Path, tulip: Robot) -> None:
    tables = _tables(exported_tables, tulip, name)
    result = play_on_mujoco(tulip, tables)
    dx, dy, dyaw = planned_displacement(tables)
    assert result.displacement_xy_m is not None and result.max_slip_m is not None
    got = result.displacement_xy_m
    print(
        f"{name}: planned ({dx:+.3f}, {dy:+.3f}) m {np.degrees(dyaw):+.1f} deg, got ({got[0]:+.3f}, {got[1]:+.3f}) m "
        f"{np.degrees(result.heading_change_rad):+.1f} deg, tracking {np.degrees(result.tracking_rms_rad):.3f} deg RMS, "
        f"slip {1000 * result.max_slip_m:.1f} mm, {result.real_time_factor:.1f}x real time"
    )
    assert not result.fell and not result.safety_events
    assert result.max_slip_m < MAX_SLIP_M
    planned = np.hypot(dx, dy)
    if name == "walk_forward":
        assert got[0] >= 1.0
    if planned > 0.05:
        assert np.linalg.norm(got - [dx, dy]) <= 0.15 * planned
    else:
        assert np.linalg.norm(got) < 0.03
    if abs(dyaw) > 0.1:
        assert abs(result.heading_change_rad - dyaw) <= 0.15 * abs(dyaw)
    else:
        assert abs(result.heading_change_rad) < np.radians(3)


@pytest.mark.parametrize("name", ["kick_right", "kick_left"])
def test_kick_moves_a_ball_at_the_foot_at_least_1m(name: str, exported_tables: Path, tulip: Robot) -> None:
    side = -1.0 if name == "kick_right" else 1.0
    start = np.array([0.21, side * 0.09])  # just ahead of the kicking foot's toe
    sim = MujocoSim(tulip, scene_with_ball(tulip, start))
    result = play_on(
        tulip, sim, _tables(exported_tables, tulip, name), None, GravitySource.TABLE, sim.ground_truth
    )
    for _ in range(3000):  # let the ball roll out
        mujoco.mj_step(sim.model, sim.data)
    moved = np.linalg.norm(ball_position_m(sim.model, sim.data)[:2] - start)
    print(f"{name}: ball moved {moved:.2f} m")
    assert not result.fell
    assert moved >= 1.0


def test_gravity_compensation_lowers_the_tracking_error(exported_tables: Path, tulip: Robot) -> None:
    """The paper's claim, on the walk: over its first 5 s (initial shift and first swing, before the
    PD-only run falls) τ_g cuts the tracking error; in double support alone (stand) the α blend
    neither helps nor hurts much, which the output shows."""
    figures = {}
    for name, seconds in (("walk_forward", 5.0), ("stand", 4.0)):
        tables = _tables(exported_tables, tulip, name)
        with_g = play_on_mujoco(tulip, tables, duration_s=seconds, gravity=GravitySource.GRAVITY)
        without = play_on_mujoco(tulip, tables, duration_s=seconds, gravity=GravitySource.OFF)
        figures[name] = (with_g.tracking_rms_rad, without.tracking_rms_rad)
        print(
            f"{name}, first {seconds:g} s: leg tracking RMS {np.degrees(with_g.tracking_rms_rad):.3f} deg with tau_g, "
            f"{np.degrees(without.tracking_rms_rad):.3f} deg without"
        )
        assert not with_g.fell
    with_g, without = figures["walk_forward"]
    assert with_g < 0.5 * without
    full = _tables(exported_tables, tulip, "walk_forward")
    assert play_on_mujoco(tulip, full, gravity=GravitySource.OFF).fell  # and without τ_g the walk falls


@pytest.mark.parametrize("name", ["walk_forward", "turn_left", "walk_forward_dynamic"])
def test_inverse_dynamics_tracks_better_than_gravity_compensation(
    name: str, exported_tables: Path, tulip: Robot
) -> None:
    """The table's inverse dynamics (version 2, the default) against its τ_g, whole gaits in MuJoCo."""
    tables = _tables(exported_tables, tulip, name)
    inverse = play_on_mujoco(tulip, tables, gravity=GravitySource.INVERSE_DYNAMICS)
    gravity = play_on_mujoco(tulip, tables, gravity=GravitySource.GRAVITY)
    print(
        f"{name}: leg tracking RMS {np.degrees(inverse.tracking_rms_rad):.3f} deg with the inverse dynamics, "
        f"{np.degrees(gravity.tracking_rms_rad):.3f} deg with tau_g; torque peak "
        f"{100 * inverse.torque_peak_ratio:.0f} % / {100 * gravity.torque_peak_ratio:.0f} %"
    )
    assert not inverse.fell and not inverse.safety_events
    assert inverse.tracking_rms_rad < 0.5 * gravity.tracking_rms_rad


def test_table_gravity_feedforward_equals_the_runtime_gravity_compensation(
    exported_tables: Path, tulip: Robot
) -> None:
    """Offline CasADi G_L/G_R with α (the table) against the runtime's pinocchio computation."""
    table = read_table(exported_tables / "walk_diagonal_left.table.npz")
    gravity = gravity_compensation(tulip)
    arrays = table.arrays
    for k in range(0, len(arrays["time_s"]), 499):
        expected = gravity.torque_Nm(arrays["q_desired_rad"][k], float(arrays["alpha"][k]))
        assert np.abs(expected - arrays["tau_gravity_Nm"][k]).max() < 1e-9
        assert gravity.alpha(arrays["q_desired_rad"][k]) == pytest.approx(arrays["alpha"][k], abs=1e-9)


def test_shipped_tables_chain(exported_tables: Path, tulip: Robot) -> None:
    """Every shipped gait starts and ends in the standing posture, so any sequence of them plays."""
    assert len(_tables(exported_tables, tulip, "walk_forward", "turn_left", "stand")) == 3


def test_play_refuses_a_walk_table_that_jumps_before_anything_moves(
    exported_tables: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The issue's case: the walk with +1 rad added to a knee from row 500 on (it played before, and
    the foot slipped 53 mm). `gaitlab play` now refuses it naming row and joint: exit 2, no traceback."""
    table = read_table(exported_tables / "walk_forward.table.npz")
    knee = table.joint_names.index("right_knee")
    table.arrays["q_desired_rad"][500:, knee] += 1.0
    jump_rad = table.arrays["q_desired_rad"][500, knee] - table.arrays["q_desired_rad"][499, knee]
    jumping = tmp_path / "walk_jump.table.npz"
    jumping.write_bytes(encode_table(table))
    code = main(["play", str(jumping), "--duration", "0.1"])
    captured = capsys.readouterr()
    assert code == 2 and captured.out == "" and "Traceback" not in captured.err
    # the +1 rad on the knee's own motion over that period (the walk bends its knees from the start)
    assert f"q_desired_rad: rows 499 → 500: right_knee moves {jump_rad:+.4g} rad" in captured.err
    assert abs(jump_rad - 1.0) < 0.01
