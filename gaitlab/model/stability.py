"""Static stability as CasADi constraints (paper §3): the CoM's ground projection c_xy inside the
support polygon with margin m, one half-plane per polygon edge, a_kᵀ c_xy ≤ b_k − m.

The residual b − A c − m (≥ 0 where the constraint holds) is one `casadi.Function`; the checker
evaluates it on every sample and the optimizer uses the same expression as its constraint. Polygons
are in the stance sole frame: the stance foot's contact rectangle in single support, the convex
hull of both feet's corners in double support (the other foot does not move in a phase).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from gaitlab.model.compiled import CompiledBatch
from gaitlab.model.support_polygon import convex_hull, edge_halfplanes
from gaitlab.phases.gait import Gait
from gaitlab.phases.posture import SWING_POSE
from runtime.robot.model import Robot
from runtime.robot.side import Side

MAX_EDGES = 8
"""Half-planes per polygon; shorter lists repeat their last edge (which changes no minimum)."""


@lru_cache(maxsize=1)
def _compiled_residual() -> CompiledBatch:
    return CompiledBatch(margin_residual_function(), chunk=2000)


@lru_cache(maxsize=1)
def margin_residual_function() -> ca.Function:
    """(c_xy (2), A (MAX_EDGES×2, row-major flattened), b (MAX_EDGES), m) → b − A c_xy − m (MAX_EDGES)."""
    c_xy = ca.SX.sym("c_xy", 2)
    a = ca.SX.sym("A", 2 * MAX_EDGES)
    b = ca.SX.sym("b", MAX_EDGES)
    m = ca.SX.sym("m")
    normals = ca.reshape(a, 2, MAX_EDGES).T
    return ca.Function(
        "static_margin_residual",
        [c_xy, a, b, m],
        [b - ca.mtimes(normals, c_xy) - m],
        ["c_xy", "A", "b", "m"],
        ["residual"],
    )


@dataclass(frozen=True)
class SupportPolygon:
    """A support polygon in a stance sole frame: vertices (k, 2) counter-clockwise, padded half-planes."""

    vertices_xy_m: np.ndarray
    normals: np.ndarray
    """(MAX_EDGES, 2) outward unit normals a_k."""
    offsets_m: np.ndarray
    """(MAX_EDGES,) b_k [m]."""
    edge_count: int

    @classmethod
    def of_points(cls, points_xy_m: np.ndarray) -> SupportPolygon:
        hull = convex_hull(points_xy_m)
        normals, offsets = edge_halfplanes(hull)
        pad = MAX_EDGES - len(hull)
        return cls(
            hull,
            np.vstack([normals, np.repeat(normals[-1:], pad, 0)]),
            np.r_[offsets, np.repeat(offsets[-1], pad)],
            len(hull),
        )


def phase_polygons(gait: Gait, robot: Robot) -> list[SupportPolygon]:
    """The support polygon of each phase, in that phase's stance sole frame. Phases with the same
    support (the single-support phases on one foot, the double supports of a regular walk) share
    one polygon, built once."""
    corners = {side: robot.contact_corners_in_sole_m(side) for side in Side}
    built: dict[tuple[Side, bytes | None], SupportPolygon] = {}
    polygons = []
    for phase in gait.phases:
        other = phase.start.vector[SWING_POSE].tobytes() if phase.kind.both_feet_down else None
        key = (phase.stance, other)
        if key not in built:
            points = corners[phase.stance][:, :2]
            if other is not None:
                swing = phase.start.transform_swing_to_stance()
                placed = corners[phase.stance.other] @ swing[:3, :3].T + swing[:3, 3]
                points = np.vstack([points, placed[:, :2]])
            built[key] = SupportPolygon.of_points(points)
        polygons.append(built[key])
    return polygons


@dataclass(frozen=True)
class MarginSamples:
    """Per-sample margin [m] (positive inside) and the index of the closest edge of that sample's polygon."""

    margin_m: np.ndarray
    edge_index: np.ndarray


def margins(
    points_xy_in_stance_m: np.ndarray, phase_index: np.ndarray, polygons: list[SupportPolygon]
) -> MarginSamples:
    """Half-plane margins min_k (b_k − a_kᵀ p) of points (n, 2), each against its phase's polygon,
    evaluated with the CasADi constraint function (m = 0)."""
    normals = np.stack([p.normals.reshape(-1) for p in polygons])[phase_index]
    offsets = np.stack([p.offsets_m for p in polygons])[phase_index]
    (residual,) = _compiled_residual()(points_xy_in_stance_m, normals, offsets, np.zeros(1))
    edges = np.argmin(residual, axis=1)
    counts = np.array([p.edge_count for p in polygons])[phase_index]
    return MarginSamples(residual[np.arange(len(residual)), edges], np.minimum(edges, counts - 1))
