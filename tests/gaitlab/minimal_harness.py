"""A minimal perturbation harness for the Monte Carlo tests (the real one is issue 14's, in
runtime/sim/): two kinds, each one MuJoCo playback through the project's Player. Like the real one
it imports nothing of gaitlab.

- `torso_mass`: the torso's mass × `scale`;
- `floor_friction`: the sliding friction of every geom × `scale`.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass

from runtime.playback import play_on
from runtime.player import PlaybackResult
from runtime.robot.model import Robot
from runtime.sim.mujoco_backend import MujocoSim
from runtime.sim.robot_scene import compiled_scene
from runtime.table import JointTable


def _own_sim(robot: Robot) -> MujocoSim:
    """A simulation of its own model: the compiled scene is shared, and a trial changes its copy."""
    return MujocoSim(robot, copy.deepcopy(compiled_scene(robot)))


@dataclass(frozen=True)
class TorsoMass:
    parameters: tuple[str, ...] = ("scale",)

    def play(
        self, robot: Robot, tables: list[JointTable], parameters: Mapping[str, float], seed: int
    ) -> PlaybackResult:
        sim = _own_sim(robot)
        sim.model.body_mass[sim.model.body(robot.base_link).id] *= parameters["scale"]
        return play_on(robot, sim, tables, None, ground_truth=sim.ground_truth)


@dataclass(frozen=True)
class FloorFriction:
    parameters: tuple[str, ...] = ("scale",)

    def play(
        self, robot: Robot, tables: list[JointTable], parameters: Mapping[str, float], seed: int
    ) -> PlaybackResult:
        sim = _own_sim(robot)
        sim.model.geom_friction[:, 0] *= parameters["scale"]
        return play_on(robot, sim, tables, None, ground_truth=sim.ground_truth)


KINDS = {"torso_mass": TorsoMass(), "floor_friction": FloorFriction()}
