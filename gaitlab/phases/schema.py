"""The phase-file schema: what a gait designer writes. The JSON Schema (`gaitlab schema`) is
generated from these models, so the editor and the loader agree.

Lengths [m], durations [s], angles [deg] in keys ending in `_deg`. Postures are relative to the
stance foot's sole frame (x forward, y left, z up, origin at the centre of the sole on the ground).
"""

from __future__ import annotations

import enum
from typing import Annotated

from pydantic import BeforeValidator, Field, StrictBool, StrictInt, model_validator

from runtime.config import Real, StrictModel
from runtime.robot.side import Side

Duration = Annotated[Real, Field(gt=0, le=600)]
"""A phase duration [s]: positive, at most 10 minutes."""
Coordinate = Annotated[Real, Field(ge=-5, le=5)]
"""A position coordinate relative to the stance foot [m], within 5 m."""
Angle = Annotated[Real, Field(ge=-180, le=180)]
"""An angle [deg]."""
Position3 = tuple[Coordinate, Coordinate, Coordinate]
Rpy3 = tuple[Angle, Angle, Angle]


def _phase_reference(value: object) -> object:
    if isinstance(value, bool) or not isinstance(value, int | str):
        raise ValueError(f"expected a phase index (an integer) or a phase name (text), found {value!r}")
    return value


PhaseReference = Annotated[int | str, BeforeValidator(_phase_reference)]


class Stability(enum.StrEnum):
    """How a gait keeps its balance."""

    STATIC = "static"
    """The paper's method: the CoM's ground projection stays inside the support polygon."""
    DYNAMIC = "dynamic"
    """The ZMP stays inside the support polygon; the toolchain plans the CoM (docs/phase-files.md)."""


class PhaseKind(enum.StrEnum):
    """What the feet do in a phase."""

    INITIAL = "initial"
    """Both feet on the ground; leaves the standing posture."""
    DOUBLE_SUPPORT = "double_support"
    """Both feet on the ground."""
    SINGLE_SUPPORT = "single_support"
    """Only the stance foot on the ground; the swing foot moves."""
    FINAL = "final"
    """Both feet on the ground; returns to the standing posture."""

    @property
    def both_feet_down(self) -> bool:
        return self is not PhaseKind.SINGLE_SUPPORT


class PostureFields(StrictModel):
    """A final posture, relative to the stance foot. An omitted field keeps its previous value."""

    com_in_stance_m: Position3 | None = Field(default=None, description="CoM position (x, y, z) [m].")
    torso_rpy_deg: Rpy3 | None = Field(default=None, description="Torso roll, pitch, yaw [deg].")
    swing_in_stance_m: Position3 | None = Field(
        default=None, description="Swing sole position (x, y, z) [m]."
    )
    swing_rpy_deg: Rpy3 | None = Field(default=None, description="Swing sole roll, pitch, yaw [deg].")


class PhaseSpec(PostureFields):
    """One explicit phase: from the previous phase's final posture to this one's."""

    name: str | None = Field(default=None, description="Label shown in checks and plots.")
    kind: PhaseKind
    stance: Side = Field(description="The foot the posture is relative to (on the ground).")
    duration_s: Duration = Field(description="Duration of the phase [s].")


class Override(PostureFields):
    """Changes to one composed phase, chosen by its 0-based index or its name."""

    phase: PhaseReference = Field(
        description="Index (from 0) or name of the composed phase, as `gaitlab expand` shows."
    )
    duration_s: Duration | None = None


class WalkDurations(StrictModel):
    """Durations of the phases of a walk [s]."""

    initial: Duration = Field(default=1.5, description="Standing → CoM over the first stance foot [s].")
    single_support: Duration = Field(default=2.0, description="One swing, lift and landing together [s].")
    double_support: Duration = Field(default=1.2, description="CoM transfer between the feet [s].")
    final: Duration = Field(default=1.5, description="CoM back to the standing posture [s].")


class CentreOfMass(StrictModel):
    """Where the CoM goes while one foot stands (defaults: the standing posture's height, over the sole)."""

    com_height_m: Annotated[Real, Field(gt=0, le=5)] | None = Field(
        default=None, description="CoM height above the stance sole [m]."
    )
    lateral_com_shift_m: Annotated[Real, Field(ge=0, le=1)] | None = Field(
        default=None,
        description="Sideways CoM shift from the middle between the feet toward the stance foot [m]; "
        "half the step width puts it above the sole centre.",
    )
    com_forward_m: Annotated[Real, Field(ge=-1, le=1)] = Field(
        default=0.0, description="CoM ahead of the stance sole centre [m]."
    )
    torso_pitch_deg: Annotated[Real, Field(ge=-30, le=30)] = Field(
        default=0.0, description="Torso lean [deg]."
    )
    torso_roll_deg: Annotated[Real, Field(ge=-20, le=20)] = Field(
        default=0.0,
        description="Torso roll toward the foot that carries the robot [deg]: over the stance foot in "
        "single support, over the new one in each transfer; it unloads the stance hip roll.",
    )


