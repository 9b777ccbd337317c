"""The figures of `gaitlab report`, each rendered to PNG bytes with matplotlib's Agg renderer.

matplotlib is imported inside the functions (it is slow to import and only the report needs it);
figures are `matplotlib.figure.Figure` objects that pyplot never registers, so nothing global is
left behind and no backend needs choosing: saving a PNG renders with Agg. Plots show SI quantities in readable
units, said on every axis: millimetres for margins, degrees for angles, N·m for torques.
"""

from __future__ import annotations

import io
import struct
from typing import TYPE_CHECKING

import numpy as np

from gaitlab.analysis import GaitAnalysis
from gaitlab.phases.schema import PhaseKind
from gaitlab.phases.trajectory import phase_start_times_s
from runtime.robot.side import Side

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from gaitlab.dynamic.sweep import SweepPoint
    from runtime.player import PlaybackResult

DPI = 100
"""Resolution of every PNG [dots per inch]; figure sizes are in inches, so pixels ≈ inches × DPI."""
MAX_PLOT_POINTS = 5000
"""Samples drawn per curve at most (curves are decimated evenly; worst values come from all samples)."""
SIDE_COLOURS = {Side.LEFT: "tab:blue", Side.RIGHT: "tab:red"}
LIMIT_COLOUR = "black"
REQUIRED_COLOUR = "tab:purple"


def warm_up() -> None:
    """Import matplotlib and load its fonts by drawing a tiny figure (before forking workers)."""
    figure = _figure(1.0, 1.0)
    figure.text(0.5, 0.5, "α")
    _png(figure)


def _figure(width_in: float, height_in: float, constrained: bool = True) -> Figure:
    """A figure outside pyplot; `constrained` layout, or none (the caller places the axes: faster)."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width_in, height_in), dpi=DPI, layout="constrained" if constrained else None)


def _png(figure: Figure) -> tuple[bytes, tuple[int, int]]:
    """Render a figure: PNG bytes (no timestamp, so equal input gives equal files) and the image's
    (width, height) [px] as written (read back from the PNG header: matplotlib truncates).

    The figure is not pyplot's, so there is nothing to close: it is freed with its last reference
    when the drawing function returns (`Figure.clear()` would cost a fifth of the drawing time)."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=DPI, metadata={"Software": None})
    png = buffer.getvalue()
    width, height = struct.unpack(">II", png[16:24])
    return png, (int(width), int(height))


def _map_axes(
    low: np.ndarray, high: np.ndarray, width_in: float, legend_in: float, max_height_in: float
) -> tuple[Figure, Axes, tuple[np.ndarray, np.ndarray]]:
    """A figure holding one equal-aspect map of at least the box `low`–`high` [m], placed by hand:
    y labels on the left, a legend column of `legend_in` [in] on the right. The axes' height follows
    the box's aspect within [1.6 in, `max_height_in`]; the shorter side of the box is widened to
    keep the scale equal. Returns (figure, axes, the (low, high) limits shown [m])."""
    left_in, right_in, bottom_in, top_in = 0.85, 0.15 + legend_in, 0.6, 0.45
    span = high - low
    axes_width_in = width_in - left_in - right_in
    axes_height_in = float(np.clip(axes_width_in * span[1] / span[0], 1.6, max_height_in))
    box_in = np.array([axes_width_in, axes_height_in])
    half = 0.5 * box_in * float(np.max(span / box_in))
    middle = 0.5 * (low + high)
    height_in = axes_height_in + bottom_in + top_in
    figure = _figure(width_in, height_in, constrained=False)
    axes = figure.add_axes(
        (left_in / width_in, bottom_in / height_in, axes_width_in / width_in, axes_height_in / height_in)
    )
    axes.set_xlim(middle[0] - half[0], middle[0] + half[0])
    axes.set_ylim(middle[1] - half[1], middle[1] + half[1])
    axes.set_aspect("equal")
    return figure, axes, (middle - half, middle + half)


def _stride(n: int) -> int:
    return max(1, int(np.ceil(n / MAX_PLOT_POINTS)))


def _phase_first_samples(analysis: GaitAnalysis) -> np.ndarray:
    """Index of the first sample of every phase (phases are contiguous and in order)."""
    index = analysis.trajectory.phase_index
    return np.searchsorted(index, np.arange(len(analysis.gait.phases)), side="left")


