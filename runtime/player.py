"""Play a sequence of joint tables on a backend at the control rate with the paper's controller
(§3.3): τ = K_P (q_d − q) + K_D (q̇_d − q̇) + τ_g, τ_g the table's α G_R(q_d) + (1 − α) G_L(q_d).

A start-up ramp (cosine profile) takes the robot from its measured posture to the first row. Every
command passes the controller guard (non-finite, joint limit, saturation) and the supervisor
(`runtime.safety`); a tripped supervisor sends damping until reset. A run is logged in memory so
that its figures (distance, heading, tracking, torque peaks, slip) and recordings can be made.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from controllers.compiled import Layout, compiled
from controllers.gravity import gravity_torque
from controllers.guard import GUARD_NON_FINITE, guard_torque
from controllers.pd import pd_torque
from runtime.backend import Backend, CommandMode, JointCommand, RobotState
from runtime.balance import buffers as balance_buffers
from runtime.balance import loop as balance_loop
from runtime.balance.loop import BalanceLoop
from runtime.joint_control import GravitySource, feedforward_column, gravity_compensation, safety_guard
from runtime.maths.profile import cosine_profile
from runtime.maths.rotations import tilt_of_quat_wxyz, yaw_of_quat_wxyz
from runtime.robot.model import Robot
from runtime.safety import FALL_TILT_RAD, SafetyEvent, SafetyState, Supervisor
from runtime.table import JointTable

RAMP_S = 1.0
"""Duration of the start-up ramp from the measured posture to the first table row [s]."""
CONTINUE_RAMP_S = 0.1
"""Ramp from the measured posture to the first row when a run continues a previous one [s]."""
JOINT_MOVE_S = 0.5
"""Time to move a pointed joint (the head) to its target [s]."""
SATURATION_RATIO = 0.95
"""A joint is saturated in a sample when |τ sent| reaches this share of its torque limit."""
GROUND_TRUTH_EVERY = 10
"""Ground truth (when the backend has it) is sampled every this many control periods."""


GroundTruth = Callable[[], tuple[np.ndarray, np.ndarray]]
"""A simulation's ground truth: () → (base position [m] (3,), left and right sole positions [m] (2, 3))."""


@dataclass(frozen=True)
class Reference:
    """The concatenated reference of a sequence: one row per control period, robot joint order."""

    q_rad: np.ndarray
    qd_rad_s: np.ndarray
    tau_feedforward_Nm: np.ndarray
    """The tables' feed-forward column chosen by the player's `GravitySource` [N·m]."""
    contact: np.ndarray
    """(n, 2) planned contact of the left and right foot."""
    table_index: np.ndarray
    ramp_rows: int

    @classmethod
    def of(
        cls,
        tables: list[JointTable],
        q_start_rad: np.ndarray,
        period_s: float,
        ramp_s: float = RAMP_S,
        source: GravitySource = GravitySource.TABLE,
    ) -> Reference:
        """The ramp from `q_start_rad` then every table in turn, the feed-forward from `source`'s column."""
        column = [feedforward_column(table, source) for table in tables]
        first = tables[0].arrays
        ramp_rows = round(ramp_s / period_s)
        tau = np.arange(ramp_rows) / ramp_rows
        shape, rate = cosine_profile(tau)
        rate = rate / ramp_s
        delta = first["q_desired_rad"][0] - q_start_rad
        parts_q = [q_start_rad + shape[:, None] * delta]
        parts_qd = [rate[:, None] * delta]
        parts_tau = [np.repeat(first[column[0]][:1], ramp_rows, axis=0)]
        parts_contact = [np.ones((ramp_rows, 2), dtype=bool)]
        parts_index = [np.full(ramp_rows, -1)]
        for index, table in enumerate(tables):
            rows = slice(1 if index else 0, None)  # a joined table starts where the previous ended
            arrays = table.arrays
            parts_q.append(arrays["q_desired_rad"][rows])
            parts_qd.append(arrays["qd_desired_rad_s"][rows])
            parts_tau.append(arrays[column[index]][rows])
            parts_contact.append(np.column_stack([arrays["contact_left"], arrays["contact_right"]])[rows])
            parts_index.append(np.full(len(arrays["time_s"][rows]), index))
        return cls(
            np.vstack(parts_q),
            np.vstack(parts_qd),
            np.vstack(parts_tau),
            np.vstack(parts_contact),
            np.concatenate(parts_index),
            ramp_rows,
        )

    def with_joint_moves(
        self, targets_rad: Mapping[int, float], q_start_rad: np.ndarray, period_s: float, move_s: float
    ) -> Reference:
        """This reference with joints `targets_rad` (robot joint index → angle [rad]) moved from their
        angle in `q_start_rad` to the target along a cosine profile over `move_s` [s], then held: how
        the head is pointed while a table plays."""
        q, qd = self.q_rad.copy(), self.qd_rad_s.copy()
        rows = min(len(q), max(1, round(move_s / period_s)))
        tau = np.arange(1, rows + 1) / rows
        shape, rate = cosine_profile(tau)
        rate = rate / move_s
        for joint, target in targets_rad.items():
            delta = target - q_start_rad[joint]
            q[:rows, joint] = q_start_rad[joint] + shape * delta
            qd[:rows, joint] = rate * delta
            q[rows:, joint], qd[rows:, joint] = target, 0.0
        return Reference(q, qd, self.tau_feedforward_Nm, self.contact, self.table_index, self.ramp_rows)


