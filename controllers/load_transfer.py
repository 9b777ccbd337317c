"""The load split applied as force, not only as leg length: J^T ΔF on the legs (docs/balance.md).

The table's inverse-dynamics feed-forward carries the planned split of the weight between the feet.
When the stabilizer wants another split (its ZMP feedback in double support, or a foot that landed
early during a planned single support), the foot-force difference control moves it through the
leg-length difference alone, slowly (it integrates, and fights the feed-forward). Here the change
of each foot's vertical load, Δf_R = (s* − s) W and Δf_L = −Δf_R (s the planned right share, s* the
stabilizer's, W the weight), is low-pass filtered and added to each leg's joint torques as the
torque that makes its sole push the ground down by Δf: Δτ = −J_v^T ΔF (J_v the sole's linear
Jacobian over its leg's joints, ΔF the ground's extra force on the sole, in the torso frame), the
static balance of a leg under a contact force (Kajita 2010's foot-force control, in torque).

Compiled (`controllers.compiled`): the balance loop runs it inside its one call per period, on a
`LOAD_TRANSFER` block of its buffer.
"""

from __future__ import annotations

import numpy as np

from controllers.compiled import Layout, compiled

LOAD_TRANSFER = Layout()
"""The load transfer's block."""
GAIN = LOAD_TRANSFER.add()
"""Share of the wanted load change applied as force (0: leg length only)."""
BLEND = LOAD_TRANSFER.add()
"""The filter's step: min(1, period / time constant)."""
CHANGE = LOAD_TRANSFER.add(2)
"""Δf per foot (left, right) [N], positive: the ground pushes harder on that foot."""


@compiled
def update_load_transfer(
    block: np.ndarray, planned_right_share: float, wanted_right_share: float, weight_N: float, active: bool
) -> None:
    """One period: the wanted split while both feet are down (`active`), else back to none."""
    wanted = block[GAIN] * (wanted_right_share - planned_right_share) * weight_N if active else 0.0
    right = block[CHANGE + 1]
    right += block[BLEND] * (wanted - right)
    block[CHANGE] = -right
    block[CHANGE + 1] = right


@compiled
def leg_torque_of_sole_force_Nm(
    jacobian_sole_in_base: np.ndarray, force_in_base_N: np.ndarray, out: np.ndarray
) -> np.ndarray:
    """Joint torques (6,) [N·m] into `out` that hold a leg still under an extra ground force
    `force_in_base_N` (3,) [N] on its sole, in the torso frame: −J_v^T F, J_v the sole's linear
    Jacobian rows (3, 6) over the leg's joints."""
    for c in range(6):
        out[c] = -(
            jacobian_sole_in_base[0, c] * force_in_base_N[0]
            + jacobian_sole_in_base[1, c] * force_in_base_N[1]
            + jacobian_sole_in_base[2, c] * force_in_base_N[2]
        )
    return out


class LoadTransfer:
    """Filtered change of each foot's vertical load from the plan's [N] (`update` each period); the
    state lives in a `LOAD_TRANSFER` block (the balance loop's buffer, or its own)."""

    def __init__(self, gain: float, time_constant_s: float, period_s: float, block: np.ndarray | None = None):
        self.block = np.zeros(LOAD_TRANSFER.size) if block is None else block
        self.block[GAIN] = gain
        self.block[BLEND] = min(1.0, period_s / time_constant_s)
        self.change_N = LOAD_TRANSFER.view(self.block, CHANGE, 2)
        """Δf per foot (left, right) [N], positive: the ground pushes harder on that foot."""

    def reset(self) -> None:
        """A new run: no change."""
        self.change_N[:] = 0.0

    def update(
        self, planned_right_share: float, wanted_right_share: float, weight_N: float, active: bool
    ) -> None:
        """One period: the wanted split while both feet are down (`active`), else back to none."""
        update_load_transfer(self.block, planned_right_share, wanted_right_share, weight_N, active)
