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

A period is one compiled call (`tick`) on the loop's preallocated buffers (`runtime.balance.buffers`):
`work` (a block per part), `joints` (per-joint rows: gains, friction, corrections), the kinematic
`tree` and the packed plan; the corrections are `runtime.balance.corrections`. Python runs only when
a fault is found, to word its warning.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from controllers import stabilizer as law
from controllers.compiled import compiled
from controllers.load_transfer import (
    LoadTransfer,
    update_load_transfer,
)
from controllers.stabilizer import ROW, StabilizerGains
from controllers.torque_observer import SCALE as TORQUE_SCALE_SCALE
from controllers.torque_observer import TorqueScaleObserver, scale_command, update_torque_scale
from runtime.backend import RobotState
from runtime.balance import kinematics as kin
from runtime.balance.buffers import (
    ANKLE,
    ATTITUDE_AT,
    ATTITUDE_END,
    COMPLIANT_KD,
    COMPLIANT_KP,
    CONTACT_ESTIMATE_AT,
    CONTACT_ESTIMATE_END,
    CONTACTS_AT,
    CONTACTS_END,
    DELTA_Q,
    DELTA_TAU,
    FADE,
    FAULT_AT,
    FAULT_FADE,
    FAULTED,
    FRICTION,
    GAINS_AT,
    GAINS_END,
    JOINT_ROWS,
    KD,
    KINEMATICS_AT,
    KINEMATICS_END,
    KP,
    LEG,
    LEG_TORQUE,
    LOAD_TRANSFER_AT,
    LOAD_TRANSFER_END,
    LOOP_AT,
    LOOP_END,
    MAX_FORCE,
    MAX_RATE,
    MEASURED_AT,
    MEASURED_END,
    PERIOD,
    PLANNED_AT,
    PLANNED_END,
    SOLE_TILT_AT,
    SOLE_TILT_END,
    SOLVE,
    STATE_AT,
    STATE_END,
    STIFF_KD,
    STIFF_KP,
    STUCK_AT,
    STUCK_END,
    SWING_HOLD,
    SWING_TWIST,
    TILT,
    TORQUE_LIMIT,
    TORQUE_SCALE_AT,
    TORQUE_SCALE_END,
    TWIST,
    WORK,
)
from runtime.balance.contact_estimate import (
    BLEND,
    MARGIN,
    TOUCHDOWN,
    USED,
    reset_contact_estimate,
    stand_in_for_blind_sensors,
    update_load_estimate,
)
from runtime.balance.corrections import corrections, solve6
from runtime.balance.estimation import (
    AttitudeEstimator,
    ContactDetector,
    update_attitude,
    update_contact,
)
from runtime.balance.estimation import pitch_rad as estimated_pitch_rad
from runtime.balance.estimation import roll_rad as estimated_roll_rad
from runtime.balance.kinematics import kinematic_tree, measure
from runtime.balance.plan import BalancePlan
from runtime.balance.sole_tilt import BLEND as SOLE_TILT_BLEND
from runtime.balance.sole_tilt import DEADBAND as SOLE_TILT_DEADBAND
from runtime.balance.sole_tilt import LIMIT as SOLE_TILT_LIMIT
from runtime.balance.sole_tilt import reset_sole_tilt, update_sole_tilt
from runtime.balance.stuck_sensors import StuckSensors, check_stuck, stuck_message
from runtime.errors import ConfigurationError, InputError
from runtime.joint_control import GravitySource
from runtime.robot.model import Robot
from runtime.robot.side import SIDES
from runtime.robot.stabilizer_config import StabilizerConfig
from runtime.table import JointTable

