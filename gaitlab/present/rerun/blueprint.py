"""Parts of the layouts the robot recordings share: series and limit lines, joint plots grouped per
leg, the 3D view that follows the robot and the view of the ground from above."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from gaitlab.present.rerun.robot import ROBOT_PREFIX, WORLD_FRAME
from runtime.robot.model import Robot
from runtime.robot.side import Side

if TYPE_CHECKING:
    import rerun as rr

BLUE, ORANGE, GREEN, RED, GREY, PURPLE = (
    0x1F77B4FF,
    0xFF7F0EFF,
    0x2CA02CFF,
    0xD62728FF,
    0x9A9A9AFF,
    0x9467BDFF,
)
"""Series colours (RGBA), matplotlib's tab10 ones and a grey."""
DESIRED = 0xFFB366FF
"""Desired (planned) values: a wide light-orange band under the measured line."""
LIMIT = 0x8C8C8CFF
FOOT_COLOURS = {"left": BLUE, "right": RED}
"""Footprints and swing paths: the left foot blue, the right red."""
PLANNED_FOOT_COLOURS = {"left": 0x9ECAE9FF, "right": 0xF2A7A7FF}
"""Planned footprints beside the measured ones of a playback: the same colours, paler."""

THIN, WIDE = 1.5, 4.0
"""Line widths [UI points]: measured or computed values, and the desired band under them."""

FOLLOW_OFFSET_M = (1.4, -1.7, 0.45)
"""Where the 3D view's eye starts, from the robot's CoM [m]: in front of it, to its right, a little
above the CoM, some 2.2 m away, so that the whole robot (1.34 m) and the ground around it show."""
ABOVE_M = 1.8
ROBOT_VIEW, GROUND_VIEW = "robot", "ground from above"
"""Height of the eye of the view from above over the CoM's ground projection [m]."""


def series(
    rec: rr.RecordingStream,
    path: str,
    time: rr.TimeColumn,
    values: np.ndarray,
    names: Sequence[str],
    colours: Sequence[int],
    widths: Sequence[float] | None = None,
) -> None:
    """Send (n, k) values as k named lines of one entity."""
    import rerun as rr

    rec.log(
        path,
        rr.SeriesLines(
            names=list(names),
            colors=np.array(colours, dtype=np.uint32),
            widths=list(widths or [THIN] * len(names)),
        ),
        static=True,
    )
    rec.send_columns(path, [time], rr.Scalars.columns(scalars=values))


def constant_lines(
    rec: rr.RecordingStream,
    path: str,
    timeline: str,
    span_s: tuple[float, float],
    values: Sequence[float],
    names: Sequence[str],
    colour: int = LIMIT,
) -> None:
    """Horizontal lines (limits, requirements) over the time span [s]: two samples each, not one per
    sample of the gait."""
    import rerun as rr

    time = rr.TimeColumn(timeline, duration=list(span_s))
    series(rec, path, time, np.tile(np.asarray(values, dtype=float), (2, 1)), names, [colour] * len(values))


def joint_groups(robot: Robot) -> list[tuple[str, list[str]]]:
    """The robot's joints by group: each leg hip to ankle, then the others (head, arms)."""
    legs = [(f"{side} leg", list(robot.leg_joints(side))) for side in (Side.LEFT, Side.RIGHT)]
    in_legs = {name for _, names in legs for name in names}
    others = [name for name in robot.joint_names if name not in in_legs]
    return [*legs, *([("head and arms", others)] if others else [])]


def joint_title(name: str) -> str:
    """A joint's name for a plot title: `left_hip_yaw` → `left hip yaw`."""
    return name.replace("_", " ")


def joint_columns(robot: Robot, root: str, title: str) -> Any:
    """A tab with one column of plots per joint group (left leg, right leg, head and arms), one plot
    per joint under `root`, titled by its joint; legends hidden (the tab's colours are in
    docs/recordings.md, and hovering a line names it)."""
    import rerun.blueprint as rrb

    columns = []
    for _, names in joint_groups(robot):
        views: list[Any] = [
            rrb.TimeSeriesView(
                origin=f"{root}/{name}", name=joint_title(name), plot_legend=rrb.PlotLegend(visible=False)
            )
            for name in names
        ]
        columns.append(rrb.Vertical(*views))
    return rrb.Horizontal(*columns, name=title)


def robot_view(start_com_m: np.ndarray) -> Any:
    """The 3D view of the robot in the world, its eye following the CoM (`/world/com`) from in front
    and to the right."""
    import rerun.blueprint as rrb

    target = np.asarray(start_com_m, dtype=float)
    return rrb.Spatial3DView(
        origin="/",
        contents=["+ /world/**", f"+ /{ROBOT_PREFIX}/**"],
        name=ROBOT_VIEW,
        spatial_information=rrb.SpatialInformation(target_frame=WORLD_FRAME),
        eye_controls=rrb.EyeControls3D(
            position=target + np.asarray(FOLLOW_OFFSET_M),
            look_target=target,
            eye_up=(0.0, 0.0, 1.0),
            tracking_entity="/world/com",
        ),
        line_grid=rrb.LineGrid3D(spacing=0.1),
    )


def ground_view(start_com_m: np.ndarray) -> Any:
    """The ground seen from above without the robot (which would hide it): x forward is up on the
    screen, y left is left; the eye follows the CoM's ground projection."""
    import rerun.blueprint as rrb

    target = np.array([start_com_m[0], start_com_m[1], 0.0])
    return rrb.Spatial3DView(
        origin="/world",
        contents=["+ /world/**", "- /world/com"],
        name=GROUND_VIEW,
        spatial_information=rrb.SpatialInformation(target_frame=WORLD_FRAME),
        eye_controls=rrb.EyeControls3D(
            position=target + np.array([0.0, 0.0, ABOVE_M]),
            look_target=target,
            eye_up=(1.0, 0.0, 0.0),
            tracking_entity="/world/com_projection",
        ),
        line_grid=rrb.LineGrid3D(spacing=0.1),
    )


def panels() -> list[Any]:
    """The viewer's side panels collapsed (their buttons stay in the top bar), the time panel to its
    compact bar: the views get the window."""
    import rerun.blueprint as rrb

    return [
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(state="collapsed"),
    ]


def text_log(origin: str, name: str, levels: bool = False) -> Any:
    """A text log view showing the time and the message (and the level, if `levels`), not the entity
    path: the messages get the width."""
    import rerun.blueprint as rrb
    from rerun.blueprint.encodings import TextLogColumnKind

    kinds = [TextLogColumnKind.LogLevel, TextLogColumnKind.Body] if levels else [TextLogColumnKind.Body]
    return rrb.TextLogView(origin=origin, name=name, columns=rrb.TextLogColumns(text_log_columns=kinds))
