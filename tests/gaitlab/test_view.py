"""Rerun recordings of gaits and of MuJoCo runs, read back with rerun's own tooling (`rerun rrd
print`, `rerun.chunk.RrdReader`): entity paths, time ranges, link geometry, and the geometry they
show (base pose, joint transforms, margin segment). No test ever opens a viewer."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gaitlab.cli import main
from gaitlab.present.rerun.scene import (
    GaitScene,
    quaternions_xyzw,
    revolute_joint_quaternions_xyzw,
    torso_to_world,
)
from runtime.maths.rotations import rotation_of_quat_wxyz, rpy_of_quat_wxyz
from runtime.robot.model import Robot
from tests.paths import REPOSITORY

RERUN = Path(sys.executable).parent / "rerun"

SHORT_WALK = """robot: tulip
description: two short steps for the recording tests
walk:
  steps: 2
  step_length_m: 0.08
  com_height_m: 0.62
  durations_s: {initial: 0.6, single_support: 1.0, double_support: 0.6, final: 0.6}
"""


@pytest.fixture(autouse=True)
def _no_viewer(monkeypatch: pytest.MonkeyPatch) -> None:
    """No display, and spawning a viewer fails loudly."""
    import rerun as rr

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("a test tried to spawn a rerun viewer")

    monkeypatch.setattr(rr, "spawn", refuse)


@pytest.fixture(scope="session")
def walk_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("gaits") / "short_walk.yaml"
    path.write_text(SHORT_WALK)
    return path


@pytest.fixture(scope="session")
def walk_analysis(walk_file: Path):  # type: ignore[no-untyped-def]
    from gaitlab.analysis import analyser_for
    from gaitlab.phases.load import load_gait

    gait = load_gait(walk_file)
    return analyser_for(gait).analyse(gait)


@pytest.fixture(scope="session")
def walk_table(walk_file: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    from gaitlab.export import export_one

    result = export_one(walk_file, tmp_path_factory.mktemp("tables"), ("npz",), None)
    return result.outputs[0]


@pytest.fixture(scope="session")
def walk_recording(walk_file: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    from gaitlab.present.rerun.gait import record_gait

    out = tmp_path_factory.mktemp("rrd") / "short_walk.rrd"
    assert record_gait(walk_file, out, spawn=False) == out
    return out


def _printed_entities(path: Path) -> set[str]:
    """Entity paths of the recording store as `rerun rrd print` lists them (blueprint entities left
    out), after `rerun rrd verify` found every archetype and component well-formed."""
    subprocess.run([str(RERUN), "rrd", "verify", str(path)], capture_output=True, check=True)
    result = subprocess.run(
        [str(RERUN), "rrd", "print", str(path)], capture_output=True, text=True, check=True
    )
    entities = set()
    for line in result.stdout.splitlines():
        if line.startswith("Chunk(") and " - /" in line:
            entity = line.split(" - ")[1].strip()
            if not entity.startswith(("/view/", "/container/", "/viewport", "/__properties")):
                entities.add(entity)
    return entities


def _chunks(path: Path) -> list:
    import rerun as rr

    return rr.chunk.RrdReader(path).stream().to_chunks()


def _time_range_s(path: Path, timeline: str, entity: str | None = None) -> tuple[float, float]:
    """Earliest and latest time [s] of any row on `timeline` (of one entity, or of all)."""
    times = []
    for chunk in _chunks(path):
        if timeline in chunk.timeline_names and (entity is None or chunk.entity_path == entity):
            column = chunk.to_record_batch().column(timeline).cast("int64").to_numpy()
            times.extend([column.min(), column.max()])
    return min(times) * 1e-9, max(times) * 1e-9


def _column(path: Path, entity: str, component: str) -> list:
    """The values of a component of an entity, over all its (temporal) rows."""
    values: list = []
    for chunk in _chunks(path):
        batch = chunk.to_record_batch()
        if chunk.entity_path == entity and component in batch.schema.names:
            values.extend(batch.column(component).to_pylist())
    return values


def _linked_links(robot: Robot) -> list[str]:
    """Links of the URDF that carry visual geometry."""
    import xml.etree.ElementTree as ET

    root = ET.parse(robot.urdf_path).getroot()
    return [link.get("name", "") for link in root.iter("link") if link.find("visual") is not None]


# ---- gait recordings --------------------------------------------------------------------------
def test_gait_recording_has_robot_balance_feet_and_plots(walk_recording: Path, tulip: Robot) -> None:
    entities = _printed_entities(walk_recording)
    expected = {
        "/world",
        "/robot/base_pose",
        "/robot/tf_static",
        "/world/com",
        "/world/com_projection",
        "/world/zmp",
        "/world/support_polygon",
        "/world/margin",
        "/world/swing_path/left",
        "/world/swing_path/right",
        "/world/footprints/left",
        "/world/footprints/right",
        "/phase/log",
        "/phase/current",
        "/plots/margin_m",
        "/plots/margin_m/required",
        "/plots/alpha",
    }
    for joint in tulip.joint_names:
        expected |= {
            f"/robot/joint_transforms/{joint}",
            f"/plots/joint_angle_deg/{joint}",
            f"/plots/joint_angle_deg/{joint}/limits",
            f"/plots/joint_velocity_deg_s/{joint}",
            f"/plots/joint_velocity_deg_s/{joint}/limits",
            f"/plots/gravity_torque_Nm/{joint}",
            f"/plots/gravity_torque_Nm/{joint}/peak",
            f"/plots/gravity_torque_Nm/{joint}/continuous",
        }
    links = _linked_links(tulip)
    assert len(links) >= 14  # torso, head, arms, both legs
    expected |= {f"/robot/tulip/visual_geometries/{link}/visual_0" for link in links}
    assert expected <= entities, sorted(expected - entities)
    assert not [e for e in entities if "collision_geometries" in e]


def test_gait_recording_spans_the_gait(walk_recording: Path, walk_analysis) -> None:  # type: ignore[no-untyped-def]
    duration = walk_analysis.gait.duration_s
    last_sample = walk_analysis.trajectory.time_s[-1]
    start, end = _time_range_s(walk_recording, "gait_time")
    assert start == 0.0
    assert end == pytest.approx(last_sample, abs=1e-9)
    assert last_sample == pytest.approx(duration, abs=1e-3)
    for entity in ("/robot/base_pose", "/robot/joint_transforms/left_knee", "/plots/margin_m", "/world/com"):
        assert _time_range_s(walk_recording, "gait_time", entity) == pytest.approx(
            (0.0, last_sample), abs=1e-9
        )
    from gaitlab.present.rerun.gait import shown_rows

    rows = len(_column(walk_recording, "/robot/joint_transforms/left_knee", "Transform3D:quaternion"))
    assert rows == len(shown_rows(GaitScene.of_analysis(walk_analysis)))
    assert rows < len(walk_analysis.trajectory) / 5  # 100 Hz (and a few more), not 1 kHz


def test_link_geometry_and_phase_log(walk_recording: Path, walk_analysis) -> None:  # type: ignore[no-untyped-def]
    boxes = _column(walk_recording, "/robot/tulip/visual_geometries/torso/visual_0", "Boxes3D:half_sizes")
    assert boxes and np.allclose(boxes[0][0], [0.09, 0.14, 0.23], atol=1e-6)
    texts = [row[0] for row in _column(walk_recording, "/phase/log", "TextLog:text")]
    names = [phase.name for phase in walk_analysis.gait.phases]
    assert len(texts) == len(names)
    assert all(name in text for name, text in zip(names, texts, strict=True))
    polygons = _column(walk_recording, "/world/support_polygon", "LineStrips3D:strips")
    assert len(polygons) == len(names)  # one polygon per phase, logged when the phase starts


def test_table_recording_shows_what_the_phase_file_shows(
    walk_table: Path, walk_analysis, tulip: Robot, tmp_path: Path
) -> None:  # type: ignore[no-untyped-def]
    from gaitlab.present.rerun.gait import record_gait
    from runtime.table import read_table

    from_table = GaitScene.of_table(read_table(walk_table), tulip)
    from_file = GaitScene.of_analysis(walk_analysis)
    assert len(from_table.polygons_in_world_m) == len(from_file.polygons_in_world_m)
    for a, b in zip(from_table.polygons_in_world_m, from_file.polygons_in_world_m, strict=True):
        assert a is not None and b is not None
        assert np.allclose(a, b, atol=1e-9)
    assert np.allclose(from_table.transform_torso_to_world, from_file.transform_torso_to_world, atol=1e-9)
    assert np.allclose(from_table.nearest_edge_point_m, from_file.nearest_edge_point_m, atol=1e-9)
    out = tmp_path / "table.rrd"
    assert record_gait(walk_table, out) == out
    entities = _printed_entities(out)
    assert {"/robot/base_pose", "/world/margin", "/plots/joint_angle_deg/left_knee"} <= entities
    assert _time_range_s(out, "gait_time")[1] == pytest.approx(walk_analysis.gait.duration_s, abs=1e-3)


def test_base_pose_puts_the_feet_where_the_gait_has_them(walk_analysis) -> None:  # type: ignore[no-untyped-def]
    """Torso pose in the world ∘ forward kinematics of each sole = the gait's sole poses (the stance
    foot exactly, the swing foot to the IK's tracking error)."""
    import pinocchio as pin

    scene = GaitScene.of_analysis(walk_analysis)
    robot = scene.robot
    model = robot.pinocchio_fixed_base
    data = model.createData()
    torso = scene.transform_torso_to_world
    for k in range(0, len(scene), 97):
        pin.framesForwardKinematics(model, data, robot.to_pinocchio(scene.q_rad[k]))
        for side in ("left", "right"):
            sole = torso[k] @ data.oMf[model.getFrameId(robot.sole_frame(side))].homogeneous
            stance = scene.stance_is_left[k] == (side == "left")
            tolerance = 1e-9 if stance else 1e-4
            assert np.allclose(sole, scene.sole_to_world(side)[k], atol=tolerance), (k, side)


