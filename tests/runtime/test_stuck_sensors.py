"""A reading that stops changing is a sensor fault (`runtime.balance.stuck_sensors`): the IMU's six
values, or a loaded foot's four corners, unchanged for `STUCK_SENSOR_S`; a foot in the air reading
zeros is not one. And the sim server's `--sensor-fault` hook that sends such readings."""

from __future__ import annotations

import numpy as np
import pytest

from runtime.backend import RobotState
from runtime.balance.stuck_sensors import STUCK_SENSOR_S, StuckSensors
from runtime.errors import GaitlabRuntimeError
from runtime.sim.sensor_faults import SensorFault
from runtime.sim.sim_server import main as sim_server

PERIOD_S = 0.001
LOADED_N = 15.0


def _state(k: int, rng: np.random.Generator, forces: np.ndarray | None = None) -> RobotState:
    """Period k's state with live (noisy) IMU readings and `forces` (default: noisy, both feet loaded)."""
    return RobotState(
        k,
        k * PERIOD_S,
        np.zeros(16),
        np.zeros(16),
        np.array([1.0, 0.0, 0.0, 0.0]),
        rng.normal(0.0, 0.005, 3),
        np.array([0.0, 0.0, 9.81]) + rng.normal(0.0, 0.05, 3),
        rng.uniform(60.0, 90.0, 8) if forces is None else forces,
    )


def _first_fault(states: list[RobotState]) -> tuple[int, str] | None:
    stuck = StuckSensors(PERIOD_S, LOADED_N)
    for k, state in enumerate(states):
        problem = stuck.check(state)
        if problem is not None:
            return k, problem
    return None


def test_live_readings_and_a_foot_in_the_air_are_never_stuck() -> None:
    rng = np.random.default_rng(1)
    # the right foot in the air: exact zeros
    states = [_state(k, rng, np.r_[rng.uniform(60.0, 90.0, 4), np.zeros(4)]) for k in range(2000)]
    assert _first_fault(states) is None
    assert _first_fault([_state(k, rng) for k in range(2000)]) is None


@pytest.mark.parametrize(
    ("field", "expected"), [("imu", "IMU reading unchanged"), ("left", "left foot force")]
)
def test_a_reading_unchanged_for_the_window_is_stuck(field: str, expected: str) -> None:
    rng = np.random.default_rng(2)
    states = [_state(k, rng) for k in range(300)]
    frozen_from = 100
    old = states[frozen_from]
    for k in range(frozen_from + 1, len(states)):
        s = states[k]
        if field == "imu":
            states[k] = RobotState(
                k,
                s.time_s,
                s.q_rad,
                s.qd_rad_s,
                s.quat_torso_to_world_wxyz,
                old.gyro_rad_s,
                old.accel_m_s2,
                s.foot_force_N,
            )
        else:
            forces = s.foot_force_N.copy()
            forces[:4] = old.foot_force_N[:4]
            states[k] = RobotState(
                k,
                s.time_s,
                s.q_rad,
                s.qd_rad_s,
                s.quat_torso_to_world_wxyz,
                s.gyro_rad_s,
                s.accel_m_s2,
                forces,
            )
    found = _first_fault(states)
    assert found is not None
    k, problem = found
    assert k == frozen_from + round(STUCK_SENSOR_S / PERIOD_S)
    assert expected in problem


def test_the_sim_servers_hook_breaks_what_it_names_from_its_time() -> None:
    rng = np.random.default_rng(3)
    fault = SensorFault.parse("imu:frozen@0.05")
    before, at, after = _state(49, rng), _state(50, rng), _state(80, rng)
    assert fault.seen(before) is before
    assert np.array_equal(fault.seen(at).gyro_rad_s, at.gyro_rad_s)
    seen = fault.seen(after)
    assert np.array_equal(seen.gyro_rad_s, at.gyro_rad_s) and np.array_equal(seen.accel_m_s2, at.accel_m_s2)
    assert np.array_equal(seen.foot_force_N, after.foot_force_N)
    missing = SensorFault.parse("force:missing@0").seen(after)
    assert np.all(np.isnan(missing.foot_force_N)) and np.array_equal(missing.gyro_rad_s, after.gyro_rad_s)


@pytest.mark.parametrize(
    "spec", ["force", "force:gone@1", "gps:missing@1", "imu:missing@-1", "imu:missing@inf", "imu:frozen@x"]
)
def test_a_bad_sensor_fault_is_refused(spec: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(GaitlabRuntimeError, match=f"found '{spec}'"):
        SensorFault.parse(spec)
    assert sim_server(["--port", "0", "--sensor-fault", spec]) == 2
    assert f"found '{spec}'" in capsys.readouterr().err
