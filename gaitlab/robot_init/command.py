"""`gaitlab robot init URDF --name NAME --out DIR`: inspect a URDF, write a commented robot.yaml."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from ruamel.yaml import YAML

from gaitlab.errors import UsageError
from gaitlab.files import write_atomically
from gaitlab.robot_init.inspect import KNEE_BEND_DEG, default_gains, inspect_urdf
from gaitlab.robot_init.posture import standing_for_com_height
from gaitlab.robot_init.yaml_writer import robot_yaml_text
from runtime.config import YamlDocument
from runtime.robot.description_v2 import Gains, RobotDescriptionV2
from runtime.robot.meshes import search_folders
from runtime.robot.model import Robot
from runtime.robot.resolve_v2 import resolve_description
from runtime.robot.urdf_tree import read_urdf_tree


def robot_init(
    urdf: Path,
    name: str,
    out_dir: Path,
    force: bool = False,
    knee_bend_deg: float = KNEE_BEND_DEG,
    com_height_m: float | None = None,
) -> tuple[Path, list[str]]:
    """Write `out_dir/robot.yaml`; returns its path and the questions left to fill in.

    The standing posture bends the knees by `knee_bend_deg`; with `com_height_m` it is then solved
    with the CLIK for that CoM height (`gaitlab.robot_init.posture`), and the gains follow it.

    Raises `InputError` (file, line, field) for a URDF it cannot use and `UsageError` for arguments.
    Nothing is written unless the whole file could be made and validates against the schema.
    """
    target = out_dir / "robot.yaml"
    if target.exists() and not force:
        raise UsageError(f"{target} exists; pass --force to overwrite it")
    if not urdf.is_file():
        raise UsageError(f"no such URDF file: {urdf}")
    tree = read_urdf_tree(urdf)
    inspection = inspect_urdf(tree, search_folders(), knee_bend_deg)
    text = robot_yaml_text(inspection, name, out_dir)
    data = YAML(typ="safe", pure=True).load(text)
    description = RobotDescriptionV2.model_validate(data)  # a failure here is a bug
    if com_height_m is not None:
        robot = Robot(out_dir, resolve_description(out_dir, YamlDocument(target, data, {}), description))
        q = standing_for_com_height(robot, com_height_m)
        inspection.standing_posture_deg = {
            name: round(float(np.degrees(angle)), 4)
            for name, angle in zip(robot.joint_names, q, strict=True)
            if abs(np.degrees(angle)) >= 5e-5
        }
        inspection.gains = default_gains(
            tree,
            inspection.legs,
            inspection.soles,
            list(inspection.gains),
            inspection.standing_posture_deg,
            {},
            Gains(),
        )
        text = robot_yaml_text(inspection, name, out_dir)
    write_atomically(target, text.encode())
    return target, inspection.questions