def test_joint_transforms_are_rerun_urdf_transforms(tulip: Robot) -> None:
    import rerun as rr

    tree = rr.urdf.UrdfTree.from_file_path(tulip.urdf_path)
    angles = np.random.default_rng(1).uniform(-1.5, 1.5, 7)
    for name in tulip.joint_names:
        joint = tree.get_joint_by_name(name)
        ours = revolute_joint_quaternions_xyzw(joint.origin_rpy, joint.axis, angles)
        for angle, quaternion in zip(angles, ours, strict=True):
            theirs = joint.compute_transform(float(angle), clamp=False)
            expected = np.asarray(theirs.quaternion.as_arrow_array().to_pylist()[0])
            assert min(np.abs(quaternion - expected).max(), np.abs(quaternion + expected).max()) < 1e-6


def test_margin_segment_runs_from_the_com_projection_to_the_nearest_edge(walk_analysis) -> None:  # type: ignore[no-untyped-def]
    scene = GaitScene.of_analysis(walk_analysis)
    length = np.linalg.norm(scene.nearest_edge_point_m - scene.position_com_in_world_m[:, :2], axis=1)
    inside = scene.static_margin_m > 0
    assert inside.all()
    # inside a convex polygon the distance to the boundary is the smallest half-plane distance
    assert np.allclose(length[inside], scene.static_margin_m[inside], atol=1e-9)


