"""Format versions 1 and 2 of the joint table: both read and validate, a newer one is refused, and
the player's feed-forward comes from the column its source names (version 1: τ_g, as before)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from runtime.errors import ConfigurationError, InputError
from runtime.joint_control import GravitySource, feedforward_column
from runtime.player import Reference
from runtime.robot.model import Robot
from runtime.table import VERSION_2_COLUMNS, JointTable, columns_of, encode_table, read_table
from runtime.table_validation import load_sequence
from tests.runtime.tables import synthetic_table


def _version_2(robot: Robot, seconds: float = 1.0) -> JointTable:
    """A synthetic table with the version-2 columns: a feed-forward distinct from τ_g, both soles
    carrying half the weight at their centres."""
    table = synthetic_table(robot, seconds, name="stand")
    arrays = dict(table.arrays)
    n = len(arrays["time_s"])
    arrays["tau_feedforward_Nm"] = 0.5 * arrays["tau_gravity_Nm"]
    weight = np.array([0.0, 0.0, 150.0])
    for side in ("left", "right"):
        arrays[f"force_{side}_in_world_N"] = np.tile(weight, (n, 1))
        arrays[f"cop_{side}_in_world_m"] = arrays[f"transform_{side}_sole_to_world"][:, :3, 3].copy()
    return JointTable(arrays, dict(table.metadata, format_version=2))


def _written(tmp_path: Path, table: JointTable) -> Path:
    path = tmp_path / f"{table.metadata['gait']}_v{table.format_version}.table.npz"
    path.write_bytes(encode_table(table))
    return path


def test_version_1_and_2_read_back_with_their_columns(tulip: Robot, tmp_path: Path) -> None:
    old = read_table(_written(tmp_path, synthetic_table(tulip, 1.0, name="stand")))
    new = read_table(_written(tmp_path, _version_2(tulip)))
    assert old.format_version == 1 and set(old.arrays) == set(columns_of(1))
    assert not old.has_inverse_dynamics
    assert new.format_version == 2 and set(new.arrays) == set(columns_of(2))
    assert set(columns_of(2)) - set(columns_of(1)) == set(VERSION_2_COLUMNS)
    assert new.has_inverse_dynamics
    assert len(load_sequence([tmp_path / "stand_v1.table.npz"], tulip, tulip.control_period_s)) == 1
    assert len(load_sequence([tmp_path / "stand_v2.table.npz"], tulip, tulip.control_period_s)) == 1


def test_a_newer_version_and_missing_columns_are_refused(tulip: Robot, tmp_path: Path) -> None:
    table = _version_2(tulip)
    newer = JointTable(table.arrays, dict(table.metadata, format_version=3))
    with pytest.raises(InputError, match="reads versions 1, 2, found 3"):
        read_table(_written(tmp_path, newer))
    old = synthetic_table(tulip, 1.0, name="stand")
    claim = dict(old.metadata, format="gaitlab-joint-table", format_version=2)
    path = tmp_path / "claims_2.table.npz"  # version-1 arrays under a version-2 label
    np.savez(path, metadata=np.frombuffer(json.dumps(claim).encode(), dtype=np.uint8), **old.arrays)
    with pytest.raises(InputError, match="missing arrays: cop_left_in_world_m"):
        read_table(path)


def test_a_non_finite_feedforward_is_refused(tulip: Robot, tmp_path: Path) -> None:
    table = _version_2(tulip)
    table.arrays["tau_feedforward_Nm"][10, 3] = np.inf
    with pytest.raises(InputError, match="tau_feedforward_Nm: non-finite value at row 10"):
        load_sequence([_written(tmp_path, table)], tulip, tulip.control_period_s)


def test_the_feedforward_column_follows_the_source_and_the_version(tulip: Robot) -> None:
    old, new = synthetic_table(tulip, 1.0, name="stand"), _version_2(tulip)
    assert feedforward_column(new, GravitySource.TABLE) == "tau_feedforward_Nm"
    assert feedforward_column(new, GravitySource.INVERSE_DYNAMICS) == "tau_feedforward_Nm"
    assert feedforward_column(new, GravitySource.GRAVITY) == "tau_gravity_Nm"
    assert feedforward_column(old, GravitySource.TABLE) == "tau_gravity_Nm"
    with pytest.raises(ConfigurationError, match="format version 1: it has no inverse dynamics"):
        feedforward_column(old, GravitySource.INVERSE_DYNAMICS)
    q0 = tulip.q_standing_rad
    by_default = Reference.of([old, new], q0, tulip.control_period_s)
    ramp, rows_old = by_default.ramp_rows, len(old)
    assert np.array_equal(by_default.tau_feedforward_Nm[ramp : ramp + rows_old], old.arrays["tau_gravity_Nm"])
    assert np.array_equal(
        by_default.tau_feedforward_Nm[ramp + rows_old :], new.arrays["tau_feedforward_Nm"][1:]
    )
    gravity = Reference.of([new], q0, tulip.control_period_s, source=GravitySource.GRAVITY)
    assert np.array_equal(gravity.tau_feedforward_Nm[ramp:], new.arrays["tau_gravity_Nm"])
