"""The shipped dynamic gaits played in MuJoCo through the runtime (`Player`: PD + the table's
feed-forward, open loop), held to the bars of issue 15: no fall, within 5 % of the planned distance
and 5° of the planned heading, no joint above 90 % of its torque limit at any control period; the
forward walk at least 3 m at 0.35 m/s mean (start and stop included), the 90° turn within 6 s and
the 0.2 m side step within 3 s (table durations)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runtime.playback import planned_displacement
from runtime.robot.model import Robot
from runtime.sim.playback import play_on_mujoco
from runtime.table_validation import load_sequence
from tests.paths import REPOSITORY

GAITS = REPOSITORY / "gaits" / "tulip"
DYNAMIC = sorted(p.stem for p in GAITS.rglob("*_dynamic.yaml"))
TORQUE_BAR = 0.90
DISTANCE_BAR = 0.05
HEADING_BAR_RAD = np.radians(5.0)


@pytest.mark.parametrize("name", DYNAMIC)
def test_dynamic_gait_meets_the_bars(name: str, exported_tables: Path, tulip: Robot) -> None:
    tables = load_sequence([exported_tables / f"{name}.table.npz"], tulip, tulip.control_period_s)
    table = tables[0]
    assert table.metadata["stability"] == "dynamic" and table.has_inverse_dynamics
    result = play_on_mujoco(tulip, tables)
    dx, dy, dyaw = planned_displacement(tables)
    assert result.displacement_xy_m is not None
    got = result.displacement_xy_m
    legs = [tulip.joint_index(joint) for joint in tulip.leg_joint_names]
    torque = np.abs(result.log.tau_sent_Nm[:, legs]) / tulip.limits.torque_Nm[legs]
    duration = float(table.metadata["duration_s"])
    print(
        f"{name}: {duration:.2f} s, planned ({dx:+.3f}, {dy:+.3f}) m {np.degrees(dyaw):+.1f} deg, got "
        f"({got[0]:+.3f}, {got[1]:+.3f}) m {np.degrees(result.heading_change_rad):+.1f} deg, torque peak "
        f"{100 * np.nanmax(torque):.1f} %, tracking {np.degrees(result.tracking_rms_rad):.3f} deg RMS"
    )
    assert not result.fell and not result.safety_events
    assert np.nanmax(torque) <= TORQUE_BAR
    planned = float(np.hypot(dx, dy))
    if planned > 0.05:
        assert abs(np.linalg.norm(got) - planned) <= DISTANCE_BAR * planned
        assert np.linalg.norm(got - [dx, dy]) <= DISTANCE_BAR * planned
    else:
        assert np.linalg.norm(got) < 0.02
    assert abs(result.heading_change_rad - dyaw) <= HEADING_BAR_RAD
    if name == "walk_forward_dynamic":
        assert np.linalg.norm(got) >= 3.0 and np.linalg.norm(got) / duration >= 0.35
    if name in ("turn_left_dynamic", "turn_right_dynamic"):
        assert abs(dyaw) == pytest.approx(np.pi / 2) and duration <= 6.0
    if name in ("side_step_left_dynamic", "side_step_right_dynamic"):
        assert abs(dy) == pytest.approx(0.2, abs=1e-3) and duration <= 3.0
