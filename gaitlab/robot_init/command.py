"""`gaitlab robot init URDF --name NAME --out DIR`: inspect a URDF, write a commented robot.yaml."""

from __future__ import annotations

from pathlib import Path

from ruamel.yaml import YAML

from gaitlab.errors import UsageError
from gaitlab.files import write_atomically
from gaitlab.robot_init.inspect import KNEE_BEND_DEG, inspect_urdf
from gaitlab.robot_init.yaml_writer import robot_yaml_text
from runtime.robot.description_v2 import RobotDescriptionV2
from runtime.robot.meshes import search_folders
from runtime.robot.urdf_tree import read_urdf_tree


def robot_init(
    urdf: Path, name: str, out_dir: Path, force: bool = False, knee_bend_deg: float = KNEE_BEND_DEG
) -> tuple[Path, list[str]]:
    """Write `out_dir/robot.yaml`; returns its path and the questions left to fill in.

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
    RobotDescriptionV2.model_validate(YAML(typ="safe", pure=True).load(text))  # a failure here is a bug
    write_atomically(target, text.encode())
    return target, inspection.questions
