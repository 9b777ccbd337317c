"""The on-board get-up sequence (runtime/getup.py): which side is down, and every step of the state
machine from a fall to standing, retrying and giving up."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from runtime.getup import (
    GET_UP_TABLES,
    MAX_ATTEMPTS,
    ROLL_TABLE,
    STILL_FOR_S,
    GetUp,
    Lying,
    Step,
    lying_side,
    planned_torso_tilt_rad,
)
from runtime.maths.profile import cosine_profile
from runtime.maths.rotations import rpy_to_matrix

STILL = np.zeros(3)
SPINNING = np.array([0.0, 1.0, 0.0])


def quat_of(roll_deg: float, pitch_deg: float, yaw_deg: float = 0.0) -> np.ndarray:
    xyzw = pin.Quaternion(rpy_to_matrix(np.radians([roll_deg, pitch_deg, yaw_deg]))).coeffs()
    return np.asarray(xyzw)[[3, 0, 1, 2]]


@pytest.mark.parametrize(
    ("roll", "pitch", "expected"),
    [
        (0, 90, Lying.FACE_DOWN),  # the torso's x (its front) points down
        (0, -90, Lying.FACE_UP),
        (-90, 0, Lying.LEFT_SIDE),  # its y (its left) points down
        (90, 0, Lying.RIGHT_SIDE),
        (0, 0, None),
        (0, 20, None),
    ],
)
@pytest.mark.parametrize("yaw", [0.0, 77.0, -150.0])
def test_lying_side_from_the_imu(roll: float, pitch: float, expected: Lying | None, yaw: float) -> None:
    assert lying_side(quat_of(roll, pitch, yaw)) is expected


def fallen(time_s: float = 0.0) -> GetUp:
    sequence = GetUp()
    sequence.fell(time_s, "torso tilt 80 deg")
    return sequence


def settle(sequence: GetUp, quat: np.ndarray, start_s: float, period_s: float = 0.01) -> float:
    """Still IMU data until the sequence leaves damping; returns the time it did [s]."""
    time_s = start_s
    while sequence.step is Step.DAMPING and time_s < start_s + 10:
        sequence.tick(time_s, quat, STILL)
        time_s += period_s
    return time_s


def test_a_fall_damps_until_the_body_is_still_then_picks_the_table_of_the_side_down() -> None:
    sequence = fallen()
    assert sequence.step is Step.DAMPING and sequence.tables_to_play() == []
    for k in range(100):  # still tumbling: no decision
        sequence.tick(k * 0.01, quat_of(0, 90), SPINNING)
    assert sequence.step is Step.DAMPING
    sequence.tick(1.0, quat_of(0, 90), STILL)
    sequence.tick(1.0 + STILL_FOR_S - 0.01, quat_of(0, 90), STILL)
    assert sequence.step is Step.DAMPING  # not yet still long enough
    sequence.tick(1.0 + STILL_FOR_S, quat_of(0, 90), STILL)
    assert sequence.step is Step.GETTING_UP
    assert sequence.tables_to_play() == [GET_UP_TABLES[Lying.FACE_DOWN]]
    assert [e.what for e in sequence.events] == ["fell", "damping", "lying_still", "side_down", "getting_up"]


def test_a_gyro_spike_restarts_the_stillness_clock() -> None:
    sequence = fallen()
    sequence.tick(0.0, quat_of(0, -90), STILL)
    sequence.tick(STILL_FOR_S - 0.1, quat_of(0, -90), SPINNING)
    sequence.tick(STILL_FOR_S + 0.01, quat_of(0, -90), STILL)
    assert sequence.step is Step.DAMPING
    sequence.tick(2 * STILL_FOR_S + 0.02, quat_of(0, -90), STILL)
    assert sequence.tables_to_play() == [GET_UP_TABLES[Lying.FACE_UP]]


def test_from_a_side_it_rolls_first_then_reads_the_side_again() -> None:
    sequence = fallen()
    time_s = settle(sequence, quat_of(-90, 0), 0.0)
    assert sequence.tables_to_play() == [ROLL_TABLE]
    sequence.table_done(time_s + 3, quat_of(0, 90))  # the roll left it face down
    assert sequence.step is Step.DAMPING and sequence.failures == 0
    settle(sequence, quat_of(0, 90), time_s + 3)
    assert sequence.tables_to_play() == [GET_UP_TABLES[Lying.FACE_DOWN]]
    assert "rolled" in [e.what for e in sequence.events]


def test_a_roll_that_stays_on_the_side_is_a_failure() -> None:
    sequence = fallen()
    time_s = settle(sequence, quat_of(90, 0), 0.0)
    sequence.table_done(time_s + 3, quat_of(90, 0))
    assert sequence.failures == 1 and sequence.step is Step.DAMPING


def test_upright_at_the_end_is_standing_and_the_player_may_continue() -> None:
    sequence = fallen()
    time_s = settle(sequence, quat_of(0, 90), 0.0)
    sequence.table_done(time_s + 8, quat_of(3, -5))
    assert sequence.step is Step.STANDING and sequence.failures == 0
    assert [e.what for e in sequence.events][-2:] == ["standing", "player_may_continue"]


def test_falls_while_getting_up_retry_up_to_the_limit_then_give_up() -> None:
    sequence = fallen()
    time_s = 0.0
    for attempt in range(1, MAX_ATTEMPTS + 1):
        time_s = settle(sequence, quat_of(0, 90), time_s)
        assert sequence.step is Step.GETTING_UP
        sequence.fell(time_s + 1, "torso tilt 30 deg, planned 90")
        assert sequence.failures == attempt
        time_s += 2
    assert sequence.step is Step.GAVE_UP
    settle(sequence, quat_of(0, 90), time_s)
    assert sequence.tables_to_play() == []
    whats = [e.what for e in sequence.events]
    assert whats.count("get_up_failed") == MAX_ATTEMPTS and whats[-1] == "gave_up"


def test_not_upright_after_the_table_counts_as_a_failure() -> None:
    sequence = fallen()
    time_s = settle(sequence, quat_of(0, -90), 0.0)
    sequence.table_done(time_s + 8, quat_of(0, 60))
    assert sequence.failures == 1 and sequence.step is Step.DAMPING


def test_a_refused_table_gives_up() -> None:
    sequence = fallen()
    time_s = settle(sequence, quat_of(0, 90), 0.0)
    sequence.table_refused(time_s, "tau_gravity_Nm beyond the motors")
    assert sequence.step is Step.GAVE_UP and sequence.events[-1].what == "gave_up"


def test_the_planned_tilt_follows_the_cosine_profile_between_keyframes() -> None:
    phases = [
        {"torso_rpy_deg": [0, 90, 0], "start_s": 0.0, "duration_s": 0.0},
        {"torso_rpy_deg": [0, 30, 0], "start_s": 0.0, "duration_s": 2.0},
        {"torso_rpy_deg": [0, 0, 0], "start_s": 2.0, "duration_s": 1.0},
    ]
    for time_s in (0.0, 0.5, 1.0, 1.7, 2.0, 2.25, 3.0, 4.0):
        if time_s <= 2.0:
            expected = 90 + (30 - 90) * cosine_profile(np.array(time_s / 2.0))[0]
        else:
            expected = 30 * (1 - cosine_profile(np.array(min(time_s - 2.0, 1.0)))[0])
        assert planned_torso_tilt_rad(phases, time_s) == pytest.approx(np.radians(expected), abs=1e-12)
