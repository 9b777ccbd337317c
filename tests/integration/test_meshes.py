"""Meshes are found as ROS tools find them, read with trimesh, and a missing one is a clear error."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import trimesh

from gaitlab.cli import main
from runtime.errors import InputError
from runtime.robot.meshes import PACKAGE_PATH_VARIABLE, candidate_paths, load_mesh, search_folders
from runtime.robot.model import Robot
from runtime.robot.shapes import support, surface_points
from runtime.robot.urdf_tree import Geometry, read_urdf_tree
from tests.paths import ROBOTS
from tests.small_urdfs import box_stl, humanoid_urdf, write

MESH = "package://feet_pkg/meshes/foot.stl"


def _robot_with_mesh_feet(tmp_path: Path) -> Path:
    return write(tmp_path / "feet_pkg" / "urdf", humanoid_urdf(foot=f"mesh:{MESH}"))


def _foot_geometry(path: Path) -> tuple:
    tree = read_urdf_tree(path)
    return tree, tree.links["left_link6"].collisions[0]


def test_package_found_in_the_urdf_folder_tree_by_name(tmp_path: Path) -> None:
    urdf = _robot_with_mesh_feet(tmp_path)
    (tmp_path / "feet_pkg" / "meshes").mkdir()
    (tmp_path / "feet_pkg" / "meshes" / "foot.stl").write_bytes(box_stl((200, 100, 20)))
    tree, geometry = _foot_geometry(urdf)
    mesh = load_mesh(tree, geometry, [])
    assert mesh.path == tmp_path / "feet_pkg" / "meshes" / "foot.stl"
    assert np.allclose(mesh.vertices_m.max(axis=0), [0.1, 0.05, 0.01])  # scale 0.001 applied


def test_package_found_by_its_package_xml(tmp_path: Path) -> None:
    folder = tmp_path / "any_folder_name"
    urdf = write(folder / "urdf", humanoid_urdf(foot=f"mesh:{MESH}"))
    (folder / "package.xml").write_text("<package><name>feet_pkg</name></package>")
    (folder / "meshes").mkdir()
    (folder / "meshes" / "foot.stl").write_bytes(box_stl((10, 10, 10)))
    tree, geometry = _foot_geometry(urdf)
    assert load_mesh(tree, geometry, []).path == folder / "meshes" / "foot.stl"


@pytest.mark.parametrize("variable", [PACKAGE_PATH_VARIABLE, "ROS_PACKAGE_PATH"])
def test_package_found_on_the_search_path(
    tmp_path: Path, variable: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    urdf = write(tmp_path / "robot", humanoid_urdf(foot=f"mesh:{MESH}"))
    shelf = tmp_path / "shelf"
    (shelf / "feet_pkg" / "meshes").mkdir(parents=True)
    (shelf / "feet_pkg" / "meshes" / "foot.stl").write_bytes(box_stl((10, 10, 10)))
    monkeypatch.setenv(variable, f"/nonexistent:{shelf}")
    tree, geometry = _foot_geometry(urdf)
    assert load_mesh(tree, geometry, search_folders()).path == shelf / "feet_pkg" / "meshes" / "foot.stl"


def test_missing_mesh_names_line_link_and_every_path_tried(tmp_path: Path) -> None:
    urdf = write(tmp_path / "robot", humanoid_urdf(foot=f"mesh:{MESH}"))
    tree, geometry = _foot_geometry(urdf)
    extra = tmp_path / "extra"
    with pytest.raises(InputError) as caught:
        load_mesh(tree, geometry, [extra])
    problem = caught.value.problems[0]
    assert problem.line == geometry.line and problem.field == "link[left_link6].collision[0].geometry"
    assert f"mesh '{MESH}' of link 'left_link6' not found" in problem.message
    for tried in candidate_paths(MESH, urdf, [extra]):
        assert str(tried) in problem.message
    assert str(extra / "feet_pkg" / "meshes" / "foot.stl") in problem.message
    assert "ROS_PACKAGE_PATH" in problem.message


def test_unreadable_mesh_is_an_input_error(tmp_path: Path) -> None:
    urdf = write(tmp_path / "robot", humanoid_urdf(foot="mesh:foot.stl"))
    (tmp_path / "robot" / "foot.stl").write_bytes(b"solid nothing here\n")
    tree, geometry = _foot_geometry(urdf)
    with pytest.raises(InputError, match=r"foot\.stl of link 'left_link6'"):
        load_mesh(tree, geometry, [])


def test_relative_and_file_uris(tmp_path: Path) -> None:
    urdf = tmp_path / "r" / "x.urdf"
    assert candidate_paths("meshes/a.stl", urdf, []) == [(tmp_path / "r" / "meshes" / "a.stl").resolve()]
    assert candidate_paths("file:///abs/a.stl", urdf, []) == [Path("/abs/a.stl")]


def _geometry(kind: str, size: tuple[float, ...]) -> Geometry:
    return Geometry("l", "visual", 0, kind, size, np.eye(4), None, (1, 1, 1), 1, 1)


@pytest.mark.parametrize(
    ("kind", "size"), [("box", (0.2, 0.1, 0.05)), ("cylinder", (0.03, 0.4)), ("sphere", (0.07,))]
)
def test_support_function_against_dense_sampling(kind: str, size: tuple[float, ...]) -> None:
    geometry = _geometry(kind, size)
    rng = np.random.default_rng(5)
    if kind == "box":
        dense = rng.uniform(-1, 1, (200000, 3)) * np.asarray(size) / 2
        dense = np.vstack([dense, surface_points(geometry, None)])
    elif kind == "cylinder":
        angle, z = rng.uniform(0, 2 * math.pi, 200000), rng.uniform(-size[1] / 2, size[1] / 2, 200000)
        dense = np.column_stack([size[0] * np.cos(angle), size[0] * np.sin(angle), z])
    else:
        v = rng.normal(size=(200000, 3))
        dense = size[0] * v / np.linalg.norm(v, axis=1, keepdims=True)
    for _ in range(20):
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        exact = support(geometry, None, d)
        assert exact >= np.max(dense @ d) - 1e-12
        assert exact - np.max(dense @ d) < 2e-3 * max(size)


def test_kestrel_meshes_are_closed_and_outward() -> None:
    for path in sorted((ROBOTS / "kestrel" / "meshes").glob("*.stl")):
        mesh = trimesh.load_mesh(path)
        assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0, path.name


def test_robot_folder_mesh_error_reaches_the_cli_as_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    urdf = write(tmp_path / "robot", humanoid_urdf(foot=f"mesh:{MESH}"))
    code = main(["robot", "init", str(urdf), "--name", "small", "--out", str(tmp_path / "out")])
    captured = capsys.readouterr()
    assert code == 2 and "Traceback" not in captured.err
    assert "not found" in captured.err and "left_link6" in captured.err
    assert not (tmp_path / "out").exists()


def test_heights_from_visuals_with_meshes_and_primitives(tulip: Robot) -> None:
    """TULip (boxes, cylinders) against today's exact height; Kestrel (meshes) against its README's lengths."""
    from gaitlab.robot_info import standing_height_m
    from runtime.robot.shapes import visual_extent_z_m

    tree = read_urdf_tree(ROBOTS / "tulip" / "tulip.urdf")
    _, top = visual_extent_z_m(tree, [])
    sole_z = tree.transform_link_to_root("left_sole")[2, 3]
    assert top - sole_z == pytest.approx(standing_height_m(tulip), abs=1e-12)
    kestrel = read_urdf_tree(ROBOTS / "kestrel" / "kestrel.urdf")
    low, high = visual_extent_z_m(kestrel, [])
    legs = 0.055 + 0.035 + 0.035 + 0.17 + 0.20 + 0.04  # pelvis origin → sole
    assert low == pytest.approx(-legs, abs=1e-12)
    assert high == pytest.approx(0.05 + 0.21 + 0.04 + 0.085, abs=1e-12)  # pelvis origin → top of head


def test_height_of_a_robot_whose_meshes_are_missing_is_an_error(tmp_path: Path) -> None:
    from runtime.robot.shapes import visual_extent_z_m

    text = humanoid_urdf().replace(
        "</robot>",
        '<link name="x"><visual><geometry><mesh filename="package://gone/x.stl"/></geometry></visual></link><joint name="xj" type="fixed"><parent link="torso"/><child link="x"/></joint></robot>',
    )
    with pytest.raises(InputError, match=re.escape("mesh 'package://gone/x.stl' of link 'x' not found")):
        visual_extent_z_m(read_urdf_tree(write(tmp_path, text)), [])
    with pytest.raises(ValueError, match="no visual geometry"):
        visual_extent_z_m(read_urdf_tree(write(tmp_path / "b", humanoid_urdf())), [])
