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

import math

import numpy as np

from controllers.compiled import Layout, compiled
from runtime.backend import RobotState
from runtime.robot.side import SIDES

STUCK_SENSOR_S = 0.05
"""A reading unchanged for this long is old [s]."""

STUCK = Layout()
"""The stuck-sensor counters' block."""
LAST = STUCK.add(14)
"""The last IMU reading (gyro, accelerometer) and the eight corner forces."""
SAME = STUCK.add(3)
"""Periods unchanged of the IMU, the left and the right foot's forces (a foot's only while loaded)."""
PRIMED = STUCK.add()
"""1 once a reading has been taken since the reset."""
PERIODS = STUCK.add()
"""Periods of an unchanged reading that make it old."""
LOADED_FORCE_N = STUCK.add()


@compiled
def _same(a: float, b: float) -> bool:
    """a and b the same bits (finite readings: equal and of the same sign, so that −0 ≠ 0)."""
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


@compiled
def check_stuck(block: np.ndarray, gyro: np.ndarray, accel: np.ndarray, forces: np.ndarray) -> int:
    """Take this period's (finite) readings: −1 if none is stuck, else 0 for the IMU, 1 + j for
    foot j's forces."""
    primed = block[PRIMED] > 0.0
    same = primed
    for i in range(3):
        same = same and _same(gyro[i], block[LAST + i]) and _same(accel[i], block[LAST + 3 + i])
        block[LAST + i], block[LAST + 3 + i] = gyro[i], accel[i]
    block[SAME] = block[SAME] + 1.0 if same else 0.0
    for j in range(2):
        same = primed
        total = 0.0
        for c in range(4):
            f = forces[4 * j + c]
            same = same and _same(f, block[LAST + 6 + 4 * j + c])
            block[LAST + 6 + 4 * j + c] = f
            total += f
        # a foot in the air reads the same zeros: only a loaded foot's count
        same = same and total > block[LOADED_FORCE_N]
        block[SAME + 1 + j] = block[SAME + 1 + j] + 1.0 if same else 0.0
    block[PRIMED] = 1.0
    for i in range(3):
        if block[SAME + i] >= block[PERIODS]:
            return i
    return -1


def stuck_message(block: np.ndarray, which: int) -> str:
    """What `check_stuck`'s answer `which` (≥ 0) means."""
    count = int(block[SAME + which])
    if which == 0:
        return f"IMU reading unchanged for {count} periods (an old value: a stuck sensor or bus)"
    return (
        f"{SIDES[which - 1]} foot force sensors unchanged under load for {count} periods "
        "(an old value: a stuck sensor or bus)"
    )


class StuckSensors:
    """Counts, per sensor, the periods its reading has not changed; `check` says which one is stuck.
    The state lives in a `STUCK` block (the balance loop's buffer, or its own)."""

    def __init__(self, period_s: float, loaded_force_N: float, block: np.ndarray | None = None):
        self.block = np.zeros(STUCK.size) if block is None else block
        self.periods = max(2, round(STUCK_SENSOR_S / period_s))
        """Periods of an unchanged reading that make it old."""
        self.block[PERIODS] = self.periods
        self.block[LOADED_FORCE_N] = loaded_force_N
        self.reset()

    def reset(self) -> None:
        self.block[LAST : PRIMED + 1] = 0.0

    def check(self, state: RobotState) -> str | None:
        """Take this period's readings; what is stuck, or None."""
        which = check_stuck(self.block, state.gyro_rad_s, state.accel_m_s2, state.foot_force_N)
        return None if which < 0 else stuck_message(self.block, which)
