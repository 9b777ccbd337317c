"""Benchmark: the controller tick (PD + gravity compensation + safety guard) and MuJoCo playback
speed of the exported walk, each against a baseline measured in the same run."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pinocchio as pin

from controllers.pd import pd_torque
from gaitlab.export import export_one
from runtime.joint_control import gravity_compensation, safety_guard
from runtime.maths.rotations import tilt_of_quat_wxyz
from runtime.robot.model import Robot, load_robot
from runtime.sim.playback import play_on_mujoco
from runtime.sim.robot_scene import compiled_scene
from runtime.table_validation import load_sequence
from tests.bench.timing import median_us

GAITS = Path(__file__).resolve().parents[2] / "gaits" / "tulip"


def test_controller_tick_and_playback(tmp_path: Path) -> None:
    robot = load_robot("tulip")
    gravity = gravity_compensation(robot)
    guard = safety_guard(robot)
    rng = np.random.default_rng(0)
    q_d = robot.q_standing_rad + rng.normal(0, 0.01, robot.nq)
    q = robot.q_standing_rad.copy()
    qd = np.zeros(robot.nq)
    torque = np.zeros(robot.nq)
    gravity_out = np.zeros(robot.nq)

    pd = np.zeros(robot.nq)
    kp, kd = robot.kp_Nm_per_rad, robot.kd_Nms_per_rad

    def tick() -> None:
        """What runtime.player does each period (in place), with the gravity computed online."""
        gravity.torque_Nm(q_d, out=gravity_out)
        np.subtract(q_d, q, out=pd)
        np.multiply(pd, kp, out=pd)
        np.add(pd, kd * (qd - qd), out=pd)
        np.add(pd, gravity_out, out=torque)
        guard.apply(q_d, q, torque, torque, qd)

    tau_table = gravity.torque_Nm(q_d).copy()

    def table_tick() -> None:
        """The player's tick: τ_g is the table's feed-forward, not computed online."""
        np.subtract(q_d, q, out=pd)
        np.multiply(pd, kp, out=pd)
        np.add(pd, kd * (qd - qd), out=pd)
        np.add(pd, tau_table, out=torque)
        guard.apply(q_d, q, torque, torque, qd)

    def allocating_tick() -> None:
        np.add(pd_torque(q_d, qd, q, qd, kp, kd), gravity.torque_Nm(q_d), out=torque)
        guard.apply(q_d, q, torque, torque, qd)

    player_us, inline_us, online_us = _player_tick_us(robot)
    gravity_us = median_us(lambda: gravity.torque_Nm(q_d, out=gravity_out))
    torque[:] = 0.0
    guard_us = median_us(lambda: guard.apply(q_d, q, torque, torque, qd))
    saturating = np.full(robot.nq, 1e3)
    guard_saturating_us = median_us(lambda: guard.apply(q_d, q, saturating, torque, qd))
    model = robot.pinocchio_fixed_base
    data = model.createData()
    q_pin = robot.to_pinocchio(q_d)
    tick_us = median_us(tick)
    allocating_us = median_us(allocating_tick)
    table_us = median_us(table_tick)
    baseline_us = median_us(lambda: pin.computeGeneralizedGravity(model, data, q_pin))
    export_one(GAITS / "walk_forward.yaml", tmp_path, ("npz",), None)
    tables = load_sequence([tmp_path / "walk_forward.table.npz"], robot, 0.001)
    result = play_on_mujoco(robot, tables)
    import mujoco

    sim_model = compiled_scene(robot)
    sim_data = mujoco.MjData(sim_model)
    started = time.perf_counter()
    for _ in range(20000):
        mujoco.mj_step(sim_model, sim_data)
    bare_steps_per_s = 20000 / (time.perf_counter() - started)
    saturated = int(np.sum(np.abs(allocating_tick_torque(robot, q_d, q, gravity)) > robot.limits.torque_Nm))
    print(
        f"\ncontroller tick (PD + online gravity compensation + guard): median {tick_us:.1f} us (target <= 20 us); "
        f"bare computeGeneralizedGravity {baseline_us:.1f} us (ratio {tick_us / baseline_us:.1f}); "
        f"the same with allocating numpy {allocating_us:.1f} us; the same with tau_g from the table {table_us:.1f} us "
        f"({saturated} joint(s) saturated by its random 0.01 rad errors: the guard's clipping path)\n"
        f"where the time goes, each alone: gravity compensation online {gravity_us:.1f} us "
        f"(ratio {gravity_us / baseline_us:.1f} to the bare call), guard {guard_us:.1f} us unclipped, "
        f"{guard_saturating_us:.1f} us clipping every joint\n"
        f"Player._command with gravity computed online (robot at its reference, nothing clipped) {online_us:.2f} us "
        f"(target <= 20 us: ratio {online_us / 20:.2f}); with tau_g from the table {player_us:.2f} us\n"
        f"Player._command (calls controllers.pd and the guard) {player_us:.2f} us against the same law written "
        f"inline as the player had it {inline_us:.2f} us: ratio {player_us / inline_us:.3f} (target <= 1.10)\n"
        f"MuJoCo playback of walk_forward ({result.duration_s:.1f} s): {result.real_time_factor:.1f}x real time "
        f"(target >= 5x); bare mj_step {bare_steps_per_s / 1000:.0f}x real time"
    )


def allocating_tick_torque(robot: Robot, q_d: np.ndarray, q: np.ndarray, gravity: object) -> np.ndarray:
    """The benchmark tick's torque before the guard [N·m] (to count what it saturates)."""
    zero = np.zeros(robot.nq)
    pd = pd_torque(q_d, zero, q, zero, robot.kp_Nm_per_rad, robot.kd_Nms_per_rad)
    return np.asarray(pd + gravity.torque_Nm(q_d))  # type: ignore[attr-defined]


