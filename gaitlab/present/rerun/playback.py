"""Rerun recordings of runs (`gaitlab play --record`): desired and measured joints, torques, foot forces, attitude and safety events."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gaitlab.present.rerun.blueprint import (
    BLUE,
    DESIRED,
    FOOT_COLOURS,
    GREEN,
    ORANGE,
    PLANNED_FOOT_COLOURS,
    RED,
    THIN,
    WIDE,
    constant_lines,
    ground_view,
    joint_columns,
    panels,
    robot_view,
    series,
    text_log,
)
from gaitlab.present.rerun.decimate import DISPLAY_PERIOD_S, display_rows
from gaitlab.present.rerun.robot import log_base_pose, log_joint_transforms, log_robot_model
from gaitlab.present.rerun.sinks import (
    PLAYBACK_APP_ID,
    close_recording,
    display_available,
    open_recording,
    spawn_viewer,
)
from runtime.maths.rotations import rotation_of_quat_wxyz, rpy_of_quat_wxyz
from runtime.robot.model import Robot
from runtime.robot.side import SIDES, Side
from runtime.table import JointTable

if TYPE_CHECKING:
    import rerun as rr

    from runtime.player import PlaybackResult


SIM_TIMELINE = "sim_time"
ANGLE_TOLERANCE_DEG = 0.05
TORQUE_TOLERANCE_NM = 0.5
"""How far a plotted measured angle or sent torque may stray from a 1 kHz sample (`display_rows`)."""
CONTACT_FORCE_N = 20.0
"""A foot whose four touch sensors add up to more than this stands on the ground [N]."""


def record_playback(
    result: PlaybackResult,
    robot: Robot,
    out: Path,
    table_names: Sequence[str] | None = None,
    spawn: bool = False,
    tables: Sequence[JointTable] = (),
) -> Path:
    """Record a run from the player's in-memory log (`PlaybackResult.log`) to `out` (.rrd) on the
    timeline `sim_time`: desired and measured joint angles, PD and gravity torques, foot forces,
    torso attitude, the robot itself with its CoM and footprints, the footprints the `tables` played
    planned, and the safety events and falls as a text log."""
    viewer = spawn and display_available() and spawn_viewer()
    played = ", ".join(table_names) if table_names else "tables"
    properties: dict[str, str | float] = {
        "kind": "playback (gaitlab play --record)",
        "tables": played,
        "robot": robot.name,
        "duration_s": result.duration_s,
        "fell": "yes" if result.fell else "no",
        "tracking_rms_deg": float(np.degrees(result.tracking_rms_rad)),
        "torque_peak_percent": 100 * result.torque_peak_ratio,
        "base_pose": "simulator ground truth" if result.log.ground_truth_rows else "IMU attitude only",
        "shown_every_s": DISPLAY_PERIOD_S,
    }
    start = MeasuredRobot.of(result, robot, first_only=True).position_com_in_world_m
    blueprint = _playback_blueprint(robot, start[0] if len(start) else np.zeros(3))
    rec = open_recording(
        PLAYBACK_APP_ID, f"playback of {played} ({robot.name})", properties, out, viewer, blueprint
    )
    log_playback(rec, result, robot, table_names)
    _log_planned_footprints(rec, tables, robot)
    close_recording(rec, viewer)
    return out


# ---- playback recordings ----------------------------------------------------------------------
def shown_rows(result: PlaybackResult) -> np.ndarray:
    """The control periods a playback recording plots: 100 Hz, both sides of every table change and
    safe-state switch, and wherever a measured angle or a sent torque would otherwise stray beyond
    its tolerance (the 1 kHz samples with a time)."""
    log = result.log
    valid = np.flatnonzero(np.isfinite(log.time_s))
    index = result.reference.table_index[: len(log.time_s)]
    rows = display_rows(
        log.time_s[valid],
        DISPLAY_PERIOD_S,
        [index[valid], log.damping[valid]],
        [(np.degrees(log.q_rad[valid]), ANGLE_TOLERANCE_DEG), (log.tau_sent_Nm[valid], TORQUE_TOLERANCE_NM)],
    )
    return valid[rows]


def log_playback(
    rec: rr.RecordingStream, result: PlaybackResult, robot: Robot, table_names: Sequence[str] | None = None
) -> None:
    """Log a run's figures to `rec` on the timeline `sim_time` (see the package docstring)."""
    import rerun as rr

    log = result.log
    rows = shown_rows(result)
    t = log.time_s[rows]
    time = rr.TimeColumn(SIM_TIMELINE, duration=t)
    span = (float(t[0]), float(t[-1]))
    desired = np.degrees(result.reference.q_rad[: len(log.time_s)][rows])
    measured = np.degrees(log.q_rad[rows])
    limit = robot.limits.torque_Nm
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    for i, name in enumerate(robot.joint_names):
        series(
            rec,
            f"plots/joint_angle_deg/{name}",
            time,
            np.column_stack([desired[:, i], measured[:, i]]),
            ["desired", "measured"],
            [DESIRED, BLUE],
            [WIDE, THIN],
        )
        series(
            rec,
            f"plots/torque_Nm/{name}",
            time,
            np.column_stack(
                [log.tau_pd_Nm[rows, i], log.tau_feedforward_Nm[rows, i], log.tau_sent_Nm[rows, i]]
            ),
            ["PD", "feed-forward", "sent"],
            [ORANGE, GREEN, BLUE],
        )
        constant_lines(
            rec,
            f"plots/torque_Nm/{name}/limits",
            SIM_TIMELINE,
            span,
            [limit[i], -limit[i]],
            ["+limit", "−limit"],
            RED,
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
    series(
        rec,
        "plots/torso_attitude_deg",
        time,
        np.degrees(rpy_of_quat_wxyz(log.quat_torso_wxyz[rows])),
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


@dataclass(frozen=True)
class MeasuredRobot:
    """Where the robot was, at the rows of the log with a ground truth (or every row without one):
    the base (torso) pose, the whole-body CoM and both soles in the world [m]."""

    rows: np.ndarray
    torso_to_world: np.ndarray
    """(n, 4, 4): the ground-truth base position (the origin without one) and the IMU attitude."""
    position_com_in_world_m: np.ndarray
    soles_to_world: np.ndarray
    """(n, 2, 4, 4) left and right sole frames (forward kinematics of the measured joint angles)."""

    @classmethod
    def of(cls, result: PlaybackResult, robot: Robot, first_only: bool = False) -> MeasuredRobot:
        import pinocchio as pin

        log = result.log
        if log.ground_truth_rows:
            rows, position = np.array(log.ground_truth_rows), np.array(log.base_position_m)
        else:
            rows = np.arange(len(log.time_s))
            position = np.zeros((len(rows), 3))
        ok = np.isfinite(log.time_s[rows]) & np.all(np.isfinite(log.q_rad[rows]), axis=1)
        ok &= np.all(np.isfinite(log.quat_torso_wxyz[rows]), axis=1)
        rows, position = rows[ok][: 1 if first_only else None], position[ok][: 1 if first_only else None]
        pose = np.zeros((len(rows), 4, 4))
        pose[:, :3, :3] = rotation_of_quat_wxyz(log.quat_torso_wxyz[rows])
        pose[:, :3, 3] = position
        pose[:, 3, 3] = 1.0
        model = robot.pinocchio_fixed_base
        data = model.createData()
        frames = [model.getFrameId(robot.sole_frame(side)) for side in SIDES]
        com = np.empty((len(rows), 3))
        soles = np.empty((len(rows), 2, 4, 4))
        for k, row in enumerate(rows):
            q = log.q_rad[row]
            com[k] = pose[k, :3, :3] @ robot.position_com_in_base_m(q) + pose[k, :3, 3]
            pin.framesForwardKinematics(model, data, robot.to_pinocchio(q))
            for j, frame in enumerate(frames):
                soles[k, j] = pose[k] @ data.oMf[frame].homogeneous
        return cls(rows, pose, com, soles)

    def footprints_m(self, result: PlaybackResult, robot: Robot, side_index: int) -> list[np.ndarray]:
        """Closed outlines (5, 3) of a foot's contact rectangle, on the ground, halfway through every
        stretch in which its touch sensors carry more than `CONTACT_FORCE_N` [m]."""
        force = result.log.foot_force_N[self.rows, 4 * side_index : 4 * side_index + 4].sum(axis=1)
        standing = np.r_[0, (force > CONTACT_FORCE_N).astype(np.int8), 0]
        edges = np.flatnonzero(np.diff(standing))
        corners = robot.contact_corners_in_sole_m(SIDES[side_index])
        outlines = []
        for start, stop in zip(edges[::2], edges[1::2], strict=True):
            pose = self.soles_to_world[(start + stop) // 2, side_index]
            points = corners @ pose[:3, :3].T + pose[:3, 3]
            points[:, 2] = 0.0
            outlines.append(np.vstack([points, points[:1]]))
        return outlines


def planned_footprints_m(tables: Sequence[JointTable], robot: Robot, side: Side) -> list[np.ndarray]:
    """Closed outlines (5, 3) of a foot's contact rectangle at every planned placement of the tables
    played in turn [m]: the first table in its gait's world frame moved so that its R at the start
    (midway between the soles, `runtime.soccer.odometry.planned_robot_poses`) is the origin facing
    +x, where MuJoCo starts the robot (the gait's own frame for a gait starting there); each next
    table placed where the plan of the one before leaves R. A foot standing from one table into the
    next is one placement."""
    from gaitlab.present.rerun.scene import GaitScene
    from runtime.soccer.odometry import planned_robot_poses

    outlines: list[np.ndarray] = []
    sequence_from_gait = np.eye(4)  # the table's world frame → the sequence's (MuJoCo's) world
    standing = False  # the foot on the ground at the previous table's end
    for table in tables:
        poses = planned_robot_poses(table)
        sequence_from_gait = sequence_from_gait @ np.linalg.inv(_planar(poses[0]))
        prints = GaitScene.of_table(table, robot).footprints_m(side)
        contact = table.arrays[f"contact_{side}"]
        for outline in prints[1:] if standing and contact[0] else prints:
            outlines.append(outline @ sequence_from_gait[:3, :3].T + sequence_from_gait[:3, 3])
        sequence_from_gait = sequence_from_gait @ _planar(poses[-1])
        standing = bool(contact[-1])
    return outlines


def _planar(pose: np.ndarray) -> np.ndarray:
    """The (4, 4) transform of a planar pose (x [m], y [m], yaw [rad])."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return np.array([[c, -s, 0.0, pose[0]], [s, c, 0.0, pose[1]], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


def _log_planned_footprints(rec: rr.RecordingStream, tables: Sequence[JointTable], robot: Robot) -> None:
    """Where the tables meant each foot to land (thin, pale), beside the measured footprints."""
    import rerun as rr

    for side in SIDES:
        prints = planned_footprints_m(tables, robot, side)
        if prints:
            rec.log(
                f"world/planned_footprints/{side}",
                rr.LineStrips3D(prints, radii=0.0015, colors=PLANNED_FOOT_COLOURS[side]),
                static=True,
            )


def _log_measured_robot(rec: rr.RecordingStream, result: PlaybackResult, robot: Robot) -> None:
    """The robot at its measured joint angles; placed by the ground truth when the backend had it
    (every `GROUND_TRUTH_EVERY` periods), else turned by the IMU attitude about the world origin; its
    CoM and ground projection, and the footprints where the feet stood."""
    import rerun as rr

    measured = MeasuredRobot.of(result, robot)
    if not len(measured.rows):
        return
    time = rr.TimeColumn(SIM_TIMELINE, duration=result.log.time_s[measured.rows])
    tree = log_robot_model(rec, robot)
    log_joint_transforms(rec, tree, robot, time, result.log.q_rad[measured.rows])
    log_base_pose(rec, tree, time, measured.torso_to_world)
    com = measured.position_com_in_world_m
    rec.log("world/com", rr.Points3D.from_fields(radii=0.02, colors=ORANGE), static=True)
    rec.send_columns("world/com", [time], rr.Points3D.columns(positions=com))
    rec.log("world/com_projection", rr.Points3D.from_fields(radii=0.012, colors=ORANGE), static=True)
    rec.send_columns(
        "world/com_projection",
        [time],
        rr.Points3D.columns(positions=np.column_stack([com[:, :2], 0 * com[:, 2]])),
    )
    for k, side in enumerate(SIDES):
        prints = measured.footprints_m(result, robot, k)
        if prints:
            rec.log(
                f"world/footprints/{side}",
                rr.LineStrips3D(prints, radii=0.003, colors=FOOT_COLOURS[side]),
                static=True,
            )


def _playback_blueprint(robot: Robot, start_com_m: np.ndarray) -> Any:
    """The playback's layout: the robot following its measured CoM, the footprints from above and the
    events on the left; desired and measured joints, torques, feet and torso in tabs on the right."""
    import rerun.blueprint as rrb

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                robot_view(start_com_m),
                rrb.Horizontal(
                    ground_view(start_com_m), text_log("/events", "events", levels=True), column_shares=[2, 3]
                ),
                row_shares=[3, 2],
            ),
            rrb.Tabs(
                joint_columns(robot, "/plots/joint_angle_deg", "angles [deg]"),
                joint_columns(robot, "/plots/torque_Nm", "torques [N·m]"),
                rrb.Vertical(
                    rrb.TimeSeriesView(origin="/plots/foot_force_N/left", name="left foot [N]"),
                    rrb.TimeSeriesView(origin="/plots/foot_force_N/right", name="right foot [N]"),
                    rrb.TimeSeriesView(origin="/plots/torso_attitude_deg", name="torso attitude [deg]"),
                    rrb.TimeSeriesView(origin="/plots/damping", name="safe state"),
                    name="feet and torso",
                ),
            ),
            column_shares=[1, 1],
        ),
        *panels(),
    )