def _to_world_xy(transform_to_world: np.ndarray, points_xy_m: np.ndarray) -> np.ndarray:
    """Ground points (k, 2) of a frame → world ground points (k, 2) with a 4×4 transform."""
    return points_xy_m @ transform_to_world[:2, :2].T + transform_to_world[:2, 3]


def _mark_phases(axes: Axes, analysis: GaitAnalysis, legend: bool = True) -> None:
    """Shade single-support phases by stance foot and draw every phase boundary as a dotted line."""
    gait = analysis.gait
    starts = phase_start_times_s(gait)
    labelled: set[Side] = set()
    for phase, start in zip(gait.phases, starts, strict=True):
        if phase.kind is PhaseKind.SINGLE_SUPPORT:
            label = None
            if legend and phase.stance not in labelled:
                label = f"single support on {phase.stance.value} foot"
                labelled.add(phase.stance)
            axes.axvspan(
                start,
                start + phase.duration_s,
                color=SIDE_COLOURS[phase.stance],
                alpha=0.08,
                lw=0,
                label=label,
            )
    for boundary in starts[1:]:
        axes.axvline(boundary, color="0.6", lw=0.6, ls=":", zorder=0)
    axes.set_xlim(0.0, gait.duration_s)


def top_view(analysis: GaitAnalysis) -> tuple[bytes, tuple[int, int]]:
    """Top view in the world frame: every phase's support polygon, both footprints at every phase
    start (and at the end), the CoM ground path and the ZMP path. Returns (PNG, size [px])."""
    trajectory, robot, gait = analysis.trajectory, analysis.robot, analysis.gait
    firsts = _phase_first_samples(analysis)
    com = analysis.to_world(analysis.position_com_in_stance_m)[:, :2]
    zmp = analysis.to_world(analysis.position_zmp_in_stance_m[:, :2])
    polygons: dict[tuple[float, ...], tuple[np.ndarray, PhaseKind, Side]] = {}
    for phase, polygon, k in zip(gait.phases, analysis.polygons, firsts, strict=True):
        world = _to_world_xy(trajectory.transform_stance_to_world[k], polygon.vertices_xy_m)
        kind = (
            PhaseKind.SINGLE_SUPPORT if phase.kind is PhaseKind.SINGLE_SUPPORT else PhaseKind.DOUBLE_SUPPORT
        )
        polygons.setdefault(tuple(np.round(world, 4).ravel()), (world, kind, phase.stance))
    feet: dict[tuple[float, ...], tuple[np.ndarray, Side]] = {}
    for side, transforms in (
        (Side.LEFT, trajectory.transform_left_sole_to_world),
        (Side.RIGHT, trajectory.transform_right_sole_to_world),
    ):
        corners = robot.contact_corners_in_sole_m(side)[:, :2]
        for k in [*firsts, len(trajectory) - 1]:
            world = _to_world_xy(transforms[k], corners)
            feet.setdefault(tuple(np.round(world, 4).ravel()), (world, side))
    points = np.vstack([com, *[w for w, _ in feet.values()]])
    low, high = points.min(axis=0) - 0.06, points.max(axis=0) + 0.06
    figure, axes, (shown_low, shown_high) = _map_axes(low, high, 11.0, 3.3, 8.0)
    from matplotlib.patches import Polygon

    labelled: set[str] = set()

    def once(label: str) -> str | None:
        if label in labelled:
            return None
        labelled.add(label)
        return label

    for world, kind, stance in polygons.values():
        if kind is PhaseKind.SINGLE_SUPPORT:
            patch = Polygon(
                world,
                closed=True,
                facecolor=SIDE_COLOURS[stance],
                alpha=0.18,
                edgecolor="none",
                label=once(f"support polygon, single support on {stance.value} foot"),
            )
        else:
            patch = Polygon(
                world,
                closed=True,
                facecolor="0.5",
                alpha=0.10,
                edgecolor="0.45",
                lw=0.8,
                ls="--",
                label=once("support polygon, double support"),
            )
        axes.add_patch(patch)
    for world, side in feet.values():
        axes.add_patch(
            Polygon(
                world,
                closed=True,
                fill=False,
                edgecolor=SIDE_COLOURS[side],
                lw=1.2,
                label=once(f"{side.value} footprint"),
            )
        )
    step = _stride(len(com))
    axes.plot(zmp[::step, 0], zmp[::step, 1], color="tab:orange", lw=0.8, alpha=0.9, label="ZMP path")
    axes.plot(com[::step, 0], com[::step, 1], color="black", lw=1.6, label="CoM ground projection")
    axes.plot(*com[0], "o", color="black", ms=6, label="CoM start")
    axes.plot(*com[-1], "s", color="black", ms=6, mfc="white", label="CoM end")
    outside = np.any((zmp < shown_low) | (zmp > shown_high), axis=1)
    if outside.any():
        axes.plot([], [], " ", label=f"ZMP clipped to the view at {int(outside.sum())} samples")
    axes.set_xlabel("x (world, forward) [m]")
    axes.set_ylabel("y (world, left) [m]")
    axes.set_title(f"{gait.name}: top view, world frame (x forward, y left)")
    axes.grid(True, lw=0.4, alpha=0.5)
    axes.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    return _png(figure)


