"""Tables are validated before anything moves: non-finite values, another robot's model, a start away
from the standing posture, a join where the postures differ."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runtime.errors import InputError
from runtime.robot.model import Robot
from runtime.table import JointTable, encode_table
from runtime.table_validation import RATE_TOLERANCE_FRACTION, load_sequence, validate_table
from tests.runtime.tables import synthetic_table


def _written(tmp_path: Path, name: str, table: JointTable) -> Path:
    path = tmp_path / f"{name}.table.npz"
    path.write_bytes(encode_table(table))
    return path


def test_nan_in_a_table_row_is_refused_before_anything_moves(tulip: Robot, tmp_path: Path) -> None:
    table = synthetic_table(tulip, 2.0, name="stand")
    table.arrays["q_desired_rad"][1234, 3] = np.nan
    with pytest.raises(InputError, match=r"q_desired_rad: non-finite value at row 1234"):
        load_sequence([_written(tmp_path, "nan", table)], tulip, 0.001)


def test_a_table_for_another_robot_names_both_hashes(tulip: Robot, tmp_path: Path) -> None:
    table = synthetic_table(tulip, 2.0, name="stand")
    table.metadata["robot_model_sha256"] = "f" * 64
    with pytest.raises(InputError) as caught:
        load_sequence([_written(tmp_path, "other", table)], tulip, 0.001)
    assert "ffffffffffffffff" in str(caught.value) and tulip.model_hash[:16] in str(caught.value)


def test_a_sequence_starts_at_the_standing_posture(tulip: Robot, tmp_path: Path) -> None:
    table = synthetic_table(tulip, 2.0, name="stand")
    table.arrays["q_desired_rad"][:, 3] += 0.01
    with pytest.raises(InputError, match="standing posture"):
        load_sequence([_written(tmp_path, "offset", table)], tulip, 0.001)


def test_tables_join_only_at_matching_postures(tulip: Robot, tmp_path: Path) -> None:
    sway, stand = synthetic_table(tulip, 2.0, 0.05, "sway"), synthetic_table(tulip, 2.0, name="stand")
    paths = [_written(tmp_path, "sway", sway), _written(tmp_path, "stand", stand)]
    assert len(load_sequence(paths, tulip, 0.001)) == 2
    stand.arrays["q_desired_rad"][:, 3] += 0.01  # a join 0.01 rad apart
    paths[1] = _written(tmp_path, "stand", stand)
    with pytest.raises(InputError, match="does not start where the previous table ends"):
        load_sequence(paths, tulip, 0.001)


def test_a_table_that_jumps_is_refused_naming_row_joint_and_values(tulip: Robot, tmp_path: Path) -> None:
    """The issue's case: +1 rad added to a knee from row 500 on (a 1000 rad/s step in one period)."""
    table = synthetic_table(tulip, 2.0, 0.05, "sway")
    knee = tulip.joint_index("left_knee")
    table.arrays["q_desired_rad"][500:, knee] += 1.0
    before, after = table.arrays["q_desired_rad"][499:501, knee]
    with pytest.raises(InputError) as caught:
        load_sequence([_written(tmp_path, "jump", table)], tulip, 0.001)
    message = str(caught.value)
    assert "q_desired_rad: rows 499 → 500: left_knee moves +1 rad" in message
    assert f"({before:.4f} → {after:.4f})" in message
    assert f"speed limit {tulip.limits.velocity_rad_s[knee]:.4g} rad/s" in message


def test_a_step_is_measured_against_the_speed_limit_of_one_period(tulip: Robot, tmp_path: Path) -> None:
    """A knee bump q = A (1 − cos 2πt/T) / 2 whose peak speed A π / T is the knee's speed limit plays;
    the same bump 10 % faster, its qd clipped to the limit (so that only the step check can see it),
    is refused near the bump's peak speed (t = T/4)."""
    knee = tulip.joint_index("left_knee")
    limit_rad_s = tulip.limits.velocity_rad_s[knee]
    period_s, bump_s = 0.001, 0.2
    for speed_factor, refused in ((1.0, False), (1.1, True)):
        table = synthetic_table(tulip, 2.0, name="bump")
        t = table.arrays["time_s"]
        amplitude_rad = speed_factor * limit_rad_s * bump_s / np.pi
        inside = t < bump_s
        table.arrays["q_desired_rad"][inside, knee] += (
            amplitude_rad * (1 - np.cos(2 * np.pi * t[inside] / bump_s)) / 2
        )
        speed = amplitude_rad * np.pi / bump_s * np.sin(2 * np.pi * t[inside] / bump_s)
        table.arrays["qd_desired_rad_s"][inside, knee] = np.clip(speed, -limit_rad_s, limit_rad_s)
        path = tmp_path / "bump.table.npz"
        if not refused:
            validate_table(table, tulip, path, period_s)
            continue
        with pytest.raises(InputError, match=r"q_desired_rad: rows \d+ → \d+: left_knee moves") as caught:
            validate_table(table, tulip, path, period_s)
        row = int(str(caught.value).split("rows ")[1].split(" ")[0])
        assert abs(row * period_s - bump_s / 4) < bump_s / 8


def test_qd_that_disagrees_with_the_motion_of_q_is_refused(tulip: Robot, tmp_path: Path) -> None:
    """The sway's q moves while its qd column says standing still: refused where the mean speed first
    differs from qd by more than the stated fraction of the speed limit."""
    table = synthetic_table(tulip, 2.0, 0.2, "sway")
    q, qd = table.arrays["q_desired_rad"], table.arrays["qd_desired_rad_s"]
    validate_table(table, tulip, tmp_path / "sway.table.npz", 0.001)  # consistent as made
    allowed = RATE_TOLERANCE_FRACTION * tulip.limits.velocity_rad_s
    speed = np.diff(q, axis=0) / 0.001
    first_row, first_joint = np.argwhere(np.abs(speed) > allowed)[0]
    qd[:] = 0.0
    with pytest.raises(InputError) as caught:
        validate_table(table, tulip, tmp_path / "sway.table.npz", 0.001)
    assert (
        f"qd_desired_rad_s: rows {first_row} → {first_row + 1}: {tulip.joint_names[first_joint]} moves at"
        in str(caught.value)
    )


def test_the_join_of_two_tables_is_continuous_as_played(tulip: Robot, tmp_path: Path) -> None:
    """A standing table 0.9 mrad off on a knee joins within the join tolerance, but the player, which
    skips a joined table's first row, would step 0.9 mrad in one period with qd = 0: refused there."""
    sway, stand = synthetic_table(tulip, 2.0, 0.05, "sway"), synthetic_table(tulip, 2.0, name="stand")
    stand.arrays["q_desired_rad"][:, tulip.joint_index("right_knee")] += 0.0009
    paths = [_written(tmp_path, "sway", sway), _written(tmp_path, "stand", stand)]
    with pytest.raises(
        InputError, match=r"at the join: rows last of the previous table → 1: right_knee moves at 0.9"
    ):
        load_sequence(paths, tulip, 0.001)
