"""Rerun recordings of runs (`gaitlab play --record`): desired and measured joints, torques, foot forces, attitude and safety events."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gaitlab.present.rerun.blueprint import (
    BLUE,
    GREEN,
    GREY,
    ORANGE,
    RED,
    joint_grid,
    series,
    spatial_view,
)
from gaitlab.present.rerun.robot import log_base_pose, log_joint_transforms, log_robot_model
from gaitlab.present.rerun.sinks import APP_ID, close_sinks, display_available, open_sinks, spawn_viewer
from runtime.maths.rotations import rotation_of_quat_wxyz, rpy_of_quat_wxyz
from runtime.robot.model import Robot

if TYPE_CHECKING:
    import rerun as rr

    from runtime.player import PlaybackResult


SIM_TIMELINE = "sim_time"


def record_playback(
    result: PlaybackResult,
    robot: Robot,
    out: Path,
    table_names: Sequence[str] | None = None,
    spawn: bool = False,
) -> Path:
    """Record a run from the player's in-memory log (`PlaybackResult.log`) to `out` (.rrd) on the
    timeline `sim_time`: desired and measured joint angles, PD and gravity torques, foot forces,
    torso attitude, the robot itself, and the safety events and falls as a text log."""
    import rerun as rr

    viewer = spawn and display_available() and spawn_viewer()
    rec = rr.RecordingStream(APP_ID)
    open_sinks(rec, out, viewer, _playback_blueprint(robot))
    rec.send_recording_name(
        f"playback of {', '.join(table_names) if table_names else 'tables'} ({robot.name})"
    )
    log_playback(rec, result, robot, table_names)
    close_sinks(rec, viewer)
    return out


# ---- playback recordings ----------------------------------------------------------------------
def log_playback(
    rec: rr.RecordingStream, result: PlaybackResult, robot: Robot, table_names: Sequence[str] | None = None
) -> None:
    """Log a run's figures to `rec` on the timeline `sim_time` (see the module docstring)."""
    import rerun as rr

    log = result.log
    valid = np.isfinite(log.time_s)
    rows = np.flatnonzero(valid)
    t = log.time_s[rows]
    time = rr.TimeColumn(SIM_TIMELINE, duration=t)
    desired = result.reference.q_rad[: len(log.time_s)][rows]
    limit = robot.limits.torque_Nm
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    for i, name in enumerate(robot.joint_names):
        series(
            rec,
            f"plots/joint_angle_deg/{name}",
            time,
            np.degrees(np.column_stack([desired[:, i], log.q_rad[rows, i]])),
            ["desired", "measured"],
            [GREY, BLUE],
        )
        ones = np.ones(len(rows))
        series(
            rec,
            f"plots/torque_Nm/{name}",
            time,
            np.column_stack(
                [
                    log.tau_pd_Nm[rows, i],
                    log.tau_feedforward_Nm[rows, i],
                    log.tau_sent_Nm[rows, i],
                    limit[i] * ones,
                    -limit[i] * ones,
                ]
            ),
            ["PD", "feed-forward", "sent", "+limit", "−limit"],
            [ORANGE, GREEN, BLUE, RED, RED],
        )
    corners = ["front left", "rear left", "rear right", "front right"]
    for k, side in enumerate(("left", "right")):
        series(
            rec,
            f"plots/foot_force_N/{side}",
            time,
            log.foot_force_N[rows, 4 * k : 4 * k + 4],
            corners,
            [BLUE, ORANGE, GREEN, RED],
        )
    quat = log.quat_torso_wxyz[rows]
    series(
        rec,
        "plots/torso_attitude_deg",
        time,
        np.degrees(rpy_of_quat_wxyz(quat)),
        ["roll", "pitch", "yaw"],
        [RED, GREEN, BLUE],
    )
    series(rec, "plots/damping", time, log.damping[rows, None].astype(float), ["damping (safe state)"], [RED])
    _log_events(rec, result, table_names)
    _log_measured_robot(rec, result, robot)