def margins(analysis: GaitAnalysis, required_margin_m: float) -> tuple[bytes, tuple[int, int]]:
    """Static margin (CoM) and ZMP margin over time [mm], the required static margin and the ZMP's
    zero limit drawn, phases marked, each worst sample labelled. Returns (PNG, size [px])."""
    time_s = analysis.trajectory.time_s
    step = _stride(len(time_s))
    size = (11.0, 6.0)
    figure = _figure(*size)
    top, bottom = figure.subplots(2, 1, sharex=True)
    for axes, samples, limit_m, limit_label, title in (
        (
            top,
            analysis.static_margin.margin_m,
            required_margin_m,
            f"required margin {1000 * required_margin_m:.1f} mm",
            "static margin: CoM ground projection to the nearest support-polygon edge",
        ),
        (
            bottom,
            analysis.zmp_margin.margin_m,
            0.0,
            "limit 0 mm (polygon edge)",
            "ZMP margin: ZMP (full dynamics) to the nearest support-polygon edge",
        ),
    ):
        _mark_phases(axes, analysis, legend=axes is top)
        values_mm = 1000 * samples
        axes.plot(time_s[::step], values_mm[::step], color="black", lw=1.2, label="margin")
        axes.axhline(1000 * limit_m, color=REQUIRED_COLOUR, lw=1.4, ls="--", label=limit_label)
        k = int(np.nanargmin(samples))
        axes.plot(
            time_s[k],
            values_mm[k],
            "v",
            color="tab:red" if samples[k] < limit_m else "tab:green",
            ms=8,
            label=f"worst {values_mm[k]:.1f} mm at t = {time_s[k]:.2f} s",
        )
        axes.set_ylabel("margin [mm]")
        axes.set_title(title, fontsize=11)
        axes.grid(True, axis="y", lw=0.4, alpha=0.5)
        axes.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    bottom.set_xlabel("time [s] (dotted lines: phase boundaries)")
    return _png(figure)


