"""Rerun recordings of gaits (`gaitlab view`): the robot along the gait, CoM, ZMP, polygons, margins,
footprints and every series, on the timeline `gait_time` (see the package docstring)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gaitlab.present.rerun.blueprint import (
    BLUE,
    FOOT_COLOURS,
    GREEN,
    GREY,
    ORANGE,
    PURPLE,
    RED,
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
from gaitlab.present.rerun.scene import GaitScene
from gaitlab.present.rerun.sinks import (
    GAIT_APP_ID,
    close_recording,
    default_recording_path,
    display_available,
    open_recording,
    spawn_viewer,
)

if TYPE_CHECKING:
    import rerun as rr


GAIT_TIMELINE = "gait_time"


# ---- entry points -----------------------------------------------------------------------------
def load_scene(source: Path) -> GaitScene:
    """The scene of a phase file (analysed) or of an exported table (`*.table.npz`)."""
    from runtime.table import SUFFIX

    if source.name.endswith(SUFFIX):
        from runtime.robot.model import load_robot
        from runtime.table import read_table

        table = read_table(source)
        robot = load_robot(table.metadata["robot"])
        if table.metadata.get("robot_model_sha256") != robot.model_hash:
            print(
                f"gaitlab: warning: {source}: made for another version of robot '{robot.name}'; "
                "shown with the current model",
                file=sys.stderr,
            )
        return GaitScene.of_table(table, robot)
    from gaitlab.analysis import analyser_for
    from gaitlab.phases.load import load_gait

    gait = load_gait(source)
    return GaitScene.of_analysis(analyser_for(gait).analyse(gait))


def record_gait(source: Path, out: Path | None = None, spawn: bool = False) -> Path | None:
    """Record a phase file or an exported table: to `out` (an .rrd), and/or into a spawned viewer.

    A viewer is spawned only when `spawn` is true and a display exists; with neither a viewer nor
    `out`, the recording goes to `default_recording_path(source)`. Returns the file written (None
    when only a viewer got it). Bad input raises `runtime.errors.InputError`.
    """
    scene = load_scene(source)
    return record_scene(scene, out, spawn=spawn, source=source)


def record_scene(
    scene: GaitScene, out: Path | None = None, spawn: bool = False, source: Path | None = None
) -> Path | None:
    """Record a `GaitScene` (see `record_gait`)."""
    viewer = spawn and display_available() and spawn_viewer()
    if not viewer and out is None:
        out = default_recording_path(source or Path(scene.gait))
    properties: dict[str, str | float] = {
        "kind": "gait design (gaitlab view)",
        "gait": scene.gait,
        "robot": scene.robot.name,
        "duration_s": scene.duration_s,
        "phases": float(len(scene.phases)),
        "required_static_margin_m": scene.required_static_margin_m,
        "shown_every_s": DISPLAY_PERIOD_S,
    }
    if source is not None:
        properties["source"] = str(source)
    rec = open_recording(
        GAIT_APP_ID, f"{scene.gait} ({scene.robot.name})", properties, out, viewer, gait_blueprint(scene)
    )
    log_gait(rec, scene)
    close_recording(rec, viewer)
    return out


# ---- gait recordings --------------------------------------------------------------------------
MARGIN_TOLERANCE_M = 1e-4
ANGLE_TOLERANCE_DEG = 0.05
VELOCITY_TOLERANCE_DEG_S = 0.1
TORQUE_TOLERANCE_NM = 0.05
ALPHA_TOLERANCE = 1e-3
"""How far a plotted line may stray from a 1 kHz sample (`display_rows`): below a pixel of the plots."""


def shown_rows(scene: GaitScene) -> np.ndarray:
    """The samples a gait recording shows: 100 Hz, both sides of every phase change, and wherever a
    plotted margin, angle, velocity, torque or α would otherwise stray beyond its tolerance."""
    return display_rows(
        scene.time_s,
        DISPLAY_PERIOD_S,
        [scene.phase_index],
        [
            (scene.static_margin_m, MARGIN_TOLERANCE_M),
            (scene.zmp_margin_m, MARGIN_TOLERANCE_M),
            (np.degrees(scene.q_rad), ANGLE_TOLERANCE_DEG),
            (np.degrees(scene.qd_rad_s), VELOCITY_TOLERANCE_DEG_S),
            (scene.tau_gravity_Nm, TORQUE_TOLERANCE_NM),
            (scene.alpha, ALPHA_TOLERANCE),
        ],
    )


def log_gait(rec: rr.RecordingStream, scene: GaitScene) -> None:
    """Log everything of a gait scene to `rec` (see the package docstring for the entity paths):
    what changes at `display_rows` (100 Hz and both sides of every phase change), what does not once."""
    import rerun as rr

    rows = shown_rows(scene)
    time = rr.TimeColumn(GAIT_TIMELINE, duration=scene.time_s[rows])
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    tree = log_robot_model(rec, scene.robot)
    log_joint_transforms(rec, tree, scene.robot, time, scene.q_rad[rows])
    log_base_pose(rec, tree, time, scene.transform_torso_to_world[rows])
    _log_balance(rec, scene, rows, time)
    _log_feet(rec, scene)
    _log_phases(rec, scene)
    _log_gait_series(rec, scene, rows, time)


def _log_balance(rec: rr.RecordingStream, scene: GaitScene, rows: np.ndarray, time: rr.TimeColumn) -> None:
    import rerun as rr

    n = len(rows)
    com = scene.position_com_in_world_m[rows]
    projection = np.column_stack([com[:, :2], np.zeros(n)])
    rec.log("world/com", rr.Points3D.from_fields(radii=0.02, colors=ORANGE), static=True)
    rec.send_columns("world/com", [time], rr.Points3D.columns(positions=com))
    rec.log("world/com_projection", rr.Points3D.from_fields(radii=0.012, colors=ORANGE), static=True)
    rec.send_columns("world/com_projection", [time], rr.Points3D.columns(positions=projection))
    zmp = np.column_stack([scene.position_zmp_in_world_m[rows], np.zeros(n)])
    rec.log("world/zmp", rr.Points3D.from_fields(radii=0.012, colors=PURPLE), static=True)
    rec.send_columns("world/zmp", [time], rr.Points3D.columns(positions=zmp))
    nearest = np.column_stack([scene.nearest_edge_point_m[rows], np.zeros(n)])
    ok = scene.static_margin_m[rows] >= scene.required_static_margin_m
    rec.log("world/margin", rr.LineStrips3D.from_fields(radii=0.004), static=True)
    rec.send_columns(
        "world/margin",
        [time],
        rr.LineStrips3D.columns(
            strips=np.stack([projection, nearest], axis=1),
            colors=np.where(ok, GREEN, RED).astype(np.uint32),
        ),
    )
    starts, outlines = [], []
    for index, polygon in enumerate(scene.polygons_in_world_m):
        if polygon is None:
            continue
        starts.append(scene.phases[index].start_s)
        closed = np.vstack([polygon, polygon[:1]])
        outlines.append(np.column_stack([closed, np.zeros(len(closed))]))
    rec.send_columns(
        "world/support_polygon",
        [rr.TimeColumn(GAIT_TIMELINE, duration=starts)],
        rr.LineStrips3D.columns(strips=outlines),
    )
    rec.log("world/support_polygon", rr.LineStrips3D.from_fields(radii=0.004, colors=GREEN), static=True)


def _log_feet(rec: rr.RecordingStream, scene: GaitScene) -> None:
    import rerun as rr

    for side in ("left", "right"):
        paths = scene.swing_paths_m(side)
        if paths:
            rec.log(
                f"world/swing_path/{side}",
                rr.LineStrips3D(paths, radii=0.003, colors=FOOT_COLOURS[side]),
                static=True,
            )
        prints = scene.footprints_m(side)
        if prints:
            rec.log(
                f"world/footprints/{side}",
                rr.LineStrips3D(prints, radii=0.003, colors=FOOT_COLOURS[side]),
                static=True,
            )


def _log_phases(rec: rr.RecordingStream, scene: GaitScene) -> None:
    import rerun as rr

    sampled = [
        (phase.start_s, f"phase {i + 1}/{len(scene.phases)}: {phase.label}")
        for i, (phase, polygon) in enumerate(zip(scene.phases, scene.polygons_in_world_m, strict=True))
        if polygon is not None
    ]
    time = rr.TimeColumn(GAIT_TIMELINE, duration=[t for t, _ in sampled])
    texts = [text for _, text in sampled]
    rec.send_columns("phase/log", [time], rr.TextLog.columns(text=texts, level=["INFO"] * len(texts)))
    rec.send_columns("phase/current", [time], rr.TextDocument.columns(text=texts))


def _log_gait_series(
    rec: rr.RecordingStream, scene: GaitScene, rows: np.ndarray, time: rr.TimeColumn
) -> None:
    robot = scene.robot
    limits = robot.limits
    span = (float(scene.time_s[0]), float(scene.time_s[-1]))
    series(
        rec,
        "plots/margin_m",
        time,
        np.column_stack([scene.static_margin_m[rows], scene.zmp_margin_m[rows]]),
        ["static margin", "ZMP margin"],
        [GREEN, PURPLE],
    )
    constant_lines(
        rec,
        "plots/margin_m/required",
        GAIT_TIMELINE,
        span,
        [scene.required_static_margin_m],
        ["required"],
        GREY,
    )
    series(rec, "plots/alpha", time, scene.alpha[rows, None], ["α (1: CoM over the right foot)"], [BLUE])
    angle, velocity = np.degrees(scene.q_rad[rows]), np.degrees(scene.qd_rad_s[rows])
    torque = scene.tau_gravity_Nm[rows]
    for i, name in enumerate(robot.joint_names):
        lower, upper = np.degrees(limits.lower_rad[i]), np.degrees(limits.upper_rad[i])
        speed = np.degrees(limits.velocity_rad_s[i])
        peak, continuous = limits.torque_Nm[i], limits.continuous_torque_Nm[i]
        series(rec, f"plots/joint_angle_deg/{name}", time, angle[:, i : i + 1], ["q"], [BLUE])
        constant_lines(
            rec,
            f"plots/joint_angle_deg/{name}/limits",
            GAIT_TIMELINE,
            span,
            [lower, upper],
            ["lower", "upper"],
        )
        series(rec, f"plots/joint_velocity_deg_s/{name}", time, velocity[:, i : i + 1], ["q̇"], [BLUE])
        constant_lines(
            rec,
            f"plots/joint_velocity_deg_s/{name}/limits",
            GAIT_TIMELINE,
            span,
            [speed, -speed],
            ["+limit", "−limit"],
        )
        series(rec, f"plots/gravity_torque_Nm/{name}", time, torque[:, i : i + 1], ["τ_g"], [BLUE])
        constant_lines(
            rec,
            f"plots/gravity_torque_Nm/{name}/peak",
            GAIT_TIMELINE,
            span,
            [peak, -peak],
            ["+peak", "−peak"],
            RED,
        )
        constant_lines(
            rec,
            f"plots/gravity_torque_Nm/{name}/continuous",
            GAIT_TIMELINE,
            span,
            [continuous, -continuous],
            ["+continuous", "−continuous"],
        )


def gait_blueprint(scene: GaitScene) -> Any:
    """The gait view's layout: the robot following its CoM and the ground from above with the phase
    log on the left; balance and the joint plots (per leg, then head and arms) in tabs on the right."""
    import rerun.blueprint as rrb

    robot = scene.robot
    start_com = scene.position_com_in_world_m[0]
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                robot_view(start_com),
                rrb.Horizontal(
                    ground_view(start_com),
                    text_log("/phase/log", "phases"),
                    column_shares=[2, 3],
                ),
                row_shares=[3, 2],
            ),
            rrb.Tabs(
                rrb.Vertical(
                    rrb.TimeSeriesView(
                        origin="/plots/margin_m",
                        name="margins [m]",
                        plot_legend=rrb.PlotLegend(rrb.Corner2D.LeftTop),
                    ),
                    rrb.TimeSeriesView(
                        origin="/plots/alpha", name="α", plot_legend=rrb.PlotLegend(rrb.Corner2D.LeftTop)
                    ),
                    name="balance",
                ),
                joint_columns(robot, "/plots/joint_angle_deg", "angles [deg]"),
                joint_columns(robot, "/plots/joint_velocity_deg_s", "velocities [deg/s]"),
                joint_columns(robot, "/plots/gravity_torque_Nm", "gravity torques [N·m]"),
            ),
            column_shares=[1, 1],
        ),
        *panels(),
    )
