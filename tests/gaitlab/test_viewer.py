"""The recordings as a person sees them: each kind (gait view, playback, episode) opened in the real
rerun viewer (headless, software Vulkan: `tests/rerun_viewer.py`), screenshots taken at set times,
and assertions on them and on the viewer's state: no view reports an error once loaded, the robot's
pixels lie inside the 3D view, each recording kind keeps its own layout in a shared viewer, and the
field map is not mirrored (the yellow goal is on the side the head camera shows it).

The screenshots and the measured figures (sizes, load times) are kept under reports/viewer/ (CI
artifacts, not committed). Load times are printed and kept, never asserted (the machine is shared)."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gaitlab.present.rerun.blueprint import ROBOT_VIEW
from gaitlab.present.rerun.episode import CAMERA_VIEW, FIELD_VIEW, GOAL_RGB, TRUTH_RGB, VIEW_RGB
from runtime.robot.model import Robot
from tests.paths import REPOSITORY
from tests.rendering import run_gaitlab
from tests.rerun_viewer import HeadlessViewer, headless_viewer, save_png

REPORTS = REPOSITORY / "reports" / "viewer"
GAIT = REPOSITORY / "gaits" / "tulip" / "walk_forward.yaml"
PLAYED = REPOSITORY / "gaits" / "tulip" / "primitives" / "walk_forward_short.yaml"
GAIT_VIEW_LIMIT_MB = 20.0
EPISODE_TIME_LIMIT_S = 60.0
EDGE_PX = 3
"""The robot's pixels must stay this far inside the 3D view's frame."""
FIGURES: dict[str, Any] = {}


@pytest.fixture(scope="module")
def viewer() -> Any:
    REPORTS.mkdir(parents=True, exist_ok=True)
    with headless_viewer(REPORTS / "viewer.log") as running:
        yield running
    (REPORTS / "figures.json").write_text(json.dumps(FIGURES, indent=1) + "\n")


@pytest.fixture(scope="module")
def gait_recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from gaitlab.present.rerun.gait import record_gait

    out = tmp_path_factory.mktemp("viewer") / "walk_forward.rrd"
    assert record_gait(GAIT, out) == out
    return out


@pytest.fixture(scope="module")
def playback_recording(tmp_path_factory: pytest.TempPathFactory, tulip: Robot) -> Path:
    from gaitlab.export import export_one
    from gaitlab.present.rerun.playback import record_playback
    from runtime.sim.playback import play_on_mujoco
    from runtime.table_validation import load_sequence

    folder = tmp_path_factory.mktemp("playback")
    table = export_one(PLAYED, folder, ("npz",), None).outputs[0]
    tables = load_sequence([table], tulip, tulip.control_period_s)
    result = play_on_mujoco(tulip, tables)
    assert not result.fell
    out = folder / "walk_forward_short.rrd"
    return record_playback(result, tulip, out, table_names=[PLAYED.stem], tables=tables)


@pytest.fixture(scope="module")
def episode_recording(soccer_tables: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("episode") / "episode.rrd"
    done = run_gaitlab(
        "episodes",
        "--tables",
        str(soccer_tables),
        "--count",
        "1",
        "--jobs",
        "1",
        "--time-limit",
        str(EPISODE_TIME_LIMIT_S),
        "--record",
        str(out),
    )
    assert done.returncode in (0, 1), done.stderr[-3000:]
    assert out.stat().st_size > 0
    return out


# ---- helpers ----------------------------------------------------------------------------------
def _open(viewer: HeadlessViewer, path: Path, kind: str) -> None:
    """Open a recording (alone), note its size and how long until its 3D or map view stops changing."""
    viewer.close_all()
    loaded = viewer.open(path)
    first_view = ROBOT_VIEW if kind != "episode" else FIELD_VIEW
    _, settled_s = viewer.settled_screenshot(viewer.view(first_view).view_id)
    recording = next(r for r in viewer.client.get_state().recordings if r.store_id == loaded.store_id)
    duration_s = max((t.end or 0) for t in recording.timelines) * 1e-9
    FIGURES[kind] = {
        "file_MB": round(path.stat().st_size / 1e6, 2),
        "recorded_s": round(duration_s, 2),
        "MB_per_recorded_s": round(path.stat().st_size / 1e6 / duration_s, 3),
        "open_to_loaded_s": round(loaded.load_s, 2),
        "open_to_first_complete_frame_s": round(loaded.load_s + settled_s, 2),
    }
    print(f"\n{kind}: {FIGURES[kind]}")


def _keep(pixels: np.ndarray, name: str) -> None:
    save_png(pixels, REPORTS / f"{name}.png")


def _visit_every_tab(viewer: HeadlessViewer, kind: str, time_s: float, timeline: str) -> dict[str, list[str]]:
    """Show each tab at `time_s` (a view reports only once it was shown); keep a screenshot of each;
    the error reports of every view seen."""
    viewer.set_time(timeline, time_s)
    errors: dict[str, list[str]] = {}
    for index, tab in enumerate(viewer.tab_names()):
        viewer.show_tab(tab)
        shot, _ = viewer.settled_screenshot()
        _keep(shot, f"{kind}_tab{index}_{tab.split()[0]}")
        errors |= viewer.errors()
    return errors


def _mask(pixels: np.ndarray, rgb: tuple[int, int, int], tolerance: int = 40) -> np.ndarray:
    """Pixels within `tolerance` (per channel, 0-255) of a colour."""
    return np.all(np.abs(pixels * 255.0 - np.array(rgb)) <= tolerance, axis=2)


def _robot_pixels(pixels: np.ndarray) -> np.ndarray:
    """The robot's light-grey link geometry (nothing else in the 3D view is light and colourless)."""
    value = pixels * 255.0
    return (value.min(axis=2) > 150) & (np.ptp(value, axis=2) < 30)