RANGE_FAULT = 1
"""`tick`'s answer for a reading out of range; STUCK_FAULT + i for stuck sensor i (`check_stuck`)."""
STUCK_FAULT = 2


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
    """Sensor checks, estimation and the stabilizer for one robot; `start` before each run, then the
    player's compiled command runs `tick` on the buffers each period."""

    def __init__(self, robot: Robot, config: StabilizerConfig, period_s: float):
        self.robot = robot
        self.config = config
        self.period_s = period_s
        self.gains = stabilizer_gains(robot, config)
        work = np.zeros(WORK.size)
        self.work = work
        work[GAINS_AT:GAINS_END] = self.gains.block(period_s)
        self.state = work[STATE_AT:STATE_END]
        """The stabilizer's state (`controllers.stabilizer.STATE`)."""
        self.estimator = AttitudeEstimator(
            config.attitude_kp_rad_s, config.attitude_ki_rad_s2, block=work[ATTITUDE_AT:ATTITUDE_END]
        )
        self.contacts = ContactDetector(
            config.touchdown_force_N, config.liftoff_force_N, block=work[CONTACTS_AT:CONTACTS_END]
        )
        self.stuck = StuckSensors(period_s, config.liftoff_force_N, block=work[STUCK_AT:STUCK_END])
        self.load_transfer = LoadTransfer(
            config.load_force_gain,
            config.load_force_time_constant_s,
            period_s,
            block=work[LOAD_TRANSFER_AT:LOAD_TRANSFER_END],
        )
        self.torque_scale = TorqueScaleObserver(
            config.torque_scale_time_constant_s,
            config.torque_scale_range,
            config.torque_scale_hold_dcm_error_m,
            period_s,
            block=work[TORQUE_SCALE_AT:TORQUE_SCALE_END],
        )
        self.contact_estimate = work[CONTACT_ESTIMATE_AT:CONTACT_ESTIMATE_END]
        """Each foot's load from its leg's joint torques (`runtime.balance.contact_estimate`)."""
        self.contact_estimate[BLEND] = min(1.0, period_s / config.load_estimate_time_constant_s)
        self.contact_estimate[MARGIN] = config.blind_load_margin_N
        self.contact_estimate[TOUCHDOWN] = config.touchdown_force_N
        self.sole_tilt = work[SOLE_TILT_AT:SOLE_TILT_END]
        """Each loaded sole's tilt taken into its leg (`runtime.balance.sole_tilt`)."""
        self.sole_tilt[SOLE_TILT_BLEND] = min(1.0, period_s / config.sole_tilt_time_constant_s)
        self.sole_tilt[SOLE_TILT_LIMIT] = config.max_sole_tilt_rad
        self.sole_tilt[SOLE_TILT_DEADBAND] = config.sole_tilt_deadband_rad
        self.tree, work[KINEMATICS_AT:KINEMATICS_END] = kinematic_tree(robot)
        work[PLANNED_AT:PLANNED_END] = work[KINEMATICS_AT:KINEMATICS_END]
        loop = work[LOOP_AT:LOOP_END]
        loop[PERIOD], loop[FAULT_FADE] = period_s, config.fault_fade_s
        loop[MAX_FORCE], loop[MAX_RATE] = config.max_sensor_force_N, config.max_tilt_rate_rad_s
        for j, side in enumerate(SIDES):
            loop[LEG + 6 * j : LEG + 6 * j + 6] = [robot.joint_index(n) for n in robot.leg_joints(side)]
            loop[ANKLE + 2 * j] = robot.joint_index(robot.leg_joint(side, "ankle_pitch"))
            loop[ANKLE + 2 * j + 1] = robot.joint_index(robot.leg_joint(side, "ankle_roll"))
        self._loop = loop
        joints = np.zeros((JOINT_ROWS.size, robot.nq))
        self.joints = joints
        joints[COMPLIANT_KP], joints[COMPLIANT_KD] = compliant_gains(robot, config)
        joints[STIFF_KP], joints[STIFF_KD] = robot.kp_Nm_per_rad, robot.kd_Nms_per_rad
        joints[FRICTION] = robot.friction_Nm
        joints[TORQUE_LIMIT] = robot.limits.torque_Nm
        self.compliant_kp, self.compliant_kd = joints[COMPLIANT_KP], joints[COMPLIANT_KD]
        self.stiff_kp, self.stiff_kd = joints[STIFF_KP], joints[STIFF_KD]
        self.kp, self.kd = joints[KP], joints[KD]
        """The gains the player's PD uses this period [N·m/rad], [N·m·s/rad]."""
        self.delta_q_rad, self.delta_tau_Nm = joints[DELTA_Q], joints[DELTA_TAU]
        self.warnings: list[str] = []
        self.plan: BalancePlan | None = None
        self.rows = np.zeros((0, ROW.size))
        """The plan packed for `tick`, one `controllers.stabilizer.ROW` per reference row."""
        self._reset_gains()

    def _reset_gains(self) -> None:
        """The compliant gains, no correction, no fault: how a run starts."""
        self.joints[KP], self.joints[KD] = self.compliant_kp, self.compliant_kd
        self.delta_q_rad[:] = 0.0
        self.delta_tau_Nm[:] = 0.0
        self._loop[FAULTED], self._loop[FADE] = 0.0, 1.0

    @property
    def faulted(self) -> bool:
        """A sensor fault turned the stabilizer off for the rest of the run."""
        return bool(self._loop[FAULTED])

    @property
    def fade(self) -> float:
        """Share of the corrections (and of the compliant gains) applied, 1 → 0 after a fault."""
        return float(self._loop[FADE])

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
        self.rows = self.plan.packed()
        law.reset(self.state)
        self.estimator.reset(state.quat_torso_to_world_wxyz)
        self.contacts.reset()
        self.stuck.reset()
        self.load_transfer.reset()
        self.torque_scale.reset()
        reset_contact_estimate(self.contact_estimate)
        reset_sole_tilt(self.sole_tilt)
        self._loop[SWING_TWIST : SWING_TWIST + 12] = 0.0
        self._loop[SWING_HOLD : SWING_HOLD + 2] = 0.0
        self._reset_gains()

    def note_fault(self, code: int, state: RobotState) -> None:
        """Latch the warning of the fault `tick` answered with `code` (> 0) at `state`."""
        if code == RANGE_FAULT:
            problem = _range_fault(int(self._loop[FAULT_AT]), state, self.config)
        else:
            problem = stuck_message(self.stuck.block, code - STUCK_FAULT)
        self.warnings.append(f"t = {state.time_s:.3f} s: {problem}; stabilizer off (open loop)")