@dataclass
class RunLog:
    """What happened in each control period (robot joint order)."""

    time_s: np.ndarray
    q_rad: np.ndarray
    qd_rad_s: np.ndarray
    tau_pd_Nm: np.ndarray
    tau_feedforward_Nm: np.ndarray
    tau_sent_Nm: np.ndarray
    foot_force_N: np.ndarray
    quat_torso_wxyz: np.ndarray
    damping: np.ndarray
    fresh: np.ndarray
    ground_truth_rows: list[int] = field(default_factory=list)
    base_position_m: list[np.ndarray] = field(default_factory=list)
    sole_position_m: list[np.ndarray] = field(default_factory=list)
    """(2, 3) left and right sole positions in the world, per ground-truth row."""

    @classmethod
    def empty(cls, n: int, nq: int) -> RunLog:
        def z(*shape: int) -> np.ndarray:
            return np.full(shape, np.nan)

        return cls(
            z(n),
            z(n, nq),
            z(n, nq),
            z(n, nq),
            z(n, nq),
            z(n, nq),
            z(n, 8),
            z(n, 4),
            np.zeros(n, bool),
            np.zeros(n, bool),
        )


@dataclass(frozen=True)
class PlaybackResult:
    """Figures of one run. Lengths [m], angles [rad], ratios of limits."""

    duration_s: float
    wall_time_s: float
    displacement_xy_m: np.ndarray | None
    """Ground truth motion of the middle between the soles, start to end (None without ground truth)."""
    heading_change_rad: float
    tracking_rms_rad: float
    tracking_rms_per_joint_rad: np.ndarray
    torque_peak_ratio: float
    torque_peak_joint: str
    torque_saturation_share: np.ndarray
    """Per joint (robot order): share of the samples at ≥ `SATURATION_RATIO` of its torque limit."""
    fell: bool
    max_slip_m: float | None
    safety_events: list[SafetyEvent]
    log: RunLog
    reference: Reference
    last_state: RobotState
    """The newest state when the run ended: where a following run starts (`Player.play(start=...)`)."""
    balance_warnings: tuple[str, ...] = ()
    """The stabilizer's latched warnings (a sensor fault that turned it off)."""

    @property
    def distance_m(self) -> float | None:
        return None if self.displacement_xy_m is None else float(np.linalg.norm(self.displacement_xy_m))

    @property
    def real_time_factor(self) -> float:
        return self.duration_s / self.wall_time_s


ROWS = Layout()
"""Rows of the tick's per-joint buffer (robot joint order)."""
TORQUE = ROWS.add()
"""The torque to send [N·m]."""
PD = ROWS.add()
FEEDFORWARD = ROWS.add()
"""The feed-forward used: the table's or the online one, as the balance loop corrected it [N·m]."""
TARGET = ROWS.add()
"""The row's q_d as the balance loop corrected it [rad]."""
KP = ROWS.add()
KD = ROWS.add()
LOWER = ROWS.add()
UPPER = ROWS.add()
LIMIT = ROWS.add()
SETTINGS = ROWS.add()
"""Not per joint: the fall tilt [rad] and the feed-forward's source in its first entries."""
FALL_TILT = 0
SOURCE = 1
SOURCE_TABLE, SOURCE_OFF, SOURCE_ONLINE = 0.0, 1.0, 2.0

