"""The stabilizer's touchdown handling and stepping against closed forms: a foot that lands early is held at the
height it was commanded to when it met the ground, and a foot planned down does not keep reaching while the force sensors
miss part of the weight."""

from __future__ import annotations

import numpy as np

from controllers.stabilizer import GRAVITY_M_S2, PlanRow, Stabilizer, StabilizerGains

PERIOD_S = 0.001
MASS_KG = 30.0
WIDTH_M = 0.2
"""The right sole is this far to the right of the left one [m]."""
GAINS = StabilizerGains(
    mass_kg=MASS_KG,
    sole_half_size_m=(0.1, 0.05),
    zmp_gain=3.0,
    cop_margin_m=0.01,
    force_difference_m_per_N_s=3e-4,
    force_difference_leak_s=1.0,
    max_leg_difference_m=0.04,
    reach_rate_m_s=0.1,
    max_reach_m=0.03,
    reach_leak_s=1.0,
    step_allowance_m=(0.05, 0.03),
    max_step_m=(0.15, 0.10),
    step_recovery=0.5,
    step_rate_m_s=1.0,
    min_step_width_m=0.12,
    early_landing_m=0.05,
    early_landing_rate_m_s=0.3,
    trusted_load_share=0.7,
    contact_force_N=15.0,
)
COM_IN_SOLE_M = np.array([[0.0, 0.0, 0.6], [0.0, WIDTH_M, 0.6]])
"""The CoM over the left sole, planned and measured (no DCM error)."""


def _row(right_down: bool, right_height_m: float, progress: float) -> PlanRow:
    """Left foot planned down at the origin, the right one WIDTH_M to its right."""
    return PlanRow(
        contact=np.array([True, right_down]),
        com_in_sole_m=COM_IN_SOLE_M,
        com_rate_in_sole_m_s=np.zeros((2, 2)),
        right_share=0.0,
        cop_in_sole_m=np.zeros((2, 2)),
        sole_position_m=np.array([[0.0, 0.0, 0.0], [0.0, -WIDTH_M, right_height_m]]),
        sole_yaw_rad=np.zeros(2),
        time_to_touchdown_s=np.array([0.0, 0.0 if right_down else 0.1]),
        landing_position_m=np.array([[0.0, 0.0, 0.0], [0.0, -WIDTH_M, 0.0]]),
        swing_progress=np.array([1.0, 1.0 if right_down else progress]),
    )


def _update(
    stabilizer: Stabilizer,
    row: PlanRow,
    force_N: tuple[float, float],
    right_in_contact: bool,
) -> None:
    stabilizer.update(
        COM_IN_SOLE_M,
        np.zeros((2, 2)),
        np.zeros(2),
        np.array([0.0, -WIDTH_M]),
        np.array(force_N),
        (True, right_in_contact),
        row,
    )


def _commanded_right_above_left_m(stabilizer: Stabilizer, row: PlanRow) -> float:
    """Planned height of the right sole above the left plus the stabilizer's change of it [m]."""
    offset = stabilizer.sole_offset_m
    planned = float(row.sole_position_m[1, 2] - row.sole_position_m[0, 2])
    return planned + float(offset[1, 2] - offset[0, 2])


def test_a_foot_that_lands_early_is_held_at_the_height_it_was_commanded_to_then() -> None:
    stabilizer = Stabilizer(GAINS, PERIOD_S)
    weight = MASS_KG * GRAVITY_M_S2
    for _ in range(100):  # swinging through the air
        _update(stabilizer, _row(False, 0.03, 0.6), (weight, 0.0), False)
    met_m = 0.004
    # it meets the ground (a box) while planned 4 mm above the floor, then the plan goes on down
    for planned_m in (met_m, 0.003, 0.002, 0.001):
        _update(stabilizer, row := _row(False, planned_m, 0.9), (weight - 60.0, 60.0), True)
        assert stabilizer.landed[1]
        # the load-split control then lengthens the leg by its leg-length difference, nothing else
        held_m = _commanded_right_above_left_m(stabilizer, row) - stabilizer.leg_difference_m
        assert abs(held_m - met_m) < 1e-12


def test_a_foot_planned_down_reaches_only_while_the_sensors_account_for_the_weight() -> None:
    weight = MASS_KG * GRAVITY_M_S2
    periods = 50
    for left_N, expected_m in ((weight, -periods * GAINS.reach_rate_m_s * PERIOD_S), (0.5 * weight, 0.0)):
        stabilizer = Stabilizer(GAINS, PERIOD_S)
        _update(stabilizer, _row(False, 0.02, 0.5), (weight, 0.0), False)  # a swing
        for _ in range(periods):  # the right foot planned down, its sensors reading nothing
            _update(stabilizer, _row(True, 0.0, 1.0), (left_N, 0.0), False)
        assert abs(stabilizer.height_m[1] - expected_m) < 1e-12, left_N