@compiled
def tick(
    work: np.ndarray,
    joints: np.ndarray,
    tree: np.ndarray,
    plan: np.ndarray,
    k: int,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    gyro_rad_s: np.ndarray,
    accel_m_s2: np.ndarray,
    force_N: np.ndarray,
    q_d: np.ndarray,
    qd_d: np.ndarray,
    tau_Nm: np.ndarray,
) -> int:
    """One period: correct the row's `q_d` [rad] and feed-forward `tau_Nm` [N·m] (copies, robot
    order) in place; `qd_d` is the row's q̇_d [rad/s] (for the joint friction feed-forward). Answers
    0, or the code of a fault found this period (`RANGE_FAULT`, `STUCK_FAULT` + sensor)."""
    if k >= plan.shape[0]:
        raise IndexError("balance tick beyond the plan (BalanceLoop.start not called for this run?)")
    loop = work[LOOP_AT:LOOP_END]
    code = 0
    if loop[FAULTED] <= 0.0:
        code = sensor_fault(work, q_rad, gyro_rad_s, accel_m_s2, force_N)
        if code:
            loop[FAULTED] = 1.0
    scale = work[TORQUE_SCALE_AT:TORQUE_SCALE_END]
    if loop[FAULTED] > 0.0:
        fade_out(loop, joints, q_d, tau_Nm)
        theta = 1.0 + loop[FADE] * (1.0 / scale[TORQUE_SCALE_SCALE] - 1.0)
        scale_command(theta, joints[KP], joints[KD], joints[KP], joints[KD], tau_Nm)
        return code
    measure_inputs(work, tree, plan, k, q_rad, qd_rad_s, gyro_rad_s, accel_m_s2, force_N)
    state = work[STATE_AT:STATE_END]
    turned = plan[k, law.PLAN_FRAME_YAW] - (plan[k - 1, law.PLAN_FRAME_YAW] if k else 0.0)
    if turned != 0.0:
        law.rotate_offsets(state, turned)
    law.update(work[GAINS_AT:GAINS_END], state, work[MEASURED_AT:MEASURED_END], plan, k)
    update_load_transfer(
        work[LOAD_TRANSFER_AT:LOAD_TRANSFER_END],
        plan[k, law.PLAN_RIGHT_SHARE],
        state[law.WANTED_RIGHT_SHARE],
        work[GAINS_AT + law.MASS] * law.GRAVITY_M_S2,
        state[law.BOTH_DOWN] > 0.0,
    )
    corrections(work, joints, tree, plan, k, q_d, qd_d)
    q_d += joints[DELTA_Q]
    tau_Nm += joints[DELTA_TAU]
    legs = loop[LEG : LEG + 12]
    compliant_kp, compliant_kd = joints[COMPLIANT_KP], joints[COMPLIANT_KD]
    estimate = update_torque_scale(
        scale,
        legs,
        compliant_kp,
        compliant_kd,
        joints[TORQUE_LIMIT],
        q_d,
        qd_d,
        q_rad,
        qd_rad_s,
        tau_Nm,
        math.hypot(state[law.DCM_ERROR], state[law.DCM_ERROR + 1]),
    )
    estimate_loads(work, joints, plan, k, q_d, qd_d, q_rad, qd_rad_s)
    scale_command(1.0 / estimate, compliant_kp, compliant_kd, joints[KP], joints[KD], tau_Nm)
    return 0


