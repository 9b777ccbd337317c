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

Arrays in robot joint order, shape (nq,). The common case (all finite, nothing clipped) creates no
arrays (preallocated buffers) and returns the shared `GuardResult.OK` constant; about 5 µs here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum
from typing import ClassVar

import numpy as np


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
        n = len(self.joint_names)
        self._negative_torque_limit_Nm = -self.torque_limit_Nm
        self._zeros = np.zeros(n)
        self._max_Nm = np.zeros(n)
        self._min_Nm = np.zeros(n)
        self._inside_upper = np.zeros(n, dtype=bool)
        self._inside_lower = np.zeros(n, dtype=bool)
        self._clipped_Nm = np.zeros(n)
        self._changed = np.zeros(n, dtype=bool)

    def _all_finite(self, values: np.ndarray) -> bool:
        # 0·x is 0 for every finite x and NaN for NaN/±inf, and a sum of zeros cannot overflow.
        # np.vdot, unlike np.dot, raises no RuntimeWarning on the NaN (a test checks it).
        return not math.isnan(np.vdot(values, self._zeros))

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
        if not (
            self._all_finite(q_desired_rad)
            and self._all_finite(q_rad)
            and (qd_rad_s is None or self._all_finite(qd_rad_s))
        ):
            return self._non_finite(q_desired_rad, q_rad, torque_Nm, qd_rad_s, out)
        # Allowed torque interval per joint: [−limit, limit], with the outward half removed for a
        # joint beyond a position limit; clip into a scratch buffer (`out` may be `torque_Nm`).
        clipped = self._clipped_Nm
        np.less_equal(q_rad, self.upper_rad, out=self._inside_upper)
        np.multiply(self.torque_limit_Nm, self._inside_upper, out=self._max_Nm)
        np.greater_equal(q_rad, self.lower_rad, out=self._inside_lower)
        np.multiply(self._negative_torque_limit_Nm, self._inside_lower, out=self._min_Nm)
        np.minimum(torque_Nm, self._max_Nm, out=clipped)
        np.maximum(clipped, self._min_Nm, out=clipped)
        changed = np.not_equal(torque_Nm, clipped, out=self._changed)
        if not np.vdot(changed, changed):  # any() on bools, cheaper than ndarray.any
            out[:] = clipped
            return GuardResult.OK
        # A NaN/inf torque always shows up as changed by the clip: check it only here.
        if not self._all_finite(torque_Nm):
            return self._non_finite(q_desired_rad, q_rad, torque_Nm, qd_rad_s, out)
        # Outward torque on a joint beyond its limit is "limited"; any other clip is saturation.
        # Few joints change: a loop over them is faster than seven array expressions (~4 µs).
        limited: list[int] = []
        saturated: list[int] = []
        inside_upper, inside_lower = self._inside_upper, self._inside_lower
        for i in np.flatnonzero(changed).tolist():
            value = torque_Nm[i]
            outward = (value > 0.0 and not inside_upper[i]) or (value < 0.0 and not inside_lower[i])
            (limited if outward else saturated).append(i)
        out[:] = clipped
        status = GuardStatus.JOINT_LIMIT if limited else GuardStatus.SATURATED
        return GuardResult(status, limited_joints=tuple(limited), saturated_joints=tuple(saturated))