SENT = 0
"""The command's outcome (`command`'s answer modulo 4): torque to send, or why not."""
NON_FINITE = 1
FALL = 2
BALANCE_FAULT = 4
"""`command`'s answer is the outcome plus this times the balance loop's fault code."""


@dataclass(frozen=True)
class _Buffers:
    """The tick's preallocated arrays, robot joint order: `rows` (ROWS) and views of them."""

    rows: np.ndarray
    torque: np.ndarray
    pd: np.ndarray
    feedforward: np.ndarray
    zero: np.ndarray

    @classmethod
    def of(cls, nq: int) -> _Buffers:
        rows = np.zeros((ROWS.size, nq))
        return cls(rows, rows[TORQUE], rows[PD], rows[FEEDFORWARD], np.zeros(nq))


@compiled
def _feedforward(rows: np.ndarray, reference_q_rad: np.ndarray, reference_tau_Nm: np.ndarray, k: int) -> None:
    """The row's q_d and feed-forward into TARGET and FEEDFORWARD."""
    if k >= reference_q_rad.shape[0]:
        raise IndexError("command beyond the reference")
    rows[TARGET, :] = reference_q_rad[k]
    source = rows[SETTINGS, SOURCE]
    if source == SOURCE_TABLE:
        rows[FEEDFORWARD, :] = reference_tau_Nm[k]
    elif source == SOURCE_OFF:
        rows[FEEDFORWARD, :] = 0.0


@compiled
def _torque(
    rows: np.ndarray,
    qd_d: np.ndarray,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    quat_wxyz: np.ndarray,
    kp: np.ndarray,
    kd: np.ndarray,
) -> int:
    """PD + feed-forward into TORQUE, guarded; SENT, NON_FINITE or FALL (torso tilted beyond the
    fall tilt)."""
    pd_torque(rows[TARGET], qd_d, q_rad, qd_rad_s, kp, kd, rows[PD])
    torque = rows[TORQUE]
    for i in range(torque.size):
        torque[i] = rows[PD, i] + rows[FEEDFORWARD, i]
    status = guard_torque(
        rows[TARGET], q_rad, qd_rad_s, torque, rows[LOWER], rows[UPPER], rows[LIMIT], torque
    )
    if status == GUARD_NON_FINITE:
        return NON_FINITE
    if tilt_of_quat_wxyz(quat_wxyz) > rows[SETTINGS, FALL_TILT]:
        return FALL
    return SENT


@compiled
def command(
    rows: np.ndarray,
    reference_q_rad: np.ndarray,
    reference_qd_rad_s: np.ndarray,
    reference_tau_Nm: np.ndarray,
    k: int,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    quat_wxyz: np.ndarray,
) -> int:
    """Eq. (11) for row k, open loop: the torque into TORQUE; SENT, NON_FINITE or FALL."""
    _feedforward(rows, reference_q_rad, reference_tau_Nm, k)
    return _torque(rows, reference_qd_rad_s[k], q_rad, qd_rad_s, quat_wxyz, rows[KP], rows[KD])


@compiled
def command_online(
    rows: np.ndarray,
    reference_q_rad: np.ndarray,
    reference_qd_rad_s: np.ndarray,
    reference_tau_Nm: np.ndarray,
    k: int,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    quat_wxyz: np.ndarray,
    tree: np.ndarray,
    block: np.ndarray,
    joints: np.ndarray,
) -> int:
    """Eq. (11) for row k, open loop, with τ_g of eq. (13) computed at the row's q_d
    (`controllers.gravity.gravity_torque` on the compensation's buffers); SENT, NON_FINITE or FALL."""
    _feedforward(rows, reference_q_rad, reference_tau_Nm, k)
    gravity_torque(tree, block, joints, rows[TARGET], 0.0, True, rows[FEEDFORWARD])
    return _torque(rows, reference_qd_rad_s[k], q_rad, qd_rad_s, quat_wxyz, rows[KP], rows[KD])


