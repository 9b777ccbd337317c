"""Get up in MuJoCo: the on-board sequence (`runtime.getup.GetUp`) driving the project's `Player`.

`lay_down` puts the robot on the floor face down, face up or on a side with random joint angles and
yaw and lets it settle under damping; `get_up` runs the sequence from a detected fall until the robot
stands, gives up, or the time runs out. While a keyframe table plays, the player's own tilt trip is
off (the table starts lying) and a fall is the torso leaving its planned tilt by `FALL_OFF_PLAN_RAD`.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from runtime.backend import CommandMode, JointCommand, RobotState
from runtime.getup import GetUp, GetUpEvent, Step, planned_torso_tilt_rad
from runtime.maths.rotations import rpy_to_matrix, tilt_of_quat_wxyz
from runtime.player import Player
from runtime.safety import SafetyState
from runtime.sim.mujoco_backend import MujocoSim
from runtime.table import JointTable

FALL_OFF_PLAN_RAD = 0.6
"""While a get-up table plays, a torso tilt this far from the planned one is a fall [rad]."""
GET_UP_RAMP_S = 1.0
"""Ramp from where the joints lay to a get-up table's first row [s]."""
SETTLE_S = 1.5
"""How long `lay_down` lets the robot settle under damping [s]."""
JOINT_SPREAD = 0.3
"""`lay_down` draws each joint uniformly within this share of its range around the middle of ±this."""


class LyingStart(enum.Enum):
    """How `lay_down` puts the robot on the floor."""

    FACE_DOWN = (0.0, 90.0)
    FACE_UP = (0.0, -90.0)
    LEFT_SIDE = (-90.0, 0.0)
    RIGHT_SIDE = (90.0, 0.0)


def lay_down(sim: MujocoSim, start: LyingStart, rng: np.random.Generator) -> RobotState:
    """The robot on the floor as `start` says (roll, pitch [deg], each ±10° more), random yaw and joint
    angles (each uniform in the middle `JOINT_SPREAD` of its range around 0), settled under damping."""
    import pinocchio as pin

    robot = sim.robot
    low, high = robot.limits.lower_rad, robot.limits.upper_rad
    q = np.clip(rng.uniform(-1, 1, robot.nq) * JOINT_SPREAD * (high - low) / 2, low, high)
    sim.reset(robot.q_standing_rad)
    roll, pitch = (np.radians(angle + rng.uniform(-10, 10)) for angle in start.value)
    rotation = rpy_to_matrix(np.array([roll, pitch, rng.uniform(-math.pi, math.pi)]))
    state = sim.place(np.array([0.0, 0.0, 0.35]), pin.Quaternion(rotation).coeffs()[[3, 0, 1, 2]], q)
    zero = np.zeros(robot.nq)
    for k in range(round(SETTLE_S / sim.period_s)):
        state = sim.step(JointCommand(k, CommandMode.DAMPING, zero))
    return state


@dataclass(frozen=True)
class GetUpRun:
    """What one get-up did. Times [s] from the fall, torques as ratios of the motor limits."""

    stood: bool
    time_to_stand_s: float | None
    events: list[GetUpEvent]
    torque_peak_ratio: float
    """Largest |τ sent| / motor limit while the tables played (the guard saturates at 1)."""
    torque_peak_joint: str
    torque_asked_peak_ratio: float
    """Largest |PD + feed-forward| / motor limit the controller asked, before the guard saturated it."""
    final_tilt_rad: float
    last_state: RobotState

    @property
    def why(self) -> str:
        """The last event: why the run ended as it did."""
        last = self.events[-1] if self.events else None
        return "" if last is None else f"{last.what}: {last.detail}" if last.detail else last.what