def _player_tick_us(robot: Robot) -> tuple[float, float, float]:
    """The real tick (`Player._command`, PD from controllers, table τ_g, guard, fall check) and, as
    its baseline, the same law written inline as runtime/player.py had it before it called
    controllers.pd, and the real tick with gravity computed online (median µs of each, measured
    alternately in this run)."""
    from runtime.joint_control import GravitySource
    from runtime.player import FALL_TILT_RAD, Player, Reference
    from runtime.sim.mujoco_backend import MujocoSim
    from tests.runtime.tables import synthetic_table

    sim = MujocoSim(robot)
    player = Player(robot, sim)
    online = Player(robot, sim, GravitySource.ONLINE)
    state = sim.reset(robot.q_standing_rad)
    player.supervisor.reset(state.time_s)
    reference = Reference.of([synthetic_table(robot, 1.0)], state.q_rad, 0.001)
    buffers, online_buffers = player._buffers(), online._buffers()
    k = 500
    kp, kd, guard = player.kp, player.kd, player.guard

    def inline() -> None:
        pd, torque = buffers.pd, buffers.torque
        np.subtract(reference.q_rad[k], state.q_rad, out=pd)
        pd *= kp
        pd += kd * (reference.qd_rad_s[k] - state.qd_rad_s)
        np.add(pd, reference.tau_feedforward_Nm[k], out=torque)
        guard.apply(reference.q_rad[k], state.q_rad, torque, torque, state.qd_rad_s)
        tilt_of_quat_wxyz(state.quat_torso_to_world_wxyz) > FALL_TILT_RAD  # noqa: B015

    online.supervisor.reset(state.time_s)
    samples_player, samples_inline, samples_online = [], [], []
    for _ in range(5):
        samples_player.append(median_us(lambda: player._command(reference, k, state, 0.0, buffers), 4000))
        samples_inline.append(median_us(inline, 4000))
        samples_online.append(
            median_us(lambda: online._command(reference, k, state, 0.0, online_buffers), 4000)
        )
    return (
        float(np.median(samples_player)),
        float(np.median(samples_inline)),
        float(np.median(samples_online)),
    )
