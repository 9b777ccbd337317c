"""The schema of `robot.yaml` and the quantities derived from it (limits, armature, encoders).

Lengths [m], torques [N·m], currents [A], speeds in the unit their key names, inertias [kg·m²].
Joint limits follow from motor data and gears:
    torque limit      τ_max = k_t · I_peak · N · η        [N·m]
    continuous torque τ_c   = τ_nominal · N · η           [N·m]
    speed limit       ω_max = ω_no-load / N                [rad/s]
    armature          I_a   = J_rotor · N²                 [kg·m²]
"""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import Field, StrictInt

from runtime.config import NonNegativeReal, PositiveReal, Real, StrictModel, Vector2
from runtime.robot.default_gains import ZMP_EXCURSION_M
from runtime.robot.side import Side
from runtime.robot.stabilizer_config import StabilizerConfig

LIMIT_AGREEMENT = 0.02
"""Largest relative difference allowed between URDF effort/velocity and the derived limits."""


class Motor(StrictModel):
    """A motor type's data-sheet values (one winding)."""

    description: str = Field(description="Make, type and winding.")
    torque_constant_Nm_per_A: PositiveReal = Field(description="k_t [N·m/A].")
    nominal_torque_Nm: PositiveReal = Field(description="Max. continuous torque at the motor shaft [N·m].")
    no_load_speed_rpm: PositiveReal = Field(description="No-load speed at nominal voltage [rpm].")
    rotor_inertia_kgm2: PositiveReal = Field(description="Rotor inertia [kg·m²].")
    peak_current_A: PositiveReal = Field(description="Current limit of the amplifier for this motor [A].")


class Joint(StrictModel):
    """One actuated joint: its drive and its default controller gains."""

    motor: str = Field(description="Key into `motors`.")
    gear_ratio: Annotated[Real, Field(ge=1)] = Field(description="Motor turns per joint turn N.")
    gear_efficiency: Annotated[Real, Field(gt=0, le=1)] = Field(description="Gearbox efficiency η.")
    damping_Nms_per_rad: NonNegativeReal = Field(description="Viscous joint friction [N·m·s/rad].")
    friction_Nm: NonNegativeReal = Field(description="Coulomb joint friction [N·m].")
    kp_Nm_per_rad: NonNegativeReal = Field(description="Default PD stiffness K_P [N·m/rad].")
    kd_Nms_per_rad: NonNegativeReal = Field(description="Default PD damping K_D [N·m·s/rad].")


class Foot(StrictModel):
    """A foot: its sole frame and the four contact corners, where the force sensors sit."""

    link: str = Field(description="URDF link of the foot.")
    sole_frame: str = Field(description="URDF frame at the centre of the contact rectangle, on the ground.")
    contact_corners_in_sole_m: list[Vector2] = Field(
        min_length=4,
        max_length=4,
        description="(x, y) of the four force sensors in the sole frame [m], counter-clockwise seen from above.",
    )
    collision_box_height_m: PositiveReal = Field(description="Height of the simulated foot box [m].")


class Feet(StrictModel):
    """Both feet; `feet[side]` with side `left` or `right`."""

    left: Foot
    right: Foot

    def __getitem__(self, side: Side) -> Foot:
        return self.left if side == Side.LEFT else self.right

    def items(self) -> tuple[tuple[Side, Foot], tuple[Side, Foot]]:
        return ((Side.LEFT, self.left), (Side.RIGHT, self.right))


class Encoders(StrictModel):
    """Incremental encoders: on every motor (HEDS) and on every joint axis (Scancon)."""

    motor_counts_per_rev: Annotated[StrictInt, Field(gt=0)] = Field(
        description="Quadrature counts per motor turn."
    )
    joint_counts_per_rev: Annotated[StrictInt, Field(gt=0)] = Field(
        description="Quadrature counts per joint turn."
    )


class Imu(StrictModel):
    """The inertial measurement unit."""

    frame: str = Field(description="URDF frame of the IMU.")
    description: str = ""


class Camera(StrictModel):
    """A camera of the head (intrinsics come with vision)."""

    frame: str = Field(description="URDF frame of the camera, x forward, y left, z up.")
    description: str = ""


class GroundAndBalance(StrictModel):
    """What both versions of robot.yaml say alike: the ground's friction and the balance stabilizer."""

    ground_friction_coefficient: PositiveReal = Field(
        default=0.6,
        description="Coulomb friction coefficient μ between the soles and the ground that dynamic gaits "
        "may rely on: the tangential contact force stays within μ times the normal force.",
    )
    stabilizer: StabilizerConfig | None = Field(
        default=None,
        description="Balance stabilizer: compliant gains, feedback gains and limits (docs/balance.md); "
        "none: open-loop playback only.",
    )


class RobotDescription(GroundAndBalance):
    """Everything about a robot that its URDF does not say."""

    name: str = Field(pattern=r"^[a-z][a-z0-9_]*$", description="Robot name, as its folder is called.")
    urdf: str = Field(description="URDF file, relative to the robot folder.")
    base_link: str = Field(description="Root link of the URDF (the floating base).")
    imu: Imu
    cameras: list[Camera] = Field(default_factory=list)
    feet: Feet
    motors: dict[str, Motor]
    encoders: Encoders
    joints: dict[str, Joint] = Field(description="Every actuated joint, in the robot's joint order.")
    standing_posture_deg: dict[str, Real] = Field(
        description="Nominal standing posture: joint angles [deg]; unlisted joints are 0."
    )
    required_static_margin_m: NonNegativeReal = Field(
        default=0.01, description="Default static stability margin a gait must keep [m]."
    )
    required_zmp_margin_m: NonNegativeReal = Field(
        default=ZMP_EXCURSION_M,
        description="ZMP margin a static gait's plan must keep [m] (version 2's field of the same name).",
    )


def torque_limit_Nm(joint: Joint, motor: Motor) -> float:
    """Peak joint torque the amplifier current limit allows, τ_max = k_t·I_peak·N·η [N·m]."""
    return motor.torque_constant_Nm_per_A * motor.peak_current_A * joint.gear_ratio * joint.gear_efficiency


def continuous_torque_Nm(joint: Joint, motor: Motor) -> float:
    """Thermally continuous joint torque, τ_c = τ_nominal·N·η [N·m]."""
    return motor.nominal_torque_Nm * joint.gear_ratio * joint.gear_efficiency


def velocity_limit_rad_s(joint: Joint, motor: Motor) -> float:
    """Joint speed at the motor's no-load speed, ω_max = ω_0/N [rad/s]."""
    return motor.no_load_speed_rpm * 2.0 * math.pi / 60.0 / joint.gear_ratio


def armature_kgm2(joint: Joint, motor: Motor) -> float:
    """Reflected rotor inertia at the joint, J_rotor·N² [kg·m²]."""
    return motor.rotor_inertia_kgm2 * joint.gear_ratio**2