def _assert_robot_inside(viewer: HeadlessViewer, name: str, timeline: str, times_s: list[float]) -> None:
    view = viewer.view(ROBOT_VIEW)
    for time_s in times_s:
        viewer.set_time(timeline, time_s)
        shot, _ = viewer.settled_screenshot(view.view_id)
        _keep(shot, f"{name}_robot_{time_s:g}s")
        robot = _robot_pixels(shot)
        rows, columns = np.nonzero(robot)
        assert robot.sum() > 2000, f"{name} at {time_s} s: only {robot.sum()} robot pixels in the 3D view"
        height, width = robot.shape
        inside = (
            rows.min() >= EDGE_PX
            and columns.min() >= EDGE_PX
            and rows.max() < height - EDGE_PX
            and columns.max() < width - EDGE_PX
        )
        assert inside, (
            f"{name} at {time_s} s: the robot touches the 3D view's frame (rows {rows.min()}-{rows.max()} "
            f"of {height}, columns {columns.min()}-{columns.max()} of {width})"
        )
        centre = (columns.min() + columns.max()) / 2
        assert width / 4 < centre < 3 * width / 4, f"{name} at {time_s} s: the view does not follow the robot"


def _chunks(path: Path, entity: str) -> list[Any]:
    import rerun as rr

    return [c for c in rr.chunk.RrdReader(path).stream().to_chunks() if c.entity_path == entity]


def _rows(path: Path, entity: str, component: str, timeline: str = "time") -> list[tuple[float, Any]]:
    """(time [s], value) of every row of a component of an entity, by time."""
    rows = []
    for chunk in _chunks(path, entity):
        batch = chunk.to_record_batch()
        if component in batch.schema.names and timeline in batch.schema.names:
            times = batch.column(timeline).cast("int64").to_numpy() * 1e-9
            rows += list(zip(times.tolist(), batch.column(component).to_pylist(), strict=True))
    return sorted(rows, key=lambda row: row[0])


def _static(path: Path, entity: str, component: str) -> Any:
    for chunk in _chunks(path, entity):
        batch = chunk.to_record_batch()
        if component in batch.schema.names:
            return batch.column(component).to_pylist()[-1]
    raise AssertionError(f"no {component} on {entity}")


def _latest(rows: list[tuple[float, Any]], time_s: float) -> Any:
    before = [value for t, value in rows if t <= time_s + 1e-9]
    assert before, f"nothing logged by {time_s} s"
    return before[-1]