def test_swing_paths_and_footprints(walk_analysis) -> None:  # type: ignore[no-untyped-def]
    scene = GaitScene.of_analysis(walk_analysis)
    for side in ("left", "right"):
        paths = scene.swing_paths_m(side)
        prints = scene.footprints_m(side)
        assert len(paths) >= 1 and len(prints) == len(paths) + 1
        for path in paths:
            assert path[0, 2] == pytest.approx(0.0, abs=1e-9) and path[-1, 2] == pytest.approx(0.0, abs=1e-9)
            assert path[:, 2].max() > 0.01
        for outline in prints:
            assert outline.shape == (5, 3) and np.allclose(outline[0], outline[-1])
            assert np.allclose(outline[:, 2], 0.0, atol=1e-9)


def test_package_mesh_paths_are_resolved_and_logged(tmp_path: Path) -> None:
    import rerun as rr

    from gaitlab.present.rerun.robot import log_urdf

    folder = tmp_path / "bot"
    (folder / "meshes").mkdir(parents=True)
    (folder / "meshes" / "tet.stl").write_text(
        "solid t\nfacet normal 0 0 -1\n outer loop\n  vertex 0 0 0\n  vertex 0.1 0 0\n  vertex 0 0.1 0\n"
        " endloop\nendfacet\nendsolid t\n"
    )
    (folder / "bot.urdf").write_text(
        '<?xml version="1.0"?><robot name="bot"><link name="base"><visual><geometry>'
        '<mesh filename="package://bot/meshes/tet.stl"/></geometry></visual></link></robot>'
    )
    out = tmp_path / "bot.rrd"
    rec = rr.RecordingStream("gaitlab_test")
    rec.save(out)
    log_urdf(rec, folder / "bot.urdf")
    rec.flush()
    rec.disconnect()
    assert _column(out, "/robot/bot/visual_geometries/base/visual_0", "Asset3D:blob")