def joint_grid(
    analysis: GaitAnalysis,
    values: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    scale: float,
    unit: str,
    title: str,
    curve_label: str,
) -> tuple[bytes, tuple[int, int]]:
    """Small multiples of the leg joints (rows hip yaw … ankle roll, columns left and right leg):
    `values` (n, nq) against `lower` and `upper` (nq,), all multiplied by `scale` for display in
    `unit`. Each title gives the smallest room to a limit. Returns (PNG, size [px])."""
    robot = analysis.robot
    time_s = analysis.trajectory.time_s
    step = _stride(len(time_s))
    rows = len(robot.leg_joint_names) // 2
    size = (11.0, 1.75 * rows + 1.0)
    figure = _figure(*size, constrained=False)  # constrained layout would double the drawing time
    grid = figure.subplots(rows, 2, sharex=True, squeeze=False)
    from matplotlib.ticker import MaxNLocator

    figure.subplots_adjust(
        left=0.075, right=0.985, bottom=0.5 / size[1], top=1 - 0.75 / size[1], wspace=0.16, hspace=0.42
    )
    for column, side in enumerate((Side.LEFT, Side.RIGHT)):
        names = robot.leg_joints(side)
        for row, name in enumerate(names):
            axes = grid[row, column]
            j = robot.joint_index(name)
            shown = scale * values[:, j]
            low, high = scale * lower[j], scale * upper[j]
            axes.axhspan(low, high, color="tab:green", alpha=0.06, lw=0)
            axes.axhline(low, color=LIMIT_COLOUR, lw=1.2, ls="--", label="limit")
            axes.axhline(high, color=LIMIT_COLOUR, lw=1.2, ls="--")
            axes.plot(time_s[::step], shown[::step], color=SIDE_COLOURS[side], lw=1.3, label=curve_label)
            room = float(np.min(np.minimum(shown - low, high - shown)))
            pad = 0.06 * (high - low)
            axes.set_ylim(min(low, float(shown.min())) - pad, max(high, float(shown.max())) + pad)
            axes.set_title(f"{name}  (closest to a limit: {room:.1f} {unit})", fontsize=9.5, y=1.0)
            axes.set_ylabel(f"[{unit}]", fontsize=9)
            axes.yaxis.set_major_locator(MaxNLocator(nbins=4))
            axes.tick_params(labelsize=8)
            axes.grid(True, axis="y", lw=0.4, alpha=0.4)
        grid[-1, column].set_xlabel("time [s]")
        grid[-1, column].set_xlim(0.0, analysis.gait.duration_s)
    handles, labels = grid[0, 0].get_legend_handles_labels()
    figure.legend(handles, labels, loc="upper right", ncols=2, fontsize=9, frameon=False)
    figure.suptitle(title, fontsize=12, x=0.02, ha="left", y=1 - 0.12 / size[1], va="top")
    return _png(figure)


def joint_angles(analysis: GaitAnalysis) -> tuple[bytes, tuple[int, int]]:
    """Leg joint angles [deg] against the URDF position limits."""
    limits = analysis.robot.limits
    return joint_grid(
        analysis,
        analysis.ik.q_rad,
        limits.lower_rad,
        limits.upper_rad,
        float(np.degrees(1.0)),
        "deg",
        f"{analysis.gait.name}: leg joint angles q (IK) against the position limits",
        "q",
    )


def joint_velocities(analysis: GaitAnalysis) -> tuple[bytes, tuple[int, int]]:
    """Leg joint velocities [deg/s] against ± the speed limits."""
    limit = analysis.robot.limits.velocity_rad_s
    return joint_grid(
        analysis,
        analysis.ik.qd_rad_s,
        -limit,
        limit,
        float(np.degrees(1.0)),
        "deg/s",
        f"{analysis.gait.name}: leg joint velocities q̇ against ± the speed limits",
        "q̇",
    )


def static_torques(analysis: GaitAnalysis) -> tuple[bytes, tuple[int, int]]:
    """The torques a gait is checked by [N·m] against ± the motor torque limits: the static (gravity)
    torques τ_g, or a dynamic gait's inverse dynamics fed forward."""
    from gaitlab.contact import planned_contact

    limit = analysis.robot.limits.torque_Nm
    static = analysis.gait.dynamic is None
    title = (
        "static torques τ_g = α G_R + (1 − α) G_L"
        if static
        else "inverse-dynamics torques fed forward (with viscous friction)"
    )
    return joint_grid(
        analysis,
        analysis.tau_gravity_Nm if static else planned_contact(analysis).tau_feedforward_Nm,
        -limit,
        limit,
        1.0,
        "N·m",
        f"{analysis.gait.name}: {title} against ± the motor torque limits",
        "τ_g" if static else "τ",
    )


