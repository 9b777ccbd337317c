"""The checks of a keyframe motion: those of a gait that apply to a motion on arbitrary contacts.

Joint positions and speeds within the limits, the joint torques of the motion with its declared contacts
(`gaitlab.motion.contact_dynamics`, with gearbox friction) within the motors, the contacts carrying
the robot (the base wrench they cannot carry, against `MAX_RESIDUAL_SHARE` of its weight), and the
declared contacts being where the floor is (`contact_geometry`: a keyframe cannot claim a contact its
posture does not make). The static CoM-in-polygon and ZMP checks of a walk assume the soles carry the robot: they do not apply to a robot
lying on its arms, thighs or torso, and the report says so (`not_applicable`) instead of leaving them out.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from gaitlab.checks.limits import joint_position_result
from gaitlab.checks.result import CheckResult, GaitReport, Status, Where, worst_ratio
from gaitlab.model.dynamics import motor_torque_ratio
from gaitlab.motion.contact_dynamics import ContactTorques
from gaitlab.motion.load import Motion
from gaitlab.motion.sample import MotionSamples
from runtime.robot.model import Robot

CONTACT_TOLERANCE_M = 0.03
"""The declared contact links must touch one floor to this, and no other link reach this below it [m]."""
MAX_RESIDUAL_SHARE = 0.05
"""The declared contacts must carry the robot: the base force they leave uncarried at most this share of
its weight (and the moment at most this share of weight × 1 m)."""
NOT_APPLICABLE = (
    (
        "static_margin",
        "the CoM over the soles' polygon: a keyframe motion is carried by its declared contacts",
    ),
    ("zmp_margin", "the ZMP in the soles' polygon: a keyframe motion is carried by its declared contacts"),
)


SIMULATED_NOT_APPLICABLE = (
    ("contact_support", "a simulated motion's contacts are MuJoCo's (gaitlab.motion.simulated)"),
    ("contact_geometry", "a simulated motion's contacts are MuJoCo's (gaitlab.motion.simulated)"),
)


@dataclass(frozen=True)
class MotionAnalysis:
    """A motion, its samples and its contact torques, for checks and the table."""

    motion: Motion
    robot: Robot
    samples: MotionSamples
    contact: ContactTorques


def _where(analysis: MotionAnalysis, k: int, detail: str) -> Where:
    segment = int(analysis.samples.segment_index[k])
    return Where(float(analysis.samples.time_s[k]), segment, analysis.motion.keyframes[segment].name, detail)


def motion_checks(analysis: MotionAnalysis) -> GaitReport:
    """Every check of a keyframe motion, and the ones that do not apply."""
    robot, samples, contact = analysis.robot, analysis.samples, analysis.contact
    limits = robot.limits
    where_of = functools.partial(_where, analysis)
    results = [
        joint_position_result(robot, samples.q_rad, where_of),
        worst_ratio(
            "joint_velocity_limits",
            np.abs(samples.qd_rad_s) / limits.velocity_rad_s,
            samples.qd_rad_s,
            limits.velocity_rad_s,
            "rad/s",
            "|q̇| / speed limit",
            robot.joint_names,
            where_of,
        ),
    ]
    if analysis.motion.dynamics == "simulated":
        return GaitReport(
            analysis.motion.name,
            str(analysis.motion.source),
            tuple(results + _not_applicable(analysis, NOT_APPLICABLE + SIMULATED_NOT_APPLICABLE)),
        )
    results.insert(
        2,
        worst_ratio(
            "joint_torque",
            motor_torque_ratio(robot, contact.tau_Nm, samples.qd_rad_s),
            contact.tau_Nm,
            limits.torque_Nm,
            "N·m",
            "inverse dynamics with the declared contacts and gearbox friction / motor torque limit",
            robot.joint_names,
            where_of,
        ),
    )
    import pinocchio as pin

    model = robot.pinocchio_floating_base
    weight_N = pin.computeTotalMass(model) * float(np.linalg.norm(model.gravity.linear))
    share = (
        np.maximum(
            np.linalg.norm(contact.residual[:, :3], axis=1), np.linalg.norm(contact.residual[:, 3:], axis=1)
        )
        / weight_N
    )
    tipping = np.array([analysis.motion.keyframes[s].tips for s in samples.segment_index])
    share = np.where(tipping, 0.0, share)
    k = int(np.argmax(share))
    tipped = sorted({analysis.motion.keyframes[s].name for s in samples.segment_index[tipping]})
    detail = f"contacts {', '.join(analysis.motion.keyframes[samples.segment_index[k]].contacts) or 'none'}"
    if tipped:
        detail += f"; not judged while tipping over to {', '.join(repr(name) for name in tipped)}"
    results.append(
        CheckResult(
            "contact_support",
            Status.PASS if share[k] <= MAX_RESIDUAL_SHARE else Status.FAIL,
            float(share[k]),
            MAX_RESIDUAL_SHARE,
            "ratio",
            _where(analysis, k, detail),
            "base wrench the declared contacts cannot carry (friction pyramid) / weight",
        )
    )
    geometry = np.where(tipping, 0.0, np.maximum(contact.contact_gap_m, contact.below_ground_m))
    k = int(np.argmax(geometry))
    detail = (
        f"weight-bearing contacts {contact.contact_gap_m[k] * 100:.1f} cm apart in height, "
        f"another link {contact.below_ground_m[k] * 100:.1f} cm below them"
        + (f"; not judged while tipping over to {', '.join(repr(name) for name in tipped)}" if tipped else "")
    )
    results.append(
        CheckResult(
            "contact_geometry",
            Status.PASS if geometry[k] <= CONTACT_TOLERANCE_M else Status.FAIL,
            float(geometry[k]),
            CONTACT_TOLERANCE_M,
            "m",
            _where(analysis, k, detail),
            "the contacts bearing weight touch one floor at the planned torso orientation, no other link below it",
        )
    )
    results += _not_applicable(analysis, NOT_APPLICABLE)
    return GaitReport(analysis.motion.name, str(analysis.motion.source), tuple(results))


def _not_applicable(analysis: MotionAnalysis, checks: tuple[tuple[str, str], ...]) -> list[CheckResult]:
    """The checks (name, why) that do not apply to `analysis`, as results."""
    return [
        CheckResult(
            name,
            Status.NOT_APPLICABLE,
            float("nan"),
            float("nan"),
            "",
            Where(0.0, 0, analysis.motion.keyframes[0].name),
            why,
        )
        for name, why in checks
    ]