def test_view_command_writes_a_recording_without_a_display(
    walk_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["view", str(walk_file)]) == 0
    assert (tmp_path / "short_walk.rrd").stat().st_size > 0
    assert "no display" in capsys.readouterr().out
    saved = tmp_path / "out" / "walk.rrd"
    assert main(["view", str(walk_file), "--save", str(saved)]) == 0
    assert saved.stat().st_size > 0


def test_a_viewer_that_cannot_start_means_a_file(
    walk_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import rerun as rr

    from gaitlab.present.rerun.gait import record_gait

    calls = []

    def broken(**kwargs: object) -> None:
        calls.append(kwargs)
        raise RuntimeError("no viewer binary here")

    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setattr(rr, "spawn", broken)
    monkeypatch.chdir(tmp_path)
    assert record_gait(walk_file, None, spawn=True) == Path("short_walk.rrd")
    assert calls and calls[0]["connect"] is False
    assert (tmp_path / "short_walk.rrd").stat().st_size > 0


def test_view_command_refuses_a_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["view", str(tmp_path / "nope.yaml")]) == 2
    assert "no such file" in capsys.readouterr().err


# ---- playback recordings ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def stand_tables(tmp_path_factory: pytest.TempPathFactory, tulip: Robot):  # type: ignore[no-untyped-def]
    from gaitlab.export import export_one
    from runtime.table_validation import load_sequence

    table = export_one(
        REPOSITORY / "gaits" / "tulip" / "stand.yaml", tmp_path_factory.mktemp("stand"), ("npz",), None
    )
    return load_sequence([table.outputs[0]], tulip, tulip.control_period_s)


@pytest.fixture(scope="module")
def stand_playback(stand_tables, tulip: Robot):  # type: ignore[no-untyped-def]
    from runtime.sim.playback import play_on_mujoco

    return play_on_mujoco(tulip, stand_tables, duration_s=2.0)