def _left_of(direction: np.ndarray, offset: np.ndarray) -> bool:
    """Whether `offset` lies to the left of `direction` (both 2D, y up)."""
    return bool(direction[0] * offset[1] - direction[1] * offset[0] > 0)


def _centroid_y_up(mask: np.ndarray, what: str) -> np.ndarray:
    """Centroid (x right, y up) [px] of a pixel mask."""
    rows, columns = np.nonzero(mask)
    assert len(rows), f"no pixels of {what} in the screenshot"
    return np.array([columns.mean(), -rows.mean()])


# ---- the tests --------------------------------------------------------------------------------
def test_gait_view_is_small_whole_and_error_free(viewer: HeadlessViewer, gait_recording: Path) -> None:
    from gaitlab.phases.load import load_gait
    from gaitlab.present.rerun.gait import GAIT_TIMELINE

    duration_s = load_gait(GAIT).duration_s
    size_mb = gait_recording.stat().st_size / 1e6
    assert size_mb < GAIT_VIEW_LIMIT_MB, f"the {duration_s:g} s gait view is {size_mb:.1f} MB"
    _open(viewer, gait_recording, "gait_view")
    assert viewer.errors() == {}, "errors right after loading"
    shot, _ = viewer.settled_screenshot()
    _keep(shot, "gait_view_start")
    _assert_robot_inside(viewer, "gait_view", GAIT_TIMELINE, [0.0, duration_s / 2, duration_s])
    errors = _visit_every_tab(viewer, "gait_view", 10.0, GAIT_TIMELINE)
    assert errors == {}, errors
    assert [name.split()[0] for name in viewer.tab_names()] == ["balance", "angles", "velocities", "gravity"]


def test_playback_is_whole_error_free_and_keeps_its_own_layout(
    viewer: HeadlessViewer, gait_recording: Path, playback_recording: Path
) -> None:
    from gaitlab.present.rerun.playback import SIM_TIMELINE

    _open(viewer, playback_recording, "playback")
    _assert_robot_inside(viewer, "playback", SIM_TIMELINE, [0.0, 8.0, 16.0])
    errors = _visit_every_tab(viewer, "playback", 8.0, SIM_TIMELINE)
    assert errors == {}, errors
    # a gait view and then a playback in the same viewer: the playback keeps its own layout
    viewer.close_all()
    viewer.open(gait_recording)
    viewer.open(playback_recording)
    assert viewer.tab_names() == ["angles [deg]", "torques [N·m]", "feet and torso"]
    shot, _ = viewer.settled_screenshot()
    _keep(shot, "playback_after_gait_view")
    assert viewer.errors() == {}