def _log_events(rec: rr.RecordingStream, result: PlaybackResult, table_names: Sequence[str] | None) -> None:
    import rerun as rr

    from runtime.safety import SafetyState

    log, reference = result.log, result.reference
    times = log.time_s
    events: list[tuple[float, str, str]] = []
    if len(times) and np.isfinite(times[0]):
        events.append(
            (float(times[0]), "INFO", f"start: {reference.ramp_rows} ramp periods to the first row")
        )
    index = reference.table_index[: len(times)]
    for row in np.flatnonzero(np.diff(index) != 0) + 1:
        table = int(index[row])
        label = table_names[table] if table_names and table < len(table_names) else f"table {table}"
        events.append((float(times[row]), "INFO", f"{label} starts"))
    for event in result.safety_events:
        level = "ERROR" if event.state is SafetyState.FALL else "WARN"
        events.append((event.time_s, level, f"{event.state.value}: {event.detail}"))
    finite = times[np.isfinite(times)]
    if len(finite):
        events.append(
            (
                float(finite[-1]),
                "ERROR" if result.fell else "INFO",
                f"end after {result.duration_s:.3f} s: {'FELL' if result.fell else 'no fall'}, "
                f"tracking {np.degrees(result.tracking_rms_rad):.3f} deg RMS, torque peak "
                f"{100 * result.torque_peak_ratio:.0f} % ({result.torque_peak_joint})",
            )
        )
    events.sort(key=lambda e: e[0])
    rec.send_columns(
        "events",
        [rr.TimeColumn(SIM_TIMELINE, duration=[e[0] for e in events])],
        rr.TextLog.columns(text=[e[2] for e in events], level=[e[1] for e in events]),
    )


def _log_measured_robot(rec: rr.RecordingStream, result: PlaybackResult, robot: Robot) -> None:
    """The robot at its measured joint angles; placed by the ground truth when the backend had it
    (every `GROUND_TRUTH_EVERY` periods), else turned by the IMU attitude about the world origin."""
    import rerun as rr

    log = result.log
    if log.ground_truth_rows:
        rows = np.array(log.ground_truth_rows)
        position = np.array(log.base_position_m)
    else:
        rows = np.arange(len(log.time_s))
        position = np.zeros((len(rows), 3))
    ok = np.isfinite(log.time_s[rows]) & np.all(np.isfinite(log.q_rad[rows]), axis=1)
    ok &= np.all(np.isfinite(log.quat_torso_wxyz[rows]), axis=1)
    rows, position = rows[ok], position[ok]
    if not len(rows):
        return
    time = rr.TimeColumn(SIM_TIMELINE, duration=log.time_s[rows])
    tree = log_robot_model(rec, robot)
    log_joint_transforms(rec, tree, robot, time, log.q_rad[rows])
    quat = log.quat_torso_wxyz[rows]
    pose = np.zeros((len(rows), 4, 4))
    pose[:, :3, :3] = rotation_of_quat_wxyz(quat)
    pose[:, :3, 3] = position
    pose[:, 3, 3] = 1.0
    log_base_pose(rec, tree, time, pose)


def _playback_blueprint(robot: Robot) -> Any:
    import rerun.blueprint as rrb

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                spatial_view(),
                rrb.TextLogView(origin="/events", name="events"),
                row_shares=[4, 1],
            ),
            rrb.Tabs(
                joint_grid(robot, "/plots/joint_angle_deg", "joint angles [deg]"),
                joint_grid(robot, "/plots/torque_Nm", "torques [N·m]"),
                rrb.Vertical(
                    rrb.TimeSeriesView(origin="/plots/foot_force_N/left", name="left foot [N]"),
                    rrb.TimeSeriesView(origin="/plots/foot_force_N/right", name="right foot [N]"),
                    name="foot forces",
                ),
                rrb.Vertical(
                    rrb.TimeSeriesView(origin="/plots/torso_attitude_deg", name="torso attitude [deg]"),
                    rrb.TimeSeriesView(origin="/plots/damping", name="safe state"),
                    name="torso",
                ),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=False,
    )
