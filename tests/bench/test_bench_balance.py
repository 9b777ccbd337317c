"""Benchmark: the player's tick with the balance stabilizer (issue 14's bar: at most 5× one bare
`pinocchio.computeGeneralizedGravity`), against that call measured in the same run, and without the
stabilizer for comparison. The ticks replay states recorded from a stabilized MuJoCo walk, so every
branch of the stabilizer (double and single support, stepping) is timed as it runs. Both sides are
measured alike: the mean per call over as many calls as there are states, the median of five such
loops, in this process's CPU time (which other processes on a shared machine inflate less) and in
wall time."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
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
from tests.bench.timing import median_s

GAITS = Path(__file__).resolve().parents[2] / "gaits" / "tulip"
TICK_BAR = 5.0
"""Issue 14: the tick with the stabilizer within this many bare gravity calls (reported, not asserted)."""
REPEATS = 5
"""Replays (or loops of as many gravity calls) per figure; the median is reported."""


def _recorded_states(robot: Robot, tables: list[JointTable], seconds: float) -> list[tuple[int, RobotState]]:
    sim = MujocoSim(robot)
    states: list[tuple[int, RobotState]] = []
    Player(robot, sim, balance=BalanceLoop.of(robot)).play(
        tables, duration_s=seconds, each_period=lambda k, state: states.append((k, state))
    )
    return states[1000:]  # after the start-up ramp: the walk itself


def _gravity_us(call: Callable[[], object], calls: int, clock: Callable[[], int]) -> float:
    """Median over repeats of the mean time of `calls` calls of `call` on `clock` [ns], per call [µs]."""
    return median_s(lambda: [call() for _ in range(calls)], REPEATS, clock) / calls * 1e6


def _tick_us(
    robot: Robot,
    tables: list[JointTable],
    states: list[tuple[int, RobotState]],
    stabilized: bool,
    clock: Callable[[], int],
) -> float:
    """Median over repeats of the mean `Player._command` time over the recorded states [µs]; the
    stabilizer's `start` (packing the plan, once per run) is outside the timed loop."""
    player = Player(robot, MujocoSim(robot), balance=BalanceLoop.of(robot) if stabilized else None)
    state, reference = player._start(tables, None, None)
    buffers = player._buffers()
    samples = []
    for _ in range(REPEATS):
        if player.balance is not None:
            player.balance.start(tables, reference.ramp_rows, state)
        started = clock()
        for k, measured in states:
            player._command(reference, k, measured, measured.time_s, buffers)
        samples.append((clock() - started) / len(states) / 1e3)
    return statistics.median(samples)


def test_tick_with_the_stabilizer_against_the_bare_gravity_call(tmp_path: Path) -> None:
    robot = load_robot("tulip")
    export_one(GAITS / "walk_forward.yaml", tmp_path, ("npz",), None)
    tables = load_sequence([tmp_path / "walk_forward.table.npz"], robot, robot.control_period_s)
    states = _recorded_states(robot, tables, 6.0)
    model = robot.pinocchio_fixed_base
    data = model.createData()
    q = robot.to_pinocchio(robot.q_standing_rad)
    n = len(states)
    for name, clock in (("CPU", time.process_time_ns), ("wall", time.perf_counter_ns)):
        gravity_us = _gravity_us(lambda: pin.computeGeneralizedGravity(model, data, q), n, clock)
        stabilized_us = _tick_us(robot, tables, states, True, clock)
        open_loop_us = _tick_us(robot, tables, states, False, clock)
        gravity_after_us = _gravity_us(lambda: pin.computeGeneralizedGravity(model, data, q), n, clock)
        baseline_us = min(gravity_us, gravity_after_us)
        print(
            f"\n{name} time: bare computeGeneralizedGravity {baseline_us:.2f} us; player tick over {n} recorded "
            f"walk states: stabilized {stabilized_us:.2f} us = {stabilized_us / baseline_us:.2f}x (bar "
            f"{TICK_BAR:g}x), open loop {open_loop_us:.2f} us = {open_loop_us / baseline_us:.2f}x"
        )
        assert stabilized_us > open_loop_us > 0.0
