"""A keyframe motion as a joint table (format 2, docs/joint-tables.md "Keyframe motions"), and its
expansion (`gaitlab expand`): the explicit keyframes a file means.

The columns of a walk that assume the soles carry the robot are filled as follows: `contact_left` /
`contact_right` say whether the keyframe declares the foot on the ground, `stance_is_left` is
`contact_left`, `alpha` is 0.5, positions (CoM, soles, centres of pressure) are in a frame at the
torso's origin with world axes (the motion does not plan where the torso is), the ZMP is the CoM's
ground projection in that frame, and the static and ZMP margins are NaN (they do not apply).
`tau_gravity_Nm` is the declared contacts' static torque (q̇ = q̈ = 0), `tau_feedforward_Nm` the motion's
(`gaitlab.motion.contact_dynamics`) plus the viscous gearbox friction; a `simulated` motion has neither (PD alone).
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np

from gaitlab import __version__, strict_json
from gaitlab.checks.result import GaitReport
from gaitlab.motion.checks import MotionAnalysis
from gaitlab.motion.contact_dynamics import ContactTorques, contact_torques
from gaitlab.motion.load import Motion, foot_links
from gaitlab.motion.sample import sample_motion
from gaitlab.phases.load import _robot
from runtime.maths.rotations import rpy_to_matrix
from runtime.robot.side import SIDES
from runtime.table import JointTable


def analyse_motion(motion: Motion, pd_alone: bool | None = None) -> MotionAnalysis:
    """Sample `motion` at its robot's control rate and solve its contact torques; with `pd_alone`
    (default: a `simulated` motion's) the torques and forces are zero: the motion is played by PD alone."""
    robot = _robot(motion.robot_name)
    samples = sample_motion(motion, 1.0 / robot.control_period_s)
    if motion.dynamics == "simulated" if pd_alone is None else pd_alone:
        return MotionAnalysis(motion, robot, samples, ContactTorques.none(len(samples.time_s), robot.nq))
    return MotionAnalysis(motion, robot, samples, contact_torques(robot, motion, samples))


def _kinematics(analysis: MotionAnalysis) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3) CoM and (n, 2, 4, 4) sole poses, in the torso-origin frame with world axes."""
    import pinocchio as pin

    robot, samples = analysis.robot, analysis.samples
    model = robot.pinocchio_floating_base
    data = model.createData()
    q = pin.neutral(model)
    n = len(samples.time_s)
    com, soles = np.zeros((n, 3)), np.tile(np.eye(4), (n, 2, 1, 1))
    frames = [model.getFrameId(robot.sole_frame(side)) for side in SIDES]
    for k in range(n):
        q[3:7] = pin.Quaternion(rpy_to_matrix(samples.rpy_torso_in_world_rad[k])).coeffs()
        q[7:] = robot.to_pinocchio(samples.q_rad[k])
        com[k] = pin.centerOfMass(model, data, q)
        pin.updateFramePlacements(model, data)
        for s, frame in enumerate(frames):
            soles[k, s] = data.oMf[frame].homogeneous
    return com, soles


def build_motion_table(
    analysis: MotionAnalysis, report: GaitReport, static: ContactTorques | None = None
) -> JointTable:
    """The joint table of an analysed, checked keyframe motion; `static` (the contact torques at rest,
    `tau_gravity_Nm`) is solved unless given."""
    motion, robot, samples, contact = analysis.motion, analysis.robot, analysis.samples, analysis.contact
    if static is None and motion.dynamics == "simulated":
        static = contact
    if static is None:
        static = contact_torques(
            robot, motion, replace(samples, qd_rad_s=0 * samples.qd_rad_s, qdd_rad_s2=0 * samples.qdd_rad_s2)
        )
    feet = foot_links(robot)
    declared = np.array(
        [[link in motion.keyframes[s].contacts for link in feet] for s in samples.segment_index]
    )
    com, soles = _kinematics(analysis)
    n = len(samples.time_s)
    arrays = {
        "time_s": samples.time_s,
        "phase_index": samples.segment_index.astype(np.int32),
        "stance_is_left": declared[:, 0].copy(),
        "contact_left": declared[:, 0],
        "contact_right": declared[:, 1],
        "alpha": np.full(n, 0.5),
        "q_desired_rad": samples.q_rad,
        "qd_desired_rad_s": samples.qd_rad_s,
        "tau_gravity_Nm": static.tau_Nm,
        "position_com_in_world_m": com,
        "position_zmp_in_world_m": com[:, :2].copy(),
        "static_margin_m": np.full(n, np.nan),
        "zmp_margin_m": np.full(n, np.nan),
        "transform_left_sole_to_world": soles[:, 0],
        "transform_right_sole_to_world": soles[:, 1],
        "tau_feedforward_Nm": contact.tau_Nm
        + (0.0 if motion.dynamics == "simulated" else robot.damping_Nms_per_rad * samples.qd_rad_s),
        "force_left_in_world_N": contact.force_feet_in_world_N[:, 0],
        "force_right_in_world_N": contact.force_feet_in_world_N[:, 1],
        "cop_left_in_world_m": contact.cop_feet_in_world_m[:, 0],
        "cop_right_in_world_m": contact.cop_feet_in_world_m[:, 1],
    }
    metadata = {
        "tool": "gaitlab",
        "tool_version": __version__,
        "gait": motion.name,
        "description": motion.description,
        "robot": robot.name,
        "robot_model_sha256": robot.model_hash,
        "source_file": motion.source.name,
        "source_sha256": motion.source_sha256,
        "rate_hz": samples.rate_hz,
        "duration_s": motion.duration_s,
        "joint_names": list(robot.joint_names),
        "units": {"length": "m", "angle": "rad", "time": "s", "torque": "N·m"},
        "net_displacement": {"dx_m": 0.0, "dy_m": 0.0, "dyaw_rad": 0.0},
        "stability": "keyframes",
        "motion": {"kind": "keyframes", "starts_from": motion.starts_from.value},
        "phases": [
            {
                "name": frame.name,
                "kind": "keyframe",
                "start_s": frame.time_s - frame.duration_s,
                "duration_s": frame.duration_s,
                "torso_rpy_deg": np.degrees(frame.rpy_torso_in_world_rad).tolist(),
                "contacts": list(frame.contacts),
            }
            for index, frame in enumerate(motion.keyframes)
        ],
        "checks": report.to_dict(),
    }
    return JointTable(arrays, json.loads(strict_json.dumps(metadata)))


def expand_motion_to_yaml(motion: Motion) -> str:
    """The keyframe file with every joint of every keyframe explicit; reloads to the same motion."""
    robot = _robot(motion.robot_name)
    lines = [
        "# yaml-language-server: $schema=../../../docs/schemas/keyframes.schema.json",
        f"# Expanded from {motion.source.name} by gaitlab {__version__}.",
        f"robot: {motion.robot_name}",
        "motion: keyframes",
        f"name: {json.dumps(motion.name)}",
        f"description: {json.dumps(motion.description)}",
        f"starts_from: {motion.starts_from.value}",
        f"friction_coefficient: {motion.friction_coefficient!r}",
        f"dynamics: {motion.dynamics}",
        "keyframes:",
    ]
    for index, frame in enumerate(motion.keyframes):
        joints = ", ".join(
            f"{name}: {_reloading_degrees(float(q))!r}"
            for name, q in zip(robot.joint_names, frame.q_rad, strict=True)
        )
        lines.append(f"  - name: {json.dumps(frame.name)}")
        if index:
            lines.append(f"    duration_s: {frame.duration_s!r}")
        lines += [
            f"    joints_deg: {{{joints}}}",
            f"    torso_rpy_deg: [{', '.join(repr(_reloading_degrees(float(v))) for v in frame.rpy_torso_in_world_rad)}]",
            f"    contacts: [{', '.join(frame.contacts)}]",
        ]
        if frame.tips:
            lines.append("    tips: true")
    return "\n".join(lines) + "\n"


def _reloading_degrees(angle_rad: float) -> float:
    """`angle_rad` in degrees, nudged by the last bits where needed so that loading converts it back to
    exactly `angle_rad` (`np.radians`)."""
    degrees = float(np.degrees(angle_rad))
    for _ in range(8):
        back = float(np.radians(degrees))
        if back == angle_rad:
            break
        degrees = float(np.nextafter(degrees, np.inf if back < angle_rad else -np.inf))
    return degrees
