"""Planning a dynamic gait when its phase file is loaded, with located errors for what cannot be planned.

Refused (exit 2, `InputError` naming the phase, the time and the constraint): a ZMP reference that
leaves its support polygon (by the margin), and footsteps and timings for which no CoM path keeps
the ZMP inside the polygons (`gaitlab.dynamic.lipm.PlanningError`). Footsteps that overlap and steps
the legs cannot reach are refused by the loader's geometric checks, which sample the planned motion.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from gaitlab.dynamic.lipm import PlanningError, plan_com
from gaitlab.dynamic.plan import Grid, PlannedMotion, PlanSettings, com_problem
from gaitlab.phases.gait import Gait
from gaitlab.phases.schema import DynamicSettings
from runtime.config import FieldPath, YamlDocument
from runtime.errors import InputError, Problem
from runtime.robot.model import Robot

REFERENCE_TOLERANCE_M = 1e-9


def plan_settings(settings: DynamicSettings) -> PlanSettings:
    """The planner's settings from a gait's (filled-in) `dynamic:` block."""
    if settings.zmp_margin_m is None:
        raise ValueError("zmp_margin_m must be filled in before planning")
    return PlanSettings(
        zmp_margin_m=settings.zmp_margin_m,
        zmp_shift_m=settings.zmp_shift_m,
        com_bounce_m=settings.com_bounce_m,
        com_bounce_phase=settings.com_bounce_phase,
    )


def _problem_at(
    gait: Gait, grid: Grid, knot: int, message: str, document: YamlDocument, field: FieldPath | None = None
) -> Problem:
    """A problem at `field` (default: where the phase of `knot` comes from) naming that phase and time."""
    from gaitlab.phases.load import phase_label

    index = int(grid.phase_index[knot])
    phase = gait.phases[index]
    return document.problem(
        phase.origin if field is None else field,
        f"{phase_label(index, phase)} at t = {grid.time_s[knot]:.2f} s: {message}",
    )


def plan_gait(gait: Gait, robot: Robot, document: YamlDocument) -> Gait:
    """`gait` with its planned motion (the pendulum model; `gaitlab.dynamic.analysis` corrects it for
    the full dynamics). Raises `InputError` located at the phase where planning fails."""
    if gait.dynamic is None:
        raise ValueError("plan_gait needs a dynamic gait")
    settings = plan_settings(gait.dynamic)
    problem, grid = com_problem(gait, robot, settings)
    inside = problem.offsets_m - np.einsum("kej,kj->ke", problem.normals, problem.reference_xy_m)
    real = np.arange(problem.normals.shape[1])[None, :] < problem.edge_count[:, None]
    worst = np.where(real, inside, np.inf).min(axis=1)
    outside = (problem.weight > 0) & (worst < -REFERENCE_TOLERANCE_M)
    if outside.any():
        knot = int(np.flatnonzero(outside)[np.argmin(worst[outside])])
        raise InputError(
            [
                _problem_at(
                    gait,
                    grid,
                    knot,
                    f"the ZMP reference is {-worst[knot] * 1000:.1f} mm outside the support polygon "
                    f"shrunk by the ZMP margin (zmp_margin_m {settings.zmp_margin_m} m, zmp_shift_m "
                    f"{settings.zmp_shift_m} m along the sole)",
                    document,
                    ("dynamic",),
                )
            ]
        )
    try:
        plan = plan_com(problem)
    except PlanningError as error:
        knot = max(error.knot, 0)
        raise InputError(
            [
                _problem_at(
                    gait,
                    grid,
                    knot,
                    f"{error}; lengthen the initial, final or double-support phases, or shorten the steps",
                    document,
                )
            ]
        ) from None
    return replace(gait, motion=PlannedMotion(plan, problem, grid, settings, np.zeros((problem.knots, 2))))
