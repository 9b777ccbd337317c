"""The zero-moment point (ZMP) from the full multibody dynamics, as CasADi functions (paper §3; docs/equations.md).

The paper's static criterion (the CoM's ground projection inside the support polygon) holds only
for slow motions; the ZMP measures how far from static a motion is.

Frames. During a phase the stance sole is flat on the ground and does not move, so its sole frame
S_j (j ∈ {left, right}) is an inertial frame: z up, the ground plane is z = 0, and gravity is the
model's (0, 0, −9.81) m/s² along S_j's axes. Every output is expressed in S_j; moments are about
S_j's origin O.

Dynamics. Every body of the fixed-base pinocchio model takes part: the torso (base link, whose
inertia sits in `model.inertias[0]`), the legs, and the arms and head, which are held still
(`q_other` is a parameter with zero velocity). With body i's mass m_i, CoM c_i, rotation R_i
(body to S_j), inertia I_i about its CoM in its own frame and angular velocity ω_i (in S_j):

    P   = Σ m_i ċ_i = M ċ                                   linear momentum [kg·m/s]
    L_O = Σ m_i c_i × ċ_i + R_i I_i R_iᵀ ω_i                angular momentum about O [kg·m²/s]
    f   = Ṗ − M g,   n_O = L̇_O − c × M g                   contact force [N], moment about O [N·m]
    p_x = −n_O,y / f_z,   p_y = n_O,x / f_z                  the ZMP on z = 0 [m]

with exact symbolic time derivatives (a velocity/acceleration recursion, see `StanceDynamics`; the
tests check it against `ca.jtimes` of the momenta along (q̇, q̈), pinocchio and finite differences).
The ZMP exists only while f_z > 0 (the ground pushes); at f_z ≤ 0 the foot would lift off.

Inputs of every function, in this order:
    q_leg    (12,)      leg joint angles in `robot.leg_joint_names` order [rad]
    qd_leg   (12,)      leg joint velocities [rad/s]
    qdd_leg  (12,)      leg joint accelerations [rad/s²] (only the ZMP function)
    q_other  (n_other,) arms and head in `LegKinematics.other_joint_names` order [rad], held still

Evaluate arrays of samples with `ZmpModel.evaluate` / `ZmpModel.zmp_in_stance`, which group the
samples by stance foot and evaluate a compiled batch once per foot (`gaitlab.model.compiled.CompiledBatch`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from itertools import pairwise
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from gaitlab.errors import GaitlabError
from gaitlab.model.compiled import CompiledBatch
from gaitlab.model.kinematics import TASK_SIZE, LegKinematics, leg_kinematics
from gaitlab.model.per_robot import per_robot
from runtime.robot.side import SIDES, Side

if TYPE_CHECKING:
    from runtime.robot.model import Robot


class ZmpError(GaitlabError):
    """The ZMP cannot be computed for these inputs (shapes, or moving arms and head)."""


@dataclass(frozen=True)
class ZmpSamples:
    """ZMP and contact wrench of N samples, each in its own stance sole frame S_j.

    position_zmp_in_stance (N, 2) [m] is NaN where force_contact_in_stance[:, 2] ≤ 0 (no ZMP).
    """

    position_zmp_in_stance: np.ndarray
    force_contact_in_stance: np.ndarray
    moment_contact_about_stance_origin: np.ndarray
    stance_is_left: np.ndarray


@dataclass(frozen=True)
class _Link:
    """One step of the tree rerooted at the stance foot: `body` hangs from `parent` through `joint`.

    `sign` is +1 where the joint turns `body` relative to `parent` by +q̇ about its axis (the
    pinocchio direction) and −1 on the stance chain, walked from the foot up to the torso.
    """

    body: int
    parent: int
    joint: int
    sign: float


@dataclass(frozen=True)
class _BodyMotion:
    """Motion of one body relative to S_j, vectors in base (B) coordinates at this instant.

    `pivot` is a point fixed in the body (its joint origin towards the stance foot) [m];
    ω [rad/s], ω̇ [rad/s²], and the pivot's acceleration [m/s²].
    """

    omega: ca.SX
    omega_rate: ca.SX
    pivot: ca.SX
    pivot_velocity: ca.SX
    pivot_acceleration: ca.SX


class StanceDynamics:
    """Momenta, contact wrench and ZMP of the robot standing on sole j, as SX expressions in S_j.

    The rates come from a forward recursion over the tree rerooted at the stance foot (whose body
    is at rest): ω_b = ω_p + s a q̇, ω̇_b = ω̇_p + s a q̈ + ω_p × s a q̇, and point accelerations
    a_o = a_p + ω̇_p × r + ω_p × (ω_p × r). These vector identities hold in any coordinates, so they
    are evaluated in the base frame B, where the placements are cheapest, and only the resulting
    wrench is rotated into S_j. About 2.6k instructions for TULip; `ca.jtimes` of the momenta along
    (q̇, q̈) gives the same values in 4.5k (the tests compare the two).
    """

    def __init__(self, model: ZmpModel, stance: Side) -> None:
        self.model = model
        self.stance: Side = stance
        legs = model.kinematics
        self._prefix = f"{legs.robot.name}_{stance}"
        sole = legs.sole_pose[stance]
        self._rotation_base_in_stance: ca.SX = sole.rotation.T
        self._origin_in_base: ca.SX = sole.position

    @cached_property
    def _links(self) -> list[_Link]:
        """The tree rerooted at the stance foot's body, parents before children."""
        legs = self.model.kinematics
        pinocchio_model = legs.robot.pinocchio_fixed_base
        frame = pinocchio_model.frames[pinocchio_model.getFrameId(legs.robot.sole_frame(self.stance))]
        path = [int(frame.parentJoint)]
        while path[-1] != 0:
            path.append(legs.parent[path[-1]])
        links = [_Link(above, below, below, -1.0) for below, above in pairwise(path)]
        links += [
            _Link(b, legs.parent[b], b, 1.0) for b in range(1, pinocchio_model.njoints) if b not in path
        ]
        return links

    @cached_property
    def _motions(self) -> dict[int, _BodyMotion]:
        """Every body's motion relative to S_j (base coordinates); leg joints move, the rest are still."""
        legs = self.model.kinematics
        rates = {
            name: (self.model.qd_leg[i], self.model.qdd_leg[i]) for i, name in enumerate(legs.leg_joint_names)
        }
        zero = ca.SX.zeros(3)
        root = self._links[0].parent
        motions = {root: _BodyMotion(zero, zero, self._origin_in_base, zero, zero)}
        for link in self._links:
            parent = motions[link.parent]
            omega, omega_rate = parent.omega, parent.omega_rate
            name = legs.joint_name[link.joint]
            axis_in_base = legs.joint_axis_in_base[link.joint]
            if axis_in_base is None:
                raise ZmpError(f"joint '{name}' has no axis")
            if name in rates:
                axis = link.sign * axis_in_base
                spin = axis * rates[name][0]
                omega = parent.omega + spin
                omega_rate = parent.omega_rate + axis * rates[name][1] + ca.cross(parent.omega, spin)
            pivot = legs.joint_pose_in_base[link.joint].position
            lever = pivot - parent.pivot
            motions[link.body] = _BodyMotion(
                omega,
                omega_rate,
                pivot,
                parent.pivot_velocity + ca.cross(parent.omega, lever),
                parent.pivot_acceleration
                + ca.cross(parent.omega_rate, lever)
                + ca.cross(parent.omega, ca.cross(parent.omega, lever)),
            )
        return motions

    def _bodies(self) -> list[tuple[float, ca.SX, ca.SX, ca.DM, _BodyMotion]]:
        """(mass [kg], CoM in B [m], rotation body → B, inertia about the CoM in the body frame
        [kg·m²], motion) of every body with mass."""
        legs = self.model.kinematics
        pinocchio_model = legs.robot.pinocchio_fixed_base
        return [
            (
                float(inertia.mass),
                legs.body_com_in_base[i],
                legs.joint_pose_in_base[i].rotation,
                ca.DM(np.asarray(inertia.inertia)),
                self._motions[i],
            )
            for i, inertia in enumerate(pinocchio_model.inertias)
            if inertia.mass > 0
        ]

    def _to_stance(self, vector_in_base: ca.SX) -> ca.SX:
        return ca.mtimes(self._rotation_base_in_stance, vector_in_base)

    # ---- symbolic expressions -------------------------------------------------------------
    @cached_property
    def momenta(self) -> tuple[ca.SX, ca.SX, ca.SX]:
        """(position_com_in_stance [m], momentum_linear_in_stance [kg·m/s],
        momentum_angular_about_stance_origin [kg·m²/s]), each 3×1, functions of (q_leg, qd_leg, q_other)."""
        linear = ca.SX.zeros(3)
        angular = ca.SX.zeros(3)
        for mass, com, rotation, inertia, motion in self._bodies():
            velocity = motion.pivot_velocity + ca.cross(motion.omega, com - motion.pivot)
            spin = ca.mtimes(rotation, ca.mtimes(inertia, ca.mtimes(rotation.T, motion.omega)))
            linear = linear + mass * velocity
            angular = angular + mass * ca.cross(com - self._origin_in_base, velocity) + spin
        com_in_stance = self._to_stance(self.model.kinematics.position_com_in_base - self._origin_in_base)
        return com_in_stance, self._to_stance(linear), self._to_stance(angular)

    @cached_property
    def contact_wrench(self) -> tuple[ca.SX, ca.SX]:
        """(force_contact_in_stance [N], moment_contact_about_stance_origin [N·m]), each 3×1:
        the ground's wrench on the robot at O, f = Ṗ − M g, n_O = L̇_O − c × M g."""
        legs = self.model.kinematics
        linear_rate = ca.SX.zeros(3)
        angular_rate = ca.SX.zeros(3)
        for mass, com, rotation, inertia, motion in self._bodies():
            lever = com - motion.pivot
            acceleration = (
                motion.pivot_acceleration
                + ca.cross(motion.omega_rate, lever)
                + ca.cross(motion.omega, ca.cross(motion.omega, lever))
            )
            spin = ca.mtimes(rotation, ca.mtimes(inertia, ca.mtimes(rotation.T, motion.omega)))
            spin_rate = ca.mtimes(rotation, ca.mtimes(inertia, ca.mtimes(rotation.T, motion.omega_rate)))
            linear_rate = linear_rate + mass * acceleration
            angular_rate = (
                angular_rate
                + mass * ca.cross(com - self._origin_in_base, acceleration)
                + spin_rate
                + ca.cross(motion.omega, spin)
            )
        gravity_in_base = ca.mtimes(self._rotation_base_in_stance.T, ca.DM(legs.gravity_in_world_m_s2))
        weight = legs.total_mass_kg * gravity_in_base
        com = legs.position_com_in_base - self._origin_in_base
        return (
            self._to_stance(linear_rate - weight),
            self._to_stance(angular_rate - ca.cross(com, weight)),
        )

    @cached_property
    def position_zmp_in_stance(self) -> ca.SX:
        """The ZMP on the ground z = 0 of S_j (2×1) [m]: (−n_O,y / f_z, n_O,x / f_z)."""
        force, moment = self.contact_wrench
        return ca.vertcat(-moment[1], moment[0]) / force[2]

    # ---- casadi Functions -----------------------------------------------------------------
    @cached_property
    def zmp_function(self) -> ca.Function:
        """(q_leg, qd_leg, qdd_leg, q_other) → (position_zmp_in_stance (2) [m],
        force_contact_in_stance (3) [N], moment_contact_about_stance_origin (3) [N·m])."""
        model = self.model
        force, moment = self.contact_wrench
        outputs = ca.cse([self.position_zmp_in_stance, force, moment])
        return ca.Function(
            f"{self._prefix}_zmp",
            [model.kinematics.q_leg, model.qd_leg, model.qdd_leg, model.kinematics.q_other],
            [ca.densify(value) for value in outputs],
            ["q_leg", "qd_leg", "qdd_leg", "q_other"],
            ["position_zmp_in_stance", "force_contact_in_stance", "moment_contact_about_stance_origin"],
        )

    @cached_property
    def momentum_function(self) -> ca.Function:
        """(q_leg, qd_leg, q_other) → (position_com_in_stance (3) [m], momentum_linear_in_stance (3)
        [kg·m/s], momentum_angular_about_stance_origin (3) [kg·m²/s])."""
        model = self.model
        outputs = ca.cse(list(self.momenta))
        return ca.Function(
            f"{self._prefix}_momentum",
            [model.kinematics.q_leg, model.qd_leg, model.kinematics.q_other],
            [ca.densify(value) for value in outputs],
            ["q_leg", "qd_leg", "q_other"],
            ["position_com_in_stance", "momentum_linear_in_stance", "momentum_angular_about_stance_origin"],
        )


