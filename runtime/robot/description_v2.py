"""The schema of `robot.yaml` version 2: the robot as its own URDF names it.

Where version 1 (`runtime.robot.description`) needs leg joints called `{left,right}_<role>`, a sole
link per foot and motor data for every joint, version 2 maps roles to the URDF's names:

- `legs.<side>.<role>`: the joint of each of the 12 leg roles (any hip order in the URDF);
- `arms.<side>`: arm joints from the shoulder out; `head.yaw` / `head.pitch`; `other_joints`:
  every further moving joint (waist, fingers); `locked_joints`: joints held rigid at the standing
  posture in every model (the rest are actuated and held by PD);
- `feet.<side>.sole`: a URDF link (`{frame: ...}`) or a pose relative to a link
  (`{link: ..., xyz_m: ..., rpy_deg: ...}`); contact corners as in version 1 or `from_collision`;
- `imu.frame`: the IMU's link; its mounting rotation is read from the URDF;
- `motors` and `drives` optional: a joint without a motor takes its torque and speed limits from the
  URDF's `effort` and `velocity`, its armature from `armature_kgm2` (default 0, with a warning),
  its damping and friction from the drive or the URDF's `<dynamics>` (default 0, with a warning);
- `gains`: the default-gain rule's parameters (docs/robots.md) and per-joint overrides.

Joint order of the robot: left leg, right leg (each hip yaw, hip roll, hip pitch, knee, ankle pitch,
ankle roll), left arm, right arm, head (yaw, pitch), other joints; locked joints left out.
Lengths [m], angles [deg] where the key says so, torques [N·m], inertias [kg·m²].
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from runtime.config import NonNegativeReal, PositiveReal, Real, StrictModel, Vector2, Vector3
from runtime.robot.default_gains import STIFFNESS_OVER_GRAVITY, ZMP_EXCURSION_M
from runtime.robot.description import Encoders, GroundAndBalance, Motor
from runtime.robot.side import Side

LEG_ROLES = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
"""The six roles of a leg's joints, in the robot's joint order."""


class Leg(StrictModel):
    """The URDF joint of each role of one leg."""

    hip_yaw: str
    hip_roll: str
    hip_pitch: str
    knee: str
    ankle_pitch: str
    ankle_roll: str

    def joints(self) -> tuple[str, ...]:
        """The six joint names in role order (`LEG_ROLES`)."""
        return tuple(getattr(self, role) for role in LEG_ROLES)


class Sides(StrictModel):
    left: Leg
    right: Leg

    def __getitem__(self, side: Side) -> Leg:
        return self.left if side == Side.LEFT else self.right


class Arms(StrictModel):
    """Arm joints per side, from the shoulder out."""

    left: list[str] = Field(default_factory=list)
    right: list[str] = Field(default_factory=list)


class Head(StrictModel):
    yaw: str | None = Field(default=None, description="Joint turning the head about the vertical (pan).")
    pitch: str | None = Field(
        default=None, description="Joint nodding the head (tilt), positive looking down."
    )


class SoleFrame(StrictModel):
    """The sole is a link (frame) of the URDF."""

    frame: str = Field(description="URDF link at the centre of the contact rectangle, on the ground.")


class SolePose(StrictModel):
    """The sole is a pose relative to a URDF link (usually the foot link); a frame of this name is added."""

    link: str
    xyz_m: Vector3
    rpy_deg: Vector3 = (0.0, 0.0, 0.0)
    name: str | None = Field(default=None, description="Name of the added frame; default `<side>_sole`.")


class FootV2(StrictModel):
    """A foot: the link the ankle roll joint moves, its sole and its contact rectangle."""

    link: str = Field(description="URDF link moved by the ankle roll joint.")
    sole: SoleFrame | SolePose
    contact_corners_in_sole_m: (
        Annotated[list[Vector2], Field(min_length=4, max_length=4)] | Literal["from_collision"]
    ) = Field(
        description="(x, y) of the four corners in the sole frame [m], counter-clockwise seen from above, "
        "or `from_collision`: the rectangle of the foot's collision geometry (docs/robots.md)."
    )
    collision_box_height_m: PositiveReal = Field(
        default=0.02, description="Height of the simulated foot box [m]."
    )


class FeetV2(StrictModel):
    left: FootV2
    right: FootV2

    def __getitem__(self, side: Side) -> FootV2:
        return self.left if side == Side.LEFT else self.right


class ImuV2(StrictModel):
    frame: str = Field(description="URDF link of the IMU; its mounting rotation is read from the URDF.")
    description: str = ""


class CameraV2(StrictModel):
    frame: str
    convention: Literal["body", "optical"] = Field(
        default="body",
        description="body: x forward, y left, z up; optical (REP 103): z forward, x right, y down.",
    )
    description: str = ""


class Drive(StrictModel):
    """How a joint is driven. With `motor`, limits follow from the motor data and gear as in version 1."""

    motor: str | None = Field(
        default=None, description="Key into `motors`; without it the URDF's limits hold."
    )
    gear_ratio: Annotated[Real, Field(ge=1)] | None = None
    gear_efficiency: Annotated[Real, Field(gt=0, le=1)] | None = None
    armature_kgm2: NonNegativeReal | None = Field(
        default=None,
        description="Reflected rotor inertia [kg·m²] (without a motor; default 0 with a warning).",
    )
    damping_Nms_per_rad: NonNegativeReal | None = Field(
        default=None, description="Default: URDF <dynamics>, else 0."
    )
    friction_Nm: NonNegativeReal | None = Field(default=None, description="Default: URDF <dynamics>, else 0.")


class Gain(StrictModel):
    kp_Nm_per_rad: NonNegativeReal
    kd_Nms_per_rad: NonNegativeReal


class Gains(StrictModel):
    """Parameters of the default PD gains (docs/robots.md) and per-joint overrides."""

    control_period_s: PositiveReal = 0.001
    bandwidth_rad_s: PositiveReal = Field(
        default=50.0, description="Closed-loop bandwidth ω of a free joint [rad/s]."
    )
    damping_ratio: PositiveReal = 1.0
    stiffness_over_gravity: PositiveReal = Field(
        default=STIFFNESS_OVER_GRAVITY,
        description="kp at least this many times the gravity stiffness the joint carries (1 + ZMP excursion / CoM error).",
    )
    inertia_margin: Annotated[Real, Field(ge=1)] = Field(
        default=2.0, description="The discrete loop must stay stable with this many times less inertia."
    )
    overrides: dict[str, Gain] = Field(default_factory=dict)


class RobotDescriptionV2(GroundAndBalance):
    """robot.yaml, version 2."""

    version: Literal[2]
    name: str = Field(pattern=r"^[a-z][a-z0-9_]*$")
    urdf: str = Field(description="URDF file, relative to the robot folder.")
    mesh_search_path: list[str] = Field(
        default_factory=list,
        description="Folders searched for package:// meshes, relative to the robot folder.",
    )
    base_link: str = Field(description="Root link of the URDF (the floating base).")
    legs: Sides
    feet: FeetV2
    arms: Arms = Field(default_factory=Arms)
    head: Head = Field(default_factory=Head)
    other_joints: list[str] = Field(default_factory=list)
    locked_joints: list[str] = Field(default_factory=list)
    imu: ImuV2
    cameras: list[CameraV2] = Field(default_factory=list)
    motors: dict[str, Motor] = Field(default_factory=dict)
    default_drive: Drive = Field(default_factory=Drive, description="Drive of every joint not in `drives`.")
    drives: dict[str, Drive] = Field(default_factory=dict)
    encoders: Encoders | None = None
    gains: Gains = Field(default_factory=Gains)
    standing_posture_deg: dict[str, Real] = Field(default_factory=dict)
    required_static_margin_m: NonNegativeReal = 0.01
    required_zmp_margin_m: NonNegativeReal = Field(
        default=ZMP_EXCURSION_M,
        description="ZMP margin a gait's plan must keep [m]: the ZMP excursion the default gains are designed "
        "against (docs/robots.md), so that the played ZMP stays inside the feet.",
    )

    def joint_order(self) -> list[str]:
        """The robot's actuated joints, in order (locked joints left out)."""
        names = [*self.legs.left.joints(), *self.legs.right.joints(), *self.arms.left, *self.arms.right]
        names += [j for j in (self.head.yaw, self.head.pitch) if j is not None]
        names += self.other_joints
        return [name for name in names if name not in self.locked_joints]