@compiled
def command_balanced(
    rows: np.ndarray,
    reference_q_rad: np.ndarray,
    reference_qd_rad_s: np.ndarray,
    reference_tau_Nm: np.ndarray,
    k: int,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    quat_wxyz: np.ndarray,
    gyro_rad_s: np.ndarray,
    accel_m_s2: np.ndarray,
    force_N: np.ndarray,
    work: np.ndarray,
    joints: np.ndarray,
    tree: np.ndarray,
    plan: np.ndarray,
) -> int:
    """Eq. (11) for row k with the balance loop's corrections and gains (`runtime.balance.loop.tick`
    on its buffers); the outcome plus BALANCE_FAULT times the loop's fault code."""
    _feedforward(rows, reference_q_rad, reference_tau_Nm, k)
    qd_d = reference_qd_rad_s[k]
    fault = balance_loop.tick(
        work,
        joints,
        tree,
        plan,
        k,
        q_rad,
        qd_rad_s,
        gyro_rad_s,
        accel_m_s2,
        force_N,
        rows[TARGET],
        qd_d,
        rows[FEEDFORWARD],
    )
    kp, kd = joints[balance_buffers.KP], joints[balance_buffers.KD]
    return _torque(rows, qd_d, q_rad, qd_rad_s, quat_wxyz, kp, kd) + BALANCE_FAULT * fault