def _swing_row(landing_width_m: float) -> PlanRow:
    """The left foot down at the origin, the right one swinging 0.1 s before landing `landing_width_m`
    to its right."""
    return PlanRow(
        contact=np.array([True, False]),
        com_in_sole_m=np.array([[0.0, 0.0, 0.6], [0.0, landing_width_m, 0.6]]),
        com_rate_in_sole_m_s=np.zeros((2, 2)),
        right_share=0.0,
        cop_in_sole_m=np.zeros((2, 2)),
        sole_position_m=np.array([[0.0, 0.0, 0.0], [0.0, -landing_width_m, 0.03]]),
        sole_yaw_rad=np.zeros(2),
        time_to_touchdown_s=np.array([0.0, 0.1]),
        landing_position_m=np.array([[0.0, 0.0, 0.0], [0.0, -landing_width_m, 0.0]]),
        swing_progress=np.array([1.0, 0.6]),
    )


def _swing_update(stabilizer: Stabilizer, row: PlanRow, com_in_sole_m: np.ndarray, width_m: float) -> None:
    """One period of `_swing_row(width_m)` with the CoM measured at `com_in_sole_m`, at rest, the
    weight on the left foot."""
    stabilizer.update(
        com_in_sole_m,
        np.zeros((2, 2)),
        np.zeros(2),
        np.array([0.0, -width_m]),
        np.array([MASS_KG * GRAVITY_M_S2, 0.0]),
        (True, False),
        row,
    )


def test_the_swinging_foot_goes_down_early_only_for_a_landing_change_it_can_make() -> None:
    """A sideways DCM error of 0.1 m predicts (closed form e_T = Δp_sat + (e − Δp_sat) e^{ωT}) a landing
    change of 0.1 m (the largest): toward the swing side the foot can make it and goes down at once;
    toward the stance side a landing does not move (below), and the foot is not put down early where
    it would carry nothing."""
    width_m = GAINS.min_step_width_m + 0.03
    for error_m, lowers in ((-0.1, True), (0.1, False)):
        stabilizer = Stabilizer(GAINS, PERIOD_S)
        row = _swing_row(width_m)
        com = row.com_in_sole_m.copy()
        com[:, 1] += error_m
        _swing_update(stabilizer, row, com, width_m)
        assert stabilizer.lowering[1] is lowers, error_m


def test_a_landing_moves_toward_the_swing_side_only() -> None:
    """A sideways DCM error of 0.1 m predicts a landing change beyond the largest (closed form
    e_T = Δp_sat + (e − Δp_sat) e^{ωT}, clipped at `max_step_m`): toward the swing side the landing
    moves out at the step rate, 1 mm a period while it is still 50 ms of the rate's pace away
    (`ARRIVE_BEFORE_S` before the planned touchdown 0.1 s ahead); toward the stance side it does not
    move at all, though the minimum width would leave it 0.03 m: swinging the leg toward the fall
    pushes the body, by reaction through the stance foot, the other way (docs/balance.md)."""
    width_m = GAINS.min_step_width_m + 0.03
    omega = np.sqrt(GRAVITY_M_S2 / 0.6)
    half_m = GAINS.sole_half_size_m[1] - GAINS.cop_margin_m
    periods = 50
    for error_m, expected_m in ((-0.1, -periods * GAINS.step_rate_m_s * PERIOD_S), (0.1, 0.0)):
        held_m = np.clip(GAINS.zmp_gain * error_m, -half_m, half_m) / GAINS.zmp_gain
        predicted_m = held_m + (error_m - held_m) * np.exp(omega * 0.1)
        excess_m = predicted_m - np.clip(predicted_m, -GAINS.step_allowance_m[1], GAINS.step_allowance_m[1])
        assert abs(excess_m) > GAINS.max_step_m[1]  # the step the error asks for is the largest
        stabilizer = Stabilizer(GAINS, PERIOD_S)
        row = _swing_row(width_m)
        com = row.com_in_sole_m.copy()
        com[:, 1] += error_m
        for _ in range(periods):
            _swing_update(stabilizer, row, com, width_m)
        assert abs(stabilizer.offset_m[1, 1] - expected_m) < 1e-12, error_m