def test_playback_recording_has_joints_torques_forces_attitude_and_events(
    stand_playback, stand_tables, tulip: Robot, tmp_path: Path
) -> None:  # type: ignore[no-untyped-def]
    from gaitlab.present.rerun.playback import planned_footprints_m, record_playback
    from runtime.safety import SafetyEvent, SafetyState

    fall = SafetyEvent(SafetyState.FALL, 1.5, "torso tilt 40 deg (injected by the test)")
    result = dataclasses.replace(stand_playback, safety_events=[fall], fell=True)
    out = tmp_path / "stand.rrd"
    assert record_playback(result, tulip, out, table_names=["stand"], tables=stand_tables) == out
    entities = _printed_entities(out)
    expected = {
        "/plots/foot_force_N/left",
        "/plots/foot_force_N/right",
        "/plots/torso_attitude_deg",
        "/plots/damping",
        "/events",
        "/robot/base_pose",
        "/world/com",
        "/world/footprints/left",
        "/world/footprints/right",
        "/world/planned_footprints/left",
        "/world/planned_footprints/right",
    }
    for side in ("left", "right"):
        logged = _column(out, f"/world/planned_footprints/{side}", "LineStrips3D:strips")[0]
        assert np.allclose(logged, planned_footprints_m(stand_tables, tulip, side), atol=1e-6)  # float32
    for joint in tulip.joint_names:
        expected |= {
            f"/plots/joint_angle_deg/{joint}",
            f"/plots/torque_Nm/{joint}",
            f"/robot/joint_transforms/{joint}",
        }
    assert expected <= entities, sorted(expected - entities)
    start, end = _time_range_s(out, "sim_time")
    assert start == pytest.approx(0.0, abs=1e-9)
    assert end == pytest.approx(2.0, abs=2e-3)
    forces = np.array([row for row in _column(out, "/plots/foot_force_N/left", "Scalars:scalars")])
    assert forces.shape[1] == 4 and forces[-1].sum() > 50.0  # standing: the left foot carries weight
    torques = np.array(_column(out, "/plots/torque_Nm/left_knee", "Scalars:scalars"))
    assert torques.shape[1] == 3  # PD, gravity, sent
    limits = np.array(_column(out, "/plots/torque_Nm/left_knee/limits", "Scalars:scalars"))
    peak = tulip.limits.torque_Nm[tulip.joint_index("left_knee")]
    assert np.allclose(limits, [[peak, -peak], [peak, -peak]])  # a line of two samples
    assert np.allclose(torques[:, 0] + torques[:, 1], torques[:, 2], atol=1e-9)
    texts = [row[0] for row in _column(out, "/events", "TextLog:text")]
    levels = [row[0] for row in _column(out, "/events", "TextLog:level")]
    assert any(text.startswith("start") for text in texts)
    assert any("stand starts" in text for text in texts)
    assert "ERROR" in levels and any("torso tilt 40 deg" in text for text in texts)
    assert _time_range_s(out, "sim_time", "/events")[1] == pytest.approx(2.0, abs=2e-3)


