"""Get-up trials in MuJoCo (`gaitlab getup`): the robot laid on the floor in random poses (face down,
face up, on either side; random joint angles and yaw), then the on-board sequence (`runtime.getup`)
stands it up through the project's `Player` with the get-up tables (docs/getup.md)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from runtime.errors import InputError
from runtime.getup import TABLES, GetUp
from runtime.player import Player
from runtime.robot.model import Robot
from runtime.table import SUFFIX, JointTable, read_table
from runtime.table_validation import validate_table

if TYPE_CHECKING:
    from runtime.sim.getup_run import GetUpRun, LyingStart

STARTS = ("FACE_DOWN", "FACE_UP", "LEFT_SIDE", "RIGHT_SIDE")
"""Trials cycle through these starts (`runtime.sim.getup_run.LyingStart`)."""


@dataclass(frozen=True)
class Trial:
    """One trial: how the robot was laid down and what the get-up did."""

    index: int
    start: LyingStart
    run: GetUpRun


def get_up_tables(robot: Robot, folder: Path) -> tuple[dict[str, JointTable], dict[str, str]]:
    """The get-up tables (`runtime.getup.TABLES`) in `folder` that the runtime accepts for `robot`, and
    why each other one is refused (as the robot would refuse it at start-up)."""
    tables, refused = {}, {}
    for name in TABLES:
        path = folder / f"{name}{SUFFIX}"
        if not path.is_file():
            refused[name] = f"no table {path} (gaitlab export examples/getup --out {folder})"
            continue
        try:
            table = read_table(path)
            validate_table(table, robot, path, robot.control_period_s)
        except InputError as error:
            refused[name] = str(error).replace("\n", "; ")
            continue
        tables[name] = table
    return tables, refused


def run_trial(
    robot: Robot, tables: dict[str, JointTable], index: int, seed: int, time_limit_s: float
) -> Trial:
    """Trial `index`: start `STARTS[index % 4]`, its pose drawn from `seed` + `index`."""
    from runtime.sim.getup_run import LyingStart, get_up, lay_down
    from runtime.sim.mujoco_backend import MujocoSim

    rng = np.random.default_rng(seed + index)
    start = LyingStart[STARTS[index % len(STARTS)]]
    sim = MujocoSim(robot)
    player = Player(robot, sim)
    state = lay_down(sim, start, rng)
    sequence = GetUp()
    sequence.fell(state.time_s, f"laid down {start.name.lower()}")
    run = get_up(sim, player, tables, state, sequence, time_limit_s)
    return Trial(index, start, run)


@dataclass(frozen=True)
class TrialTask:
    """One trial as a worker process gets it: where the robot and the tables are, and which trial."""

    robot_folder: Path
    tables_folder: Path
    index: int
    seed: int
    time_limit_s: float


def trial_of(task: TrialTask) -> Trial:
    """`run_trial` of a `TrialTask` (in a worker process)."""
    from runtime.robot.model import load_robot

    robot = load_robot(task.robot_folder)
    return run_trial(
        robot, get_up_tables(robot, task.tables_folder)[0], task.index, task.seed, task.time_limit_s
    )
