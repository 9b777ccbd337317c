"""Benchmark: a get-up evaluation on the fast path (`runtime.sim.getup_rollout`, the PD law as MuJoCo
actuators) against the runtime's playback (`runtime.sim.getup_run.get_up` through `Player`) in the same
run, same PD-only tables from the same lying poses: CPU-time ratio and where each ends (fall time,
torso position and tilt). Ratios and differences, no wall-time assertions; `make bench`."""

from __future__ import annotations

import math
import os
import time

import numpy as np

from gaitlab.getup_search import search_table
from gaitlab.getup_templates import TEMPLATES
from runtime.getup import GetUp
from runtime.player import Player
from runtime.robot.model import load_robot
from runtime.sim.getup_rollout import lying_pose, rollouts, servo_model
from runtime.sim.getup_run import LyingStart, get_up, lay_down
from runtime.sim.mujoco_backend import MujocoSim

CASES = [
    ("face_down", 1),
    ("face_down", 2),
    ("face_down_rock", 3),
    ("face_up_throw", 1),
    ("face_up_throw", 2),
]


def test_fast_rollout_against_runtime_playback() -> None:
    robot = load_robot("tulip")
    model = servo_model(robot)
    fast_s = runtime_s = 0.0
    worst_time, worst_position, worst_tilt = 0.0, 0.0, 0.0
    for name, seed in CASES:
        template = TEMPLATES[name]
        table, _ = search_table(template, template.middle())
        start = LyingStart[template.start]
        before = time.process_time()
        pose = lying_pose(robot, start, seed)
        fast = rollouts(robot, model, table, [pose])[0]
        fast_s += time.process_time() - before
        before = time.process_time()
        sim = MujocoSim(robot)
        state = lay_down(sim, start, np.random.default_rng(seed))
        sequence = GetUp(max_failures=1)
        sequence.fell(state.time_s, "laid down")
        run = get_up(sim, Player(robot, sim), {template.name: table}, state, sequence, 15.0)
        runtime_s += time.process_time() - before
        ended = [e.time_s - state.time_s for e in run.events if e.what in ("get_up_failed", "standing")]
        fast_end = fast.fell_at_s if fast.fell_at_s is not None else fast.time_to_stand_s
        position = float(np.linalg.norm(fast.torso_position_m - sim.base_pose()[0]))
        tilt = math.degrees(abs(fast.final_tilt_rad - run.final_tilt_rad))
        if fast_end is not None and ended:
            worst_time = max(worst_time, abs(fast_end - ended[-1]))
        worst_position, worst_tilt = max(worst_position, position), max(worst_tilt, tilt)
        print(
            f"{name} seed {seed}: fast ends {fast_end} s stood {fast.stood}, runtime ends {ended} s stood "
            f"{run.stood}; torso {position * 1000:.1f} mm, tilt {tilt:.2f} deg apart"
        )
    print(
        f"CPU: fast {fast_s:.2f} s, runtime {runtime_s:.2f} s, ratio {runtime_s / fast_s:.2f}x "
        f"(load {os.getloadavg()[0]:.1f}); worst: end {worst_time * 1000:.0f} ms, torso "
        f"{worst_position * 1000:.1f} mm, tilt {worst_tilt:.2f} deg"
    )
    assert worst_position < 0.02 and worst_tilt < 2.0