def _sole(x_m: float, y_m: float, yaw_rad: float) -> np.ndarray:
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    return np.array([[c, -s, 0.0, x_m], [s, c, 0.0, y_m], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


def _stepping_table(tulip: Robot, placements: dict[str, list[tuple[float, float, float]]], gait_from_world):  # type: ignore[no-untyped-def]
    """A table of 90 rows whose feet stand at `placements` (x, y, yaw per side: one placement for
    all rows, or two: rows 0–29 and 60–89, the foot in the air between), its sole poses given in a
    gait frame `gait_from_world` (4, 4) away from the sequence's world."""
    from tests.runtime.tables import synthetic_table

    table = synthetic_table(tulip, 89 * tulip.control_period_s)
    rows = len(table.arrays["time_s"])
    assert rows == 90
    for side, where in placements.items():
        poses = np.empty((rows, 4, 4))
        contact = np.ones(rows, bool)
        poses[:] = gait_from_world @ _sole(*where[0])
        if len(where) == 2:
            contact[30:60] = False
            poses[45:] = gait_from_world @ _sole(*where[1])
        table.arrays[f"transform_{side}_sole_to_world"] = poses
        table.arrays[f"contact_{side}"] = contact
    return table


def test_planned_footprints_are_the_soles_corners_at_every_placement(tulip: Robot) -> None:
    """Two tables played in turn, each planned in its own gait frame: the footprints land where the
    closed form (x + c·cx − s·cy, y + s·cx + c·cy) of each placement puts its sole's corners, in the
    world where the first table's R starts at the origin, and the second table where the first ends."""
    from gaitlab.present.rerun.playback import planned_footprints_m

    # in the world: R starts at the origin; the right foot steps to (0.1, −0.09, 0.2 rad): R ends at
    # (0.05, 0) with heading 0.1; then the left foot steps to (0.2, 0.1, 0.4 rad)
    first = {"left": [(0.0, 0.09, 0.0)], "right": [(0.0, -0.09, 0.0), (0.1, -0.09, 0.2)]}
    second = {"left": [(0.0, 0.09, 0.0), (0.2, 0.1, 0.4)], "right": [(0.1, -0.09, 0.2)]}
    tables = [
        _stepping_table(tulip, first, _sole(1.5, -2.0, 0.7)),
        _stepping_table(tulip, second, _sole(-0.3, 0.4, -2.5)),
    ]
    expected = {  # each placement once: a foot standing from one table into the next is one
        "left": [(0.0, 0.09, 0.0), (0.2, 0.1, 0.4)],
        "right": [(0.0, -0.09, 0.0), (0.1, -0.09, 0.2)],
    }
    for side, placements in expected.items():
        corners = tulip.contact_corners_in_sole_m(side)  # type: ignore[arg-type]
        prints = planned_footprints_m(tables, tulip, side)  # type: ignore[arg-type]
        assert len(prints) == len(placements)
        for outline, (x, y, yaw) in zip(prints, placements, strict=True):
            c, s = np.cos(yaw), np.sin(yaw)
            closed_form = np.column_stack(
                [
                    x + c * corners[:, 0] - s * corners[:, 1],
                    y + s * corners[:, 0] + c * corners[:, 1],
                    0 * corners[:, 0],
                ]
            )
            assert np.allclose(outline, np.vstack([closed_form, closed_form[:1]]), atol=1e-12)


def test_playback_attitude_is_the_imu_quaternion(stand_playback) -> None:  # type: ignore[no-untyped-def]
    quat = stand_playback.log.quat_torso_wxyz
    rpy = rpy_of_quat_wxyz(quat)
    assert np.all(np.abs(rpy[:, :2]) < np.radians(5))  # standing upright
    assert np.allclose(
        quaternions_xyzw(rotation_of_quat_wxyz(quat))[:, [3, 0, 1, 2]] * np.sign(quat[:, :1]),
        quat,
        atol=1e-9,
    )


# ---- helpers and import rules -----------------------------------------------------------------
def test_quaternions_round_trip_including_half_turns() -> None:
    from runtime.maths.rotations import rpy_to_matrix

    rng = np.random.default_rng(0)
    rotations = rpy_to_matrix(rng.uniform(-np.pi, np.pi, (500, 3)))
    half_turns = np.array(
        [np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), np.diag([-1.0, -1.0, 1.0])]
    )
    rotations = np.concatenate([rotations, half_turns, np.eye(3)[None]])
    quat = quaternions_xyzw(rotations)
    assert np.allclose(np.linalg.norm(quat, axis=1), 1.0)
    back = rotation_of_quat_wxyz(quat[:, [3, 0, 1, 2]])
    assert np.allclose(back, rotations, atol=1e-12)
    assert np.allclose(rpy_to_matrix(rpy_of_quat_wxyz(quat[:, [3, 0, 1, 2]])), rotations, atol=1e-9)


def test_torso_pose_of_the_standing_robot_is_above_the_feet(tulip: Robot) -> None:
    left = np.eye(4)[None].copy()
    right = np.eye(4)[None].copy()
    left[0, 1, 3], right[0, 1, 3] = 0.1, -0.1
    pose = torso_to_world(tulip, tulip.q_standing_rad[None], np.array([False]), left, right)
    assert 0.5 < pose[0, 2, 3] < 1.2


def test_rerun_is_imported_only_by_the_recording_writers() -> None:
    offenders = []
    for folder in ("gaitlab", "runtime", "controllers"):
        for path in (REPOSITORY / folder).rglob("*.py"):
            if path.relative_to(REPOSITORY).as_posix().startswith("gaitlab/present/rerun/"):
                continue
            text = path.read_text()
            if "import rerun" in text or "from rerun" in text:
                offenders.append(str(path))
    assert offenders == []
    code = (
        "import sys, pkgutil, importlib, gaitlab.present.rerun, gaitlab.episodes\n"
        "for m in pkgutil.walk_packages(gaitlab.present.rerun.__path__, 'gaitlab.present.rerun.'):\n"
        "    importlib.import_module(m.name)\n"
        "print('rerun' in sys.modules)"
    )
    result = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        cwd=REPOSITORY,
        env={**os.environ, "PYTHONPATH": str(REPOSITORY)},
    )
    assert result.stdout.strip() == "False"