def _damp_until_decided(sim: MujocoSim, sequence: GetUp, state: RobotState, deadline_s: float) -> RobotState:
    """Damping until the sequence leaves `DAMPING` (it chose a table, or gave up) or the deadline."""
    zero = np.zeros(sim.robot.nq)
    k = 0
    while sequence.step is Step.DAMPING and state.time_s < deadline_s:
        state = sim.step(JointCommand(k, CommandMode.DAMPING, zero))
        sequence.tick(state.time_s, state.quat_torso_to_world_wxyz, state.gyro_rad_s)
        k += 1
    return state


def _fall_watch(player: Player, table: JointTable, ramp_rows: int) -> Callable[[int, RobotState], None]:
    """The player's `each_period` while a keyframe table plays: trips `FALL` when the torso leaves the
    table's planned tilt by more than `FALL_OFF_PLAN_RAD`."""
    phases, rate, supervisor = table.metadata["phases"], table.rate_hz, player.supervisor

    def watch(k: int, now: RobotState) -> None:
        planned = planned_torso_tilt_rad(phases, max(k - ramp_rows, 0) / rate)
        tilt = tilt_of_quat_wxyz(now.quat_torso_to_world_wxyz)
        if abs(tilt - planned) > FALL_OFF_PLAN_RAD:
            detail = f"torso tilt {math.degrees(tilt):.0f} deg, planned {math.degrees(planned):.0f}"
            supervisor.trip(SafetyState.FALL, now.time_s, detail)

    return watch


def get_up(
    sim: MujocoSim,
    player: Player,
    tables: Mapping[str, JointTable],
    state: RobotState,
    sequence: GetUp,
    time_limit_s: float,
) -> GetUpRun:
    """Run `sequence` (just told of a fall) on `sim` through `player` with the get-up `tables` (by name)
    until it stands, gives up or `time_limit_s` [s] has passed since `state`."""
    started_s = state.time_s
    deadline_s = started_s + time_limit_s
    peak, peak_joint, asked = 0.0, "", 0.0
    limits = sim.robot.limits.torque_Nm
    trip_tilt = player.fall_tilt_rad
    while sequence.step in (Step.DAMPING, Step.GETTING_UP) and state.time_s < deadline_s:
        state = _damp_until_decided(sim, sequence, state, deadline_s)
        if sequence.step is not Step.GETTING_UP:
            break
        name = sequence.tables_to_play()[0]
        if name not in tables:
            sequence.table_refused(state.time_s, "not among the accepted get-up tables")
            break
        table = tables[name]
        watch = _fall_watch(player, table, round(GET_UP_RAMP_S / sim.period_s))
        player.supervisor.reset(state.time_s)
        player.fall_tilt_rad = math.pi
        try:
            result = player.play(
                [table], start=state, each_period=watch, stop_when_safe=True, ramp_s=GET_UP_RAMP_S
            )
        finally:
            player.fall_tilt_rad = trip_tilt
        state = result.last_state
        requested = np.abs(result.log.tau_pd_Nm + result.log.tau_feedforward_Nm)[~result.log.damping] / limits
        asked = max(asked, float(np.nanmax(requested, initial=0.0)))
        if result.torque_peak_ratio > peak:
            peak, peak_joint = result.torque_peak_ratio, result.torque_peak_joint
        if result.fell:
            sequence.fell(state.time_s, result.safety_events[-1].detail)
        else:
            sequence.table_done(state.time_s, state.quat_torso_to_world_wxyz)
    stood = sequence.step is Step.STANDING
    if stood:
        player.supervisor.reset(state.time_s)
    standing = [e.time_s for e in sequence.events if e.what == "standing"]
    return GetUpRun(
        stood=stood,
        time_to_stand_s=standing[-1] - started_s if stood and standing else None,
        events=list(sequence.events),
        torque_peak_ratio=peak,
        torque_peak_joint=peak_joint,
        torque_asked_peak_ratio=asked,
        final_tilt_rad=tilt_of_quat_wxyz(state.quat_torso_to_world_wxyz),
        last_state=state,
    )
