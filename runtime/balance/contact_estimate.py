"""Each foot's vertical load from its leg's joint torques, for a sole the corner sensors do not see
(docs/balance.md, "A load the corner sensors miss").

The four corner sensors see only loads near the corners: a sole resting on an edge under its middle
(a box under part of a footprint) carries load they miss. The leg's joints feel it: in the static
balance of a leg, τ = g(q) − Jᵀ W (W the ground's wrench on the sole, J the sole's 6×6 Jacobian over
the leg's joints in the torso frame), and the table's feed-forward holds the leg under its planned
wrench. What the joints exert beyond the feed-forward (the PD's torque and the stabilizer's
corrections, Δτ) then maps to the ground's extra wrench ΔW = −J⁻ᵀ Δτ, and its vertical part to the
foot's extra load, ΔF_z = −(J⁻¹ e_z)ᵀ Δτ with e_z the level vertical in the torso frame. The estimate
is the planned vertical load plus that, low-pass filtered.

The balance loop replaces a foot's sensor reading by the estimate where the estimate exceeds it by
`blind_load_margin_N` (more than the estimate's own errors: the legs' dynamics that the feed-forward
plans differently, and the joints' friction) and counts the foot as touching where the estimate
exceeds the touchdown force by that margin.

Compiled (`controllers.compiled`): the balance loop runs it inside its one call per period, on a
`CONTACT_ESTIMATE` block of its buffer.
"""

from __future__ import annotations

import numpy as np

from controllers.compiled import Layout, compiled

CONTACT_ESTIMATE = Layout()
"""The estimate's block."""
BLEND = CONTACT_ESTIMATE.add()
"""The filter's step: min(1, period / time constant)."""
MARGIN = CONTACT_ESTIMATE.add()
"""The estimate stands in for a reading only beyond it by this [N]."""
TOUCHDOWN = CONTACT_ESTIMATE.add()
"""The contact detector's touchdown force [N]."""
LOAD = CONTACT_ESTIMATE.add(2)
"""Each foot's estimated vertical load (left, right) [N]."""
USED = CONTACT_ESTIMATE.add(2)
"""The estimate stood in for the foot's sensors this period."""


@compiled
def reset_contact_estimate(block: np.ndarray) -> None:
    """A new run: both feet unloaded, no estimate used."""
    block[LOAD] = block[LOAD + 1] = 0.0
    block[USED] = block[USED + 1] = 0.0


@compiled
def update_load_estimate(
    block: np.ndarray, j: int, vertical_per_torque: np.ndarray, extra_torque_Nm: np.ndarray, planned_N: float
) -> float:
    """One period for foot j: the planned vertical load `planned_N` plus −yᵀ Δτ, y = J⁻¹ e_z
    (`vertical_per_torque`, (6,)), Δτ the leg's torques beyond the feed-forward (6,) [N·m],
    filtered; answers the estimate [N]."""
    extra = 0.0
    for r in range(6):
        extra -= vertical_per_torque[r] * extra_torque_Nm[r]
    block[LOAD + j] += block[BLEND] * (planned_N + extra - block[LOAD + j])
    return block[LOAD + j]


@compiled
def stand_in_for_blind_sensors(block: np.ndarray, force_N: np.ndarray, in_contact: np.ndarray) -> None:
    """Each foot's normal force `force_N` (2,) [N] and contact `in_contact` (2,) (1 or 0) from the
    sensors, in place: the estimate where it exceeds the reading by the margin."""
    for j in range(2):
        estimate = block[LOAD + j]
        used = estimate > force_N[j] + block[MARGIN]
        block[USED + j] = 1.0 if used else 0.0
        if used:
            force_N[j] = estimate
            if estimate > block[TOUCHDOWN] + block[MARGIN]:
                in_contact[j] = 1.0