class WalkVariables(CentreOfMass):
    """The paper's gait variables; the toolchain composes the phases (see docs/phase-files.md)."""

    steps: Annotated[StrictInt, Field(ge=2, le=100)] = Field(
        description="Number of swings; the first leaves the feet side by side, the last closes them."
    )
    step_length_m: Annotated[Real, Field(ge=0, le=0.4)] = Field(
        default=0.0,
        description="How far each swing lands ahead of the stance foot, along `direction_deg` [m].",
    )
    direction_deg: Annotated[Real, Field(ge=-180, le=180)] = Field(
        default=0.0, description="Direction of travel: 0 forward, 180 backward, 90 left, −90 right [deg]."
    )
    turn_deg: Annotated[Real, Field(ge=-45, le=45)] = Field(
        default=0.0, description="Yaw per swing, positive to the left (counter-clockwise) [deg]."
    )
    step_width_m: Annotated[Real, Field(gt=0, le=2)] | None = Field(
        default=None, description="Lateral distance between the sole centres [m] (default: standing)."
    )
    lift_height_m: Annotated[Real, Field(gt=0, le=0.3)] = Field(
        default=0.04, description="Swing foot apex height [m]."
    )
    apex_fraction: Annotated[Real, Field(gt=0, lt=1)] = Field(
        default=0.5,
        description="Share of the swing's travel (from lift-off to landing) done at the apex, where "
        "`step j lift` ends; above 0.5 the foot is nearer its landing when it comes down.",
    )
    first_swing: Side | None = Field(
        default=None, description="Foot that swings first (default: toward the travel or turn, else left)."
    )
    durations_s: WalkDurations = Field(default_factory=WalkDurations)
    step_period_s: Annotated[Real, Field(gt=0, le=60)] | None = Field(
        default=None,
        description="One swing plus one transfer [s]; with `double_support_fraction`, replaces "
        "`durations_s.single_support` and `durations_s.double_support`.",
    )
    double_support_fraction: Annotated[Real, Field(gt=0, lt=1)] | None = Field(
        default=None, description="Share of `step_period_s` with both feet on the ground."
    )

    @model_validator(mode="after")
    def _one_timing(self) -> WalkVariables:
        if (self.step_period_s is None) != (self.double_support_fraction is None):
            raise ValueError("give step_period_s and double_support_fraction together")
        given = self.durations_s.model_fields_set & {"single_support", "double_support"}
        if self.step_period_s is not None and given:
            raise ValueError(
                f"durations_s.{sorted(given)[0]} and step_period_s both set the step timing; give one of them"
            )
        return self

    def durations(self) -> WalkDurations:
        """The phase durations, with `step_period_s` and `double_support_fraction` applied."""
        if self.step_period_s is None or self.double_support_fraction is None:
            return self.durations_s
        double = self.step_period_s * self.double_support_fraction
        return self.durations_s.model_copy(
            update={"single_support": self.step_period_s - double, "double_support": double}
        )


class KickDurations(StrictModel):
    """Durations of the phases of a kick [s]."""

    initial: Duration = 1.5
    backswing: Duration = 1.2
    kick: Duration = 0.3
    retract: Duration = 0.8
    place: Duration = 1.0
    final: Duration = 1.5


class KickVariables(CentreOfMass):
    """A kick: CoM over the support foot, the kicking foot swings back, forward through the ball, back down."""

    foot: Side = Field(default=Side.RIGHT, description="The kicking foot.")
    backswing_m: Annotated[Real, Field(ge=0, le=1)] = Field(
        default=0.08, description="How far the foot swings back [m]."
    )
    reach_m: Annotated[Real, Field(gt=0, le=1)] = Field(
        default=0.16, description="How far ahead of the support foot the kick ends [m]."
    )
    lift_height_m: Annotated[Real, Field(gt=0, le=0.3)] = Field(
        default=0.05, description="Foot height in the backswing [m]."
    )
    kick_height_m: Annotated[Real, Field(ge=0, le=1)] = Field(
        default=0.04, description="Foot height at the end of the kick [m]."
    )
    durations_s: KickDurations = Field(default_factory=KickDurations)