def speed_against_step_length(
    gait_name: str, points: Sequence[SweepPoint], step_length_m: float
) -> tuple[bytes, tuple[int, int]]:
    """Mean speed [m/s] against step length [m] of a step-length sweep (`gaitlab.dynamic.sweep`)."""
    size = (9.0, 4.2)
    figure = _figure(*size)
    axes = figure.add_subplot()
    passing = [p for p in points if p.checks_passed and p.planned_speed_m_s is not None]
    axes.plot(
        [p.step_length_m * 100 for p in passing],
        [p.planned_speed_m_s or 0.0 for p in passing],
        color="grey",
        lw=1.2,
        label="planned (passes its checks)",
    )
    for point in points:
        x = point.step_length_m * 100
        if point.simulated_speed_m_s is None:
            axes.plot(x, point.planned_speed_m_s or 0.0, "x", color="tab:red", ms=8)
            continue
        axes.plot(
            x,
            point.simulated_speed_m_s,
            "o",
            ms=8,
            color="tab:green" if point.meets_bars else "tab:orange",
            fillstyle="full" if point.meets_bars else "none",
        )
        axes.annotate(
            f"{100 * (point.torque_peak_ratio or 0.0):.0f} %",
            (x, point.simulated_speed_m_s),
            textcoords="offset points",
            xytext=(0, 9),
            ha="center",
            fontsize=8,
        )
    axes.plot([], [], "o", color="tab:green", label="MuJoCo, meets the bars (torque peak)")
    axes.plot([], [], "o", color="tab:orange", fillstyle="none", label="MuJoCo, misses a bar")
    axes.plot([], [], "x", color="tab:red", label="refused, or fails a check")
    axes.axvline(step_length_m * 100, color="black", ls=":", lw=1)
    axes.set_xlabel("step length [cm]")
    axes.set_ylabel("mean speed [m/s] (start and stop included)")
    axes.set_title(f"{gait_name}: speed against step length", fontsize=11)
    axes.grid(True, lw=0.4, alpha=0.5)
    axes.legend(loc="upper left", fontsize=8, frameon=False)
    return _png(figure)


def alpha(analysis: GaitAnalysis) -> tuple[bytes, tuple[int, int]]:
    """The gravity-compensation blend α = d_L / (d_L + d_R) over time (1: CoM over the right foot)."""
    time_s = analysis.trajectory.time_s
    step = _stride(len(time_s))
    size = (11.0, 3.4)
    figure = _figure(*size)
    axes = figure.add_subplot()
    _mark_phases(axes, analysis)
    axes.plot(time_s[::step], analysis.alpha[::step], color="black", lw=1.3, label="α")
    axes.set_ylim(-0.05, 1.05)
    axes.set_yticks([0.0, 0.25, 0.5, 0.75, 1.0])
    axes.set_xlabel("time [s] (dotted lines: phase boundaries)")
    axes.set_ylabel("α [1]")
    axes.set_title("α = d_L / (d_L + d_R): 1 = CoM over the right foot, 0 = over the left foot", fontsize=11)
    axes.grid(True, axis="y", lw=0.4, alpha=0.5)
    axes.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    return _png(figure)


def simulated_path(
    analysis: GaitAnalysis, result: PlaybackResult, planned_xy_m: tuple[float, float]
) -> tuple[bytes, tuple[int, int]]:
    """Planned against simulated ground path of the point midway between the soles, both from the
    start position [m], with the planned and reached end points. Returns (PNG, size [px])."""
    trajectory = analysis.trajectory
    middle = 0.5 * (
        trajectory.transform_left_sole_to_world[:, :2, 3] + trajectory.transform_right_sole_to_world[:, :2, 3]
    )
    planned = middle - middle[0]
    soles = np.array(result.log.sole_position_m)
    simulated = soles.mean(axis=1)[:, :2] - soles[0].mean(axis=0)[:2] if len(soles) else np.zeros((1, 2))
    points = np.vstack([planned, simulated, [planned_xy_m]])
    low, high = points.min(axis=0) - 0.05, points.max(axis=0) + 0.05
    figure, axes, _ = _map_axes(low, high, 9.0, 2.5, 6.0)
    step = _stride(len(planned))
    axes.plot(planned[::step, 0], planned[::step, 1], color="tab:gray", lw=2.0, label="planned")
    axes.plot(simulated[:, 0], simulated[:, 1], color="tab:green", lw=1.3, label="MuJoCo")
    axes.plot(*planned_xy_m, "x", color="tab:gray", ms=10, mew=2, label="planned end (table metadata)")
    axes.plot(*simulated[-1], "o", color="tab:green", ms=7, label="simulated end")
    axes.plot(0.0, 0.0, "k+", ms=10, label="start")
    axes.set_xlabel("x from start (world, forward) [m]")
    axes.set_ylabel("y from start (world, left) [m]")
    axes.set_title("ground path of the point midway between the soles", fontsize=11)
    axes.grid(True, lw=0.4, alpha=0.5)
    axes.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    return _png(figure)


