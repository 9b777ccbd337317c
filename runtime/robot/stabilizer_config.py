"""The `stabilizer` section of robot.yaml: the compliant joint gains the stabilizer plays with, its
gains and limits, and its sensor checks (`controllers.stabilizer`, docs/balance.md). Lengths [m],
times [s], forces [N], rates [rad/s]. The robot's mass and sole size come from its model."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from runtime.config import NonNegativeReal, PositiveReal, Real, StrictModel

Pair = tuple[NonNegativeReal, NonNegativeReal]


class StabilizerConfig(StrictModel):
    """Gains and limits of the balance loop."""

    joint_bandwidth_rad_s: PositiveReal = Field(
        description="ω of the compliant leg gains kp = I ω², kd = 2 ζ I ω, I = 1/(M⁻¹)_ii of the leg "
        "hanging from the torso (the smallest inertia the joint moves) [rad/s]."
    )
    joint_damping_ratio: PositiveReal = Field(description="ζ of the compliant leg gains.")
    zmp_gain: NonNegativeReal = Field(description="k_zmp: ZMP offset per DCM error [m/m].")
    cop_margin_m: NonNegativeReal = Field(
        description="The commanded centre of pressure stays this far inside each sole [m]."
    )
    force_difference_m_per_N_s: NonNegativeReal = Field(
        description="Leg-length difference rate per load-split error [m/(N·s)]."
    )
    force_difference_leak_s: PositiveReal = Field(
        description="Time constant returning the leg-length difference to zero [s]."
    )
    max_leg_difference_m: NonNegativeReal = Field(description="Largest leg-length difference [m].")
    touchdown_force_N: PositiveReal = Field(description="A foot touches down above this normal force [N].")
    liftoff_force_N: PositiveReal = Field(description="A foot lifts off below this normal force [N].")
    reach_rate_m_s: NonNegativeReal = Field(
        description="Speed at which a foot planned down and not touching keeps reaching down [m/s]."
    )
    max_reach_m: NonNegativeReal = Field(description="Farthest it reaches below its planned height [m].")
    reach_leak_s: PositiveReal = Field(description="Time constant returning a touching foot's reach [s].")
    step_allowance_m: Pair = Field(
        description="Predicted DCM error at touchdown (forward, sideways) the double support absorbs [m]."
    )
    max_step_m: Pair = Field(description="Largest change of a landing position (forward, sideways) [m].")
    step_recovery: Annotated[Real, Field(ge=0, le=1)] = Field(
        description="Share of the stance foot's shift from the plan that a landing takes back."
    )
    step_rate_m_s: NonNegativeReal = Field(description="Speed at which a landing position may move [m/s].")
    min_step_width_m: NonNegativeReal = Field(
        description="Closest a landing may come to the stance sole sideways, centre to centre [m]."
    )
    early_landing_m: PositiveReal = Field(
        description="Predicted DCM excess beyond which the swinging foot goes down at once [m]."
    )
    early_landing_rate_m_s: NonNegativeReal = Field(description="Speed at which it goes down then [m/s].")
    load_force_gain: Annotated[Real, Field(ge=0, le=1)] = Field(
        description="Share of the stabilizer's change of the load split applied as leg force, "
        "Δτ = −J^T ΔF, besides the leg-length difference (0: leg length only)."
    )
    load_force_time_constant_s: PositiveReal = Field(
        description="Time constant of the low-pass filter on that force change [s]."
    )
    trusted_load_share: Annotated[Real, Field(ge=0, le=1)] = Field(
        description="The foot sensors steer the load split and the touchdown only while both feet "
        "together read at least this share of the robot's weight (a load between the corner sensors "
        "is unseen)."
    )
    torque_scale_time_constant_s: PositiveReal = Field(
        description="Time constant T of the motors' torque-constant estimate (least squares of the "
        "planned leg torques against the commanded ones, with forgetting over T) [s]."
    )
    torque_scale_range: Pair = Field(
        description="(lowest, highest) torque scale the estimate may take; every command is divided by "
        "it ((1, 1): off)."
    )
    torque_scale_hold_dcm_error_m: PositiveReal = Field(
        description="The torque-constant estimate holds while the DCM error is beyond this (a push, "
        "not the motors) [m]."
    )
    blind_load_margin_N: NonNegativeReal = Field(
        description="A foot's load estimated from its leg's joint torques stands in for its corner "
        "sensors' reading where it exceeds the reading by this (a load between the sensors) [N]."
    )
    load_estimate_time_constant_s: PositiveReal = Field(
        description="Time constant of the low-pass filter on that estimate [s]."
    )
    sole_tilt_time_constant_s: PositiveReal = Field(
        description="Time constant with which a loaded sole's measured tilt enters its leg's "
        "targets (a sole resting on an edge or a slope) [s]."
    )
    max_sole_tilt_rad: NonNegativeReal = Field(
        description="Largest sole tilt taken into the leg's targets (0: off) [rad]."
    )
    sole_tilt_deadband_rad: NonNegativeReal = Field(
        description="Of a sole whose load its corner sensors read, only the tilt beyond this enters its "
        "leg's targets (a foot rolling on its own edge is not a tilted ground) [rad]."
    )
    attitude_kp_rad_s: PositiveReal = Field(description="Attitude estimator: accelerometer gain [rad/s].")
    attitude_ki_rad_s2: NonNegativeReal = Field(description="Attitude estimator: gyro bias gain [rad/s²].")
    max_sensor_force_N: PositiveReal = Field(
        description="A corner force reading above this (or negative, or not finite) is a fault [N]."
    )
    max_tilt_rate_rad_s: Annotated[Real, Field(gt=0)] = Field(
        description="A gyro reading beyond this (or not finite) is a fault [rad/s]."
    )
    fault_fade_s: PositiveReal = Field(
        description="Time over which the corrections and the compliant gains fade out after a fault [s]."
    )

    @model_validator(mode="after")
    def _hysteresis(self) -> StabilizerConfig:
        if not self.liftoff_force_N < self.touchdown_force_N:
            raise ValueError(
                f"liftoff_force_N ({self.liftoff_force_N:g}) must be below touchdown_force_N "
                f"({self.touchdown_force_N:g}): contact detection needs hysteresis"
            )
        low, high = self.torque_scale_range
        if not 0 < low <= 1 <= high:
            raise ValueError(
                f"torque_scale_range ({low:g}, {high:g}) must hold 1 and stay above 0: the nominal "
                "torque scale is 1"
            )
        return self