class Player:
    """Runs tables on a backend with PD + a feed-forward, guarded and supervised; with a `BalanceLoop`
    each row is corrected by the stabilizer first (docs/balance.md)."""

    def __init__(
        self,
        robot: Robot,
        backend: Backend,
        gravity: GravitySource = GravitySource.TABLE,
        balance: BalanceLoop | None = None,
    ):
        self.robot = robot
        self.balance = balance
        """The stabilizer (`runtime.balance`): corrects each row and sets the gains; None plays open loop."""
        self.backend = backend
        self.gravity = gravity
        self.gravity_compensation = gravity_compensation(robot) if gravity is GravitySource.ONLINE else None
        self.guard = safety_guard(robot)
        self.supervisor = Supervisor()
        self.fall_tilt_rad = FALL_TILT_RAD
        """Torso tilt beyond which the supervisor trips `FALL` [rad]; a get-up (`runtime.getup`), which
        starts lying, watches its falls itself and sets this to π for its tables."""
        self.kp = robot.kp_Nm_per_rad
        self.kd = robot.kd_Nms_per_rad

    def play(
        self,
        tables: list[JointTable],
        duration_s: float | None = None,
        ground_truth: GroundTruth | None = None,
        each_period: Callable[[int, RobotState], None] | None = None,
        start: RobotState | None = None,
        joint_targets_rad: Mapping[int, float] | None = None,
        stop_when_safe: bool = False,
        ramp_s: float | None = None,
    ) -> PlaybackResult:
        """Play `tables` in order (validated and joined by the caller). `ground_truth()` returns
        (base position, (2, 3) sole positions); `each_period(k, state)` runs before every command (test disturbances, a referee watching the ball).

        Without `start` the backend is reset to the standing posture and a `RAMP_S` ramp leads to the
        first row; with `start` (the last state of a previous run) the robot plays on from where it is,
        with a `CONTINUE_RAMP_S` ramp. `joint_targets_rad` (joint index → angle [rad]) points joints the
        tables do not move, the head, to targets over `JOINT_MOVE_S`. `stop_when_safe` ends the run at
        the supervisor's first safe state (a robustness trial needs no more of it). `ramp_s` sets the
        ramp's duration [s] (a get-up starts from wherever the joints lay)."""
        period = self.backend.period_s
        state, reference = self._start(tables, start, joint_targets_rad, ramp_s)
        if self.balance is not None:
            self.balance.start(tables, reference.ramp_rows, state)
        n = (
            len(reference.q_rad)
            if duration_s is None
            else min(len(reference.q_rad), round(duration_s / period))
        )
        log = RunLog.empty(n, self.robot.nq)
        buffers = self._buffers()
        supervisor = self.supervisor
        last: RobotState = state
        missed = 0
        started = time.perf_counter()
        for k in range(n):
            if stop_when_safe and supervisor.damping:
                n = k
                break
            now = last.time_s + missed * period
            if ground_truth is not None and k % GROUND_TRUTH_EVERY == 0:
                base, soles = ground_truth()
                log.ground_truth_rows.append(k)
                log.base_position_m.append(base)
                log.sole_position_m.append(soles)
            if each_period is not None:
                each_period(k, last)
            mode, gravity = self._command(reference, k, last, now, buffers)
            torque = buffers.torque
            if mode is CommandMode.DAMPING:
                torque[:] = 0.0
            log.time_s[k], log.q_rad[k], log.qd_rad_s[k] = now, last.q_rad, last.qd_rad_s
            log.tau_pd_Nm[k], log.tau_feedforward_Nm[k], log.tau_sent_Nm[k] = buffers.pd, gravity, torque
            log.foot_force_N[k], log.quat_torso_wxyz[k], log.damping[k] = (
                last.foot_force_N,
                last.quat_torso_to_world_wxyz,
                supervisor.damping,
            )
            fresh = self.backend.step(JointCommand(k, mode, torque.copy()))
            if fresh is None:
                missed += 1
                supervisor.check_staleness(last.time_s + missed * period)
            else:
                last, missed = fresh, 0
                supervisor.fresh_state(fresh.time_s)
            log.fresh[k] = fresh is not None
        wall = time.perf_counter() - started
        return self._result(reference, log, n, period, wall, last)

    def _start(
        self,
        tables: list[JointTable],
        start: RobotState | None,
        joint_targets_rad: Mapping[int, float] | None,
        ramp_s: float | None = None,
    ) -> tuple[RobotState, Reference]:
        """The state the run starts from and its reference (ramp, tables, pointed joints)."""
        period = self.backend.period_s
        if start is None:
            state, ramp = self.backend.reset(self.robot.q_standing_rad), RAMP_S
            self.supervisor.reset(state.time_s)
        else:
            state, ramp = start, CONTINUE_RAMP_S
            self.supervisor.fresh_state(state.time_s)  # a latched safe state stays latched across runs
        ramp_s = ramp if ramp_s is None else ramp_s
        reference = Reference.of(tables, state.q_rad, period, ramp_s, self.gravity)
        if joint_targets_rad:
            reference = reference.with_joint_moves(joint_targets_rad, state.q_rad, period, JOINT_MOVE_S)
        return state, reference

    def _buffers(self) -> _Buffers:
        """The tick's buffers with this run's gains, limits, fall tilt and feed-forward source."""
        buffers = _Buffers.of(self.robot.nq)
        rows, limits = buffers.rows, self.robot.limits
        rows[KP], rows[KD] = self.kp, self.kd
        rows[LOWER], rows[UPPER], rows[LIMIT] = limits.lower_rad, limits.upper_rad, limits.torque_Nm
        rows[SETTINGS, FALL_TILT] = self.fall_tilt_rad
        rows[SETTINGS, SOURCE] = (
            SOURCE_OFF
            if self.gravity is GravitySource.OFF
            else SOURCE_ONLINE
            if self.gravity_compensation is not None
            else SOURCE_TABLE
        )
        return buffers

    def _command(
        self, reference: Reference, k: int, last: RobotState, now: float, buffers: _Buffers
    ) -> tuple[CommandMode, np.ndarray]:
        """Eq. (11) for row k into `buffers.torque`: PD (eq. 12) plus the feed-forward (the table's
        inverse dynamics, or τ_g of eq. 13), guarded, with the balance loop's corrections: one
        compiled call (`command`, `command_balanced`); a fault trips the supervisor. Returns the mode
        to send and the feed-forward used [N·m]."""
        if self.supervisor.damping:
            gravity = buffers.zero if self.gravity is GravitySource.OFF else reference.tau_feedforward_Nm[k]
            return CommandMode.DAMPING, gravity
        balance, online = self.balance, self.gravity_compensation
        try:
            if online is not None:
                code = command_online(
                    buffers.rows,
                    reference.q_rad,
                    reference.qd_rad_s,
                    reference.tau_feedforward_Nm,
                    k,
                    last.q_rad,
                    last.qd_rad_s,
                    last.quat_torso_to_world_wxyz,
                    online.tree,
                    online.block,
                    online.joints,
                )
            elif balance is None:
                code = command(
                    buffers.rows,
                    reference.q_rad,
                    reference.qd_rad_s,
                    reference.tau_feedforward_Nm,
                    k,
                    last.q_rad,
                    last.qd_rad_s,
                    last.quat_torso_to_world_wxyz,
                )
            else:
                code = command_balanced(
                    buffers.rows,
                    reference.q_rad,
                    reference.qd_rad_s,
                    reference.tau_feedforward_Nm,
                    k,
                    last.q_rad,
                    last.qd_rad_s,
                    last.quat_torso_to_world_wxyz,
                    last.gyro_rad_s,
                    last.accel_m_s2,
                    last.foot_force_N,
                    balance.work,
                    balance.joints,
                    balance.tree,
                    balance.rows,
                )
        except Exception as error:  # any controller fault ends in damping this cycle
            self.supervisor.trip(SafetyState.CONTROLLER_ERROR, now, f"{type(error).__name__}: {error}")
            return CommandMode.DAMPING, buffers.feedforward
        if code == SENT:
            return CommandMode.TORQUE, buffers.feedforward
        return self._fault(code, last, now, buffers), buffers.feedforward

    def _fault(self, code: int, last: RobotState, now: float, buffers: _Buffers) -> CommandMode:
        """What `command`'s answer `code` says besides SENT: a balance fault's warning latched, a
        non-finite command or a fall tripping the supervisor."""
        if code >= BALANCE_FAULT and self.balance is not None:
            self.balance.note_fault(code // BALANCE_FAULT, last)
        outcome = code % BALANCE_FAULT
        rows = buffers.rows
        if outcome == NON_FINITE:
            target = rows[TARGET]
            found = self.guard.find_non_finite(target, last.q_rad, buffers.torque, last.qd_rad_s)
            buffers.torque[:] = 0.0
            self.supervisor.trip(SafetyState.NON_FINITE_COMMAND, now, str(found[0]))
        elif outcome == FALL:
            tilt = tilt_of_quat_wxyz(last.quat_torso_to_world_wxyz)
            self.supervisor.trip(SafetyState.FALL, now, f"torso tilt {np.degrees(tilt):.0f} deg")
        else:
            return CommandMode.TORQUE
        return CommandMode.DAMPING

    def _result(
        self, reference: Reference, log: RunLog, n: int, period: float, wall: float, last: RobotState
    ) -> PlaybackResult:
        robot = self.robot
        moving = slice(reference.ramp_rows, n)
        error = reference.q_rad[moving] - log.q_rad[moving]
        error = error[np.all(np.isfinite(error), axis=1)]
        per_joint = np.sqrt(np.mean(error**2, axis=0)) if len(error) else np.full(robot.nq, np.nan)
        legs = [robot.joint_index(name) for name in robot.leg_joint_names]
        ratio = np.abs(log.tau_sent_Nm) / robot.limits.torque_Nm
        peak = np.unravel_index(int(np.nanargmax(ratio)), ratio.shape)
        displacement, slip = None, None
        if log.ground_truth_rows:
            soles = np.array(log.sole_position_m)
            middle = soles.mean(axis=1)
            displacement = middle[-1, :2] - middle[0, :2]
            slip = _max_slip(
                soles,
                reference.contact[np.array(log.ground_truth_rows)],
                log.foot_force_N[np.array(log.ground_truth_rows)],
            )
        quats = log.quat_torso_wxyz[np.all(np.isfinite(log.quat_torso_wxyz), axis=1)]
        heading = (
            float(
                np.unwrap([yaw_of_quat_wxyz(q) for q in quats[::GROUND_TRUTH_EVERY]])[-1]
                - yaw_of_quat_wxyz(quats[0])
            )
            if len(quats)
            else 0.0
        )
        return PlaybackResult(
            duration_s=n * period,
            wall_time_s=wall,
            displacement_xy_m=displacement,
            heading_change_rad=heading,
            tracking_rms_rad=float(np.sqrt(np.mean(per_joint[legs] ** 2))),
            tracking_rms_per_joint_rad=per_joint,
            torque_peak_ratio=float(ratio[peak]),
            torque_peak_joint=robot.joint_names[int(peak[1])],
            torque_saturation_share=np.mean(ratio >= SATURATION_RATIO, axis=0),
            fell=any(event.state is SafetyState.FALL for event in self.supervisor.events),
            max_slip_m=slip,
            safety_events=list(self.supervisor.events),
            log=log,
            reference=reference,
            last_state=last,
            balance_warnings=tuple(self.balance.warnings) if self.balance is not None else (),
        )


CONTACT_FORCE_N = 20.0
"""A foot counts as loaded (for slip) above this total touch force [N]."""


def _max_slip(soles: np.ndarray, planned_contact: np.ndarray, forces: np.ndarray) -> float:
    """Largest horizontal drift of a sole during one planned, loaded contact period [m]."""
    worst = 0.0
    for side in range(2):
        loaded = planned_contact[:, side] & (forces[:, 4 * side : 4 * side + 4].sum(axis=1) > CONTACT_FORCE_N)
        edges = np.flatnonzero(np.diff(np.r_[0, loaded.astype(np.int8), 0]))
        for start, stop in zip(edges[::2], edges[1::2], strict=True):
            drift = np.linalg.norm(soles[start:stop, side, :2] - soles[start, side, :2], axis=1)
            worst = max(worst, float(drift.max()))
    return worst
