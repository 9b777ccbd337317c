"""Fast get-up rollouts in MuJoCo for the search (docs/getup.md, "Fast rollouts").

The runtime plays a get-up table through `Player`, one Python tick per 1 ms step: PD + feed-forward,
clipped at the motor limits. Here the same law is a MuJoCo actuator: force = ctrl − K_P q − K_D q̇ with
ctrl = K_P q_d + K_D q̇_d + τ_ff precomputed per step (`Reference.of`, the player's own ramp and rows)
and `forcerange` = the torque limits: each step is one `mj_step` with no Python control law, and a
rollout stops where the fall watch trips (most searched motions fall early). What differs from the runtime: the player's PD reads the encoders MuJoCo computed before the previous
step's integration (one step older), and its guard also removes the outward torque beyond a position
limit. `tests/runtime/test_getup_rollout.py` bounds the difference.

A lying pose is made the runtime's way (`runtime.sim.getup_run.lay_down`, then damping until the
on-board sequence has chosen its table) and kept as MuJoCo's full physics state, so each rollout
starts where the real table would.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeAlias

import mujoco
import numpy as np

from runtime.getup import UPRIGHT_TILT_RAD, GetUp, Step, planned_torso_tilt_rad
from runtime.player import Reference
from runtime.sim.getup_run import FALL_OFF_PLAN_RAD, GET_UP_RAMP_S, LyingStart, lay_down

if TYPE_CHECKING:
    from runtime.robot.model import Robot
    from runtime.table import JointTable

ServoModel: TypeAlias = mujoco.MjModel
"""A MuJoCo model whose joint actuators are the PD law (`servo_model`)."""

STATE_SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS
"""What a rollout's initial state holds (time, positions, velocities, actuator activations...)."""


def servo_model(robot: Robot) -> ServoModel:
    """The robot's MuJoCo scene with each joint motor turned into the runtime's PD law: force = ctrl −
    K_P q − K_D q̇, limited to ± the motor's torque limit [N·m] (ctrl unlimited)."""
    from runtime.sim.robot_scene import build_scene

    model = build_scene(robot).compile()
    for index, name in enumerate(robot.joint_names):
        actuator = model.actuator(name)
        actuator.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        actuator.biasprm[:3] = [0.0, -robot.kp_Nm_per_rad[index], -robot.kd_Nms_per_rad[index]]
        actuator.gainprm[0] = 1.0
        actuator.ctrllimited = 0
        actuator.forcelimited = 1
        limit = robot.limits.torque_Nm[index]
        actuator.forcerange[:] = [-limit, limit]
    return model


@dataclass(frozen=True)
class LyingPose:
    """Where a get-up table would start: MuJoCo's full physics state, the joint angles [rad] and the
    time [s] since the fall at which the sequence chose its table."""

    seed: int
    start: LyingStart
    state: np.ndarray
    q_rad: np.ndarray
    chosen_after_s: float


def lying_pose(robot: Robot, start: LyingStart, seed: int) -> LyingPose:
    """Lay the robot down as the trials do (`lay_down` with `numpy.random.default_rng(seed)`) and damp
    until the on-board sequence chooses a table (at most 5 s)."""
    from runtime.backend import CommandMode, JointCommand
    from runtime.sim.mujoco_backend import MujocoSim

    sim = MujocoSim(robot)
    state = lay_down(sim, start, np.random.default_rng(seed))
    fallen_s = state.time_s
    sequence = GetUp(max_failures=1)
    sequence.fell(fallen_s, "laid down")
    zero = np.zeros(robot.nq)
    k = 0
    while sequence.step is Step.DAMPING and state.time_s < fallen_s + 5.0:
        state = sim.step(JointCommand(k, CommandMode.DAMPING, zero))
        sequence.tick(state.time_s, state.quat_torso_to_world_wxyz, state.gyro_rad_s)
        k += 1
    physics = np.empty(mujoco.mj_stateSize(sim.model, STATE_SPEC))
    mujoco.mj_getState(sim.model, sim.data, physics, STATE_SPEC)
    return LyingPose(seed, start, physics, state.q_rad.copy(), state.time_s - fallen_s)


@dataclass(frozen=True)
class Outcome:
    """One fast rollout of a get-up table from a lying pose. Times [s] since the fall."""

    stood: bool
    time_to_stand_s: float | None
    fell_at_s: float | None
    """When the torso left the planned tilt by more than `FALL_OFF_PLAN_RAD` (None: never)."""
    final_tilt_rad: float
    """At the end of the table (or at the fall)."""
    progress: float
    """Share of the table played before the fall [0, 1]."""
    torque_asked_peak_ratio: float
    """Largest |PD + feed-forward| / motor limit (before the actuator's force limit)."""
    torso_position_m: np.ndarray
    """Torso origin in the world at the end (or at the fall)."""


