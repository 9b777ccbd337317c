"""The commented robot.yaml (version 2) that `gaitlab robot init` writes from an `Inspection`."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from gaitlab.robot_init.inspect import Inspection
from runtime.robot.description_v2 import LEG_ROLES
from runtime.robot.side import Side


def _number(value: float) -> str:
    text = f"{value:.6g}"
    return "0" if text in ("-0", "0") else text


def _vector(values: np.ndarray | tuple[float, ...]) -> str:
    return "[" + ", ".join(_number(float(v)) for v in values) + "]"


def _feet(inspection: Inspection) -> list[str]:
    lines = ["feet:"]
    for side, leg in inspection.legs.items():
        sole = inspection.soles[side]
        lines.append(f"  {side}:")
        lines.append(f"    link: {leg.foot_link}")
        if sole is None:
            lines += [
                "    # FILL IN: no flat collision sole under this foot (see the questions at the top)",
                f"    sole: {{link: {leg.foot_link}, xyz_m: [0, 0, 0], rpy_deg: [0, 0, 0]}}",
                "    contact_corners_in_sole_m: [[0.05, 0.03], [-0.05, 0.03], [-0.05, -0.03], [0.05, -0.03]]",
            ]
            continue
        import pinocchio as pin

        rpy = np.round(np.degrees(pin.rpy.matrixToRpy(sole.transform_sole_to_foot[:3, :3])), 3)
        lines.append(f"    # sole: the lowest face of {', '.join(sole.sources)}, level at q = 0")
        if inspection.sole_links[side]:
            lines.append(
                f"    sole: {{frame: {inspection.sole_links[side]}}}  # a URDF link at exactly that pose"
            )
        else:
            xyz = np.round(sole.transform_sole_to_foot[:3, 3], 6)
            lines.append(
                f"    sole: {{link: {leg.foot_link}, xyz_m: {_vector(xyz)}, rpy_deg: {_vector(rpy)}}}"
            )
        lines += [
            f"    # the footprint's rectangle{'' if sole.shrink == 1.0 else f', shrunk to {sole.shrink:.3f} to lie inside the footprint'}:",
            f"    # {_vector(sole.contact_corners_in_sole_m[0])} ... (front-left first, counter-clockwise)",
            "    contact_corners_in_sole_m: from_collision",
            f"    collision_box_height_m: {_number(min(sole.height_m, 0.03))}",
        ]
    return lines


def _upper(inspection: Inspection) -> list[str]:
    lines = []
    if inspection.arms[Side.LEFT] or inspection.arms[Side.RIGHT]:
        lines += ["arms:  # from the shoulder out"]
        lines += [f"  {side}: [{', '.join(joints)}]" for side, joints in inspection.arms.items()]
    if inspection.head:
        lines += ["head:"] + [f"  {role}: {joint}" for role, joint in inspection.head.items()]
    if inspection.other_joints:
        lines += [
            "# Further moving joints (waist, fingers): held at the standing posture by PD. Move one to",
            "# locked_joints to make it rigid in every model instead.",
            f"other_joints: [{', '.join(inspection.other_joints)}]",
            "locked_joints: []",
        ]
    return lines


def _sensors(inspection: Inspection) -> list[str]:
    imu = inspection.imu
    if imu is None:
        lines = ["imu:", "  frame: FILL_IN  # no IMU frame found"]
    else:
        lines = [
            "imu:",
            f"  frame: {imu.link}  # mounted rpy {_vector(imu.rpy_in_base_deg)} deg in the base link: taken from the URDF",
        ]
    if inspection.cameras:
        lines.append("cameras:")
        for camera in inspection.cameras:
            convention = (
                camera.convention if camera.convention != "turned" else "body  # FILL IN: the axes are turned"
            )
            lines.append(f"  - {{frame: {camera.link}, convention: {convention}}}")
    return lines


def robot_yaml_text(inspection: Inspection, name: str, out_dir: Path) -> str:
    """The whole file."""
    tree = inspection.tree
    urdf = os.path.relpath(tree.path.resolve(), out_dir.resolve())
    lines = [
        "# yaml-language-server: $schema=../../docs/schemas/robot-v2.schema.json",
        f"# {name}: written by `gaitlab robot init {tree.path.name}` from the URDF alone. Lengths [m], angles [deg],",
        "# inertias [kg·m²]. docs/robots.md says what every key means and how the defaults are derived.",
    ]
    if inspection.questions:
        lines += ["#", "# TO FILL IN (robot init could not decide these):"]
        lines += [f"#  - {q}" for q in inspection.questions]
    lines += ["#", "# Found:"] + [f"#  - {n}" for n in inspection.notes]
    if inspection.frames:
        lines.append(f"#  - frames (no mass or no rotational inertia): {', '.join(inspection.frames)}")
    lines += ["", "version: 2", f"name: {name}", f"urdf: {urdf}", f"base_link: {tree.root_link}", "", "legs:"]
    for side, leg in inspection.legs.items():
        lines.append(f"  {side}:  # hip order in the URDF: {leg.hip_order}")
        for role in LEG_ROLES:
            joint = leg.roles[role] if leg.roles else "FILL_IN"
            lines.append(f"    {role}: {joint}")
    lines += ["", *_feet(inspection), "", *_upper(inspection), "", *_sensors(inspection), ""]
    lines += [
        "# No motors: limits come from the URDF's effort and velocity. Armature (reflected rotor inertia)",
        "# is not in a URDF: 0 until filled in, and the default gains depend on it (docs/robots.md).",
        "default_drive: {armature_kgm2: 0}",
        "",
        "# Default gains (docs/robots.md) at the standing posture with the armature above; override a joint",
        "# with gains: {overrides: {JOINT: {kp_Nm_per_rad: .., kd_Nms_per_rad: ..}}}.",
        "#   joint                  I [kg·m²]  K_g [N·m/rad]  kp [N·m/rad]  kd [N·m·s/rad]",
    ]
    for joint, design in inspection.gains.items():
        lines.append(
            f"#   {joint:22s} {design.inertia_kgm2:9.4g} {design.gravity_stiffness_Nm_per_rad:13.4g} "
            f"{design.kp_Nm_per_rad:13.4g} {design.kd_Nms_per_rad:14.4g}{'  CAPPED' if design.capped else ''}"
        )
    lines += [
        "gains: {control_period_s: 0.001, bandwidth_rad_s: 50, damping_ratio: 1}",
        "",
        "# Standing posture: soles flat, torso upright (knees bent, hip and ankle pitch sharing the bend; `robot init --com-height-m` solves it with the IK for a CoM height).",
        "standing_posture_deg:",
    ]
    lines += [f"  {joint}: {_number(angle)}" for joint, angle in inspection.standing_posture_deg.items()]
    lines += ["", "required_static_margin_m: 0.01", ""]
    return "\n".join(lines)
