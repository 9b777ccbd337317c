"""Readings that no longer change: a sensor, or its bus, that keeps sending its last value.

A live MEMS IMU never repeats its six readings (gyro and accelerometer) bit for bit from one sample to
the next: its white noise (0.3 °/s per 1 kHz sample, docs/balance.md) is many times its least
significant bit. Nor does a loaded foot's set of four corner forces while the robot moves. So the
same reading for `STUCK_SENSOR_S` in a row is an old value, not a measurement: the balance loop treats
it as a sensor fault. A foot that carries no load (below the liftoff force) legitimately reads the
same zeros for a whole swing and is not judged.

Measured over the stabilized walk_forward_short in MuJoCo: no IMU reading and no loaded foot's forces
ever repeat from one period to the next (the gyro once, on the first period after the reset). A robot
whose force sensors are quantized coarsely enough to repeat while it stands still needs a longer
window.
"""

from __future__ import annotations

import numpy as np

from runtime.backend import RobotState
from runtime.robot.side import SIDES

STUCK_SENSOR_S = 0.05
"""A reading unchanged for this long is old [s]."""


class StuckSensors:
    """Counts, per sensor, the periods its reading has not changed; `check` says which one is stuck.
    Readings are compared as their bytes (a few hundred nanoseconds a period)."""

    def __init__(self, period_s: float, loaded_force_N: float):
        self.periods = max(2, round(STUCK_SENSOR_S / period_s))
        """Periods of an unchanged reading that make it old."""
        self.loaded_force_N = loaded_force_N
        self._last = [b"", b"", b""]
        """The last IMU reading and each foot's forces, as bytes."""
        self._same = [0, 0, 0]
        """Periods unchanged of the IMU, the left and the right foot's forces (a foot's only while loaded)."""

    def reset(self) -> None:
        self._last = [b"", b"", b""]
        self._same = [0, 0, 0]

    def check(self, state: RobotState) -> str | None:
        """Take this period's readings; what is stuck, or None."""
        forces = state.foot_force_N
        raw = forces.tobytes()
        size = len(raw) // 2
        readings = (state.gyro_rad_s.tobytes() + state.accel_m_s2.tobytes(), raw[:size], raw[size:])
        for i, reading in enumerate(readings):
            same = reading == self._last[i]
            if same and i > 0:  # a foot in the air reads the same zeros: only a loaded foot's count
                same = float(np.sum(forces[4 * (i - 1) : 4 * i])) > self.loaded_force_N
            self._same[i] = self._same[i] + 1 if same else 0
            self._last[i] = reading
        if self._same[0] >= self.periods:
            return f"IMU reading unchanged for {self._same[0]} periods (an old value: a stuck sensor or bus)"
        for j in range(2):
            if self._same[1 + j] >= self.periods:
                return (
                    f"{SIDES[j]} foot force sensors unchanged under load for {self._same[1 + j]} periods "
                    "(an old value: a stuck sensor or bus)"
                )
        return None
