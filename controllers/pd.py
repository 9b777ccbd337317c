"""Per-joint PD control, the paper's eq. (12): τ_n = K_P (q_d − q) + K_D (q̇_d − q̇) [N·m].

The error is e = q_d − q, so positive gains pull towards the desired angle (the paper writes
e = q − q_d, which would need negative gains).
"""

from __future__ import annotations

import numpy as np

from controllers.compiled import compiled


@compiled
def pd_torque(
    q_desired_rad: np.ndarray,
    qd_desired_rad_s: np.ndarray,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    kp_Nm_per_rad: np.ndarray,
    kd_Nms_per_rad: np.ndarray,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """PD torque per joint [N·m]; all arguments are arrays in the same joint order.

    `out` (shape (nq,)) receives the result in place (compiled: the control tick allocates nothing).
    """
    result = np.empty(q_rad.size) if out is None else out
    for i in range(q_rad.size):
        result[i] = (q_desired_rad[i] - q_rad[i]) * kp_Nm_per_rad[i]
        result[i] += kd_Nms_per_rad[i] * (qd_desired_rad_s[i] - qd_rad_s[i])
    return result
