"""Inverse-kinematics checks: the CLIK's residuals, whether it followed the task to the end, and how
far the task Jacobian stays from singular."""

from __future__ import annotations

import numpy as np

from gaitlab.analysis import GaitAnalysis, analyser_for
from gaitlab.checks.result import CheckResult, Status, at_least, where
from runtime.robot.side import SIDES

IK_POSITION_TOLERANCE_M = 1e-4
IK_ORIENTATION_TOLERANCE_RAD = 1e-4
SINGULAR_VALUE_FLOOR = 1e-3
"""Smallest singular value of the task Jacobian accepted [m/rad or 1]; below it the IK is near singular."""
CONDITIONING_RATE_HZ = 100.0
"""Rate at which the Jacobian's singular values are sampled for `ik_conditioning` [Hz]."""


def ik_checks(analysis: GaitAnalysis, required_margin_m: float) -> list[CheckResult]:
    """`ik_position_residual`, `ik_orientation_residual`, `ik_tracking` and `ik_conditioning`."""
    ik, trajectory = analysis.ik, analysis.trajectory
    results = [
        at_least(
            analysis,
            "ik_position_residual",
            -ik.position_error_m,
            -IK_POSITION_TOLERANCE_M,
            "-m",
            "−|e_p| of the CLIK (CoM, swing sole)",
        ),
        at_least(
            analysis,
            "ik_orientation_residual",
            -ik.orientation_error_rad,
            -IK_ORIENTATION_TOLERANCE_RAD,
            "-rad",
            "−|e_o| of the CLIK (torso, swing sole)",
        ),
        _tracking(analysis),
    ]
    decimated = np.arange(0, len(trajectory), max(1, round(trajectory.rate_hz / CONDITIONING_RATE_HZ)))
    smallest = np.full(len(trajectory), np.inf)
    smallest[decimated] = analyser_for(analysis.gait).clik.smallest_singular_values_near_minimum(
        analysis.ik.q_rad[decimated], trajectory.stance_is_left[decimated]
    )
    k = int(np.argmin(smallest))
    results.append(
        at_least(
            analysis,
            "ik_conditioning",
            smallest,
            SINGULAR_VALUE_FLOOR,
            "1",
            "smallest singular value of the task Jacobian",
            _singular_detail(analysis, k),
        )
    )
    return results


def _tracking(analysis: GaitAnalysis) -> CheckResult:
    ik, trajectory = analysis.ik, analysis.trajectory
    if ik.lost_at is None:
        end = len(trajectory) - 1
        return CheckResult(
            "ik_tracking",
            Status.PASS,
            float(trajectory.time_s[end]),
            float(trajectory.time_s[end]),
            "s",
            where(analysis, end),
            "the IK followed the task to the end",
        )
    k = max(ik.lost_at - 1, 0)
    sigma = singular_values(analysis, np.array([k]))[0]
    return CheckResult(
        "ik_tracking",
        Status.FAIL,
        float(trajectory.time_s[ik.lost_at]),
        float(trajectory.time_s[-1]),
        "s",
        where(analysis, ik.lost_at, f"{_singular_detail(analysis, k)}; smallest singular value {sigma:.2g}"),
        "the IK lost the task here (near a singularity or unreachable); later samples hold the last good posture",
    )


def singular_values(analysis: GaitAnalysis, samples: np.ndarray) -> np.ndarray:
    """Smallest singular value of the task Jacobian at sample indices `samples`."""
    values = analyser_for(analysis.gait).clik.jacobian_singular_values(
        analysis.ik.q_rad[samples], analysis.trajectory.stance_is_left[samples]
    )
    return values[:, -1]


def _singular_detail(analysis: GaitAnalysis, k: int) -> str:
    """Name the joint closest to a singular configuration (the straight knee, typically)."""
    robot = analysis.robot
    knees = [robot.leg_joint(side, "knee") for side in SIDES]
    angles = {name: float(np.degrees(analysis.ik.q_rad[k, robot.joint_index(name)])) for name in knees}
    name = min(angles, key=lambda n: abs(angles[n]))
    return f"{name} at {angles[name]:.1f} deg" + (" (straight knee)" if abs(angles[name]) < 5 else "")
