"""A test hook of the sim server (`--sensor-fault SENSOR:KIND@T`): from robot time T on, the STATEs it
sends carry a broken sensor field, as a robot whose sensor or its bus fails would send them.

- `missing`: the field reads NaN, what a robot sends for a reading it does not have (a sensor that is
  not fitted, a board that stopped answering);
- `frozen`: the field keeps the value it had at T (a reading that is no longer updated).

SENSOR is `force` (the eight touch sensors, `foot_force_N`) or `imu` (gyro and accelerometer, what the
stabilizer reads; the orientation, which the fall check reads, is left alone). The simulation itself
is not changed: only what the controller is told.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from runtime.backend import RobotState
from runtime.errors import GaitlabRuntimeError

FIELDS = {"force": ("foot_force_N",), "imu": ("gyro_rad_s", "accel_m_s2")}
"""The STATE fields each SENSOR names."""
KINDS = ("missing", "frozen")


@dataclass
class SensorFault:
    """Break the fields of `sensor` from robot time `at_s` [s] on, the way `kind` says."""

    sensor: str
    kind: str
    at_s: float
    _frozen: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)

    @classmethod
    def parse(cls, text: str) -> SensorFault:
        """`SENSOR:KIND@T` (e.g. `force:missing@2.5`); GaitlabRuntimeError naming what is wrong."""
        sensor, _, rest = text.partition(":")
        kind, _, at = rest.partition("@")
        try:
            at_s = float(at)
        except ValueError:
            at_s = math.nan
        if sensor not in FIELDS or kind not in KINDS or not 0.0 <= at_s < math.inf:
            raise GaitlabRuntimeError(
                f"--sensor-fault: expected SENSOR:KIND@T with SENSOR one of {', '.join(FIELDS)}, KIND one "
                f"of {', '.join(KINDS)} and T a robot time >= 0 [s], found '{text}'"
            )
        return cls(sensor, kind, at_s)

    def reset(self) -> None:
        """A new run (RESET): a frozen field is taken again at `at_s`."""
        self._frozen.clear()

    def seen(self, state: RobotState) -> RobotState:
        """`state` as the controller is told it."""
        if state.time_s < self.at_s:
            return state
        changes: dict[str, Any] = {}
        for name in FIELDS[self.sensor]:
            if self.kind == "missing":
                changes[name] = np.full_like(getattr(state, name), np.nan)
            else:
                changes[name] = self._frozen.setdefault(name, getattr(state, name).copy())
        return dataclasses.replace(state, **changes)
