"""The balance loop on board: the player calls `tick` each control period after reading the table row.

It checks the sensors the stabilizer reads (a corner force that is not finite, negative or beyond
`max_sensor_force_N`, or a gyro/accelerometer value that is not finite or a rate beyond
`max_tilt_rate_rad_s`, is a fault: the corrections fade out over `fault_fade_s` and stay off, the
gains return to robot.yaml's stiff ones, with a latched warning), updates the attitude estimator and
the measured kinematics, runs `controllers.stabilizer`, and writes the corrections into the row's
q_d (each sole's offset through its leg's Jacobian) and feed-forward torque (the ankle torques, the
stabilizer's change of the load split as leg force, `controllers.load_transfer`, and the joints'
Coulomb friction along the planned motion; the table's feed-forward has the viscous part).

While it runs, the leg joints play with compliant gains, kp = I ω², kd = 2 ζ I ω with I = 1/(M⁻¹)_ii
of the leg hanging from the torso (`compliant_gains`): low enough that the loop stays stable with
several milliseconds of delay, which needs the inverse-dynamics feed-forward of the table.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from controllers.load_transfer import LoadTransfer, leg_torque_of_sole_force_Nm
from controllers.stabilizer import GRAVITY_M_S2, PlanRow, Stabilizer, StabilizerGains
from runtime.backend import RobotState
from runtime.balance.estimation import AttitudeEstimator, ContactDetector
from runtime.balance.kinematics import MeasuredKinematics, rotation_of_tilt
from runtime.balance.plan import BalancePlan
from runtime.balance.stuck_sensors import StuckSensors
from runtime.errors import ConfigurationError, InputError
from runtime.joint_control import GravitySource
from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from runtime.robot.stabilizer_config import StabilizerConfig
from runtime.table import JointTable

SWING_RAMP = 0.2
"""Share of a swing over which the stance-relative correction of the swinging foot comes in."""
SWING_FADE_S = 0.3
"""Time over which it fades out after touchdown [s]."""
FRICTION_SPEED_RAD_S = 0.05
"""Planned joint speed at which the Coulomb friction feed-forward reaches 76 % (tanh(1)) [rad/s]."""


def leg_inertia_kgm2(robot: Robot) -> np.ndarray:
    """(nq,) 1/(M⁻¹)_ii of each joint, the legs hanging from the fixed torso at the standing posture,
    armature included [kg·m²]: the smallest inertia a leg joint moves (a swinging leg)."""
    model = robot.pinocchio_fixed_base
    data = model.createData()
    mass = pin.crba(model, data, robot.to_pinocchio(robot.q_standing_rad))
    mass = np.triu(mass) + np.triu(mass, 1).T
    index = np.array([model.joints[model.getJointId(n)].idx_v for n in robot.joint_names])
    mass = mass[np.ix_(index, index)] + np.diag(robot.armature_kgm2)
    return 1.0 / np.diag(np.linalg.inv(mass))


def compliant_gains(robot: Robot, config: StabilizerConfig) -> tuple[np.ndarray, np.ndarray]:
    """(kp [N·m/rad], kd [N·m·s/rad]) in robot order: the compliant rule on the leg joints,
    robot.yaml's gains on the others."""
    inertia = leg_inertia_kgm2(robot)
    omega, zeta = config.joint_bandwidth_rad_s, config.joint_damping_ratio
    kp, kd = robot.kp_Nm_per_rad.copy(), robot.kd_Nms_per_rad.copy()
    legs = [robot.joint_index(name) for name in robot.leg_joint_names]
    kp[legs] = inertia[legs] * omega**2
    kd[legs] = 2.0 * zeta * inertia[legs] * omega
    return kp, kd