def controls(robot: Robot, table: JointTable, q_start_rad: np.ndarray) -> tuple[Reference, np.ndarray]:
    """The player's reference for `table` from `q_start_rad` (its `GET_UP_RAMP_S` ramp first) and the
    servo model's ctrl per step: K_P q_d + K_D q̇_d + τ_ff [N·m], shape (steps, nq)."""
    from runtime.joint_control import GravitySource

    reference = Reference.of([table], q_start_rad, robot.control_period_s, GET_UP_RAMP_S, GravitySource.TABLE)
    ctrl = (
        robot.kp_Nm_per_rad * reference.q_rad
        + robot.kd_Nms_per_rad * reference.qd_rad_s
        + reference.tau_feedforward_Nm
    )
    return reference, ctrl


def rollouts(robot: Robot, model: ServoModel, table: JointTable, poses: list[LyingPose]) -> list[Outcome]:
    """Play `table` from each of `poses` on the servo `model` (`mj_step` with the ctrl precomputed) and
    judge each as the on-board sequence would: a fall when the torso leaves the planned tilt by more
    than `FALL_OFF_PLAN_RAD` (the rollout stops there), standing when the table ends with the torso
    within `UPRIGHT_TILT_RAD`."""
    period = robot.control_period_s
    joint_q = np.array([int(model.joint(n).qposadr[0]) for n in robot.joint_names])
    joint_v = np.array([int(model.joint(n).dofadr[0]) for n in robot.joint_names])
    base = int(model.joint("floating_base").qposadr[0])
    phases = table.metadata["phases"]
    table_s = float(table.metadata["duration_s"])
    data = mujoco.MjData(model)
    outcomes = []
    planned = np.empty(0)
    for pose in poses:
        reference, ctrl = controls(robot, table, pose.q_rad)
        ramp, steps = reference.ramp_rows, ctrl.shape[0]
        if planned.size != steps:  # the same for every pose: one ramp, one table
            planned = _planned_tilt_rad(phases, steps, ramp, period)
        mujoco.mj_setState(model, data, pose.state, STATE_SPEC)
        q, qd = np.empty((steps, robot.nq)), np.empty((steps, robot.nq))
        end, fell, tilt = steps - 1, False, 0.0
        for k in range(steps):
            q[k], qd[k] = data.qpos[joint_q], data.qvel[joint_v]
            data.ctrl[:] = ctrl[k]
            mujoco.mj_step(model, data)
            x, y = data.qpos[base + 4], data.qpos[base + 5]
            tilt = math.acos(min(max(1.0 - 2.0 * (x * x + y * y), -1.0), 1.0))
            if abs(tilt - planned[k]) > FALL_OFF_PLAN_RAD:
                end, fell = k, True
                break
        asked = np.abs(
            ctrl[: end + 1] - robot.kp_Nm_per_rad * q[: end + 1] - robot.kd_Nms_per_rad * qd[: end + 1]
        )
        played_s = (end + 1) * period
        stood = not fell and tilt <= UPRIGHT_TILT_RAD
        outcomes.append(
            Outcome(
                stood=stood,
                time_to_stand_s=pose.chosen_after_s + played_s if stood else None,
                fell_at_s=pose.chosen_after_s + played_s if fell else None,
                final_tilt_rad=tilt,
                progress=min(max((end + 1 - ramp) * period / table_s, 0.0), 1.0),
                torque_asked_peak_ratio=float(np.max(asked / robot.limits.torque_Nm)),
                torso_position_m=data.qpos[base : base + 3].copy(),
            )
        )
    return outcomes


PLANNED_TILT_EVERY = 20
"""`_planned_tilt_rad` evaluates the planned tilt every this many steps and interpolates linearly."""


def _planned_tilt_rad(
    phases: list[dict[str, object]], steps: int, ramp_rows: int, period_s: float
) -> np.ndarray:
    """The fall watch's planned tilt [rad] after each step (the first row's during the ramp), from
    `planned_torso_tilt_rad` every `PLANNED_TILT_EVERY` steps, linear between."""
    coarse = np.arange(0, steps + PLANNED_TILT_EVERY, PLANNED_TILT_EVERY)
    values = [planned_torso_tilt_rad(phases, max(int(k) - ramp_rows, 0) * period_s) for k in coarse]
    return np.interp(np.arange(steps), coarse, values)