@compiled
def estimate_loads(
    work: np.ndarray,
    joints: np.ndarray,
    plan: np.ndarray,
    k: int,
    q_d: np.ndarray,
    qd_d: np.ndarray,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
) -> None:
    """Each foot's vertical load from what its leg's joints exert beyond the feed-forward this
    period (the PD on the corrected `q_d` [rad], `qd_d` [rad/s] and the corrections' torques;
    `runtime.balance.contact_estimate`), for the next period's measured loads."""
    loop = work[LOOP_AT:LOOP_END]
    block = work[KINEMATICS_AT:KINEMATICS_END]
    t = loop[TILT : TILT + 9]
    weight = work[GAINS_AT + law.MASS] * law.GRAVITY_M_S2
    share = plan[k, law.PLAN_RIGHT_SHARE]
    vertical = loop[TWIST : TWIST + 6]
    extra = loop[LEG_TORQUE : LEG_TORQUE + 6]
    for j in range(2):
        vertical[0], vertical[1], vertical[2] = t[6], t[7], t[8]  # the level vertical in B
        vertical[3] = vertical[4] = vertical[5] = 0.0
        solve6(block[kin.JACOBIAN + 36 * j : kin.JACOBIAN + 36 * j + 36], vertical, loop[SOLVE : SOLVE + 42])
        for r in range(6):
            i = int(loop[LEG + 6 * j + r])
            extra[r] = (
                joints[COMPLIANT_KP, i] * (q_d[i] - q_rad[i])
                + joints[COMPLIANT_KD, i] * (qd_d[i] - qd_rad_s[i])
                + joints[DELTA_TAU, i]
            )
        planned = (share if j == 1 else 1.0 - share) * weight
        update_load_estimate(work[CONTACT_ESTIMATE_AT:CONTACT_ESTIMATE_END], j, vertical, extra, planned)


