"""The motors' torque constant estimated on board, and every command scaled by its inverse
(docs/balance.md, "The motors' torque constant").

Model: each motor delivers s·c of the torque c it is commanded (s: the true torque constant over the
one the commands assume, 1 nominal), and while the robot follows its table the legs need the torques
the feed-forward plans, τ_ff (the table's inverse dynamics with the stabilizer's corrections). With
the command c = θ (τ_ff + τ_pd), the compliant PD τ_pd makes up the difference: s c ≈ τ_ff. The
least-squares estimate of s over the leg joints, with forgetting over a time constant T,

    N ← N + β (Σ τ_ff,i² − N),   D ← D + β (Σ τ_ff,i c_i − D),   ŝ = N / D,   θ = 1 / ŝ,

β = period / T, c_i first held within the joint's torque limit (a saturated motor delivers no more
than its limit, so the estimate does not wind up), ŝ within [min, max] (anti-windup of θ). Both sums
start at the first period's Σ τ_ff² (a prior of s = 1 with T's weight): for a constant need the
estimate then follows θ(t) = 1/s + (1 − 1/s) e^(−t/T) while the PD keeps up, a first-order approach
with T (`tests/controllers/test_torque_observer.py`). θ scales the whole command: the PD gains and the
feed-forward, so that the compliant gains keep their designed bandwidth.

Compiled (`controllers.compiled`): the balance loop runs it inside its one call per period, on a
`TORQUE_SCALE` block of its buffer.
"""

from __future__ import annotations

import numpy as np

from controllers.compiled import Layout, clip, compiled

TORQUE_SCALE = Layout()
"""The observer's block."""
BLEND = TORQUE_SCALE.add()
"""β = min(1, period / time constant)."""
MIN_SCALE = TORQUE_SCALE.add()
MAX_SCALE = TORQUE_SCALE.add()
NEED = TORQUE_SCALE.add()
"""N: filtered Σ τ_ff² over the leg joints [N²·m²]."""
DELIVERED = TORQUE_SCALE.add()
"""D: filtered Σ τ_ff c over the leg joints [N²·m²]."""
SCALE = TORQUE_SCALE.add()
"""ŝ: the estimated torque scale."""
STARTED = TORQUE_SCALE.add()
"""N and D hold their prior (the first period's need)."""
HOLD_ERROR = TORQUE_SCALE.add()
"""The estimate holds while the stabilizer's DCM error is beyond this [m] (a push, not the motors)."""


@compiled
def reset_torque_scale(block: np.ndarray) -> None:
    """A new run: no estimate yet (ŝ = 1 until the first period)."""
    block[NEED] = block[DELIVERED] = 0.0
    block[SCALE] = 1.0
    block[STARTED] = 0.0


@compiled
def update_torque_scale(
    block: np.ndarray,
    legs: np.ndarray,
    kp_Nm_per_rad: np.ndarray,
    kd_Nms_per_rad: np.ndarray,
    limit_Nm: np.ndarray,
    q_d_rad: np.ndarray,
    qd_d_rad_s: np.ndarray,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    tau_feedforward_Nm: np.ndarray,
    dcm_error_m: float,
) -> float:
    """One period: the command this period's row will send, c = θ (τ_ff + PD) with θ = 1/ŝ of the
    last period, against the need τ_ff, over the joints `legs` (robot indices, as floats); answers
    the new ŝ. The gains are the unscaled ones [N·m/rad], [N·m·s/rad]; `limit_Nm` each joint's. While
    the stabilizer's DCM error `dcm_error_m` [m] is beyond the hold error the robot is not following
    its plan (a push): the estimate holds."""
    if block[STARTED] > 0.0 and dcm_error_m > block[HOLD_ERROR]:
        return block[SCALE]
    theta = 1.0 / block[SCALE]
    need = delivered = 0.0
    for index in legs:
        i = int(index)
        feedforward = tau_feedforward_Nm[i]
        pd = kp_Nm_per_rad[i] * (q_d_rad[i] - q_rad[i]) + kd_Nms_per_rad[i] * (qd_d_rad_s[i] - qd_rad_s[i])
        command = clip(theta * (feedforward + pd), -limit_Nm[i], limit_Nm[i])
        need += feedforward * feedforward
        delivered += feedforward * command
    if block[STARTED] <= 0.0:
        block[NEED] = block[DELIVERED] = need
        block[STARTED] = 1.0
    beta = block[BLEND]
    block[NEED] += beta * (need - block[NEED])
    block[DELIVERED] += beta * (delivered - block[DELIVERED])
    if block[DELIVERED] > 0.0:
        block[SCALE] = clip(block[NEED] / block[DELIVERED], block[MIN_SCALE], block[MAX_SCALE])
    return block[SCALE]


@compiled
def scale_command(
    theta: float,
    kp_in: np.ndarray,
    kd_in: np.ndarray,
    kp_out: np.ndarray,
    kd_out: np.ndarray,
    tau_feedforward_Nm: np.ndarray,
) -> None:
    """The command scaled by θ: the gains `kp_in`, `kd_in` × θ into `kp_out`, `kd_out`, and the
    feed-forward × θ in place."""
    for i in range(tau_feedforward_Nm.size):
        kp_out[i] = theta * kp_in[i]
        kd_out[i] = theta * kd_in[i]
        tau_feedforward_Nm[i] *= theta


class TorqueScaleObserver:
    """The torque scale estimate ŝ (`update_torque_scale` each period); the state lives in a `TORQUE_SCALE` block
    (the balance loop's buffer, or its own)."""

    def __init__(
        self,
        time_constant_s: float,
        scale_range: tuple[float, float],
        hold_error_m: float,
        period_s: float,
        block: np.ndarray | None = None,
    ):
        self.block = np.zeros(TORQUE_SCALE.size) if block is None else block
        self.block[HOLD_ERROR] = hold_error_m
        self.block[BLEND] = min(1.0, period_s / time_constant_s)
        self.block[MIN_SCALE], self.block[MAX_SCALE] = scale_range
        self.reset()

    @property
    def scale(self) -> float:
        """ŝ, the estimated torque scale (1 nominal)."""
        return float(self.block[SCALE])

    def reset(self) -> None:
        reset_torque_scale(self.block)