def simulated_joints(analysis: GaitAnalysis, result: PlaybackResult) -> tuple[bytes, tuple[int, int]]:
    """Per joint, in MuJoCo: tracking error RMS [deg] and peak |τ sent| / motor torque limit.
    Returns (PNG, size [px])."""
    robot = analysis.robot
    names = list(robot.joint_names)
    colours = [
        SIDE_COLOURS[Side.LEFT]
        if n in robot.leg_joints(Side.LEFT)
        else SIDE_COLOURS[Side.RIGHT]
        if n in robot.leg_joints(Side.RIGHT)
        else "0.55"
        for n in names
    ]
    rms_deg = np.degrees(result.tracking_rms_per_joint_rad)
    peak = np.nanmax(np.abs(result.log.tau_sent_Nm), axis=0) / robot.limits.torque_Nm
    size = (11.0, 6.5)
    figure = _figure(*size)
    top, bottom = figure.subplots(2, 1, sharex=True)
    positions = np.arange(len(names))
    top.bar(positions, rms_deg, color=colours)
    top.set_ylabel("tracking RMS [deg]")
    top.set_title(
        f"tracking error q_d − q, RMS after the start-up ramp (legs: {np.degrees(result.tracking_rms_rad):.3f} deg)",
        fontsize=11,
    )
    bottom.bar(positions, peak, color=colours)
    bottom.axhline(1.0, color=LIMIT_COLOUR, lw=1.2, ls="--")
    bottom.set_ylim(0.0, max(1.1, float(np.nanmax(peak)) * 1.1))
    bottom.set_ylabel("peak |τ| / limit [1]")
    bottom.set_title(
        "peak torque sent (PD + gravity compensation) relative to the motor limit (dashed: the limit)",
        fontsize=11,
    )
    bottom.set_xticks(positions, names, rotation=55, ha="right", fontsize=8.5)
    for axes in (top, bottom):
        axes.grid(True, axis="y", lw=0.4, alpha=0.5)
    return _png(figure)


def margin_against_speed(
    speed_m_s: np.ndarray, margin_m: np.ndarray, passed: np.ndarray, required_margin_m: float
) -> tuple[bytes, tuple[int, int]]:
    """A sweep's variants: worst static margin [mm] against mean speed [mm/s], passing ones green."""
    figure = _figure(7.0, 4.2)
    axes = figure.add_subplot()
    for mask, colour, label in (
        (passed, "tab:green", "passes every check"),
        (~passed, "tab:red", "fails a check"),
    ):
        if mask.any():
            axes.scatter(
                1000 * speed_m_s[mask], 1000 * margin_m[mask], s=14, c=colour, label=label, alpha=0.8
            )
    axes.axhline(
        1000 * required_margin_m, color=REQUIRED_COLOUR, linestyle="--", label="required static margin"
    )
    axes.set_xlabel("mean speed [mm/s] (planned distance / duration)")
    axes.set_ylabel("worst static margin [mm]")
    axes.grid(alpha=0.3)
    axes.legend(loc="best", fontsize="small")
    return _png(figure)


def passing_region(
    x: np.ndarray, y: np.ndarray, passed: np.ndarray, x_label: str, y_label: str
) -> tuple[bytes, tuple[int, int]]:
    """The fraction of variants that pass at each (x, y) of two swept variables (over the others)."""
    pairs, inverse = np.unique(np.column_stack([x, y]), axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    fraction = np.bincount(inverse, weights=passed.astype(float)) / np.bincount(inverse)
    figure = _figure(7.0, 4.8)
    axes = figure.add_subplot()
    drawn = axes.scatter(
        pairs[:, 0],
        pairs[:, 1],
        c=fraction,
        cmap="RdYlGn",
        vmin=0.0,
        vmax=1.0,
        s=90,
        marker="s",
        edgecolors="grey",
    )
    figure.colorbar(drawn, ax=axes, label="fraction of variants that pass")
    axes.set_xlabel(x_label)
    axes.set_ylabel(y_label)
    axes.grid(alpha=0.3)
    return _png(figure)
