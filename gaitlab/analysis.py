"""From a gait to everything the checks and the joint table need, in memory.

trajectory (eq. 2) → CLIK joint angles → per sample: CoM, swing sole and its corners, gravity
torques G_L and G_R, α, τ_g = α G_R + (1 − α) G_L, static margin, ZMP from full dynamics and its
margin. Per-sample quantities come from compiled CasADi functions evaluated in batches. A dynamic
gait's plan is corrected for the full dynamics first (`gaitlab.dynamic.analysis`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from controllers.gravity import gravity_blend, right_support_weight
from gaitlab.ik import SIDES_BY_FLAG, Clik, IkSolution
from gaitlab.memory import keep_freed_memory
from gaitlab.model.compiled import CompiledBatch
from gaitlab.model.per_robot import per_robot
from gaitlab.model.stability import MarginSamples, SupportPolygon, margins, phase_polygons
from gaitlab.model.zmp import zmp_model, zmp_samples
from gaitlab.phases.gait import Gait
from gaitlab.phases.load import gait_robot
from gaitlab.phases.schema import Stability
from gaitlab.phases.trajectory import DEFAULT_RATE_HZ, Trajectory, sample
from runtime.robot.model import Robot
from runtime.robot.side import Side

if TYPE_CHECKING:
    from gaitlab.contact import PlannedContact
    from gaitlab.dynamic.analysis import DynamicAnalysis

NO_ZMP_M = 1e3
"""Where a sample without a ZMP (f_z ≤ 0) is placed for its margin [m]: far outside any polygon."""


class Analyser:
    """Compiled per-sample functions of one robot, built once and reused for every gait."""

    def __init__(self, robot: Robot):
        keep_freed_memory()  # the next gait reuses this one's arrays (`gaitlab.memory`)
        self.robot = robot
        self.clik = Clik(robot)
        self.legs = self.clik.legs
        self.zmp = zmp_model(robot)

    def _sample_outputs(self, side: Side) -> list[ca.SX]:
        """The outputs of `sample_functions` on stance `side`, as expressions of `legs.inputs`."""
        stance = self.legs.rooted_at(side)
        left_leg, left_other = self.legs.left.gravity_torque
        right_leg, right_other = self.legs.right.gravity_torque
        (_, corners_swing) = stance.corners_function(*self.legs.inputs)
        return [
            stance.position_com_in_stance,
            stance.position_swing_in_stance,
            stance.rotation_swing_to_stance,
            corners_swing,
            left_leg,
            left_other,
            right_leg,
            right_other,
        ]

    @cached_property
    def sample_functions(self) -> dict[bool, CompiledBatch]:
        """Per stance (keyed by stance_is_left): (q_leg, q_other) → CoM, swing sole position, rotation
        and corners in the stance frame, and the gravity torques of both roots (leg, other)."""
        return {
            is_left: CompiledBatch(
                ca.Function(
                    f"{self.robot.name}_samples_{side}",
                    self.legs.inputs,
                    [ca.densify(o) for o in self._sample_outputs(side)],
                )
            )
            for is_left, side in SIDES_BY_FLAG
        }

    @cached_property
    def motion_functions(self) -> dict[bool, CompiledBatch]:
        """Per stance (keyed by stance_is_left): (q_leg, qd_leg, qdd_leg, q_other) → CoM, swing sole
        position, rotation and corners in the stance frame, the gravity torques G_L and G_R (robot
        order), the ZMP, contact force and moment (`gaitlab.model.zmp`) and the joint torques (robot
        order) of the inverse dynamics rooted at the stance sole (`gaitlab.model.dynamics`): one
        compiled pass per sample, in which they share their kinematics (a quarter fewer instructions
        than the three functions apart)."""
        from gaitlab.model.dynamics import StanceInverseDynamics

        functions = {}
        join = self.legs.join_expressions
        for is_left, side in SIDES_BY_FLAG:
            dynamics = StanceInverseDynamics(self.zmp, side)
            com, swing, rotation, corners, left_leg, left_other, right_leg, right_other = (
                self._sample_outputs(side)
            )
            outputs = [
                com,
                swing,
                rotation,
                corners,
                join(left_leg, left_other),
                join(right_leg, right_other),
                dynamics.position_zmp_in_stance,
                *dynamics.contact_wrench,
                join(*dynamics.joint_torque),
            ]
            functions[is_left] = CompiledBatch(
                ca.Function(
                    f"{self.robot.name}_motion_{side}",
                    [self.legs.q_leg, self.zmp.qd_leg, self.zmp.qdd_leg, self.legs.q_other],
                    [ca.densify(o) for o in ca.cse(outputs)],
                )
            )
        return functions

    def analyse(self, gait: Gait, rate_hz: float = DEFAULT_RATE_HZ) -> GaitAnalysis:
        """Sample the gait, run the CLIK, and analyse the joint trajectory it gives (a dynamic gait: its
        plan corrected for the full dynamics first, `gaitlab.dynamic.analysis`)."""
        if gait.stability is Stability.DYNAMIC:
            from gaitlab.dynamic.analysis import analyse_dynamic

            return analyse_dynamic(self, gait, rate_hz)
        trajectory = sample(gait, rate_hz)
        ik = self.clik.solve(
            trajectory,
            self.robot.q_standing_rad,
            gait.ik_gains.position_per_s,
            gait.ik_gains.orientation_per_s,
        )
        analysis = self.analyse_joints(gait, trajectory, ik, np.gradient(ik.qd_rad_s, 1.0 / rate_hz, axis=0))
        from gaitlab.contact import planned_contact

        return replace(analysis, contact=planned_contact(analysis))

    def analyse_joints(
        self, gait: Gait, trajectory: Trajectory, ik: IkSolution, qdd_rad_s2: np.ndarray
    ) -> GaitAnalysis:
        """Everything per sample for a joint trajectory (the CLIK's, or a retimed one) along `trajectory`."""
        n = len(trajectory)
        q_leg, qd_leg, qdd_leg, q_other, left = self.zmp.leg_motion(
            ik.q_rad, ik.qd_rad_s, qdd_rad_s2, trajectory.stance_is_left
        )
        com = np.empty((n, 3))
        swing_position = np.empty((n, 3))
        swing_rotation = np.empty((n, 3, 3))
        swing_corners = np.empty((n, 4, 3))
        gravity = {side: np.empty((n, self.robot.nq)) for side in ("left", "right")}
        zmp, force, moment = np.empty((n, 2)), np.empty((n, 3)), np.empty((n, 3))
        torque = np.empty((n, self.robot.nq))
        targets = (
            com,
            swing_position,
            swing_rotation,
            swing_corners,
            gravity["left"],
            gravity["right"],
            zmp,
            force,
            moment,
            torque,
        )
        for is_left, _ in SIDES_BY_FLAG:
            rows = np.flatnonzero(left == is_left)
            if len(rows):
                self.motion_functions[is_left].into(
                    targets,
                    rows,
                    q_leg[rows],
                    qd_leg[rows],
                    qdd_leg[rows],
                    q_other[rows],
                )
        zmp_at = zmp_samples(zmp, force, moment, left)
        distance_stance = np.linalg.norm(com[:, :2], axis=1)
        distance_swing = np.linalg.norm(com[:, :2] - swing_position[:, :2], axis=1)
        distance_left = np.where(trajectory.stance_is_left, distance_stance, distance_swing)
        distance_right = np.where(trajectory.stance_is_left, distance_swing, distance_stance)
        alpha = right_support_weight(distance_left, distance_right)
        tau_gravity = gravity_blend(alpha[:, None], gravity["right"], gravity["left"])
        polygons = phase_polygons(gait, self.robot)
        return GaitAnalysis(
            gait=gait,
            robot=self.robot,
            trajectory=trajectory,
            ik=ik,
            position_com_in_stance_m=com,
            position_swing_in_stance_m=swing_position,
            rotation_swing_to_stance=swing_rotation,
            corners_swing_in_stance_m=swing_corners,
            gravity_left_Nm=gravity["left"],
            gravity_right_Nm=gravity["right"],
            alpha=alpha,
            tau_gravity_Nm=tau_gravity,
            qdd_rad_s2=qdd_rad_s2,
            position_zmp_in_stance_m=zmp_at.position_zmp_in_stance,
            force_contact_in_stance_N=zmp_at.force_contact_in_stance,
            moment_contact_about_stance_origin_Nm=zmp_at.moment_contact_about_stance_origin,
            torque_rooted_at_stance_Nm=torque,
            polygons=polygons,
            static_margin=margins(com[:, :2], trajectory.phase_index, polygons),
            # no ZMP (the ground would have to pull, NaN) counts as far outside the polygon
            zmp_margin=margins(
                np.nan_to_num(zmp_at.position_zmp_in_stance, nan=NO_ZMP_M), trajectory.phase_index, polygons
            ),
        )


@dataclass(frozen=True)
class GaitAnalysis:
    """Everything computed for one gait; arrays have one row per trajectory sample, stance frames."""

    gait: Gait
    robot: Robot
    trajectory: Trajectory
    ik: IkSolution
    position_com_in_stance_m: np.ndarray
    position_swing_in_stance_m: np.ndarray
    rotation_swing_to_stance: np.ndarray
    corners_swing_in_stance_m: np.ndarray
    gravity_left_Nm: np.ndarray
    gravity_right_Nm: np.ndarray
    alpha: np.ndarray
    tau_gravity_Nm: np.ndarray
    qdd_rad_s2: np.ndarray
    position_zmp_in_stance_m: np.ndarray
    force_contact_in_stance_N: np.ndarray
    """(n, 3) the ground's whole force on the robot [N]."""
    moment_contact_about_stance_origin_Nm: np.ndarray
    """(n, 3) its moment about the stance sole origin [N·m]."""
    torque_rooted_at_stance_Nm: np.ndarray
    """(n, nq) rigid-body inverse dynamics with the stance sole fixed and carrying the whole robot (no
    armature, no friction; `gaitlab.model.dynamics.InverseDynamics.rooted`) [N·m]."""
    polygons: list[SupportPolygon]
    static_margin: MarginSamples
    zmp_margin: MarginSamples
    contact: PlannedContact | None = None
    """Torques and per-sole contact (`gaitlab.contact`), computed with the analysis by `Analyser.analyse`
    (a retimed joint motion's are left to `gaitlab.contact.planned_contact`)."""
    dynamics: DynamicAnalysis | None = None
    """What the checks of a dynamic gait need besides (None for a static gait)."""

    def to_world(self, points_in_stance: np.ndarray) -> np.ndarray:
        """(n, 2 or 3) points in each sample's stance frame → world frame (same width)."""
        width = points_in_stance.shape[1]
        padded = np.zeros((len(points_in_stance), 4))
        padded[:, :width], padded[:, 3] = points_in_stance, 1.0
        return np.einsum("nij,nj->ni", self.trajectory.transform_stance_to_world, padded)[:, :width]


def analyser_for(gait: Gait) -> Analyser:
    """The (cached) analyser of a gait's robot."""
    return per_robot(gait_robot(gait), Analyser)
