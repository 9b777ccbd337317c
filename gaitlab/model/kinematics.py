"""Symbolic (CasADi) kinematics of a humanoid's two legs, rooted at either sole (TULip paper §3.1).

The pinocchio fixed-base model (rooted at the base link, the torso) is walked joint by joint into
CasADi SX expressions; nothing is robot-specific beyond the leg joint naming convention
`{left,right}_{hip_yaw,…,ankle_roll}` and one sole frame per foot.

Frames. B is the base link (torso) frame, the root of the symbolic tree. S_j is the sole frame of
the stance foot j ∈ {left, right}: origin at the centre of the contact rectangle on the ground,
axes as the world's when that foot stands flat. The other foot is the "swing" foot, also in double
support. Every output of a `StanceKinematics` function is expressed in S_j.

Inputs of every function, in this order:
    q_leg    (12,)      the leg joint angles in `robot.leg_joint_names` order (left leg hip → ankle,
                        then right leg) [rad]
    q_other  (n_other,) the remaining joints (arms, head) in `LegKinematics.other_joint_names`
                        order [rad]; a parameter, so the whole-body CoM and the gravity torques
                        stay right when the arms or head are not at zero

Task vector (12,): x = [p_com (3), p_swing (3), rpy_torso (3), rpy_swing (3)] [m, rad], with
RPY angles of R = Rz(yaw) Ry(pitch) Rx(roll) (pitch in [−π/2, π/2], as `pin.rpy.matrixToRpy`).

Task Jacobian (12 × 12), geometric, in S_j: rows [∂p_com/∂q; ∂p_swing/∂q; ω_torso; ω_swing] so that
    d/dt p_com = J[0:3] q̇_leg,   d/dt p_swing = J[3:6] q̇_leg,
    [ω_torso]× = Ṙ_torso_to_stance R_torso_to_stanceᵀ  with  ω_torso = J[6:9] q̇_leg  (same for swing),
i.e. the angular velocities of torso and swing sole relative to the stance sole, expressed in S_j,
not RPY rates. Joint k moving the stance chain turns the rest of the robot about its axis with the
opposite sign, so column k is −a_k (or −a_k × (p − o_k)) for stance-chain joints and +a_k
(+a_k × (p − o_k)) for joints above p; a_k, o_k the axis and origin of joint k in S_j.

Gravity torques G_j (16 = 12 leg + n_other): τ = ∂V/∂q with V = −Σ_i m_i g · c_i, c_i the CoM of
body i in S_j and g the model's gravity vector (0, 0, −9.81) m/s² taken along S_j's axes (foot j
flat on the ground, the only support). They are the joint torques [N·m] that hold the robot still.

Calling a `casadi.Function` from Python costs about 20 µs of argument conversion: evaluate arrays
of configurations with `evaluate_batch`, which uses `Function.map(N)`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import casadi as ca
import numpy as np

from gaitlab.errors import GaitlabError
from gaitlab.model.per_robot import per_robot
from gaitlab.model.rotations import axis_rotation, rpy_of_rotation
from runtime.robot.side import SIDES, Side

if TYPE_CHECKING:
    from runtime.robot.model import Robot


TASK_SIZE = 12
"""Length of the task vector and number of leg joints."""

_AXES = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0), "JointModelRZ": (0.0, 0.0, 1.0)}


class KinematicsError(GaitlabError):
    """The robot model cannot be turned into the two-leg symbolic kinematics."""


@dataclass(frozen=True)
class _Pose:
    """A rigid placement: `rotation` (3×3 SX) and `position` (3×1 SX) of a frame in a parent frame."""

    rotation: ca.SX
    position: ca.SX

    @staticmethod
    def constant(rotation: np.ndarray, position: np.ndarray) -> _Pose:
        return _Pose(ca.SX(ca.DM(rotation)), ca.SX(ca.DM(position.reshape(3, 1))))

    def compose(self, child: _Pose) -> _Pose:
        """This pose times `child` (child given in this frame)."""
        return _Pose(ca.mtimes(self.rotation, child.rotation), self.act(child.position))

    def act(self, point: ca.SX | ca.DM) -> ca.SX:
        """A point given in this frame, in the parent frame."""
        return ca.mtimes(self.rotation, point) + self.position


class LegKinematics:
    """The symbolic kinematics of one robot, rooted at the base link B; `rooted_at(side)` gives S_j."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.leg_joint_names: tuple[str, ...] = tuple(robot.leg_joint_names)
        self.other_joint_names: tuple[str, ...] = tuple(
            name for name in robot.joint_names if name not in self.leg_joint_names
        )
        if len(self.leg_joint_names) != TASK_SIZE:
            raise KinematicsError(
                f"{robot.name}: expected {TASK_SIZE} leg joints, found {len(self.leg_joint_names)}"
            )
        self.q_leg = ca.SX.sym("q_leg", TASK_SIZE)
        self.q_other = ca.SX.sym("q_other", len(self.other_joint_names))
        self._stance: dict[Side, StanceKinematics] = {}
        self._build_tree()

    @property
    def n_other(self) -> int:
        """Number of non-leg joints (arms, head), the length of `q_other`."""
        return len(self.other_joint_names)

    @property
    def inputs(self) -> list[ca.SX]:
        """The symbolic inputs [q_leg (12), q_other (n_other)] of every function."""
        return [self.q_leg, self.q_other]

    def _build_tree(self) -> None:
        """Walk the fixed-base pinocchio model: joint placements in B, body CoMs, sole frames."""
        model = self.robot.pinocchio_fixed_base
        symbols = {name: self.q_leg[i] for i, name in enumerate(self.leg_joint_names)}
        symbols.update({name: self.q_other[i] for i, name in enumerate(self.other_joint_names)})
        identity = _Pose.constant(np.eye(3), np.zeros(3))
        self.joint_pose_in_base: list[_Pose] = [identity]
        self.joint_axis_in_base: list[ca.SX | None] = [None]
        self.joint_name: list[str] = [model.names[0]]
        self.parent: list[int] = [0]
        for i in range(1, model.njoints):
            name = model.names[i]
            joint = model.joints[i]
            shortname = joint.shortname()
            if name not in symbols:
                raise KinematicsError(f"{self.robot.name}: joint '{name}' of the URDF is not a robot joint")
            if shortname in _AXES:
                axis = _AXES[shortname]
            elif shortname == "JointModelRevoluteUnaligned":
                x, y, z = (float(a) for a in joint.extract().axis)
                axis = (x, y, z)
            else:
                raise KinematicsError(
                    f"{self.robot.name}: joint '{name}' is a {shortname}; only 1-DoF revolute joints are supported"
                )
            placement = model.jointPlacements[i]
            parent = int(model.parents[i])
            before = self.joint_pose_in_base[parent].compose(
                _Pose.constant(placement.rotation, placement.translation)
            )
            rotation = axis_rotation(shortname, axis, symbols[name])
            self.joint_pose_in_base.append(_Pose(ca.mtimes(before.rotation, rotation), before.position))
            self.joint_axis_in_base.append(ca.mtimes(before.rotation, ca.DM(axis)))
            self.joint_name.append(name)
            self.parent.append(parent)
        self.body_mass_kg = np.array([inertia.mass for inertia in model.inertias])
        self.total_mass_kg = float(self.body_mass_kg.sum())
        if self.total_mass_kg <= 0:
            raise KinematicsError(f"{self.robot.name}: the model has no mass")
        self.body_com_in_base: list[ca.SX] = [
            self.joint_pose_in_base[i].act(ca.DM(model.inertias[i].lever)) for i in range(model.njoints)
        ]
        self.moment_in_base = sum(
            (float(m) * c for m, c in zip(self.body_mass_kg, self.body_com_in_base, strict=True) if m > 0),
            ca.SX.zeros(3),
        )
        self.position_com_in_base: ca.SX = self.moment_in_base / self.total_mass_kg
        # Subtree sums per joint (pinocchio orders parents before children).
        self.subtree_mass_kg = self.body_mass_kg.copy()
        self.subtree_moment: list[ca.SX] = [
            float(m) * c if m > 0 else ca.SX.zeros(3)
            for m, c in zip(self.body_mass_kg, self.body_com_in_base, strict=True)
        ]
        for i in range(model.njoints - 1, 0, -1):
            self.subtree_mass_kg[self.parent[i]] += self.subtree_mass_kg[i]
            self.subtree_moment[self.parent[i]] = self.subtree_moment[self.parent[i]] + self.subtree_moment[i]
        self.gravity_in_world_m_s2 = np.array(model.gravity.linear, dtype=float)
        base = self.robot.base_link
        self.base_pose = self._frame_pose(base)
        self.base_chain = self._chain(base)
        self.sole_pose: dict[Side, _Pose] = {}
        self.sole_chain: dict[Side, frozenset[int]] = {}
        for side in SIDES:
            frame = self.robot.sole_frame(side)
            self.sole_pose[side] = self._frame_pose(frame)
            self.sole_chain[side] = self._chain(frame)
            names = {self.joint_name[i] for i in self.sole_chain[side]}
            if names != set(self.robot.leg_joints(side)):
                raise KinematicsError(
                    f"{self.robot.name}: the joints between '{base}' and '{frame}' are {sorted(names)}, "
                    f"expected the six {side} leg joints {list(self.robot.leg_joints(side))}"
                )
        if self.sole_chain[Side.LEFT] & self.sole_chain[Side.RIGHT]:
            raise KinematicsError(f"{self.robot.name}: the two legs share joints")
        self.leg_joint_ids = [self.joint_name.index(name) for name in self.leg_joint_names]

    def _frame_pose(self, frame: str) -> _Pose:
        model = self.robot.pinocchio_fixed_base
        if not model.existFrame(frame):
            raise KinematicsError(f"{self.robot.name}: no frame '{frame}' in the model")
        f = model.frames[model.getFrameId(frame)]
        return self.joint_pose_in_base[f.parentJoint].compose(
            _Pose.constant(f.placement.rotation, f.placement.translation)
        )

    def _chain(self, frame: str) -> frozenset[int]:
        """Ids of the joints between the base and `frame`."""
        model = self.robot.pinocchio_fixed_base
        joint = int(model.frames[model.getFrameId(frame)].parentJoint)
        chain: set[int] = set()
        while joint != 0:
            chain.add(joint)
            joint = self.parent[joint]
        return frozenset(chain)

    def rooted_at(self, stance: Side) -> StanceKinematics:
        """The model rooted at the sole of foot `stance` (built once, then cached)."""
        if stance not in SIDES:
            raise KinematicsError(f"stance must be 'left' or 'right', got {stance!r}")
        if stance not in self._stance:
            self._stance[stance] = StanceKinematics(self, stance)
        return self._stance[stance]

    @property
    def left(self) -> StanceKinematics:
        """Rooted at the left sole (the paper's model L)."""
        return self.rooted_at(Side.LEFT)

    @property
    def right(self) -> StanceKinematics:
        """Rooted at the right sole (the paper's model R)."""
        return self.rooted_at(Side.RIGHT)

    def split(self, q_robot_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Robot-order joints (..., nq) → (q_leg (..., 12), q_other (..., n_other)) [rad]."""
        q = np.asarray(q_robot_rad, dtype=float)
        index = self._robot_index
        return q[..., index[:TASK_SIZE]], q[..., index[TASK_SIZE:]]

    def join(self, q_leg: np.ndarray, q_other: np.ndarray) -> np.ndarray:
        """(q_leg (..., 12), q_other (..., n_other)) → robot-order joints (..., nq); the inverse of `split`."""
        leg, other = np.asarray(q_leg, dtype=float), np.asarray(q_other, dtype=float)
        rows = np.broadcast_shapes(leg.shape[:-1], other.shape[:-1])
        stacked = np.concatenate(
            [np.broadcast_to(leg, (*rows, leg.shape[-1])), np.broadcast_to(other, (*rows, other.shape[-1]))],
            axis=-1,
        )
        return np.take(stacked, self._join_order, axis=-1)  # a gather: twice as fast as two scatters

    def join_expressions(self, q_leg: ca.SX, q_other: ca.SX) -> ca.SX:
        """`join` of column expressions (12 and n_other rows) into one in robot joint order."""
        stacked = ca.vertcat(q_leg, q_other)
        return ca.vertcat(*(stacked[int(k)] for k in self._join_order))

    @cached_property
    def _join_order(self) -> np.ndarray:
        """Column of [leg joints, other joints] holding each robot-order joint."""
        return np.argsort(self._robot_index)

    @cached_property
    def _robot_index(self) -> np.ndarray:
        """Robot-order indices of [leg joints, other joints]."""
        names = self.leg_joint_names + self.other_joint_names
        return np.array([self.robot.joint_index(name) for name in names])


class StanceKinematics:
    """Kinematics rooted at the stance sole S_j; every `*_function` is a cached `casadi.Function`.

    All functions take (q_leg (12,), q_other (n_other,)) [rad] and give results in S_j.
    """

    def __init__(self, legs: LegKinematics, stance: Side) -> None:
        self.legs = legs
        self.stance: Side = stance
        self.swing: Side = stance.other
        self._prefix = f"{legs.robot.name}_{stance}"
        sole = legs.sole_pose[stance]
        self._rotation_base_in_stance: ca.SX = sole.rotation.T
        self._origin_in_base: ca.SX = sole.position

    def _in_stance(self, point_in_base: ca.SX) -> ca.SX:
        return ca.mtimes(self._rotation_base_in_stance, point_in_base - self._origin_in_base)

    def _function(self, name: str, outputs: dict[str, ca.SX]) -> ca.Function:
        """A Function of (q_leg, q_other) with dense outputs (structural zeros stored as zeros)."""
        return ca.Function(
            f"{self._prefix}_{name}",
            self.legs.inputs,
            [ca.densify(value) for value in outputs.values()],
            ["q_leg", "q_other"],
            list(outputs),
        )

    # ---- symbolic expressions -------------------------------------------------------------
    @cached_property
    def position_com_in_stance(self) -> ca.SX:
        """Whole-body CoM in S_j (3×1) [m]."""
        return self._in_stance(self.legs.position_com_in_base)

    @cached_property
    def position_swing_in_stance(self) -> ca.SX:
        """Origin of the swing sole frame in S_j (3×1) [m]."""
        return self._in_stance(self.legs.sole_pose[self.swing].position)

    @cached_property
    def rotation_swing_to_stance(self) -> ca.SX:
        """Rotation of the swing sole frame in S_j (3×3): v_stance = R v_swing."""
        return ca.mtimes(self._rotation_base_in_stance, self.legs.sole_pose[self.swing].rotation)

    @cached_property
    def position_torso_in_stance(self) -> ca.SX:
        """Origin of the base link (torso) frame in S_j (3×1) [m]."""
        return self._in_stance(self.legs.base_pose.position)

    @cached_property
    def rotation_torso_to_stance(self) -> ca.SX:
        """Rotation of the base link (torso) frame in S_j (3×3)."""
        return ca.mtimes(self._rotation_base_in_stance, self.legs.base_pose.rotation)

    @cached_property
    def task_in_stance(self) -> ca.SX:
        """x = [p_com, p_swing, rpy_torso, rpy_swing] in S_j (12×1) [m, rad]."""
        return ca.vertcat(
            self.position_com_in_stance,
            self.position_swing_in_stance,
            rpy_of_rotation(self.rotation_torso_to_stance),
            rpy_of_rotation(self.rotation_swing_to_stance),
        )

    def _sign(self, joint: int, chain: frozenset[int]) -> int:
        """+1 if `joint` moves a target below it, −1 if it moves the stance sole, 0 if both or neither."""
        return int(joint in chain) - int(joint in self.legs.sole_chain[self.stance])

    @cached_property
    def jacobian_task_in_stance(self) -> ca.SX:
        """Geometric task Jacobian in S_j (12×12): [∂p_com/∂q; ∂p_swing/∂q; ω_torso; ω_swing] per q̇_leg."""
        legs = self.legs
        swing_chain = legs.sole_chain[self.swing]
        swing_origin = legs.sole_pose[self.swing].position
        total = legs.total_mass_kg
        columns = []
        for k in legs.leg_joint_ids:
            axis = legs.joint_axis_in_base[k]
            origin = legs.joint_pose_in_base[k].position
            if axis is None:  # the universe has no axis; leg joints always do
                raise KinematicsError("a leg joint without an axis")
            # CoM: Σ_i s_ik m_i (c_i − o_k), s_ik = [k above body i] − [k on the stance chain].
            moment = legs.subtree_moment[k] - legs.subtree_mass_kg[k] * origin
            if k in legs.sole_chain[self.stance]:
                moment = moment - (legs.moment_in_base - total * origin)
            column_com = ca.cross(axis, moment) / total
            s_swing = self._sign(k, swing_chain)
            s_torso = self._sign(k, legs.base_chain)
            column = ca.vertcat(
                column_com,
                s_swing * ca.cross(axis, swing_origin - origin),
                s_torso * axis,
                s_swing * axis,
            )
            columns.append(column)
        jacobian_in_base = ca.horzcat(*columns)
        rotation = self._rotation_base_in_stance
        return ca.vertcat(*(ca.mtimes(rotation, jacobian_in_base[3 * b : 3 * b + 3, :]) for b in range(4)))

    @cached_property
    def gravity_torque(self) -> tuple[ca.SX, ca.SX]:
        """(τ_leg (12×1), τ_other (n_other×1)) [N·m] holding the robot on foot j: ∂V/∂q."""
        gravity = ca.DM(self.legs.gravity_in_world_m_s2)
        potential = -self.legs.total_mass_kg * ca.dot(gravity, self.position_com_in_stance)
        return ca.gradient(potential, self.legs.q_leg), ca.gradient(potential, self.legs.q_other)

    # ---- casadi Functions -----------------------------------------------------------------
    @cached_property
    def task_function(self) -> ca.Function:
        """(q_leg, q_other) → (task_in_stance (12), rotation_torso_to_stance (3×3), rotation_swing_to_stance (3×3))."""
        return self._function(
            "task",
            {
                "task_in_stance": self.task_in_stance,
                "rotation_torso_to_stance": self.rotation_torso_to_stance,
                "rotation_swing_to_stance": self.rotation_swing_to_stance,
            },
        )

    @cached_property
    def jacobian_function(self) -> ca.Function:
        """(q_leg, q_other) → jacobian_task_in_stance (12×12), geometric (see the module docstring)."""
        return self._function("jacobian", {"jacobian_task_in_stance": self.jacobian_task_in_stance})

    @cached_property
    def task_and_jacobian_function(self) -> ca.Function:
        """`task_function`'s outputs plus jacobian_task_in_stance (12×12), in one graph (for the CLIK)."""
        return self._function(
            "task_and_jacobian",
            {
                "task_in_stance": self.task_in_stance,
                "rotation_torso_to_stance": self.rotation_torso_to_stance,
                "rotation_swing_to_stance": self.rotation_swing_to_stance,
                "jacobian_task_in_stance": self.jacobian_task_in_stance,
            },
        )

    @cached_property
    def com_function(self) -> ca.Function:
        """(q_leg, q_other) → position_com_in_stance (3) [m], the whole-body CoM."""
        return self._function("com", {"position_com_in_stance": self.position_com_in_stance})

    @cached_property
    def corners_function(self) -> ca.Function:
        """(q_leg, q_other) → (corners_stance_in_stance (4×3), corners_swing_in_stance (4×3)) [m].

        Rows are the contact corners in `robot.contact_corners_in_sole_m(side)` order; the stance
        ones are constant (S_j is the stance sole frame).
        """
        robot = self.legs.robot
        stance = ca.SX(ca.DM(robot.contact_corners_in_sole_m(self.stance)))
        corners = ca.DM(robot.contact_corners_in_sole_m(self.swing).T)
        swing = ca.mtimes(self.rotation_swing_to_stance, corners) + ca.repmat(
            self.position_swing_in_stance, 1, 4
        )
        return self._function(
            "corners", {"corners_stance_in_stance": stance, "corners_swing_in_stance": swing.T}
        )

    @cached_property
    def placements_function(self) -> ca.Function:
        """(q_leg, q_other) → position [m] and rotation of the torso and the swing sole in S_j.

        Outputs position_torso_in_stance (3), rotation_torso_to_stance (3×3), position_swing_in_stance
        (3), rotation_swing_to_stance (3×3); the stance sole is the identity by definition.
        """
        return self._function(
            "placements",
            {
                "position_torso_in_stance": self.position_torso_in_stance,
                "rotation_torso_to_stance": self.rotation_torso_to_stance,
                "position_swing_in_stance": self.position_swing_in_stance,
                "rotation_swing_to_stance": self.rotation_swing_to_stance,
            },
        )

    @cached_property
    def gravity_function(self) -> ca.Function:
        """(q_leg, q_other) → (torque_gravity_leg (12), torque_gravity_other (n_other)) [N·m], G_j(q)."""
        leg, other = self.gravity_torque
        return self._function("gravity", {"torque_gravity_leg": leg, "torque_gravity_other": other})


def leg_kinematics(robot: Robot) -> LegKinematics:
    """The `LegKinematics` of `robot`, built once per robot object and then reused."""
    return per_robot(robot, LegKinematics)


def evaluate_batch(function: ca.Function, *inputs: Any) -> tuple[np.ndarray, ...]:
    """Evaluate `function` on N configurations in one call with `function.map(N)`.

    Each input is (N, n_in), one row per sample, or (n_in,), the same for every sample; at least
    one input must be 2-D. Returns one array per output, shaped (N, rows) for column outputs and
    (N, rows, cols) for matrix outputs.
    The mapped function reads and writes numpy memory directly (`Function.buffer`), so the cost
    per sample is the evaluation itself, not the ~20 µs conversion of a Python call.
    """
    if len(inputs) != function.n_in():
        raise ValueError(f"{function.name()} takes {function.n_in()} inputs, got {len(inputs)}")
    arrays = [np.asarray(x, dtype=float) for x in inputs]
    counts = {a.shape[0] for a in arrays if a.ndim == 2}
    if len(counts) != 1:
        raise ValueError(
            f"expected 2-D (N, n) inputs with one common N, got shapes {[a.shape for a in arrays]}"
        )
    (n,) = counts
    arguments = []
    for i, array in enumerate(arrays):
        size = function.size1_in(i)
        if array.ndim not in (1, 2) or array.shape[-1] != size or function.size2_in(i) != 1:
            raise ValueError(
                f"{function.name()} input {function.name_in(i)}: expected ({size},) or (N, {size}), got {array.shape}"
            )
        # Row-major (N, size) memory is the column-major size×N matrix the mapped function reads.
        arguments.append(np.ascontiguousarray(np.broadcast_to(array, (n, size))))
    results = [np.zeros((n, function.size2_out(i), function.size1_out(i))) for i in range(function.n_out())]
    if n > 0:
        mapped = function.map(n)
        if not all(mapped.sparsity_out(i).is_dense() for i in range(mapped.n_out())):
            symbols = [ca.MX.sym(mapped.name_in(i), mapped.sparsity_in(i)) for i in range(mapped.n_in())]
            mapped = ca.Function(
                f"{function.name()}_dense", symbols, [ca.densify(r) for r in mapped.call(symbols)]
            )
        buffer, evaluate = mapped.buffer()
        binder: Any = buffer  # the stubs ask for a byte count the binding takes from the memoryview
        for i, argument in enumerate(arguments):
            binder.set_arg(i, argument.data)
        for i, result in enumerate(results):
            binder.set_res(i, result.data)
        evaluate()
        if buffer.ret() != 0:
            raise RuntimeError(f"evaluating {function.name()} failed (code {buffer.ret()})")
    # Each sample's block is column-major (cols, rows) in memory: transpose to (rows, cols).
    return tuple(r[:, 0, :] if r.shape[1] == 1 else r.transpose(0, 2, 1) for r in results)
