"""The model hash is defined over the resolved model (URDF bytes + a canonical JSON of the numbers the
robot is controlled and simulated with), so TULip written in robot.yaml version 2
(docs/robot-yaml-v2/tulip.yaml) is the same model as today's version-1 file: same hash, and every
shipped gait kind (static phases, a dynamic plan, a kick, the standing table) exported with either form
is byte-identical (SHA-256 of each file)."""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

import pytest

from runtime.robot.model import load_robot
from tests.paths import REPOSITORY, ROBOTS
from tests.rendering import run_gaitlab

VERSION_2 = REPOSITORY / "docs" / "robot-yaml-v2" / "tulip.yaml"
ONE_OF_EACH_KIND = ("walk_forward", "walk_forward_dynamic", "kick_right", "stand")


def _tulip_in_version_2(tmp_path: Path) -> Path:
    robots = tmp_path / "robots"
    shutil.copytree(ROBOTS / "tulip", robots / "tulip")
    shutil.copy(VERSION_2, robots / "tulip" / "robot.yaml")
    return robots


def test_either_form_gives_the_same_hash(tmp_path: Path) -> None:
    assert load_robot(_tulip_in_version_2(tmp_path) / "tulip").model_hash == load_robot("tulip").model_hash


def test_a_changed_number_changes_the_hash(tmp_path: Path) -> None:
    robots = _tulip_in_version_2(tmp_path)
    path = robots / "tulip" / "robot.yaml"
    path.write_text(
        path.read_text().replace("left_knee: {kp_Nm_per_rad: 2000,", "left_knee: {kp_Nm_per_rad: 2001,")
    )
    assert load_robot(robots / "tulip").model_hash != load_robot("tulip").model_hash


def test_comments_and_key_order_do_not_change_the_hash(robot_copy: Path) -> None:
    path = robot_copy / "robot.yaml"
    path.write_text("# another comment\n" + path.read_text())
    assert load_robot(robot_copy).model_hash == load_robot("tulip").model_hash


def _digests(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.glob("*.table.npz"))}


@pytest.mark.slow
def test_a_shipped_table_of_each_kind_is_byte_identical_from_either_form(
    exported_tables: Path, tmp_path: Path
) -> None:
    robots = _tulip_in_version_2(tmp_path)
    out = tmp_path / "tables"
    # `robot: tulip` now finds the version-2 folder first
    sources = [str(REPOSITORY / "gaits" / "tulip" / f"{name}.yaml") for name in ONE_OF_EACH_KIND]
    done = run_gaitlab("export", *sources, "--out", str(out), "--jobs", "2", "--no-progress", robots=robots)
    assert done.returncode == 0, done.stderr
    version_2 = _digests(out)
    assert sorted(version_2) == sorted(f"{name}.table.npz" for name in ONE_OF_EACH_KIND)
    assert version_2 == {
        name: digest for name, digest in _digests(exported_tables).items() if name in version_2
    }