@compiled
def sensor_fault(
    work: np.ndarray, q_rad: np.ndarray, gyro_rad_s: np.ndarray, accel_m_s2: np.ndarray, force_N: np.ndarray
) -> int:
    """A reading out of range (`RANGE_FAULT`: a corner force not finite, negative or beyond the
    limit, a gyro rate not finite or beyond its limit, an accelerometer or joint reading not
    finite), else a reading stuck for too long (`STUCK_FAULT` + sensor), else 0."""
    loop = work[LOOP_AT:LOOP_END]
    limit, rate = loop[MAX_FORCE], loop[MAX_RATE]
    at = -1
    for i, f in enumerate(force_N):  # NaN fails every comparison, so these also catch non-finite readings
        if at < 0 and not (f >= 0.0 and f <= limit):
            at = i
    for i, w in enumerate(gyro_rad_s):
        if at < 0 and not abs(w) <= rate:
            at = 8 + i
    for i, a in enumerate(accel_m_s2):
        if at < 0 and not math.isfinite(a):
            at = 11 + i
    for i, q in enumerate(q_rad):
        if at < 0 and not math.isfinite(q):
            at = 14 + i
    if at >= 0:
        loop[FAULT_AT] = at
        return RANGE_FAULT
    which = check_stuck(work[STUCK_AT:STUCK_END], gyro_rad_s, accel_m_s2, force_N)
    return 0 if which < 0 else STUCK_FAULT + which


@compiled
def measure_inputs(
    work: np.ndarray,
    tree: np.ndarray,
    plan: np.ndarray,
    k: int,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    gyro_rad_s: np.ndarray,
    accel_m_s2: np.ndarray,
    force_N: np.ndarray,
) -> None:
    """Attitude, kinematics and forces of this period into the stabilizer's `MEASURED` block: the
    CoM relative to each sole levelled by the estimated tilt and turned into the sole's heading."""
    loop = work[LOOP_AT:LOOP_END]
    attitude = work[ATTITUDE_AT:ATTITUDE_END]
    a = law.PLAN_COM_ACCEL
    update_attitude(
        attitude, gyro_rad_s, accel_m_s2, loop[PERIOD], plan[k, a], plan[k, a + 1], plan[k, a + 2]
    )
    roll, pitch = estimated_roll_rad(attitude), estimated_pitch_rad(attitude)
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    t = loop[TILT : TILT + 9]
    t[0], t[1], t[2] = cp, sp * sr, sp * cr
    t[3], t[4], t[5] = 0.0, cr, -sr
    t[6], t[7], t[8] = -sp, cp * sr, cp * cr
    block = work[KINEMATICS_AT:KINEMATICS_END]
    measure(tree, block, q_rad, qd_rad_s)
    m = work[MEASURED_AT:MEASURED_END]
    wx, wy, wz = gyro_rad_s[0], gyro_rad_s[1], gyro_rad_s[2]
    for j in range(2):
        sole = kin.SOLE_POSE + 12 * j
        rx = block[kin.COM] - block[sole + 3]
        ry = block[kin.COM + 1] - block[sole + 7]
        rz = block[kin.COM + 2] - block[sole + 11]
        v = kin.SOLE_VELOCITY + 3 * j
        vx = block[kin.VCOM] - block[v]
        vy = block[kin.VCOM + 1] - block[v + 1]
        vz = block[kin.VCOM + 2] - block[v + 2]
        # ω × r: the torso's rotation moves the CoM over the sole
        ux, uy, uz = vx + wy * rz - wz * ry, vy + wz * rx - wx * rz, vz + wx * ry - wy * rx
        lx, ly, lz = (
            t[0] * rx + t[1] * ry + t[2] * rz,
            t[3] * rx + t[4] * ry + t[5] * rz,
            t[6] * rx + t[7] * ry + t[8] * rz,
        )
        hx, hy = t[0] * ux + t[1] * uy + t[2] * uz, t[3] * ux + t[4] * uy + t[5] * uz
        # the sole's x axis, level
        ax = t[0] * block[sole] + t[1] * block[sole + 4] + t[2] * block[sole + 8]
        ay = t[3] * block[sole] + t[4] * block[sole + 4] + t[5] * block[sole + 8]
        yaw = math.atan2(ay, ax)
        c, s = math.cos(yaw), math.sin(yaw)
        m[law.SOLE_YAW_IN_LEVEL + j] = yaw
        m[law.COM_IN_SOLE + 3 * j] = c * lx + s * ly
        m[law.COM_IN_SOLE + 3 * j + 1] = -s * lx + c * ly
        m[law.COM_IN_SOLE + 3 * j + 2] = lz
        m[law.COM_RATE_IN_SOLE + 2 * j] = c * hx + s * hy
        m[law.COM_RATE_IN_SOLE + 2 * j + 1] = -s * hx + c * hy
    left, right = kin.SOLE_POSE, kin.SOLE_POSE + 12
    dx = block[right + 3] - block[left + 3]
    dy = block[right + 7] - block[left + 7]
    dz = block[right + 11] - block[left + 11]
    m[law.RIGHT_FROM_LEFT] = t[0] * dx + t[1] * dy + t[2] * dz
    m[law.RIGHT_FROM_LEFT + 1] = t[3] * dx + t[4] * dy + t[5] * dz
    contacts = work[CONTACTS_AT:CONTACTS_END]
    for j in range(2):
        f = force_N[4 * j] + force_N[4 * j + 1] + force_N[4 * j + 2] + force_N[4 * j + 3]
        m[law.FORCE + j] = f
        m[law.IN_CONTACT + j] = 1.0 if update_contact(contacts, j, f) else 0.0
    stand_in_for_blind_sensors(
        work[CONTACT_ESTIMATE_AT:CONTACT_ESTIMATE_END],
        m[law.FORCE : law.FORCE + 2],
        m[law.IN_CONTACT : law.IN_CONTACT + 2],
    )
    for j in range(2):
        resting = plan[k, law.PLAN_CONTACT + j] > 0.0 and m[law.IN_CONTACT + j] > 0.0
        on_edge = work[CONTACT_ESTIMATE_AT + USED + j] > 0.0  # its load between the corner sensors
        sole = kin.SOLE_POSE + 12 * j
        update_sole_tilt(work[SOLE_TILT_AT:SOLE_TILT_END], j, resting, on_edge, t, block[sole : sole + 12])


