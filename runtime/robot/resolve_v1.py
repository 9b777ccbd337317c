"""robot.yaml version 1 (`runtime.robot.description`): checked against its URDF, then said again in
version 2 (`v1_as_v2`) so that one resolution (`runtime.robot.resolve_v2`) serves both forms.

Version 1 names the leg joints by convention (`{left,right}_<role>`), needs a sole link per foot and
motor data and gains for every joint. A URDF with other joint names needs version 2's `legs:` map:
the message for missing leg joints says so.
"""

from __future__ import annotations

from runtime.config import YamlDocument
from runtime.errors import Problem, did_you_mean
from runtime.robot.description import (
    LIMIT_AGREEMENT,
    RobotDescription,
    torque_limit_Nm,
    velocity_limit_rad_s,
)
from runtime.robot.description_v2 import (
    LEG_ROLES,
    CameraV2,
    Drive,
    FeetV2,
    FootV2,
    Gain,
    Gains,
    Head,
    ImuV2,
    Leg,
    RobotDescriptionV2,
    Sides,
    SoleFrame,
)
from runtime.robot.side import SIDES, Side
from runtime.robot.urdf import UrdfInfo

HEAD_JOINTS = {"yaw": "head_yaw", "pitch": "head_pitch"}
"""Version 1's head joints, by name (version 2 maps them in `head:`)."""


def leg_joint_names_v1(side: Side) -> tuple[str, ...]:
    """Version 1's six leg joint names of one side, in role order."""
    return tuple(f"{side}_{role}" for role in LEG_ROLES)


def cross_check_v1(document: YamlDocument, description: RobotDescription, urdf: UrdfInfo) -> list[Problem]:
    """Every fault of a version-1 file against its URDF, located in robot.yaml or the URDF."""
    problems: list[Problem] = []
    links = set(urdf.links)

    def need_link(field_path: tuple[str | int, ...], name: str, what: str) -> None:
        if name not in links:
            message = f"{what} '{name}' is not a link of {urdf.path.name}{did_you_mean(name, links)}"
            problems.append(document.problem(field_path, message))

    if description.base_link != urdf.root_link:
        problems.append(
            document.problem(
                ("base_link",),
                f"expected the URDF root link '{urdf.root_link}', found '{description.base_link}'",
            )
        )
    need_link(("imu", "frame"), description.imu.frame, "IMU frame")
    for index, camera in enumerate(description.cameras):
        need_link(("cameras", index, "frame"), camera.frame, "camera frame")
    for side, foot in description.feet.items():
        need_link(("feet", side, "link"), foot.link, "foot link")
        need_link(("feet", side, "sole_frame"), foot.sole_frame, "sole frame")
    for name, joint in description.joints.items():
        if joint.motor not in description.motors:
            message = f"unknown motor '{joint.motor}'{did_you_mean(joint.motor, description.motors)}"
            problems.append(document.problem(("joints", name, "motor"), message))
    for name in description.standing_posture_deg:
        if name not in description.joints:
            message = f"not a joint of this robot{did_you_mean(name, description.joints)}"
            problems.append(document.problem(("standing_posture_deg", name), message))
    moving = {name for name, joint in urdf.joints.items() if joint.type != "fixed"}
    for name in description.joints:
        if name not in urdf.joints:
            problems.append(
                document.problem(
                    ("joints", name),
                    f"no joint '{name}' in {urdf.path.name}{did_you_mean(name, urdf.joints)}",
                )
            )
        elif urdf.joints[name].type != "revolute":
            problems.append(
                document.problem(
                    ("joints", name), f"expected a revolute joint, found '{urdf.joints[name].type}'"
                )
            )
    for name in sorted(moving - set(description.joints)):
        problems.append(
            Problem(
                urdf.path,
                urdf.joints[name].line,
                1,
                f"joint[{name}]",
                "moving joint not listed in robot.yaml joints",
            )
        )
    missing = [n for side in SIDES for n in leg_joint_names_v1(side) if n not in description.joints]
    if missing:
        problems.append(
            document.problem(
                ("joints",),
                f"missing leg joints {', '.join(missing)}: robot.yaml version 1 needs the leg joints named "
                "{left,right}_{" + ",".join(LEG_ROLES) + "}; for a URDF with its own joint names write "
                "version 2, which maps each leg role to a joint (`legs:`; `gaitlab robot init URDF` proposes it)",
            )
        )
    if problems:
        return problems
    for name, joint in description.joints.items():
        motor = description.motors[joint.motor]
        urdf_joint = urdf.joints[name]
        for label, written, derived in (
            ("effort", urdf_joint.effort, torque_limit_Nm(joint, motor)),
            ("velocity", urdf_joint.velocity, velocity_limit_rad_s(joint, motor)),
        ):
            if abs(written - derived) > LIMIT_AGREEMENT * derived:
                problems.append(
                    Problem(
                        urdf.path,
                        urdf_joint.line,
                        1,
                        f"joint[{name}].limit.{label}",
                        f"expected {derived:.4g} (derived from robot.yaml motor and gear), found {written:.4g}",
                    )
                )
    return problems


def v1_as_v2(d: RobotDescription) -> RobotDescriptionV2:
    """The same robot in version 2: leg roles and head by version 1's names, every drive and gain given."""
    legs = {side: Leg(**dict(zip(LEG_ROLES, leg_joint_names_v1(side), strict=True))) for side in SIDES}
    head = {role: name for role, name in HEAD_JOINTS.items() if name in d.joints}
    leg_names = {n for side in SIDES for n in leg_joint_names_v1(side)}
    feet = {
        side: FootV2(
            link=foot.link,
            sole=SoleFrame(frame=foot.sole_frame),
            contact_corners_in_sole_m=[list(c) for c in foot.contact_corners_in_sole_m],
            collision_box_height_m=foot.collision_box_height_m,
        )
        for side, foot in d.feet.items()
    }
    return RobotDescriptionV2(
        version=2,
        name=d.name,
        urdf=d.urdf,
        base_link=d.base_link,
        legs=Sides(left=legs[Side.LEFT], right=legs[Side.RIGHT]),
        feet=FeetV2(left=feet[Side.LEFT], right=feet[Side.RIGHT]),
        head=Head(**head),
        other_joints=[n for n in d.joints if n not in leg_names and n not in head.values()],
        imu=ImuV2(frame=d.imu.frame, description=d.imu.description),
        cameras=[CameraV2(frame=c.frame, description=c.description) for c in d.cameras],
        motors=d.motors,
        drives={
            name: Drive(
                motor=j.motor,
                gear_ratio=j.gear_ratio,
                gear_efficiency=j.gear_efficiency,
                damping_Nms_per_rad=j.damping_Nms_per_rad,
                friction_Nm=j.friction_Nm,
            )
            for name, j in d.joints.items()
        },
        encoders=d.encoders,
        gains=Gains(
            overrides={
                n: Gain(kp_Nm_per_rad=j.kp_Nm_per_rad, kd_Nms_per_rad=j.kd_Nms_per_rad)
                for n, j in d.joints.items()
            }
        ),
        standing_posture_deg=d.standing_posture_deg,
        required_static_margin_m=d.required_static_margin_m,
        required_zmp_margin_m=d.required_zmp_margin_m,
        ground_friction_coefficient=d.ground_friction_coefficient,
        stabilizer=d.stabilizer,
    )