def stabilizer_gains(robot: Robot, config: StabilizerConfig) -> StabilizerGains:
    """The controller's gains: `config` plus the model's mass and sole size."""
    corners = robot.contact_corners_in_sole_m(SIDES[0])
    half = (corners.max(axis=0) - corners.min(axis=0)) / 2
    return StabilizerGains(
        mass_kg=float(pin.computeTotalMass(robot.pinocchio_floating_base)),
        sole_half_size_m=(float(half[0]), float(half[1])),
        contact_force_N=config.liftoff_force_N,
        **{name: getattr(config, name) for name in _FROM_CONFIG},
    )


_FROM_CONFIG = tuple(
    name
    for name in StabilizerGains.__dataclass_fields__
    if name in StabilizerConfig.model_fields and name != "contact_force_N"
)


class BalanceLoop:
    """Sensor checks, estimation and the stabilizer for one robot; `start` before each run."""

    def __init__(self, robot: Robot, config: StabilizerConfig, period_s: float):
        self.robot = robot
        self.config = config
        self.period_s = period_s
        self.stabilizer = Stabilizer(stabilizer_gains(robot, config), period_s)
        self.load_transfer = LoadTransfer(config.load_force_gain, config.load_force_time_constant_s, period_s)
        self._leg_torque = np.zeros(6)
        self._sole_force = np.zeros(3)
        self.estimator = AttitudeEstimator(config.attitude_kp_rad_s, config.attitude_ki_rad_s2)
        self.contacts = ContactDetector(config.touchdown_force_N, config.liftoff_force_N)
        self.stuck = StuckSensors(period_s, config.liftoff_force_N)
        self.kinematics = MeasuredKinematics(robot)
        self.planned_kinematics = MeasuredKinematics(robot)
        self._swing_twist = np.zeros((2, 6))
        """Each foot's last correction keeping it where planned relative to the stance sole."""
        self._swing_hold = np.zeros(2)
        self.compliant_kp, self.compliant_kd = compliant_gains(robot, config)
        self.stiff_kp, self.stiff_kd = robot.kp_Nm_per_rad.copy(), robot.kd_Nms_per_rad.copy()
        self.kp, self.kd = self.compliant_kp.copy(), self.compliant_kd.copy()
        self._legs = [np.array([robot.joint_index(n) for n in robot.leg_joints(side)]) for side in SIDES]
        self._ankles = [
            (
                robot.joint_index(robot.leg_joint(side, "ankle_pitch")),
                robot.joint_index(robot.leg_joint(side, "ankle_roll")),
            )
            for side in SIDES
        ]
        self.delta_q_rad = np.zeros(robot.nq)
        self.delta_tau_Nm = np.zeros(robot.nq)
        self.warnings: list[str] = []
        self.plan: BalancePlan | None = None
        self.faulted = False
        self.fade = 1.0
        """Share of the corrections (and of the compliant gains) applied, 1 → 0 after a fault."""
        self._com = np.zeros((2, 3))
        self._rate = np.zeros((2, 2))
        self._yaw = np.zeros(2)
        self._right_from_left = np.zeros(2)
        self._force = np.zeros(2)
        self._twist = np.zeros(6)
        self._relative = np.zeros(3)
        self._relative_rate = np.zeros(3)
        self._table = 0

    @classmethod
    def of(cls, robot: Robot) -> BalanceLoop:
        """The balance loop of `robot` from its robot.yaml; InputError if it has no `stabilizer` section."""
        config = robot.stabilizer
        if config is None:
            raise InputError.single(
                robot.folder / "robot.yaml",
                "no stabilizer section: this robot plays open loop only (--no-stabilizer)",
                field="stabilizer",
            )
        return cls(robot, config, robot.control_period_s)

    def start(self, tables: list[JointTable], ramp_rows: int, state: RobotState) -> None:
        """Prepare a run of `tables` (the player's reference has `ramp_rows` rows before them).

        Raises `ConfigurationError` for a table without the inverse dynamics (`check_playable`)."""
        check_playable(self.robot, tables)
        self.plan = BalancePlan.of(tables, ramp_rows, self.period_s)
        self.stabilizer.reset()
        self.load_transfer.reset()
        self.estimator.reset(state.quat_torso_to_world_wxyz)
        self.contacts.reset()
        self.stuck.reset()
        self.delta_q_rad[:] = 0.0
        self.delta_tau_Nm[:] = 0.0
        self._swing_twist[:] = 0.0
        self._swing_hold[:] = 0.0
        self.faulted = False
        self.fade = 1.0
        self.kp[:], self.kd[:] = self.compliant_kp, self.compliant_kd

    def tick(self, k: int, state: RobotState, q_d: np.ndarray, qd_d: np.ndarray, tau_Nm: np.ndarray) -> None:
        """Correct the row's `q_d` [rad] and feed-forward `tau_Nm` [N·m] (copies, robot order) in
        place; `qd_d` is the row's q̇_d [rad/s] (for the joint friction feed-forward)."""
        plan = self.plan
        if plan is None:
            raise RuntimeError("BalanceLoop.tick before start")
        if not self.faulted:
            problem = self._sensor_fault(state)
            if problem is not None:
                self.faulted = True
                self.warnings.append(f"t = {state.time_s:.3f} s: {problem}; stabilizer off (open loop)")
        if self.faulted:
            self._fade_out(q_d, tau_Nm)
            return
        self._measure(plan, k, state)
        row = plan.frame_yaw_rad[k] - (plan.frame_yaw_rad[k - 1] if k else 0.0)
        if row != 0.0:
            self.stabilizer.rotate_offsets(float(row))
        stabilizer = self.stabilizer
        stabilizer.update(
            self._com,
            self._rate,
            self._yaw,
            self._right_from_left,
            self._force,
            (self.contacts.in_contact[0], self.contacts.in_contact[1]),
            _row(plan, k),
        )
        self.load_transfer.update(
            float(plan.right_share[k]),
            stabilizer.wanted_right_share,
            stabilizer.gains.mass_kg * GRAVITY_M_S2,
            stabilizer.both_down,
        )
        self._corrections(plan, k, q_d, qd_d)
        q_d += self.delta_q_rad
        tau_Nm += self.delta_tau_Nm

    def _measure(self, plan: BalancePlan, k: int, state: RobotState) -> None:
        """Attitude, kinematics and forces of this period into the stabilizer's inputs."""
        estimator = self.estimator
        accel = plan.com_accel_in_world_m_s2[k]
        estimator.update(
            state.gyro_rad_s,
            state.accel_m_s2,
            self.period_s,
            (float(accel[0]), float(accel[1]), float(accel[2])),
        )
        tilt = rotation_of_tilt(estimator.roll_rad, estimator.pitch_rad)
        self.tilt = tilt
        kin = self.kinematics
        kin.update(state.q_rad, state.qd_rad_s)
        wx, wy, wz = state.gyro_rad_s.tolist()
        com, relative, rate = kin.position_com_in_base_m, self._relative, self._relative_rate
        for j, leg in enumerate(kin.legs):
            np.subtract(com, leg.position_sole_in_base_m, out=relative)
            rx, ry, rz = relative.tolist()
            vx, vy, vz = (kin.velocity_com_in_base_m_s - leg.velocity_sole_in_base_m_s).tolist()
            # ω × r: the torso's rotation moves the CoM over the sole
            rate[:] = (vx + wy * rz - wz * ry, vy + wz * rx - wx * rz, vz + wx * ry - wy * rx)
            lx, ly, lz = (tilt @ relative).tolist()
            ux, uy, _ = (tilt @ rate).tolist()
            hx, hy = (tilt[:2] @ leg.rotation_sole_to_base[:, 0]).tolist()  # the sole's x axis, level
            yaw = math.atan2(hy, hx)
            c, s = math.cos(yaw), math.sin(yaw)
            self._yaw[j] = yaw
            self._com[j] = (c * lx + s * ly, -s * lx + c * ly, lz)
            self._rate[j] = (c * ux + s * uy, -s * ux + c * uy)
        self._right_from_left[:] = (
            tilt @ (kin.legs[1].position_sole_in_base_m - kin.legs[0].position_sole_in_base_m)
        )[:2]
        forces = state.foot_force_N.tolist()
        for j in range(2):
            self._force[j] = forces[4 * j] + forces[4 * j + 1] + forces[4 * j + 2] + forces[4 * j + 3]
            self.contacts.update(j, self._force[j])

    def _corrections(self, plan: BalancePlan, k: int, q_d: np.ndarray, qd_d: np.ndarray) -> None:
        """Each sole's offset through its leg's Jacobian into Δq; the ankle torques and the joint
        friction along the planned motion into Δτ."""
        stabilizer = self.stabilizer
        robot = self.robot
        np.tanh(qd_d / FRICTION_SPEED_RAD_S, out=self.delta_tau_Nm)
        self.delta_tau_Nm *= robot.friction_Nm
        turn = self._yaw[0] - float(plan.sole_yaw_rad[k, 0])
        c, s = math.cos(turn), math.sin(turn)
        twist = self._twist
        self._swing_corrections(plan, k, q_d)
        for j, leg in enumerate(self.kinematics.legs):
            x, y, z = stabilizer.sole_offset_m[j]
            level = np.array([c * x - s * y, s * x + c * y, z])
            twist[:3] = self.tilt.T @ level
            twist[3:] = 0.0
            twist += self._swing_twist[j] * self._swing_hold[j]
            self.delta_q_rad[self._legs[j]] = np.linalg.solve(leg.jacobian_sole_in_base, twist)
            self._sole_force[:] = self.tilt[2] * float(self.load_transfer.change_N[j])  # level z in B
            self.delta_tau_Nm[self._legs[j]] += leg_torque_of_sole_force_Nm(
                leg.jacobian_sole_in_base, self._sole_force, self._leg_torque
            )
            pitch, roll = self._ankles[j]
            self.delta_tau_Nm[pitch] += stabilizer.ankle_torque_Nm[j, 0]
            self.delta_tau_Nm[roll] += stabilizer.ankle_torque_Nm[j, 1]

    def _swing_corrections(self, plan: BalancePlan, k: int, q_d: np.ndarray) -> None:
        """A swinging foot's pose relative to the stance sole as planned, whatever the stance leg's
        joints do (the stabilizer leans the body over the stance ankle): T_swing = T_stance,measured
        T_stance,planned⁻¹ T_swing,planned in B, ramped in over the first part of the swing and held,
        fading, after touchdown."""
        contact = plan.contact[k]
        progress = plan.swing_progress[k]
        planned_poses = False
        for j in range(2):
            stance = 1 - j
            if not contact[j] and contact[stance] and not self.stabilizer.landed[j]:
                if not planned_poses:  # the planned posture's soles, only while a foot swings
                    self.planned_kinematics.update_poses(q_d)
                    planned_poses = True
                measured = self.kinematics.legs[stance]
                planned = self.planned_kinematics.legs[stance]
                swing = self.planned_kinematics.legs[j]
                turn = measured.rotation_sole_to_base @ planned.rotation_sole_to_base.T
                position = measured.position_sole_in_base_m + turn @ (
                    swing.position_sole_in_base_m - planned.position_sole_in_base_m
                )
                self._swing_twist[j, :3] = position - swing.position_sole_in_base_m
                self._swing_twist[j, 3:] = 0.5 * np.array(
                    [turn[2, 1] - turn[1, 2], turn[0, 2] - turn[2, 0], turn[1, 0] - turn[0, 1]]
                )
                self._swing_hold[j] = min(1.0, float(progress[j]) / SWING_RAMP)
            else:
                self._swing_hold[j] = max(0.0, self._swing_hold[j] - self.period_s / SWING_FADE_S)

    def _fade_out(self, q_d: np.ndarray, tau_Nm: np.ndarray) -> None:
        """After a fault: the last corrections and the compliant gains fade to open-loop playback."""
        self.fade = max(0.0, self.fade - self.period_s / self.config.fault_fade_s)
        q_d += self.fade * self.delta_q_rad
        tau_Nm += self.fade * self.delta_tau_Nm
        np.add(self.fade * self.compliant_kp, (1.0 - self.fade) * self.stiff_kp, out=self.kp)
        np.add(self.fade * self.compliant_kd, (1.0 - self.fade) * self.stiff_kd, out=self.kd)

    def _sensor_fault(self, state: RobotState) -> str | None:
        """What is wrong with the sensors the stabilizer reads, or None: a reading out of range (one
        vectorised check per sensor in the usual case, the readings walked one by one only to name a
        fault), else one stuck for too long (`StuckSensors`)."""
        limit = self.config.max_sensor_force_N
        forces, rate = state.foot_force_N, self.config.max_tilt_rate_rad_s
        if (  # NaN fails every comparison, so these also catch non-finite readings
            forces.min() >= 0.0
            and forces.max() <= limit
            and np.abs(state.gyro_rad_s).max() <= rate
            and np.isfinite(state.accel_m_s2).all()
            and np.isfinite(state.q_rad).all()
        ):
            return self.stuck.check(state)
        for index, value in enumerate(state.foot_force_N):
            f = float(value)
            if not math.isfinite(f) or f < 0.0 or f > limit:
                side = SIDES[index // 4]
                return f"{side} foot force sensor {index % 4} reads {f:.6g} N (expected 0 to {limit:g})"
        for value in state.gyro_rad_s:
            if not abs(float(value)) <= rate:
                return f"IMU gyro reads {float(value):.6g} rad/s (expected within ±{rate:g})"
        for value in state.accel_m_s2:
            if not math.isfinite(float(value)):
                return f"IMU accelerometer reads {float(value)}"
        for value in state.q_rad:
            if not math.isfinite(float(value)):
                return f"a joint angle reads {float(value)}"
        return self.stuck.check(state)


def unplayable(
    robot: Robot, tables: list[JointTable], source: GravitySource = GravitySource.TABLE
) -> str | None:
    """Why the stabilizer cannot play `tables` on `robot` with the feed-forward from `source`, or None:
    it needs robot.yaml's `stabilizer` section, the table's inverse dynamics for its compliant gains
    and the per-sole contact forces and centres of pressure for its plan (format version 2)."""
    if robot.stabilizer is None:
        return f"robot '{robot.name}' has no stabilizer section in its robot.yaml"
    if source not in (GravitySource.TABLE, GravitySource.INVERSE_DYNAMICS):
        return (
            f"the stabilizer plays with the table's inverse dynamics, not the '{source.value}' feed-forward"
        )
    for table in tables:
        if not table.has_inverse_dynamics:
            return (
                f"table '{table.metadata.get('gait')}' is format version {table.format_version}: the stabilizer "
                "needs its inverse dynamics and planned contact forces (version 2); export it again"
            )
    return None


def check_playable(
    robot: Robot, tables: list[JointTable], source: GravitySource = GravitySource.TABLE
) -> None:
    """Raise `ConfigurationError` with `unplayable`'s reason when there is one."""
    reason = unplayable(robot, tables, source)
    if reason is not None:
        raise ConfigurationError(f"{reason} (or play open loop: --no-stabilizer)")


def _row(plan: BalancePlan, k: int) -> PlanRow:
    return PlanRow(
        plan.contact[k],
        plan.com_in_sole_m[k],
        plan.com_rate_in_sole_m_s[k],
        float(plan.right_share[k]),
        plan.cop_in_sole_m[k],
        plan.sole_position_m[k],
        plan.sole_yaw_rad[k],
        plan.time_to_touchdown_s[k],
        plan.landing_position_m[k],
        plan.swing_progress[k],
    )
