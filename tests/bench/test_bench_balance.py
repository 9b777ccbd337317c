"""Benchmark: the player's tick with the balance stabilizer (issue 14's bar: at most 5× one bare
`pinocchio.computeGeneralizedGravity`), against that call measured in the same run, and without the
stabilizer for comparison. The ticks replay states recorded from a stabilized MuJoCo walk, so every
branch of the stabilizer (double and single support, stepping) is timed as it runs."""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import pinocchio as pin

from gaitlab.export import export_one
from runtime.backend import RobotState
from runtime.balance.loop import BalanceLoop
from runtime.player import Player
from runtime.robot.model import Robot, load_robot
from runtime.sim.mujoco_backend import MujocoSim
from runtime.table import JointTable
from runtime.table_validation import load_sequence
from tests.bench.timing import median_us

GAITS = Path(__file__).resolve().parents[2] / "gaits" / "tulip"
TICK_BAR = 5.0
"""Issue 14: the tick with the stabilizer within this many bare gravity calls (reported, not asserted)."""


def _recorded_states(robot: Robot, tables: list[JointTable], seconds: float) -> list[tuple[int, RobotState]]:
    sim = MujocoSim(robot)
    states: list[tuple[int, RobotState]] = []
    Player(robot, sim, balance=BalanceLoop.of(robot)).play(
        tables, duration_s=seconds, each_period=lambda k, state: states.append((k, state))
    )
    return states[1000:]  # after the start-up ramp: the walk itself


def _tick_us(
    robot: Robot, tables: list[JointTable], states: list[tuple[int, RobotState]], stabilized: bool
) -> float:
    """Median over repeats of the mean `Player._command` time over the recorded states [µs]."""
    player = Player(robot, MujocoSim(robot), balance=BalanceLoop.of(robot) if stabilized else None)
    state, reference = player._start(tables, None, None)
    buffers = player._buffers()
    samples = []
    for _ in range(5):
        if player.balance is not None:
            player.balance.start(tables, reference.ramp_rows, state)
        started = time.perf_counter_ns()
        for k, measured in states:
            player._command(reference, k, measured, measured.time_s, buffers)
        samples.append((time.perf_counter_ns() - started) / len(states) / 1e3)
    return statistics.median(samples)


def test_tick_with_the_stabilizer_against_the_bare_gravity_call(tmp_path: Path) -> None:
    robot = load_robot("tulip")
    export_one(GAITS / "walk_forward.yaml", tmp_path, ("npz",), None)
    tables = load_sequence([tmp_path / "walk_forward.table.npz"], robot, robot.control_period_s)
    states = _recorded_states(robot, tables, 6.0)
    model = robot.pinocchio_fixed_base
    data = model.createData()
    q = robot.to_pinocchio(robot.q_standing_rad)
    gravity_us = median_us(lambda: pin.computeGeneralizedGravity(model, data, q))
    stabilized_us = _tick_us(robot, tables, states, stabilized=True)
    open_loop_us = _tick_us(robot, tables, states, stabilized=False)
    gravity_after_us = median_us(lambda: pin.computeGeneralizedGravity(model, data, q))
    baseline = min(gravity_us, gravity_after_us)
    print(
        f"\nbare computeGeneralizedGravity {baseline:.2f} us; player tick over {len(states)} recorded walk "
        f"states: stabilized {stabilized_us:.1f} us = {stabilized_us / baseline:.1f}x (bar {TICK_BAR:g}x), "
        f"open loop {open_loop_us:.1f} us = {open_loop_us / baseline:.1f}x"
    )
    assert stabilized_us > open_loop_us > 0.0