class IkGains(StrictModel):
    """Closed-loop IK error feedback (paper eq. 9): K_p, K_o [1/s]."""

    position_per_s: Annotated[Real, Field(gt=0, le=1000)] = 50.0
    orientation_per_s: Annotated[Real, Field(gt=0, le=1000)] = 50.0


class Objective(StrictModel):
    """What `gaitlab optimize` minimises: a weighted sum (weights ≥ 0, at least one > 0)."""

    max_margin: Annotated[Real, Field(ge=0)] = Field(
        default=0.0, description="Weight on −(worst static margin) [1/m]."
    )
    min_duration: Annotated[Real, Field(ge=0)] = Field(
        default=0.0, description="Weight on the total duration [1/s]."
    )
    min_peak_torque: Annotated[Real, Field(ge=0)] = Field(
        default=0.0, description="Weight on the peak static torque as a fraction of the motor limit."
    )
    max_speed: Annotated[Real, Field(ge=0)] = Field(
        default=0.0,
        description="Maximise the mean speed (net distance over the whole duration) under every check; "
        "on its own (the other weights 0). Frees step_length_m, step_period_s, double_support_fraction.",
    )


class OptimizeSpec(StrictModel):
    """Free variables of the gait and the objective of `gaitlab optimize`."""

    free: dict[str, tuple[Real, Real]] = Field(
        description="Variable (dotted path such as `walk.com_height_m` or `walk.durations_s.single_support`) → [lower, upper]."
    )
    objective: Objective = Field(default_factory=lambda: Objective(max_margin=1.0))


class DynamicSettings(StrictModel):
    """How a dynamic gait is planned and what it must keep (docs/phase-files.md, "Dynamic gaits")."""

    zmp_margin_m: Annotated[Real, Field(ge=0, le=0.1)] | None = Field(
        default=None,
        description="The ZMP of the final joint motion keeps this far inside every support polygon [m] "
        "(default: the robot's required_static_margin_m).",
    )
    zmp_shift_m: Annotated[Real, Field(ge=0, le=0.1)] = Field(
        default=0.0,
        description="In single support the ZMP reference rolls from this far behind the sole centre to "
        "this far ahead of it, along the direction of travel [m].",
    )
    com_bounce_m: Annotated[Real, Field(ge=0, le=0.05)] = Field(
        default=0.0,
        description="Peak-to-peak rise and fall of the CoM once per step [m]; straightens the stance knee "
        "at mid-stance (faded in over the first two swings and out over the last two).",
    )
    com_bounce_phase: Annotated[Real, Field(ge=-0.5, le=0.5)] = Field(
        default=0.0,
        description="Fraction of a step by which the CoM's highest point follows the middle of single support.",
    )
    max_torque_fraction: Annotated[Real, Field(gt=0, le=1)] = Field(
        default=0.9,
        description="Largest joint torque of the inverse dynamics (with gearbox friction) as a fraction "
        "of the motor limit; the rest is left to the PD for what the plan does not foresee.",
    )


class PhaseFile(StrictModel):
    """A gait: a walk or a kick composed from variables, explicit phases, or both (explicit ones follow)."""

    robot: str = Field(
        description="Robot name (a folder on the robot search path), or a robot folder: a path relative to this file."
    )
    name: str | None = Field(default=None, description="Gait name (default: the file name).")
    description: str = ""
    mirror: StrictBool = Field(default=False, description="Mirror the whole gait left ↔ right.")
    required_static_margin_m: Annotated[Real, Field(ge=0, le=1)] | None = Field(
        default=None, description="Static stability margin the gait must keep [m] (default: the robot's)."
    )
    max_torque_fraction: Annotated[Real, Field(gt=0, le=1)] | None = Field(
        default=None,
        description="Static gaits: the planned inverse-dynamics torques (with gearbox friction) stay below "
        "this fraction of every motor limit, in `gaitlab check` and in `gaitlab retime` (default 1); a "
        "reserve for weak motors and the stabilizer. Dynamic gaits give `dynamic.max_torque_fraction`.",
    )
    ik_gains: IkGains | None = None
    stability: Stability = Field(
        default=Stability.STATIC,
        description="static: the paper's method, the CoM over the support polygon; dynamic: footsteps "
        "given, the CoM planned from a ZMP reference.",
    )
    dynamic: DynamicSettings | None = Field(
        default=None, description="Planning settings of a dynamic gait (only with `stability: dynamic`)."
    )
    walk: WalkVariables | None = None
    kick: KickVariables | None = None
    overrides: list[Override] = Field(default_factory=list)
    phases: list[PhaseSpec] = Field(default_factory=list)
    optimize: OptimizeSpec | None = Field(
        default=None, description="Free variables and objective for `gaitlab optimize`."
    )