class ZmpModel:
    """The ZMP of one robot on either stance sole; `function(side)` is the cached CasADi Function."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.kinematics: LegKinematics = leg_kinematics(robot)
        self.qd_leg = ca.SX.sym("qd_leg", TASK_SIZE)
        self.qdd_leg = ca.SX.sym("qdd_leg", TASK_SIZE)
        self._stance: dict[Side, StanceDynamics] = {}
        self._batches: dict[Side, CompiledBatch] = {}

    def rooted_at(self, stance: Side) -> StanceDynamics:
        """The dynamics on sole `stance` (built once, then cached)."""
        if stance not in SIDES:
            raise ZmpError(f"stance must be 'left' or 'right', got {stance!r}")
        if stance not in self._stance:
            self._stance[stance] = StanceDynamics(self, stance)
        return self._stance[stance]

    def function(self, stance: Side) -> ca.Function:
        """(q_leg, qd_leg, qdd_leg, q_other) → (position_zmp_in_stance (2) [m], force_contact_in_stance
        (3) [N], moment_contact_about_stance_origin (3) [N·m]), all in S_stance."""
        return self.rooted_at(stance).zmp_function

    def batch(self, stance: Side) -> CompiledBatch:
        """`function(stance)` compiled for batches of samples (built once)."""
        if stance not in self._batches:
            self._batches[stance] = CompiledBatch(self.function(stance))
        return self._batches[stance]

    def evaluate(
        self,
        q_robot_rad: np.ndarray,
        qd_robot_rad_s: np.ndarray,
        qdd_robot_rad_s2: np.ndarray,
        stance_is_left: np.ndarray,
    ) -> ZmpSamples:
        """ZMP and contact wrench of N samples, each in its own stance sole frame.

        q, q̇, q̈ are (N, nq) in robot joint order [rad, rad/s, rad/s²]; `stance_is_left` (N,) bool.
        Arms and head must be still: their q̇ and q̈ must be zero (else `ZmpError`).
        """
        q_leg, qd_leg, qdd_leg, q_other, left = self.leg_motion(
            q_robot_rad, qd_robot_rad_s, qdd_robot_rad_s2, stance_is_left
        )
        n = q_leg.shape[0]
        zmp, force, moment = np.empty((n, 2)), np.empty((n, 3)), np.empty((n, 3))
        for side, on_side in zip(SIDES, (left, ~left), strict=True):
            rows = np.flatnonzero(on_side)
            if len(rows):
                self.batch(side).into(
                    (zmp, force, moment), rows, q_leg[rows], qd_leg[rows], qdd_leg[rows], q_other[rows]
                )
        return zmp_samples(zmp, force, moment, left)

    def leg_motion(
        self,
        q_robot_rad: np.ndarray,
        qd_robot_rad_s: np.ndarray,
        qdd_robot_rad_s2: np.ndarray,
        stance_is_left: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The inputs of `evaluate` checked (shapes; arms and head still, else `ZmpError`) and split into
        the functions' (q_leg, qd_leg, qdd_leg, q_other) (N, …) and stance_is_left (N,) bool."""
        legs = self.kinematics
        q = np.asarray(q_robot_rad, dtype=float)
        qd = np.asarray(qd_robot_rad_s, dtype=float)
        qdd = np.asarray(qdd_robot_rad_s2, dtype=float)
        left = np.asarray(stance_is_left)
        nq = self.robot.nq
        if q.ndim != 2 or q.shape[1] != nq or qd.shape != q.shape or qdd.shape != q.shape:
            raise ZmpError(f"expected q, qd, qdd of shape (N, {nq}), got {q.shape}, {qd.shape}, {qdd.shape}")
        if left.shape != (q.shape[0],) or left.dtype != np.bool_:
            raise ZmpError(f"expected stance_is_left as ({q.shape[0]},) bool, got {left.shape} {left.dtype}")
        q_leg, q_other = legs.split(q)
        qd_leg, qd_other = legs.split(qd)
        qdd_leg, qdd_other = legs.split(qdd)
        for label, values in (("velocity", qd_other), ("acceleration", qdd_other)):
            moving = np.flatnonzero(np.any(values != 0, axis=0))
            if moving.size:
                names = [legs.other_joint_names[k] for k in moving]
                raise ZmpError(
                    f"the ZMP model holds arms and head still; expected zero {label}, found non-zero for {names}"
                )
        return q_leg, qd_leg, qdd_leg, q_other, left

    def zmp_in_stance(
        self,
        q_robot_rad: np.ndarray,
        qd_robot_rad_s: np.ndarray,
        qdd_robot_rad_s2: np.ndarray,
        stance_is_left: np.ndarray,
    ) -> np.ndarray:
        """position_zmp_in_stance (N, 2) [m] of N samples (see `evaluate`); NaN where f_z ≤ 0."""
        return self.evaluate(
            q_robot_rad, qd_robot_rad_s, qdd_robot_rad_s2, stance_is_left
        ).position_zmp_in_stance


def zmp_samples(
    zmp: np.ndarray, force: np.ndarray, moment: np.ndarray, stance_is_left: np.ndarray
) -> ZmpSamples:
    """`ZmpSamples` of evaluated ZMPs (N, 2) and wrenches (N, 3): the ZMP is NaN where f_z ≤ 0."""
    zmp[force[:, 2] <= 0] = np.nan
    return ZmpSamples(zmp, force, moment, stance_is_left.copy())


def zmp_model(robot: Robot) -> ZmpModel:
    """The `ZmpModel` of `robot`, built once per robot object and then reused."""
    return per_robot(robot, ZmpModel)