@compiled
def fade_out(loop: np.ndarray, joints: np.ndarray, q_d: np.ndarray, tau_Nm: np.ndarray) -> None:
    """After a fault: the last corrections and the compliant gains fade to open-loop playback."""
    fade = max(0.0, loop[FADE] - loop[PERIOD] / loop[FAULT_FADE])
    loop[FADE] = fade
    for i in range(q_d.size):
        q_d[i] += fade * joints[DELTA_Q, i]
        tau_Nm[i] += fade * joints[DELTA_TAU, i]
        joints[KP, i] = fade * joints[COMPLIANT_KP, i] + (1.0 - fade) * joints[STIFF_KP, i]
        joints[KD, i] = fade * joints[COMPLIANT_KD, i] + (1.0 - fade) * joints[STIFF_KD, i]


def _range_fault(at: int, state: RobotState, config: StabilizerConfig) -> str:
    """The reading `sensor_fault` found out of range (its FAULT_AT), named."""
    if at < 8:
        side, value, limit = SIDES[at // 4], float(state.foot_force_N[at]), config.max_sensor_force_N
        return f"{side} foot force sensor {at % 4} reads {value:.6g} N (expected 0 to {limit:g})"
    if at < 11:
        value, rate = float(state.gyro_rad_s[at - 8]), config.max_tilt_rate_rad_s
        return f"IMU gyro reads {value:.6g} rad/s (expected within ±{rate:g})"
    if at < 14:
        return f"IMU accelerometer reads {float(state.accel_m_s2[at - 11])}"
    return f"a joint angle reads {float(state.q_rad[at - 14])}"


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
