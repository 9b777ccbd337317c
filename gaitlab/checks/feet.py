"""Foot checks: the swing foot clears the ground in the middle of each swing, never goes into it, and
the feet never overlap where they are at the same height."""

from __future__ import annotations

import numpy as np

from gaitlab.analysis import GaitAnalysis
from gaitlab.checks.result import CheckResult, at_least
from gaitlab.model.support_polygon import separating_gap_m
from gaitlab.phases.trajectory import Trajectory
from runtime.robot.side import SIDES

CLEARANCE_WINDOW = 0.25
"""Fraction of each swing at lift-off and touchdown left out of the clearance check (the middle half counts)."""
PENETRATION_TOLERANCE_M = 1e-3
REQUIRED_CLEARANCE_M = 0.005


def swing_windows(trajectory: Trajectory, window: float) -> np.ndarray:
    """Samples of single support away from lift-off and touchdown (`window` of each swing at each end)."""
    swinging = ~(trajectory.contact_left & trajectory.contact_right)
    keep = np.zeros(len(trajectory), dtype=bool)
    edges = np.flatnonzero(np.diff(np.r_[0, swinging.astype(np.int8), 0]))
    for start, stop in zip(edges[::2], edges[1::2], strict=True):
        margin = int(np.ceil((stop - start) * window))
        keep[start + margin : stop - margin] = True
    return keep


def _feet_gap_m(analysis: GaitAnalysis, rows: np.ndarray) -> np.ndarray:
    """Separating-axis gap between the two feet's contact rectangles in the ground plane at sample
    indices `rows` [m] (< 0: overlap)."""
    phases = analysis.gait.phases
    stance = np.stack([analysis.robot.contact_corners_in_sole_m(p.stance)[:, :2] for p in phases])[
        analysis.trajectory.phase_index[rows]
    ]
    return separating_gap_m(stance, analysis.corners_swing_in_stance_m[rows, :, :2])


def feet_checks(analysis: GaitAnalysis, required_margin_m: float) -> list[CheckResult]:
    """`swing_clearance` and `no_ground_penetration` (gaits that swing a foot), and `feet_apart`."""
    robot, trajectory = analysis.robot, analysis.trajectory
    results = []
    lowest = analysis.corners_swing_in_stance_m[:, :, 2].min(axis=1)
    swinging = swing_windows(trajectory, 0.0)
    if np.any(swinging):
        middle = swing_windows(trajectory, CLEARANCE_WINDOW)
        results.append(
            at_least(
                analysis,
                "swing_clearance",
                np.where(middle, lowest, np.inf),
                REQUIRED_CLEARANCE_M,
                "m",
                "lowest swing-foot corner in the middle half of each swing",
            )
        )
        results.append(
            at_least(
                analysis,
                "no_ground_penetration",
                np.where(swinging, lowest, np.inf),
                -PENETRATION_TOLERANCE_M,
                "m",
                "lowest swing-foot corner in single support",
            )
        )
    box = max(robot.collision_box_height_m(s) for s in SIDES)
    # In double support the other foot does not move: one sample per double-support phase is enough.
    both_down = trajectory.contact_left & trajectory.contact_right
    first_of_phase = np.r_[True, np.diff(trajectory.phase_index) != 0]
    low = np.abs(analysis.position_swing_in_stance_m[:, 2]) < box
    level = np.flatnonzero(low & (~both_down | first_of_phase))
    gap = np.full(len(trajectory), np.inf)
    gap[level] = _feet_gap_m(analysis, level)
    results.append(
        at_least(analysis, "feet_apart", gap, 0.0, "m", "gap between the feet while at the same height")
    )
    return results
