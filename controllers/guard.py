"""The last stage of a controller tick: non-finite guard, joint-limit guard, torque saturation.

`SafetyGuard.apply(q_d, q, τ, out)` writes the torque that may be sent to the motors [N·m] and
returns a typed `GuardResult`, in this order of precedence:

1. Non-finite guard: any NaN/inf in q_d [rad], q [rad], q̇ [rad/s] (if given) or τ [N·m] → `out`
   is all zeros and the result names every offending (signal, joint); the runtime then switches
   to its damping mode. Nothing else is checked.
2. Joint-limit guard: a joint beyond its position limit (q < lower or q > upper) gets no torque
   that pushes it further out: that component is clamped to zero; torque back towards the range
   passes (PD towards a q_d inside the range pulls it back). Chosen over adding damping, which
   would need q̇ and a gain, and would still push outward against a moving joint.
3. Saturation: every torque is clipped to ± its torque limit.

Arrays in robot joint order, shape (nq,). The checks and the clip are one compiled function,
`guard_torque`, which the player's compiled command calls too; the common case (all finite,
nothing clipped) creates no arrays and returns the shared `GuardResult.OK` constant.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum
from typing import ClassVar

import numpy as np

from controllers.compiled import compiled

GUARD_OK = 0
"""`guard_torque`: the torque passed unchanged."""
GUARD_CLIPPED = 1
"""`guard_torque`: at least one torque was clipped (a joint limit or saturation)."""
GUARD_NON_FINITE = 2
"""`guard_torque`: a NaN/inf was found; `out` is untouched."""


@compiled
def _finite(values: np.ndarray) -> bool:
    for value in values:  # noqa: SIM110 (numba compiles the loop, not a generator)
        if not math.isfinite(value):
            return False
    return True


@compiled
def guard_torque(
    q_desired_rad: np.ndarray,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray | None,
    torque_Nm: np.ndarray,
    lower_rad: np.ndarray,
    upper_rad: np.ndarray,
    torque_limit_Nm: np.ndarray,
    out: np.ndarray,
) -> int:
    """The guard's checks and clip (module doc) into `out` (may be `torque_Nm`): GUARD_OK,
    GUARD_CLIPPED, or GUARD_NON_FINITE (then `out` is not written)."""
    if not (_finite(q_desired_rad) and _finite(q_rad) and _finite(torque_Nm)):
        return GUARD_NON_FINITE
    if qd_rad_s is not None and not _finite(qd_rad_s):
        return GUARD_NON_FINITE
    changed = False
    for i in range(torque_Nm.size):
        # allowed: [−limit, limit], with the outward half removed beyond a position limit
        high = torque_limit_Nm[i] if q_rad[i] <= upper_rad[i] else 0.0
        low = -torque_limit_Nm[i] if q_rad[i] >= lower_rad[i] else 0.0
        value = torque_Nm[i]
        clipped = max(min(value, high), low)
        changed = changed or clipped != value
        out[i] = clipped
    return GUARD_CLIPPED if changed else GUARD_OK


class Signal(Enum):
    """A vector the guard inspects."""

    Q_DESIRED = "q_desired"
    Q = "q"
    QD = "qd"
    TORQUE = "torque"


class GuardStatus(Enum):
    """What the guard did, most severe first."""

    NON_FINITE = "non_finite"
    """A NaN/inf was found: the torque is zero; switch to damping mode."""
    JOINT_LIMIT = "joint_limit"
    """At least one joint beyond its position limit had its outward torque removed."""
    SATURATED = "saturated"
    """At least one torque was clipped to the motor limit (and no joint-limit action)."""
    OK = "ok"
    """The torque passed unchanged."""


@dataclass(frozen=True)
class NonFiniteValue:
    """One NaN/inf entry: which vector, which joint (robot order index and name), its value."""

    signal: Signal
    joint_index: int
    joint_name: str
    value: float


@dataclass(frozen=True)
class GuardResult:
    """Outcome of one `SafetyGuard.apply`: status plus the joints concerned (robot order indices)."""

    status: GuardStatus
    non_finite: tuple[NonFiniteValue, ...] = ()
    limited_joints: tuple[int, ...] = ()
    """Joints beyond a position limit whose outward torque was clamped to zero."""
    saturated_joints: tuple[int, ...] = ()
    """Joints whose torque was clipped to ±torque limit."""

    OK: ClassVar[GuardResult]

    @property
    def ok(self) -> bool:
        """True when the torque passed unchanged (status OK)."""
        return self.status is GuardStatus.OK


GuardResult.OK = GuardResult(GuardStatus.OK)


class SafetyGuard:
    """Non-finite guard, joint-limit guard and torque saturation for one robot (see module doc)."""

    def __init__(
        self,
        joint_names: Sequence[str],
        lower_rad: np.ndarray,
        upper_rad: np.ndarray,
        torque_limit_Nm: np.ndarray,
    ) -> None:
        """Position limits [rad] and torque limits [N·m] per joint, in the order of `joint_names`."""
        self.joint_names = tuple(joint_names)
        self.lower_rad = np.array(lower_rad, dtype=float)
        self.upper_rad = np.array(upper_rad, dtype=float)
        self.torque_limit_Nm = np.array(torque_limit_Nm, dtype=float)
        self._clipped_Nm = np.zeros(len(self.joint_names))

    def find_non_finite(
        self,
        q_desired_rad: np.ndarray,
        q_rad: np.ndarray,
        torque_Nm: np.ndarray,
        qd_rad_s: np.ndarray | None = None,
    ) -> tuple[NonFiniteValue, ...]:
        """Every NaN/inf entry of the given vectors, in signal then joint order; () if none."""
        signals = [(Signal.Q_DESIRED, q_desired_rad), (Signal.Q, q_rad)]
        if qd_rad_s is not None:
            signals.append((Signal.QD, qd_rad_s))
        signals.append((Signal.TORQUE, torque_Nm))
        return tuple(
            NonFiniteValue(signal, int(i), self.joint_names[int(i)], float(values[i]))
            for signal, values in signals
            for i in np.flatnonzero(~np.isfinite(values))
        )

    def _non_finite(
        self,
        q_desired_rad: np.ndarray,
        q_rad: np.ndarray,
        torque_Nm: np.ndarray,
        qd_rad_s: np.ndarray | None,
        out: np.ndarray,
    ) -> GuardResult:
        found = self.find_non_finite(q_desired_rad, q_rad, torque_Nm, qd_rad_s)
        out[:] = 0.0  # after the search: `out` may be `torque_Nm`
        return GuardResult(GuardStatus.NON_FINITE, non_finite=found)

    def apply(
        self,
        q_desired_rad: np.ndarray,
        q_rad: np.ndarray,
        torque_Nm: np.ndarray,
        out: np.ndarray,
        qd_rad_s: np.ndarray | None = None,
    ) -> GuardResult:
        """Write the safe torque [N·m] into `out` (may be `torque_Nm` itself) and say what was done.

        q_d, q [rad], τ [N·m] and optionally q̇ [rad/s]: arrays of shape (nq,) in robot order.
        """
        clipped = self._clipped_Nm
        status = guard_torque(
            q_desired_rad,
            q_rad,
            qd_rad_s,
            torque_Nm,
            self.lower_rad,
            self.upper_rad,
            self.torque_limit_Nm,
            clipped,
        )
        if status == GUARD_NON_FINITE:
            return self._non_finite(q_desired_rad, q_rad, torque_Nm, qd_rad_s, out)
        if status == GUARD_OK:
            out[:] = clipped
            return GuardResult.OK
        # Outward torque on a joint beyond its limit is "limited"; any other clip is saturation.
        limited: list[int] = []
        saturated: list[int] = []
        for i in np.flatnonzero(torque_Nm != clipped).tolist():
            value = torque_Nm[i]
            outward = (value > 0.0 and q_rad[i] > self.upper_rad[i]) or (
                value < 0.0 and q_rad[i] < self.lower_rad[i]
            )
            (limited if outward else saturated).append(i)
        out[:] = clipped
        status_ = GuardStatus.JOINT_LIMIT if limited else GuardStatus.SATURATED
        return GuardResult(status_, limited_joints=tuple(limited), saturated_joints=tuple(saturated))
