"""A minimal perturbation harness for the Monte Carlo tests (the real one is issue 14's, in
runtime/sim/): two kinds, each one MuJoCo playback through the project's Player.

- `torso_mass`: the torso's mass × `scale`;
- `floor_friction`: the sliding friction of every geom × `scale`.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from gaitlab.robustness import TrialOutcome
from runtime.playback import planned_displacement, play_on
from runtime.robot.model import Robot
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.robot_scene import compiled_scene
from runtime.table import JointTable


def _own_sim(robot: Robot) -> MujocoSim:
    """A simulation of its own model: the compiled scene is shared, and a trial changes its copy."""
    return MujocoSim(robot, copy.deepcopy(compiled_scene(robot)))


def _outcome(sim: MujocoSim, robot: Robot, tables: list[JointTable]) -> TrialOutcome:
    result = play_on(robot, sim, tables, None, ground_truth=sim.ground_truth)
    dx, dy, dyaw = planned_displacement(tables)
    got = result.displacement_xy_m if result.displacement_xy_m is not None else np.full(2, np.inf)
    heading = math.remainder(float(result.heading_change_rad) - dyaw, math.tau)
    return TrialOutcome(bool(result.fell), float(np.hypot(got[0] - dx, got[1] - dy)), heading)


@dataclass(frozen=True)
class TorsoMass:
    parameters: tuple[str, ...] = ("scale",)

    def play(self, robot: Robot, tables: list[JointTable], parameters: Mapping[str, float]) -> TrialOutcome:
        sim = _own_sim(robot)
        sim.model.body_mass[sim.model.body(robot.description.base_link).id] *= parameters["scale"]
        return _outcome(sim, robot, tables)


@dataclass(frozen=True)
class FloorFriction:
    parameters: tuple[str, ...] = ("scale",)

    def play(self, robot: Robot, tables: list[JointTable], parameters: Mapping[str, float]) -> TrialOutcome:
        sim = _own_sim(robot)
        sim.model.geom_friction[:, 0] *= parameters["scale"]
        return _outcome(sim, robot, tables)


KINDS = {"torso_mass": TorsoMass(), "floor_friction": FloorFriction()}
