"""Sole frames and contact rectangles from collision geometry, against the URDF's own sole links and
closed forms of the shapes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runtime.errors import InputError
from runtime.robot.foot_geometry import sole_from_collision
from runtime.robot.urdf_tree import read_urdf_tree
from tests.paths import ROBOTS
from tests.small_urdfs import ANKLE_HEIGHT_M, FOOT, box_stl, humanoid_urdf, write


@pytest.mark.parametrize("side", ["left", "right"])
def test_tulip_sole_is_its_sole_link(side: str) -> None:
    """TULip's URDF has sole links (written by hand at the bottom of the foot box): the derived sole is one."""
    tree = read_urdf_tree(ROBOTS / "tulip" / "tulip.urdf")
    sole = sole_from_collision(tree, f"{side}_foot")
    written = tree.joints[f"{side}_sole_joint"].transform_child_to_parent
    assert np.allclose(sole.transform_sole_to_foot, written, atol=1e-12)
    assert np.allclose(
        sole.contact_corners_in_sole_m, [[0.11, 0.06], [-0.11, 0.06], [-0.11, -0.06], [0.11, -0.06]]
    )
    assert sole.shrink == 1.0


def test_kestrel_rounded_sole_keeps_its_corners_inside() -> None:
    """The foot mesh is a 0.16 × 0.09 m rounded rectangle (corner radius 12 mm), its bottom 0.04 m below the ankle."""
    tree = read_urdf_tree(ROBOTS / "kestrel" / "kestrel.urdf")
    sole = sole_from_collision(tree, "foot_l")
    assert np.allclose(sole.transform_sole_to_foot[:3, 3], [0.015, 0.0, -0.04], atol=1e-9)
    assert np.allclose(sole.transform_sole_to_foot[:3, :3], np.eye(3))
    radius, hx, hy = 0.012, 0.08, 0.045
    for x, y in sole.contact_corners_in_sole_m:  # inside the rounded rectangle, by its closed form
        dx, dy = max(abs(x) - (hx - radius), 0.0), max(abs(y) - (hy - radius), 0.0)
        assert abs(x) <= hx and abs(y) <= hy and dx * dx + dy * dy <= radius**2 + 1e-12
    # and on the mesh's boundary (the largest such rectangle): the mesh draws each rounded corner with
    # 6 chords of 15°, which lie inside the arc by at most the sagitta r (1 - cos 7.5°)
    corner = sole.contact_corners_in_sole_m[0]
    dx, dy = corner[0] - (hx - radius), corner[1] - (hy - radius)
    assert radius - np.hypot(dx, dy) <= radius * (1 - np.cos(np.radians(7.5))) + 1e-9
    assert sole.height_m == pytest.approx(0.02)


def test_rotated_foot_link_gives_a_level_sole(tmp_path: Path) -> None:
    """A foot link turned by rpy (as CAD exports write them) with its box turned back: the sole is level."""
    text = humanoid_urdf().replace(
        '<child link="left_link6"/><origin xyz="0 0 0" rpy="0 0 0"/>',
        '<child link="left_link6"/><origin xyz="0 0 0" rpy="1.5708 0 1.5708"/>',
    )
    tree = read_urdf_tree(write(tmp_path, text))
    rotation = tree.transform_link_to_root("left_link6")[:3, :3]
    box = tree.links["left_link6"].collisions[0]
    object.__setattr__(box, "transform_geometry_to_link", box.transform_geometry_to_link.copy())
    box.transform_geometry_to_link[:3, :3] = rotation.T  # undo the link's rotation for the shape
    box.transform_geometry_to_link[:3, 3] = rotation.T @ np.array(
        [0.02, 0.0, -(ANKLE_HEIGHT_M - FOOT[2] / 2)]
    )
    sole = sole_from_collision(tree, "left_link6")
    sole_to_root = tree.transform_link_to_root("left_link6") @ sole.transform_sole_to_foot
    assert np.allclose(sole_to_root[:3, :3], np.eye(3), atol=1e-9)
    foot_origin = tree.transform_link_to_root("left_link6")[:3, 3]
    assert np.allclose(sole_to_root[:3, 3], foot_origin + [0.02, 0, -ANKLE_HEIGHT_M], atol=1e-9)
    assert np.allclose(np.abs(sole.contact_corners_in_sole_m), [FOOT[0] / 2, FOOT[1] / 2])


def test_mesh_foot_matches_the_same_box(tmp_path: Path) -> None:
    urdf = write(tmp_path, humanoid_urdf(foot="mesh:foot.stl"))
    (tmp_path / "foot.stl").write_bytes(box_stl(tuple(1000 * s for s in FOOT)))  # mm, scale 0.001
    mesh_sole = sole_from_collision(read_urdf_tree(urdf), "left_link6")
    box_sole = sole_from_collision(read_urdf_tree(write(tmp_path / "box", humanoid_urdf())), "left_link6")
    assert np.allclose(mesh_sole.transform_sole_to_foot, box_sole.transform_sole_to_foot, atol=1e-9)
    assert np.allclose(mesh_sole.contact_corners_in_sole_m, box_sole.contact_corners_in_sole_m, atol=1e-9)


@pytest.mark.parametrize("foot", ["sphere", "none"])
def test_no_flat_sole_is_refused_with_what_to_fill_in(tmp_path: Path, foot: str) -> None:
    tree = read_urdf_tree(write(tmp_path, humanoid_urdf(foot=foot)))
    with pytest.raises(InputError) as caught:
        sole_from_collision(tree, "left_link6")
    message = str(caught.value)
    assert "left_link6" in message and "robot.yaml" in message
    assert ("point or line contact" in message) == (foot == "sphere")