# ---- what a recording shows: 100 Hz and enough more -------------------------------------------
def test_shown_rows_keep_steps_and_stay_on_the_curve() -> None:
    from gaitlab.present.rerun.decimate import display_rows, interpolation_error

    time = np.arange(20001) * 1e-3  # 20 s at 1 kHz
    sine = 0.05 * np.sin(2 * np.pi * 1.7 * time)  # a closed form with curvature everywhere
    step = (time >= 7.3005).astype(int)  # a discontinuity off the 10 ms grid
    rows = display_rows(time, 0.01, [step], [(sine, 1e-4)])
    assert np.all(np.diff(rows) > 0) and rows[0] == 0 and rows[-1] == len(time) - 1
    assert set(range(0, len(time), 10)) <= set(rows.tolist())  # every 10 ms slot
    change = int(np.flatnonzero(np.diff(step))[0])
    assert {change, change + 1} <= set(rows.tolist())  # both sides of the step
    assert interpolation_error(time, sine, rows).max() <= 1e-4
    # straight lines through a sine sampled every h stray by at most A (2π f)² h² / 8 = 7.1e-5 < 1e-4:
    # the 10 ms grid and the step's two samples suffice
    assert len(rows) <= 2001 + 2
    finer = display_rows(time, 0.01, [], [(sine, 1e-5)])
    assert interpolation_error(time, sine, finer).max() <= 1e-5 and len(finer) > len(rows)


def test_recorded_margins_and_angles_follow_the_1khz_gait(walk_recording: Path, walk_analysis) -> None:  # type: ignore[no-untyped-def]
    """The plotted lines, read back from the file, are within their tolerance of every 1 kHz sample."""
    from gaitlab.present.rerun.gait import ANGLE_TOLERANCE_DEG, MARGIN_TOLERANCE_M

    scene = GaitScene.of_analysis(walk_analysis)
    for entity, expected, tolerance in (
        ("/plots/margin_m", np.column_stack([scene.static_margin_m, scene.zmp_margin_m]), MARGIN_TOLERANCE_M),
        ("/plots/joint_angle_deg/left_knee", np.degrees(scene.q_rad[:, [3]]), ANGLE_TOLERANCE_DEG),
    ):
        values = np.array(_column(walk_recording, entity, "Scalars:scalars"))
        times = []
        for chunk in _chunks(walk_recording):
            if chunk.entity_path == entity and "gait_time" in chunk.timeline_names:
                times.extend(chunk.to_record_batch().column("gait_time").cast("int64").to_numpy() * 1e-9)
        assert len(times) == len(values) < len(scene) / 5
        for k in range(expected.shape[1]):
            drawn = np.interp(scene.time_s, np.array(times), values[:, k])
            assert np.abs(drawn - expected[:, k]).max() <= tolerance * (1 + 1e-6), entity
