"""A rerun recording of one simulated soccer episode (`gaitlab episodes --record`, `make demo`).

Entities (timeline `time`, the simulated time [s]); the field map shows F as seen from above with x
to the right and y up (`field` carries a transform that turns rerun's y-down 2D view around, so
the data keep F's coordinates):

    field                          the map's transform: F seen from above (static)
    field/lines, field/goals/*     the white lines and the goal posts in F (static) [m]
    field/robot/truth              the true pose every 0.1 s: a dot on R's origin and an arrow along its heading
    field/robot/estimate           the localization's estimate after each camera frame (arrow)
    field/robot/trail              the true path, one segment every 0.1 s (shown from the start up to the cursor)
    field/robot/view               the head camera's horizontal field of view at each processed frame
    field/particles                the particle cloud of the localization after each processed frame
    field/ball/truth, /estimate    the ball every 0.1 s, and the world model's estimate of it
    camera/image                   the head camera: every processed frame (320×240) and one a second between
    camera/image/ball, /posts, /line_points   what the detector found in a processed frame [px]
    strategy/decisions             the chosen table (or head motion), the state and why
    plots/pose_error_m, plots/ball_error_m     estimate − truth after each decision [m]
    plots/every_0.1s/pose_error_m, /ball_error_m   the same every 0.1 s, tables playing or not (with
                                   `--frame-rate` the estimates follow the robot through the tables)
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gaitlab.present.rerun.blueprint import panels, text_log
from gaitlab.present.rerun.sinks import EPISODE_APP_ID, close_recording, open_recording
from runtime.sim.episode import EpisodeResult
from runtime.soccer.field import field_lines

if TYPE_CHECKING:
    import rerun as rr

    from runtime.sim.simulated_episode import Frame, SimulatedEpisode

TIMELINE = "time"
TRUTH_RGB = (40, 230, 90)
TRAIL_RGB = (150, 150, 150)
ESTIMATE_RGB = (255, 140, 0)
PARTICLE_RGBA = (150, 180, 255, 170)
VIEW_RGB = (0, 200, 230)
BALL_RGB = (255, 60, 40)
BALL_ESTIMATE_RGB = (255, 170, 200)
GOAL_RGB = {"yellow": (240, 220, 0), "blue": (0, 90, 255)}
ARROW_M = 0.5
"""Length of the pose arrows on the map [m] (the robot's feet are some 0.3 m long)."""
VIEW_RAY_M = 1.5
CIRCLE_POINTS = 97
JPEG_QUALITY = 85
FIELD_VIEW = "field from above (x right, y up)"
CAMERA_VIEW = "head camera"


def record_episode(
    episode: SimulatedEpisode,
    result: EpisodeResult,
    out: Path,
    more: Callable[[rr.RecordingStream], None] | None = None,
) -> Path:
    """Write the recording of a finished `episode` (run with `keep_frames=True`) to `out`; `more(rec)`
    logs what else belongs in it (a team's other robots and messages: `record_team_episode`)."""
    first = episode.path[0] if episode.path else (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    properties: dict[str, str | float] = {
        "kind": "soccer episode in MuJoCo (gaitlab episodes --record)",
        "role": episode.strategy.role,
        "outcome": result.outcome,
        "duration_s": result.time_s,
        "tables": float(result.tables),
        "kicks": float(result.kicks),
        "decisions": float(len(result.steps)),
        "start_x_m": first[1],
        "start_y_m": first[2],
        "start_yaw_deg": float(np.degrees(first[3])),
        "processed_frames": float(len(episode.frames)),
    }
    name = f"episode: {result.outcome} after {result.time_s:.0f} s ({episode.robot.name})"
    rec = open_recording(EPISODE_APP_ID, name, properties, out, False, _blueprint(episode))
    _log_field(rec, episode)
    _log_truth(rec, episode)
    _log_video(rec, episode)
    for frame in episode.frames:
        _log_frame(rec, episode, frame)
    _log_steps(rec, episode, result)
    log_events(rec, episode)
    _log_tracking(rec, episode)
    if more is not None:
        more(rec)
    close_recording(rec, False)
    return out


def _blueprint(episode: SimulatedEpisode) -> Any:
    import rerun as rr
    import rerun.blueprint as rrb

    lines = field_lines(episode.field)
    outer = np.abs(lines.segments_m.reshape(-1, 2)).max(axis=0) + 0.5
    trail_from_start = rrb.VisibleTimeRanges(
        timeline=TIMELINE, start=rrb.TimeRangeBoundary.infinite(), end=rrb.TimeRangeBoundary.cursor_relative()
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial2DView(
                origin="/",
                contents=["+ /field/**"],
                name=FIELD_VIEW,
                visual_bounds=rrb.VisualBounds2D(
                    x_range=(-outer[0], outer[0]), y_range=(-outer[1], outer[1])
                ),
                background=rr.components.Color([20, 60, 30]),
                overrides={"/field/robot/trail": trail_from_start},
            ),
            rrb.Vertical(
                rrb.Spatial2DView(origin="/camera/image", name=CAMERA_VIEW),
                text_log("/strategy", "decisions"),
                rrb.TimeSeriesView(
                    origin="/plots",
                    name="estimate errors [m]",
                    plot_legend=rrb.PlotLegend(rrb.Corner2D.LeftTop),
                ),
                row_shares=[3, 2, 2],
            ),
            column_shares=[3, 2],
        ),
        *panels(),
    )


def _log_field(rec: rr.RecordingStream, episode: SimulatedEpisode) -> None:
    import rerun as rr

    rec.log("field", rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)
    lines = field_lines(episode.field)
    angles = np.linspace(0.0, 2 * np.pi, CIRCLE_POINTS)
    circle = lines.circle_centre_m + lines.circle_radius_m * np.column_stack([np.cos(angles), np.sin(angles)])
    rec.log("field/lines", rr.LineStrips2D([*lines.segments_m, circle], colors=(230, 230, 230)), static=True)
    for colour, posts in episode.world_model.localization.post_positions_m.items():
        rec.log(
            f"field/goals/{colour}",
            rr.Points2D(posts, radii=0.08, colors=GOAL_RGB[colour], labels=[f"{colour} goal"] * len(posts)),
            static=True,
        )


def _log_truth(rec: rr.RecordingStream, episode: SimulatedEpisode) -> None:
    """The true robot and ball every `PATH_EVERY` periods, and the trail as segments."""
    import rerun as rr

    if not episode.path:
        return
    path = np.array(episode.path)
    time = rr.TimeColumn(TIMELINE, duration=path[:, 0])
    position, yaw = path[:, 1:3], path[:, 3]
    heading = ARROW_M * np.column_stack([np.cos(yaw), np.sin(yaw)])
    rec.log(
        "field/robot/truth",
        rr.Arrows2D.from_fields(
            radii=0.03, colors=TRUTH_RGB, labels=["truth"], show_labels=False, draw_order=30
        ),
        static=True,
    )
    rec.send_columns("field/robot/truth", [time], rr.Arrows2D.columns(origins=position, vectors=heading))
    rec.log(
        "field/robot/trail",
        rr.LineStrips2D.from_fields(radii=0.015, colors=TRAIL_RGB, draw_order=10),
        static=True,
    )
    rec.send_columns(
        "field/robot/trail",
        [time],
        rr.LineStrips2D.columns(
            strips=np.stack([np.vstack([position[:1], position[:-1]]), position], axis=1)
        ),
    )
    rec.log(
        "field/ball/truth",
        rr.Points2D.from_fields(radii=episode.referee.ball_radius_m, colors=BALL_RGB, draw_order=25),
        static=True,
    )
    rec.send_columns("field/ball/truth", [time], rr.Points2D.columns(positions=path[:, 4:6]))


def _log_video(rec: rr.RecordingStream, episode: SimulatedEpisode) -> None:
    """The head camera between processed frames (no detections on these)."""
    import rerun as rr

    for time_s, image in episode.video:
        rec.set_time(TIMELINE, duration=time_s)
        rec.log("camera/image", rr.Image(image).compress(jpeg_quality=JPEG_QUALITY))
        for part in ("ball", "posts", "line_points"):
            rec.log(f"camera/image/{part}", rr.Clear(recursive=False))


def _log_frame(rec: rr.RecordingStream, episode: SimulatedEpisode, frame: Frame) -> None:
    """A processed frame: the image, what the detector found in it, the particles after it, and the
    camera's horizontal field of view on the map (from the true pose)."""
    import rerun as rr

    observation = frame.observation
    rec.set_time(TIMELINE, duration=observation.time_s)
    rec.log("camera/image", rr.Image(frame.image_rgb).compress(jpeg_quality=JPEG_QUALITY))
    found = observation.detections
    ball = found.ball
    if ball is not None:
        radius_px = episode.detector.camera.fx * float(np.tan(ball.angular_radius_rad))
        rec.log("camera/image/ball", rr.Points2D([ball.centroid_px], radii=radius_px, colors=BALL_RGB))
    else:
        rec.log("camera/image/ball", rr.Clear(recursive=False))
    rec.log(
        "camera/image/posts",
        rr.Boxes2D(
            centers=[[p.column_px, p.foot_row_px - p.height_px / 2] for p in found.posts],
            sizes=[[p.width_px, p.height_px] for p in found.posts],
            labels=[p.colour.name.lower() for p in found.posts],
        ),
    )
    rec.log(
        "camera/image/line_points", rr.Points2D(found.line_points.pixels_px, radii=1.5, colors=(255, 0, 255))
    )
    rec.log(
        "field/particles",
        rr.Points2D(frame.particles[:, :2], radii=0.03, colors=PARTICLE_RGBA, draw_order=5),
    )
    truth = _truth_at(episode, observation.time_s)
    if truth is not None:
        rec.log(
            "field/robot/view",
            rr.LineStrips2D(
                [_view_wedge(episode, frame, truth)], radii=0.012, colors=VIEW_RGB, draw_order=20
            ),
        )


def _truth_at(episode: SimulatedEpisode, time_s: float) -> np.ndarray | None:
    """The last true (x, y, yaw) of R kept at or before `time_s`."""
    if not episode.path:
        return None
    path = np.array(episode.path)
    rows = np.flatnonzero(path[:, 0] <= time_s + 1e-9)
    return path[rows[-1], 1:4] if len(rows) else None


def _view_wedge(episode: SimulatedEpisode, frame: Frame, truth: np.ndarray) -> np.ndarray:
    """(3, 2) points in F: the left edge of the camera's horizontal view, its position, the right edge."""
    rotation = frame.observation.camera_pose.rotation_camera_to_world
    position = frame.observation.camera_pose.position_m
    yaw = truth[2] + float(np.arctan2(rotation[1, 0], rotation[0, 0]))
    c, s = np.cos(truth[2]), np.sin(truth[2])
    apex = truth[:2] + np.array([c * position[0] - s * position[1], s * position[0] + c * position[1]])
    width = frame.image_rgb.shape[1]
    half = float(np.arctan(width / (2 * episode.detector.camera.fx)))
    edges = [apex + VIEW_RAY_M * np.array([np.cos(yaw + a), np.sin(yaw + a)]) for a in (half, -half)]
    return np.array([edges[0], apex, edges[1]])


def log_events(rec: rr.RecordingStream, episode: SimulatedEpisode, entity: str = "strategy/robot") -> None:
    """Pushes, falls and the steps of getting up (`gaitlab episodes --push`), beside the decisions."""
    import rerun as rr

    for event in episode.events:
        rec.set_time(TIMELINE, duration=event.time_s)
        level = "WARN" if event.what in ("push", "fell", "get_up_failed", "gave_up") else "INFO"
        rec.log(entity, rr.TextLog(f"{event.what}: {event.detail}", level=level))


def _log_steps(rec: rr.RecordingStream, episode: SimulatedEpisode, result: EpisodeResult) -> None:
    import rerun as rr

    for path, name in (("plots/pose_error_m", "robot position error"), ("plots/ball_error_m", "ball error")):
        rec.log(path, rr.SeriesLines(names=[name]), static=True)
    rec.log(
        "field/robot/estimate",
        rr.Arrows2D.from_fields(
            radii=0.015, colors=ESTIMATE_RGB, labels=["estimate"], show_labels=False, draw_order=31
        ),
        static=True,
    )
    for step in result.steps:
        rec.set_time(TIMELINE, duration=step.time_s)
        decision = step.decision
        what = decision.table or f"head to yaw {np.degrees(decision.head_yaw_rad):+.0f}°"
        rec.log("strategy/decisions", rr.TextLog(f"{decision.state.value}: {what} ({decision.reason})"))
        rec.set_time(TIMELINE, duration=step.ended_s)
        estimate = step.robot_estimate
        rec.log(
            "field/robot/estimate",
            rr.Arrows2D.from_fields(
                origins=[[estimate.x_m, estimate.y_m]],
                vectors=[[ARROW_M * np.cos(estimate.yaw_rad), ARROW_M * np.sin(estimate.yaw_rad)]],
            ),
        )
        rec.log("plots/pose_error_m", rr.Scalars(step.position_error_m))
        if step.ball_estimate_m is not None:
            rec.log(
                "field/ball/estimate",
                rr.Points2D([step.ball_estimate_m], radii=0.05, colors=BALL_ESTIMATE_RGB, draw_order=26),
            )
            rec.log(
                "plots/ball_error_m",
                rr.Scalars(float(np.linalg.norm(step.ball_estimate_m - step.ball_truth_m))),
            )
    rec.set_time(TIMELINE, duration=result.time_s)
    rec.log("strategy/decisions", rr.TextLog(f"episode over: {result.outcome} at {result.time_s:.0f} s"))


def _log_tracking(rec: rr.RecordingStream, episode: SimulatedEpisode) -> None:
    """The estimates against the truth every 0.1 s (`SimulatedEpisode.tracking`)."""
    import rerun as rr

    series = (
        ("pose_error_m", "robot position error, every 0.1 s", 1),
        ("ball_error_m", "ball error, every 0.1 s", 3),
    )
    for name, label, _ in series:
        rec.log(f"plots/every_0.1s/{name}", rr.SeriesLines(names=[label]), static=True)
    rows = np.array(episode.tracking, dtype=float).reshape(-1, 4)
    for name, _, column in series:
        known = np.isfinite(rows[:, column])
        if known.any():
            rec.send_columns(
                f"plots/every_0.1s/{name}",
                indexes=[rr.TimeColumn(TIMELINE, duration=rows[known, 0])],
                columns=rr.Scalars.columns(scalars=rows[known, column]),
            )