def test_episode_map_is_unmirrored_and_agrees_with_the_head_camera(
    viewer: HeadlessViewer, episode_recording: Path
) -> None:
    _open(viewer, episode_recording, "episode")
    assert viewer.errors() == {}
    # the processed frame whose yellow posts are the largest, all whole and on one side of the image
    centres = dict(_rows(episode_recording, "/camera/image/posts", "Boxes2D:centers"))
    sizes = dict(_rows(episode_recording, "/camera/image/posts", "Boxes2D:half_sizes"))
    labels = dict(_rows(episode_recording, "/camera/image/posts", "Boxes2D:labels"))
    width = 320.0
    candidates = []
    for t, found in labels.items():
        boxes = [
            (np.array(c), np.array(h))
            for c, h, label in zip(centres[t], sizes[t], found, strict=True)
            if label == "yellow"
        ]
        sides = {c[0] < width / 2 for c, _ in boxes}
        whole = all(c[0] - h[0] >= 0 and c[0] + h[0] <= width for c, h in boxes)
        if boxes and len(sides) == 1 and whole:
            candidates.append((max(float(np.prod(2 * h)) for _, h in boxes), t))
    assert candidates, f"no whole yellow post seen in {EPISODE_TIME_LIMIT_S} s: nothing to compare"
    _, time_s = max(candidates)
    viewer.set_time("time", time_s)
    camera, _ = viewer.settled_screenshot(viewer.view(CAMERA_VIEW).view_id)
    field, _ = viewer.settled_screenshot(viewer.view(FIELD_VIEW).view_id)
    whole, _ = viewer.settled_screenshot()
    _keep(camera, "episode_camera")
    _keep(field, "episode_field")
    _keep(whole, "episode")
    # the head camera: is the yellow post left of the image centre?
    value = camera * 255.0
    yellow_in_camera = (value[..., 0] > 150) & (value[..., 1] > 120) & (value[..., 2] < 90)
    camera_left = bool(_centroid_y_up(yellow_in_camera, "a yellow post")[0] < camera.shape[1] / 2)
    # the recording's data: the camera's view on the field (apex, left and right edge) and the goals
    left_edge, apex, right_edge = (
        np.array(p)
        for p in _latest(_rows(episode_recording, "/field/robot/view", "LineStrips2D:strips"), time_s)[0]
    )
    axis = (left_edge + right_edge) / 2 - apex
    yellow = np.mean(_static(episode_recording, "/field/goals/yellow", "Points2D:positions"), axis=0)
    blue = np.mean(_static(episode_recording, "/field/goals/blue", "Points2D:positions"), axis=0)
    assert _left_of(axis, yellow - apex) == camera_left, "the recorded camera view disagrees with its image"
    # the map on screen: the robot on the same side of the goal-to-goal axis as in F (not mirrored)
    truth = np.array(_latest(_rows(episode_recording, "/field/robot/truth", "Arrows2D:origins"), time_s)[0])
    on_screen = {
        "yellow": _centroid_y_up(_mask(field, GOAL_RGB["yellow"]), "the yellow goal"),
        "blue": _centroid_y_up(_mask(field, GOAL_RGB["blue"], 30), "the blue goal"),
        "robot": _centroid_y_up(_mask(field, TRUTH_RGB), "the true robot"),
        "view": _centroid_y_up(_mask(field, VIEW_RGB, 30), "the camera's view"),
    }
    in_f = _left_of(yellow - blue, truth - blue)
    assert (
        _left_of(on_screen["yellow"] - on_screen["blue"], on_screen["robot"] - on_screen["blue"]) == in_f
    ), "the field map is mirrored"
    # and on screen the yellow goal lies on the side of the camera's view the camera shows it
    looking = on_screen["view"] - on_screen["robot"]
    assert _left_of(looking, on_screen["yellow"] - on_screen["robot"]) == camera_left
    FIGURES["episode"]["compared_at_s"] = round(time_s, 2)
    FIGURES["episode"]["yellow_post_in_camera"] = "left" if camera_left else "right"
    errors = _visit_every_tab(viewer, "episode", time_s, "time")
    assert errors == {}, errors
    assert viewer.errors() == {}


@pytest.mark.parametrize("kind", ["gait", "playback", "episode"])
def test_recordings_say_what_they_are(
    kind: str, gait_recording: Path, playback_recording: Path, episode_recording: Path
) -> None:
    """Each kind has its own application id, a name, `gaitlab` properties that say what it is, and
    only its own timeline (no `log_time`, which made an episode of 675 s say "Duration 0.17 s")."""
    import subprocess

    import rerun as rr

    from tests.gaitlab.test_view import RERUN

    path = {"gait": gait_recording, "playback": playback_recording, "episode": episode_recording}[kind]
    printed = subprocess.run(
        [str(RERUN), "rrd", "print", str(path)], capture_output=True, text=True, check=True
    )
    assert re.search(rf'StoreId\(\s*Recording,\s*"gaitlab_{kind}"', printed.stdout)
    assert f'BlueprintActivationCommand(StoreId(Blueprint, "gaitlab_{kind}"' in printed.stdout
    assert "make_active: true" in printed.stdout
    kinds = {"gait": "gait design", "playback": "playback", "episode": "soccer episode"}
    assert kinds[kind] in _static(path, "/__properties/gaitlab", "kind")[0]
    assert _static(path, "/__properties", "RecordingInfo:name")[0]
    timelines = {
        name for chunk in rr.chunk.RrdReader(path).stream().to_chunks() for name in chunk.timeline_names
    }
    assert timelines == {"gait": {"gait_time"}, "playback": {"sim_time"}, "episode": {"time"}}[kind]
